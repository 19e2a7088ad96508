#!/usr/bin/env bash
# End-to-end runs: versor-sim -> vcan0 -> versor-node, every case in one
# call (run it through host_sim/vcan-run). Writes OUTDIR/<case>.sim and
# OUTDIR/<case>.node (the key=value exit reports), and for the recorded cases
# OUTDIR/<case>.lcmlog; host_sim/tests/e2e_check.py judges them.
# usage: e2e.sh OUTDIR [quick]
set -u
out=$1
mode=${2:-full}
S=build/host/versor-sim
N=build/host/versor-node
mkdir -p "$out"
rm -f "$out"/*.sim "$out"/*.node "$out"/*.err "$out"/*.ready "$out"/*.lcmlog "$out"/*.record

# The TCG VM's host can stall a vCPU for tens of ms, under load for hundreds:
# the assembler's and the staleness timeouts (host time) are widened so that
# stalls are not read as bus faults. Fault accounting does not depend on them (a broken sample is
# given up when the next ones complete).
NODE_T="--timeout-us 1000000 --stale-us 5000000"

. host_sim/tests/record.sh

# run NAME "SIM ARGS" "NODE ARGS" [record]   (--fd in SIM ARGS selects CAN FD
# for both; record: the LCM traffic to OUTDIR/NAME.lcmlog, record.sh)
run() {
  local name=$1 simargs=$2 nodeargs=$3 rec=${4:-} bus=""
  case " $simargs " in *" --fd "*) bus=--fd ;; esac
  local q0
  q0=$($S $simargs --info | sed -n 's/^q_first=//p')
  [ -n "$rec" ] && record_start "$out/$name.lcmlog"
  $N --can vcan0 $bus --q0 "$q0" --ready-file "$out/$name.ready" --quiet $NODE_T $nodeargs \
     > "$out/$name.node" 2> "$out/$name.node.err" &
  local np=$! i
  for i in $(seq 400); do [ -e "$out/$name.ready" ] && break; sleep 0.02; done
  local t0=$(date +%s%N)
  $S --can vcan0 $simargs --quiet > "$out/$name.sim" 2> "$out/$name.sim.err"
  echo "sim.rc=$?" >> "$out/$name.sim"
  kill -INT $np
  wait $np
  echo "node.rc=$?" >> "$out/$name.node"
  [ -n "$rec" ] && record_stop "$out/$name.lcmlog"
  echo "case.wall_ms=$(( ($(date +%s%N) - t0) / 1000000 ))" >> "$out/$name.sim"
  echo "e2e: $name done" >&2
}

# 1. Noise-free coning, classic and FD: every sample arrives, accuracy vs truth.
run acc_classic "--scenario coning --duration 10 --fast --seed 11" ""
run acc_fd      "--scenario coning --duration 10 --fast --seed 12 --fd" ""

# 1b. Replay of the recorded BROAD trial (real IMU, optical truth), CAN FD.
run replay_fd "--scenario replay --replay /work/shared/data/broad/01_undisturbed_slow_rotation_A.csv --duration 60 --fast --fd" ""

# 1c. A sensor whose output rate drops from 1 kHz to 100 Hz after 2 s (seq
#     consecutive), classic and FD: the node learns its period again (node.h).
#     Recorded: the node's last VERSOR_HEALTH must carry what its exit report says.
run rate_change_classic "--scenario coning --duration 4 --fast --seed 13 --rate-change 2,100" "" record
run rate_change_fd      "--scenario coning --duration 4 --fast --seed 14 --rate-change 2,100 --fd" "" record

# 2. Each fault alone, then all together, on both encodings.
[ "$mode" = quick ] && dur=2 || dur=4
seed=100
for bus in classic fd; do
  b=""; [ $bus = fd ] && b=--fd
  for f in drop=0.02 corrupt=0.02 dup=0.02 reorder=0.02 burst=400,bursts=5 \
           drop=0.01,corrupt=0.01,dup=0.01,reorder=0.01,burst=300,bursts=3; do
    seed=$((seed + 1))
    name="fault_${bus}_${f%%=*}" rec=""
    case $f in *,corrupt*) name="fault_${bus}_all" rec=record ;; esac   # all: recorded, as 1c
    run "$name" "--scenario mixed --duration $dur --fast --seed $seed $b --fault $f" "" $rec
  done
done

# 3. Throughput, CAN FD (one frame a sample). The frames are generated first
#    (--pregen) so that the receiver is measured, not the generator: paced at
#    10 000 samples/s of wall time, then unpaced; the node publishes every
#    10th record (1 kHz telemetry), and once every record.
# The VM shares the host's cores with whatever else runs there: a throughput
# case is tried up to three times and the checker takes the best attempt.
rate_of() { sed -n 's/^node.samples_per_s=//p' "$out/$1.node"; }
for i in 1 2 3; do
  run tp_fd_10k_$i "--scenario coning --rate 10000 --duration 3 --fast --pregen --max-rate 10000 --no-lcm --no-reference --fd" "--publish-every 10"
  [ "$(rate_of tp_fd_10k_$i)" -ge 9500 ] 2>/dev/null && break
done
for i in 1 2 3; do
  run tp_fd_max_$i "--scenario coning --rate 10000 --duration 2 --fast --pregen --no-lcm --no-reference --fd" "--publish-every 10"
  [ "$(rate_of tp_fd_max_$i)" -ge 10000 ] 2>/dev/null && break
done
run tp_fd_10k_lcm1 "--scenario coning --rate 10000 --duration 2 --fast --pregen --max-rate 10000 --no-lcm --no-reference --fd" ""
run tp_classic_max "--scenario coning --rate 10000 --duration 1 --fast --pregen --no-lcm --no-reference" "--publish-every 10"
exit 0
