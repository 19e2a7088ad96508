#!/usr/bin/env bash
# Runs under host_sim/vcan-run (from tests/vm/test_vcan.sh): checks what the
# sandbox must provide. Usage: inside.sh TOKEN EXPECTED_CWD OUTDIR "two words"
# Prints "ok - ..." / "FAIL - ..." lines; exits 1 if any check failed.
set -u
token=$1 want_cwd=$2 outdir=$3 spaced=$4
fails=0
ok()  { echo "ok - $*"; }
bad() { echo "FAIL - $*"; fails=$((fails + 1)); }
check() { local d=$1; shift; if "$@"; then ok "$d"; else bad "$d"; fi; }
tmp=$(mktemp -d)
# Debian's python3 itself: a pyenv shim first in PATH costs ~10 s per start
# in the VM (it runs a dozen processes, each exec slow under TCG).
py3=/usr/bin/python3

# The caller's working directory, environment and arguments.
check "cwd is the caller's ($want_cwd)" [ "$PWD" = "$want_cwd" ]
check "environment variable VSR_TEST_TOKEN arrived" [ "${VSR_TEST_TOKEN:-}" = "$token" ]
check "argument with a space arrived whole" [ "$spaced" = "two words" ]
check "PATH arrived" [ "$PATH" = "${VSR_TEST_PATH:-}" ]

# Interfaces.
link0=$(ip -d link show vcan0 2>&1)
check "vcan0 is up with mtu 72" grep -q "vcan0: <NOARP,UP,LOWER_UP> mtu 72" <<< "$link0"
check "vcan0 is a vcan device" grep -q "^ *vcan " <<< "$link0"
check "vcan1 is up" grep -q "vcan1: <NOARP,UP,LOWER_UP> mtu 72" <<< "$(ip link show vcan1 2>&1)"
check "no other network device than lo and vcan" \
  [ "$(ip -o link show | awk -F': ' '{print $2}' | sort | tr '\n' ' ')" = "lo vcan0 vcan1 " ]

# One classic and one CAN FD frame through candump (started first; the frame
# is sent again until candump has it, so its start-up time does not matter).
roundtrip() {   # roundtrip FRAME -> prints what candump received
  local frame=$1 f=$tmp/cd.$RANDOM i
  candump -n 1 vcan0 > "$f" 2>&1 &
  local pid=$!
  for i in $(seq 50); do
    cansend vcan0 "$frame" || break
    sleep 0.1
    kill -0 "$pid" 2>/dev/null || break
  done
  kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  tr -s ' ' < "$f"
}
got=$(roundtrip 123#DEADBEEF)
check "classic frame 123#DEADBEEF round-trips (got '$got')" [ "$got" = " vcan0 123 [4] DE AD BE EF" ]
fd=00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF
got=$(roundtrip "0C0##1$fd")
want=" vcan0 0C0 [32] $(sed 's/../& /g; s/ $//' <<< "$fd")"
check "CAN FD frame 0C0##1<32 bytes> round-trips (got '$got')" [ "$got" = "$want" ]

# LCM's multicast route and a UDP multicast datagram through it.
check "route 224.0.0.0/4 exists" grep -q "^224.0.0.0/4 dev lo" <<< "$(ip route show)"
mc=$($py3 - "$token" <<'PY' 2>&1
import socket, struct, sys
grp, port = "239.255.76.67", 7667          # LCM's default udpm address
rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
rx.bind(("", port))
rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
              struct.pack("4s4s", socket.inet_aton(grp), socket.inet_aton("0.0.0.0")))
rx.settimeout(5)
tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
tx.sendto(sys.argv[1].encode(), (grp, port))
print(rx.recv(100).decode())
PY
)
check "UDP multicast to 239.255.76.67:7667 received (got '$mc')" [ "$mc" = "$token" ]

# A file written here shows up on the host (checked by test_vcan.sh).
mkdir -p "$outdir" && echo "$token" > "$outdir/from-guest.txt"
check "wrote $outdir/from-guest.txt" [ -s "$outdir/from-guest.txt" ]
echo "to-stderr $token" >&2

# Throughput smoke: cangen -g 0 -n N counted by a raw socket reader.
N=${VSR_TEST_FRAMES:-100000}
$py3 - "$N" "$tmp/ready" > "$tmp/count" 2>&1 <<'PY' &
import socket, sys, time
n = int(sys.argv[1])
s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
s.setsockopt(socket.SOL_SOCKET, 33, 1 << 28)   # SO_RCVBUFFORCE: hold them all
s.bind(("vcan0",))
open(sys.argv[2], "w").close()
s.settimeout(10)
got, t0 = 0, None
try:
    while got < n:
        s.recv(72)
        if t0 is None:
            t0 = time.monotonic()
        got += 1
except socket.timeout:
    pass
print(got, time.monotonic() - t0 if t0 else 0.0)
PY
reader=$!
for i in $(seq 100); do [ -e "$tmp/ready" ] && break; sleep 0.05; done
t0=$EPOCHREALTIME
cangen vcan0 -g 0 -p 10 -n "$N"
t1=$EPOCHREALTIME
wait "$reader"
read -r got rxdt < "$tmp/count"
rate=$(awk -v n="$got" -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f", n / (b - a) }')
echo "rate: cangen sent $N frames in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s, reader got $got (${rate} frames/s)"
check "all $N cangen frames received (got $got)" [ "$got" = "$N" ]

rm -rf "$tmp"
[ "$fails" -eq 0 ]
