#!/usr/bin/env bash
# Tests of host_sim/vcan-run (`make test-vcan`): exit status, the sandbox's
# CAN/CAN FD interfaces, multicast route and UDP multicast, working directory,
# environment and arguments, stdout/stderr kept apart, files written inside
# reaching the host, and a 100000-frame throughput smoke (tests/vm/inside.sh
# does the checks inside). In VM mode each vcan-run call boots the VM once.
# Native mode runs natively where the kernel has vcan, else inside the VM.
set -u
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$top"
VR=$top/host_sim/vcan-run
out=build/tests/vm
mkdir -p "$out"
pass=0 fail=0
ok()  { echo "ok - $*"; pass=$((pass + 1)); }
bad() { echo "FAIL - $*"; fail=$((fail + 1)); }
check() { local d=$1; shift; if "$@"; then ok "$d"; else bad "$d"; fi; }
now() { echo "$EPOCHREALTIME"; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t_all=$(now)

# Exit status: exactly CMD's, also for a non-zero one.
t=$(now); "$VR" -- sh -c 'exit 7'; rc=$?
check "vcan-run -- sh -c 'exit 7' returns 7 (got $rc, $(secs "$t" "$(now)") s)" [ "$rc" -eq 7 ]

# Everything else in one run, started from a subdirectory with a fresh token
# in the environment; inside.sh prints ok/FAIL lines.
# MODE native-in-vm: vcan-run's native mode (a network namespace, vcan0 and
# vcan1 created there by host_sim/vm/netsetup.sh) run inside the VM, whose
# Debian kernel has vcan: the path a Linux box with vcan takes, on a machine
# without kernel CAN. The guest runs as root, so this is `unshare -n`; a
# non-root caller's `unshare -rn` runs only on a host with vcan (the guest is
# chrooted, and unshare(CLONE_NEWUSER) fails with EPERM in a chroot).
run_inside() {   # run_inside MODE
  local mode=$1 token t rc n want
  local -a wrap=("$VR")
  [ "$mode" = native-in-vm ] && wrap=(env VCAN_RUN_MODE=vm "$VR" env VCAN_RUN_MODE=native "$VR")
  want=$(grep -c '^check ' tests/vm/inside.sh)
  token=$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')
  rm -f "$out/from-guest.txt"
  t=$(now)
  (cd tests/vm && VCAN_RUN_MODE=$mode VSR_TEST_TOKEN=$token VSR_TEST_PATH=$PATH \
     "${wrap[@]}" ./inside.sh "$token" "$top/tests/vm" "$top/$out" "two words" \
     > "$top/$out/inside.$mode.out" 2> "$top/$out/inside.$mode.err")
  rc=$?
  echo "# $mode run: $(secs "$t" "$(now)") s, stderr: $(grep '^vcan-run:' "$out/inside.$mode.err" | tr '\n' ' ')"
  sed "s/^/  [$mode] /" "$out/inside.$mode.out"
  n=$(grep -c '^ok - ' "$out/inside.$mode.out")
  check "[$mode] inside.sh exits 0 (got $rc)" [ "$rc" -eq 0 ]
  check "[$mode] inside.sh passed its $want checks (got $n)" [ "$n" -eq "$want" ]
  check "[$mode] stderr of the command reached stderr" grep -qx "to-stderr $token" "$out/inside.$mode.err"
  check "[$mode] ... and not stdout" test -z "$(grep to-stderr "$out/inside.$mode.out")"
  check "[$mode] the file written inside is on the host" grep -qx "$token" "$out/from-guest.txt"
  if [ "$mode" = native-in-vm ]; then
    check "[$mode] vcan-run said how it ran: the VM, then native inside it" \
      [ "$(grep '^vcan-run:' "$out/inside.$mode.err" | cut -d' ' -f2 | tr '\n' ' ')" = "VM native " ]
  else
    check "[$mode] vcan-run said how it ran" grep -q "^vcan-run: $( [ "$mode" = vm ] && echo VM || echo native)" "$out/inside.$mode.err"
  fi
}

run_inside vm

# Native mode: only where this kernel can create vcan in a namespace.
if VCAN_RUN_MODE=native VCAN_RUN_QUIET=1 "$VR" true 2>/dev/null; then
  run_inside native
else
  VCAN_RUN_MODE=native "$VR" true 2>"$out/native.err"; rc=$?
  check "native mode refused on this kernel (no vcan): status 125 (got $rc)" [ "$rc" -eq 125 ]
  echo "# native mode not available here: $(cat "$out/native.err"); running it inside the VM"
  run_inside native-in-vm
fi

echo "# test-vcan took $(secs "$t_all" "$(now)") s"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
