#!/usr/bin/env bash
# The main job (`make sim`): versor-node on vcan0, lcm-logger recording the
# bus, then versor-sim playing a scenario in real time; at the end the node's
# counters, its attitude error against truth, and the log's path.
# Run it through host_sim/vcan-run.   usage: run-sim.sh SCENARIO OUTDIR LCM_LOGGER [SIM ARGS...]
set -u
scn=$1 out=$2 logger=$3
shift 3
S=build/host/versor-sim
N=build/host/versor-node
mkdir -p "$out"
rm -f "$out/node.ready" "$out/sim.lcmlog"
bus=""
case " $* " in *" --fd "*) bus=--fd ;; esac
q0=$($S --scenario "$scn" "$@" --info | sed -n 's/^q_first=//p')
"$logger" -q -f "$out/sim.lcmlog" &
lp=$!
$N --can vcan0 $bus --q0 "$q0" --ready-file "$out/node.ready" --quiet > "$out/node.txt" &
np=$!
for i in $(seq 400); do [ -e "$out/node.ready" ] && break; sleep 0.02; done
echo "sim: $scn on vcan0 (node pid $np), LCM log $out/sim.lcmlog"
$S --can vcan0 --scenario "$scn" "$@" > "$out/sim.txt"
rc=$?
sleep 0.3
kill -INT $np; wait $np
kill -INT $lp; wait $lp 2>/dev/null
grep -E '^sim\.(samples|frames_sent|send_failed|wall_s)=|^fault\.total=' "$out/sim.txt"
grep -E '^node\.(samples_ok|samples_lost|frames_rejected|kernel_drops|latency_mean_us|latency_worst_us|status)=' "$out/node.txt"
py=python3; [ -x .venv/bin/python ] && py=.venv/bin/python
$py - "$out/sim.txt" "$out/node.txt" <<'PY'
import math, sys
def kv(p):
    return dict(l.strip().split("=", 1) for l in open(p) if "=" in l and not l.startswith("att "))
s, n = kv(sys.argv[1]), kv(sys.argv[2])
if "truth.q_last" in s and "node.q_last" in n:
    a = [float(x) for x in s["truth.q_last"].split(",")]
    b = [float(x) for x in n["node.q_last"].split(",")]
    d = abs(sum(x * y for x, y in zip(a, b)))
    e = 2 * math.acos(min(1.0, d))
    print(f"attitude error against truth at the end: {e:.3g} rad ({math.degrees(e):.3g} deg)")
PY
echo "plots: tools/plot-run $out/sim.lcmlog   CSV: tools/lcmlog2csv $out/sim.lcmlog"
exit $rc
