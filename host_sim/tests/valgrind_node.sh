#!/usr/bin/env bash
# versor-node under valgrind memcheck on vcan0 (run it through host_sim/vcan-run):
# a short valid stream from versor-sim with versor-hostile's flood meanwhile,
# both encodings; SIGTERM at the end. Fails on any memcheck error or definite /
# indirect leak (valgrind exits 99), on a node exit status other than 0, or
# when the node did not integrate every sample.   usage: valgrind_node.sh OUTDIR
set -u
out=$1
S=build/host/versor-sim
N=build/host/versor-node
H=build/host/versor-hostile
VG="valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --track-origins=yes"
mkdir -p "$out"
status=0
for bus in classic fd; do
  b=""; [ $bus = fd ] && b=--fd
  rm -f "$out/node-$bus.ready"
  simargs="--scenario coning --duration 2 --rate 100 --seed 5 $b"
  q0=$($S $simargs --info | sed -n 's/^q_first=//p')
  $VG --log-file="$out/node-$bus.valgrind" $N --can vcan0 $b --q0 "$q0" --print 0 --quiet \
      --timeout-us 1000000 --stale-us 5000000 --ready-file "$out/node-$bus.ready" > "$out/node-$bus.out" 2>&1 &
  np=$!
  for i in $(seq 1500); do [ -e "$out/node-$bus.ready" ] && break; sleep 0.1; done
  $H --can vcan0 $b --duration 3 --burst 50 --period-ms 100 --seed 9 > "$out/hostile-$bus.out" 2>&1 &
  hp=$!
  sleep 0.2
  $S --can vcan0 $simargs --quiet --no-reference > "$out/sim-$bus.out" 2>&1
  wait $hp
  sleep 1
  kill -TERM $np
  wait $np
  rc=$?
  ok=$(sed -n 's/^node.samples_ok=//p' "$out/node-$bus.out")
  want=$(sed -n 's/^sim.samples=//p' "$out/sim-$bus.out")
  errs=$(sed -n 's/.*ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' "$out/node-$bus.valgrind" | tail -1)
  leak=$(grep -E "definitely lost|indirectly lost" "$out/node-$bus.valgrind" | sed 's/^==[0-9]*== *//' | paste -sd';' -)
  echo "valgrind versor-node $bus: exit $rc, memcheck errors ${errs:-?}, ${leak:-no leaks reported}, samples ok ${ok:-?} of ${want:-?}"
  if [ "$rc" -ne 0 ] || [ "${errs:-1}" != 0 ] || [ -z "$ok" ] || [ "$ok" != "$want" ]; then
    status=1; tail -30 "$out/node-$bus.valgrind"
  fi
done
exit $status
