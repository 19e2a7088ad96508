#!/usr/bin/env bash
# fuzz/run.sh BIN NAME SECONDS MAX_LEN OUTDIR — run one libFuzzer harness for a
# bounded time, from the committed seeds (fuzz/corpus/NAME) plus the working
# corpus of earlier runs (OUTDIR/corpus/NAME), and print one summary line:
#   fuzz NAME: N executions in S s, F findings[, known findings ...]
# Exit status 0 only when the run ended with no finding (a crash, a failed
# check, a sanitizer report, a leak, a timeout or an out-of-memory all count);
# the input that caused it is kept in OUTDIR/artifacts/ and named on stderr.
set -uo pipefail
bin=$1 name=$2 secs=$3 maxlen=$4 out=$5
seeds=fuzz/corpus/$name
work=$out/corpus/$name
art=$out/artifacts
log=$out/$name.log
mkdir -p "$work" "$art" "$seeds"

# -timeout: one input taking over 10 s is a finding (a hang); -rss_limit_mb:
# memory growth is one too. Leak detection is on (ASan's default).
"$bin" -max_total_time="$secs" -max_len="$maxlen" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$art/$name-" "$work" "$seeds" >"$log" 2>&1
status=$?

execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
known=$(sed -n 's/^known finding \(F[0-9]*\): \([0-9]*\) .*/\1 x\2/p' "$log" | paste -sd, - | sed 's/,/, /g')
if [ $status -eq 0 ] && ! grep -q "FUZZ FINDING\|ERROR: \(AddressSanitizer\|LeakSanitizer\|libFuzzer\)\|runtime error:" "$log"; then
  echo "fuzz $name: ${execs:-?} executions in ${took:-?} s, 0 findings${known:+ (known, skipped: $known)}"
  exit 0
fi
echo "fuzz $name: FINDING after ${execs:-?} executions (exit $status); log $log" >&2
grep -m1 -A3 "FUZZ FINDING\|ERROR: \|runtime error:" "$log" >&2
grep -m1 "Test unit written to\|artifact_prefix" "$log" >&2
exit 1
