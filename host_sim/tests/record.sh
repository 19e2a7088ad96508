# Sourced by the vcan test scripts (hostile.sh, e2e.sh): an LCM recording
# (build/host/versor-record, run-sim's recorder) around one run, with the
# receive buffer run-sim uses, so that the node's last VERSOR_HEALTH (sent at
# its exit) can be checked against its exit report.
#   record_start LOG     starts the recorder on LOG (stdout/stderr: LOG.record)
#   record_stop LOG      once LOG stopped growing (the node published its last
#                        message at exit; the emulated machine may be behind),
#                        stops it with SIGINT; appends record.rc to LOG.record
REC=build/host/versor-record
sysctl -qw net.core.rmem_max=33554432 2>/dev/null || true
export LCM_DEFAULT_URL=${LCM_DEFAULT_URL:-"udpm://239.255.76.67:7667?ttl=0&recv_buf_size=33554432"}

record_start() {
  rm -f "$1" "$1.record"
  "$REC" "$1" > "$1.record" 2>&1 &
  REC_PID=$!
}

record_stop() {
  local last=-1 size i
  for i in $(seq 60); do
    size=$(stat -c %s "$1" 2>/dev/null || echo 0)
    [ "$size" = "$last" ] && break
    last=$size; sleep 0.5
  done
  kill -INT "$REC_PID" 2>/dev/null
  wait "$REC_PID"
  echo "record.rc=$?" >> "$1.record"
}
