#!/usr/bin/env bash
# Hostile-traffic runs (run it through host_sim/vcan-run): for each encoding,
# versor-node listens on vcan0, versor-sim sends a valid coning stream in real
# time, and versor-hostile floods the same bus meanwhile (hostile.c: random
# identifiers, wrong lengths, bad CRCs, the other encoding, error and remote
# frames, CAN FD at a classic node, duplicates and stale counters, bursts at
# the maximum rate). The node is stopped with SIGTERM (classic) / SIGINT (FD)
# after checking that it is still running. Writes OUTDIR/<bus>.{node,sim,hostile}
# (key=value reports; the node's stdout also has every attitude record) and
# OUTDIR/<bus>.lcmlog (versor-record, record.sh: the LCM traffic, for the
# node's last VERSOR_HEALTH); host_sim/tests/hostile_check.py judges
# them.   usage: hostile.sh OUTDIR
set -u
out=$1
S=build/host/versor-sim
N=build/host/versor-node
H=build/host/versor-hostile
dur=${HOSTILE_SECONDS:-6}
. host_sim/tests/record.sh
mkdir -p "$out"
rm -f "$out"/*.node "$out"/*.sim "$out"/*.hostile "$out"/*.err "$out"/*.ready "$out"/*.lcmlog "$out"/*.record

# vcan has no arbitration: a burst queues ahead of the stream's next frames,
# and the TCG VM takes tens of ms to send one (hundreds when the host is
# busy). The host-time timeouts are widened as in e2e.sh, so that a delayed
# sample is not given up; the counts do not depend on them (hostile.c sends
# only replays that cannot join a live sample).
for bus in classic fd; do
  b=""; sig=TERM
  [ $bus = fd ] && { b=--fd; sig=INT; }
  simargs="--scenario coning --duration $dur --rate 200 --seed 7 $b"
  q0=$($S $simargs --info | sed -n 's/^q_first=//p')
  record_start "$out/$bus.lcmlog"
  $N --can vcan0 $b --q0 "$q0" --print 1 --quiet --timeout-us 1000000 --stale-us 5000000 --ready-file "$out/$bus.ready" \
     > "$out/$bus.node" 2> "$out/$bus.node.err" &
  np=$!
  for i in $(seq 400); do [ -e "$out/$bus.ready" ] && break; sleep 0.02; done
  $H --can vcan0 $b --duration $((dur + 1)) --burst 500 --period-ms 50 --seed 3 \
     --ready-file "$out/$bus.hready" > "$out/$bus.hostile" 2> "$out/$bus.hostile.err" &
  hp=$!
  for i in $(seq 400); do [ -e "$out/$bus.hready" ] && break; sleep 0.02; done
  sleep 0.3                                  # the flood starts before the stream
  $S --can vcan0 $simargs --quiet > "$out/$bus.sim" 2> "$out/$bus.sim.err"
  echo "sim.rc=$?" >> "$out/$bus.sim"
  wait $hp
  echo "hostile.rc=$?" >> "$out/$bus.hostile"
  sleep 0.3
  if kill -0 $np 2>/dev/null; then alive=1; else alive=0; fi
  kill -$sig $np 2>/dev/null
  wait $np
  rc=$?
  { echo "node.alive_before_signal=$alive"; echo "node.signal=$sig"; echo "node.rc=$rc"; } >> "$out/$bus.node"
  record_stop "$out/$bus.lcmlog"
  echo "hostile: $bus done" >&2
done
exit 0
