#!/usr/bin/env bash
# Turns the benchmark runs of mk/bench.mk into one table (build/bench/cycles.md).
#
#   report.sh <dir>
#
# <dir> holds (all produced by mk/bench.mk):
#   host.txt         bench on the host (rdtsc)
#   cg/cg.out.N      callgrind dumps, one per row (--dump-after=bench_row_done)
#   m4f.txt          bench-m4f.elf under qemu-system-arm -M mps2-an386 -icount shift=0
#   m4f.dis          objdump -d of bench-m4f.elf (the baselines' instructions)
#   trace.txt        trace-m4f.elf's row list, trace.log its QEMU -d exec trace
#   trace.dis        objdump -d of trace-m4f.elf, trace.sym its nm
#   m4f.sym          nm -S of the Cortex-M4F library (code bytes)
set -euo pipefail
D=$1
MCA=${MCA:-llvm-mca-14}

# The library function a row times, and how many of its calls make one of the
# row's calls (a classic node sample: the TIME, GYRO and ACCEL frames).
ROW_AWK='
  function sym(row) {
    if (row ~ /^att_dtheta_dt/) return "vsr_att_add_dtheta_dt"
    if (row ~ /^att_dtheta/) return "vsr_att_add_dtheta"
    if (row ~ /^att_rate/) return "vsr_att_add_rate"
    if (row ~ /^node_/) return "vsr_node_push_frame"
    if (row ~ /^floor_/) return "bench_" row
    if (row ~ /^quat_from_mat3_(defect|far)/) return "vsr_quat_from_mat3"
    return "vsr_" row
  }
  function per_call(row) { return row ~ /^node_classic/ ? 3 : 1 }
  # objdump syntax to llvm-mc syntax: branch targets become one label,
  # comments go, a VFP immediate takes the value objdump decodes.
  function clean(t,   m, v, k) {
    if (t ~ /^vmov(\.f32)?\t[sd][0-9]+, #[0-9]+\t@/) {
      k = split(t, v, " "); m = v[k]
      sub(/#[0-9]+\t@.*/, "#" m, t)
    }
    sub(/\t@.*/, "", t); sub(/ *@.*/, "", t)
    gsub(/[0-9a-f]+ <[^>]*>/, ".Lend", t)
    # llvm-mca 14 crashes on post-indexed ldr/pre-indexed str of sp: the
    # same instructions as pop/push of one register.
    if (match(t, /^ldr(\.w)?\t[a-z0-9]+, \[sp\], #4$/)) { split(t, v, /[\t,]/); t = "pop\t{" v[2] "}" }
    if (match(t, /^str(\.w)?\t[a-z0-9]+, \[sp, #-4\]!$/)) { split(t, v, /[\t,]/); t = "push\t{" v[2] "}" }
    # llvm-mc 14 rejects or crashes on several of objdump'"'"'s .w spellings
    # (sbcs.w/adc.w/mul.w, str.w with a negative offset, loads and stores
    # with writeback): the width suffix goes, the instruction and its
    # scheduling class stay (the model does not look at the encoding width).
    sub(/\.w\t/, "\t", t)
    # A call is "not modelled, 100 cycles" in llvm-mca: count it as the
    # branch it is (the link register write is free on the M4).
    sub(/^bl\t/, "b\t", t); sub(/^blx\t/, "bx\t", t)
    return "\t" t
  }
'

# ---- callgrind: inclusive instructions per call of each row's routine ----
cg_rows() {
  local k=0 name f
  while read -r name; do
    f="$D/cg/cg.out.$((k + 2))"
    if [ -f "$f" ]; then
      gawk -v row="$name" "$ROW_AWK"'
        function name_of(s,   id, n) {   # "(12) vsr_quat_mul" or "(12)"
          if (match(s, /^\([0-9]+\)/)) {
            id = substr(s, 2, RLENGTH - 2); n = substr(s, RLENGTH + 2)
            if (n != "") names[id] = n
            return names[id]
          }
          return s
        }
        BEGIN { want = sym(row) }
        /^cfn=/ { callee = name_of(substr($0, 5)); next }
        /^fn=/  { name_of(substr($0, 4)); next }
        /^calls=/ { split(substr($0, 7), c, " "); ncalls = c[1]; getline; if (callee == want) { n += ncalls; ir += $2 }; next }
        END { if (n > 0) printf "cg\t%s\t%.1f\n", row, ir / n * per_call(row) }' "$f"
    fi
    k=$((k + 1))
  done < <(gawk '$1 == "kind" { print $2 }' "$D/host.txt")
}

# ---- the M4F instruction trace: per row, executed instructions and llvm-mca cycles ----
# A routine's calls are modelled one by one from an empty pipeline (-iterations=1)
# and averaged; the integrator's samples as one back-to-back stream, per sample.
# llvm-mca on every <dir>/*.s (each closed with a label), one run per distinct
# instruction stream (most calls repeat a path), two at a time: <file>.s.out.
mca_dir() {
  local dir=$1 f
  for f in "$dir"/*.s; do echo ".Lend:" >> "$f"; done
  md5sum "$dir"/*.s > "$dir/sums"
  gawk '!seen[$1]++ { print $2 }' "$dir/sums" | xargs -P 2 -I{} sh -c \
    '"$0" -mtriple=thumbv7em-none-eabihf -mcpu=cortex-m4 -iterations=1 "$1" > "$1.out" 2> "$1.err"' "$MCA" {} || true
  gawk '{ if ($1 in first) print first[$1], $2; else first[$1] = $2 }' "$dir/sums" |
    while read -r a b; do cp "$a.out" "$b.out"; done
}

mca_rows() {
  mkdir -p "$D/mca/per"
  rm -f "$D"/mca/*.s "$D"/mca/*.out "$D"/mca/*.err "$D"/mca/sums "$D"/mca/per/*
  gawk -v dir="$D/mca" "$ROW_AWK"'
    # A node row counts only vsr_node_push_frame (its loop also calls the
    # encoder), per sample: its stream over the samples the row sent.
    FILENAME ~ /trace\.txt$/ {
      if ($1 == "trace") { stream[$2 + 1] = ($3 ~ /^(att|node)_/); if ($3 ~ /^node_/) { only[$2 + 1] = sym($3); per[$2 + 1] = $4 } }
      next
    }
    FILENAME ~ /trace\.sym$/ { if ($2 ~ /^[Tt]$/) { a = sprintf("%08x", strtonum("0x" $1)); entry[a] = 1; addr[$3] = a; if ($3 == "bench_row_done") marker = a }; next }
    FILENAME ~ /trace\.dis$/ {
      if (match($0, /^ +[0-9a-f]+:\t/)) {
        a = substr($0, RSTART, RLENGTH - 2); gsub(/ /, "", a); a = sprintf("%08x", strtonum("0x" a))
        insn[a] = substr($0, RLENGTH + 1)
      }
      next
    }
    FILENAME ~ /trace\.log$/ {
      if ($1 != "Trace") next
      split($4, f, "/"); pc = f[2]; s = $NF
      if (pc == marker) { g++; seg = 0; prevcall = 0; next }
      incall = (s ~ /^call_/)
      if (!seg && prevcall && !incall && (pc in entry) && g > 0 && (!(g in only) || pc == addr[only[g]])) {
        seg = 1; calls[g]++
        out = dir "/" (g - 1) "." (stream[g] ? 0 : calls[g]) ".s"
      }
      if (seg && incall) seg = 0
      if (seg) { n[g]++; print clean(insn[pc]) > out; if (stream[g] && !(g in only)) print clean(insn[pc]) > (dir "/per/" (g - 1) "." calls[g] ".s") }
      prevcall = incall
      next
    }
    END { for (k in calls) printf "tr\t%d\t%d\t%d\n", k - 1, (k in per) ? per[k] : calls[k], n[k] }
  ' "$D/trace.txt" "$D/trace.sym" "$D/trace.dis" "$D/trace.log" > "$D/mca/trace.tsv"
  local k calls ins f sum c
  mca_dir "$D/mca"
  # A stack frame opened and closed without a single stack access (gcc 12 leaves
  # one around by-value float aggregates): its two instructions are waste.
  for f in "$D"/mca/*.1.s; do
    [ -e "$f" ] || continue
    gawk -v k="$(basename "$f" .1.s)" '
      /^\tsub\tsp, #/ { sub_ = 1 } /^\tadd\tsp, #/ { add_ = 1 }
      /\[sp|push|pop|stmdb\tsp|ldmia\tsp|vpush|vpop/ { used = 1 }
      END { if (sub_ && add_ && !used) printf "dead\t%s\n", k }' "$f"
  done > "$D/mca/dead.tsv"
  cat "$D/mca/dead.tsv"
  # The same calls modelled without that pair: what the routine costs once
  # the compiler drops it (as it does when it inlines the routine).
  local kd nd sd
  while IFS=$'\t' read -r _ kd; do
    nd=0; sd=0
    for f in "$D/mca/$kd".*.s; do
      case "$f" in *.nodead.s) continue ;; esac
      grep -v -P '^\t(sub|add)\tsp, #' "$f" > "${f%.s}.nodead.s"
      c=$("$MCA" -mtriple=thumbv7em-none-eabihf -mcpu=cortex-m4 -iterations=1 "${f%.s}.nodead.s" 2>/dev/null |
          gawk '/^Total Cycles:/ { print $3 }')
      [ -n "$c" ] || { sd=; break; }
      sd=$((sd + c)); nd=$((nd + 1))
    done
    [ -n "$sd" ] && [ "$nd" -gt 0 ] && printf 'nodead\t%s\t%s\n' "$kd" "$(gawk -v s="$sd" -v n="$nd" 'BEGIN { printf "%.1f", s / n }')"
  done < "$D/mca/dead.tsv"
  # The integrator's samples one by one as well (each from an empty pipeline):
  # its worst sample, and how many samples cost what.
  if compgen -G "$D/mca/per/*.s" > /dev/null; then
    mca_dir "$D/mca/per"
    for f in "$D"/mca/per/*.s; do
      k=$(basename "$f" .s); k=${k%%.*}
      printf '%s\t%s\n' "$k" "$(gawk '/^Total Cycles:/ { print $3 }' "$f.out")"
    done | sort -t$'\t' -k1,1n -k2,2n | gawk -F'\t' '$2 != "" {
        if (!(($1, $2) in c)) ord[$1, ++m[$1]] = $2
        c[$1, $2]++; if ($2 + 0 > max[$1]) max[$1] = $2 + 0 }
      END { for (k in m) { d = ""; for (i = 1; i <= m[k]; i++) d = d (i > 1 ? ", " : "") c[k, ord[k, i]] " x " ord[k, i]
                           printf "ps\t%s\t%d\t%s\n", k, max[k], d } }'
  fi
  while IFS=$'\t' read -r _ k calls ins; do
    sum=0; max=0
    for f in "$D/mca/$k".*.s; do
      case "$f" in *.nodead.s) continue ;; esac
      c=$(gawk '/^Total Cycles:/ { print $3 }' "$f.out")
      [ -n "$c" ] || { sum=; break; }
      sum=$((sum + c)); [ "$c" -gt "$max" ] && max=$c
    done
    printf 'tr\t%s\t%s\t%s\t%s\t%s\n' "$k" "$calls" "$ins" "${sum:-?}" "${sum:+$max}"
  done < "$D/mca/trace.tsv"
}

# ---- compiler flags: static code of a few routines under each flag set ----
# $D/flags/<n>.flags holds the flags, $D/flags/<n>.dis objdump of quat.o + rotate.o.
# ---- hand-ordered routines: the assembly against gcc's C, both static code ----
# $D/asm/asm.dis and c.dis: objdump of rotate.o + dcm.o with and without -DVSR_NO_ASM.
asm_table() {
  [ -f "$D/asm/asm.dis" ] || return 0
  local v fn f n c
  for v in asm c; do
    for fn in vsr_quat_rotate vsr_quat_rotate_inv vsr_quat_to_mat3; do
      f="$D/asm/$v.$fn.s"
      gawk -v fn="$fn" "$ROW_AWK"'
        $0 == "" { p = 0 }
        $0 ~ ("^[0-9a-f]+ <" fn ">:$") { p = 1; next }
        p && /^ +[0-9a-f]+:\t/ {
          t = $0; sub(/^ +[0-9a-f]+:\t/, "", t)
          if (t !~ /\tnop$/ && t != "nop") print clean(t)
        }' "$D/asm/$v.dis" > "$f"
      n=$(grep -c . "$f")
      c=$("$MCA" -mtriple=thumbv7em-none-eabihf -mcpu=cortex-m4 -iterations=1 "$f" 2>/dev/null | gawk '/^Total Cycles/ { print $3 }')
      printf '%s\t%s\t%s\t%s\n' "$v" "$fn" "$n" "${c:-?}"
    done
  done > "$D/asm/table.tsv"
  echo
  echo "## Hand-ordered routines (Cortex-M4F, the library's flags, static code of the external copies)"
  echo
  echo "| routine | hand-ordered (VSR_ASM_M_FMA): instr / llvm-mca cycles | gcc's C (-DVSR_NO_ASM): instr / llvm-mca cycles |"
  echo "|---|--:|--:|"
  gawk -F'\t' '{ v[$1, $2] = $3 " / " $4 } END {
      n = split("vsr_quat_rotate vsr_quat_rotate_inv vsr_quat_to_mat3", r, " ")
      for (i = 1; i <= n; i++) printf "| %s | %s | %s |\n", r[i], v["asm", r[i]], v["c", r[i]] }' "$D/asm/table.tsv"
  cat <<'TXT'

The same formulas, in an order the Cortex-M4 pipeline does not stall on: gcc 12 puts an addition
or a stack adjustment right after a multiply-add, a one-cycle bubble each time in llvm-mca's model,
and ends the rotation with three additions that wait on the multiply-adds (the assembly ends it with
multiply-adds into v instead, one rounding fewer: rotate_err 3.4 -> 1.9 eps on the M4F). to_mat3's
diagonal shares 1 - 2z^2 between m00 and m11, one instruction fewer than gcc's. The rotation is an inline
`asm` in rotation.h (gcc allocates its registers; it keeps the unused stack frame around a by-value
quaternion, the `sub sp`/`add sp` in its count); to_mat3 is a file-scope assembly function in
src/dcm.c, so it has no frame. The unit tests run both builds on QEMU (`make test-target`,
`make test-target-m4f-c`).
TXT
}

flags_table() {
  [ -d "$D/flags" ] || return 0
  echo
  echo "## Compiler flags (Cortex-M4F, gcc -std=c99 -O2 -DVSR_NO_ASM: what gcc makes of the C, static code of the external copies)"
  echo
  echo "| flags | quat_mul | quat_rotate | quat_normalize | quat_norm |"
  echo "|---|---|---|---|---|"
  local f
  for f in "$D"/flags/*.flags; do
    gawk -v flags="$(cat "$f")" '
      /^[0-9a-f]+ <vsr_[a-z0-9_]+>:$/ { fn = $2; gsub(/[<>:]/, "", fn); next }
      /^$/ { fn = ""; next }
      fn != "" && /^ +[0-9a-f]+:\t/ {
        if ($0 ~ /\tnop$/ || $0 ~ /\t\.(word|short|byte)\t/) next   # padding and literal-pool data
        n[fn]++
        if ($0 ~ /\tvf[mn]/) fma[fn]++
        if (match($0, /<(sqrtf|sinf|cosf|__errno)[^>]*>/)) call[fn] = call[fn] " " substr($0, RSTART + 1, RLENGTH - 2)
      }
      function cell(f) { return n[f] " instr, " (fma[f] + 0) " vfma" (call[f] != "" ? ", calls" call[f] : "") }
      END { printf "| `%s` | %s | %s | %s | %s |\n", flags == "" ? "(none)" : flags,
              cell("vsr_quat_mul"), cell("vsr_quat_rotate"), cell("vsr_quat_normalize"), cell("vsr_quat_norm") }' "${f%.flags}.dis"
  done
  cat <<'TXT'

Decision: the library is built with `-ffp-contract=fast -fno-math-errno` (LIB_FLAGS, the CMake target's
private options), and firmware that compiles the sources itself should use both. `-std=c99` puts gcc
in ISO mode, which turns FMA contraction off: without `-ffp-contract=fast` the product is 12 separate
multiplies and adds more (and rounds twice per term). Without `-fno-math-errno` every `sqrtf` is a
`vsqrt` plus a compare and a cold call to the libm `sqrtf` that sets errno; the library never reads
errno (its inputs are checked instead). Neither flag changes a result the tests accept: contraction
only removes roundings, and the same error bounds pass both ways, uncontracted on the x86-64 host
(no FMA instructions at gcc's default -march) and contracted on the Cortex-M4F (`make test-target`).
Code whose roundings must stay exactly as written (the integrator's TwoSum) uses additions only,
which contraction cannot touch. `-ffast-math` is not recommended: the library
relies on NaN/Inf checks (`isfinite`) and on the order of its compensated sums, which it would break.
TXT
}

# ---- the table ----
{
  cat "$D/host.txt" | sed 's/^/host /'
  cat "$D/m4f.txt" | sed 's/^/m4f /'
  gawk '$1 == "trace" { printf "trow\t%d\t%s\n", $2, $3 }' "$D/trace.txt"
  cg_rows
  mca_rows
  # Straight-line baselines: instructions up to and including the return.
  gawk '/^[0-9a-f]+ <base_[a-z_]+>:/ { k = $2; gsub(/[<>:]/, "", k); sub(/^base_/, "", k); on = 1; n = 0; next }
        on && /^ +[0-9a-f]+:\t/ { n++; if ($0 ~ /\tbx\tlr|\tpop\t.*pc}|\tldmia.*pc}/) { printf "base\t%s\t%d\n", k, n; on = 0 } }
        /^$/ { on = 0 }' "$D/m4f.dis"
  gawk 'NF == 4 && $3 ~ /^[Tt]$/ { printf "bytes\t%s\t%d\n", $4, strtonum("0x" $2) }' "$D/m4f.sym"
  # The target unit run's measured normalise error, when make test-target has run.
  [ -f "${UNIT_LOG:-}" ] && gawk '$1 == "measure" && $2 == "quat" && $3 == "normalize_unit_err" { printf "unit\tquat_normalize\t%s\n", $4 }' "$UNIT_LOG"
  true
} | gawk -F'\t' "$ROW_AWK"'
  # host/m4f lines are space separated inside field 1
  $1 ~ /^(host|m4f) / {
    split($1, w, " "); p = w[1]
    if (w[2] == "clock") { clk[p] = w[3]; for (k = 4; k < length(w); k++) if (w[k] == "calls") ncalls[p] = w[k + 1]; else if (w[k] == "reps") nreps[p] = w[k + 1] }
    if (w[2] == "calib") { ipt = w[3] / w[4] }
    if (w[2] == "bench") { v[p, w[3], w[4]] = w[5]; vmed[p, w[3], w[4]] = w[6]; if (p == "host" && !(w[3] in seen)) { seen[w[3]] = 1; rows[++nr] = w[3] } }
    if (w[2] == "kind") kind[w[3]] = w[4]
    next
  }
  $1 == "trow"  { trow[$2] = $3; next }
  $1 == "cg"    { cg[$2] = $3; next }
  $1 == "tr"    { tcalls[trow[$2]] = $3; tins[trow[$2]] = $4; tcyc[trow[$2]] = $5; tmax[trow[$2]] = $6; next }
  $1 == "ps"    { pmax[trow[$2]] = $3; pdist[trow[$2]] = $4; next }
  $1 == "base"  { bins[$2] = $3; next }
  $1 == "bytes" { bytes[$2] = $3; next }
  $1 == "dead"  { dead[trow[$2]] = 1; next }
  $1 == "nodead" { nodead[trow[$2]] = $3; next }
  $1 == "unit"  { unit[$2] = $3; next }
  function f1(x) { return x == "" ? "-" : sprintf("%.1f", x) }
  # A host figure as "min / median" of the blocks; node rows net of the encoding baseline.
  function hm(r, m,   lo, md) {
    if (!(("host", r, m) in v)) return "-"
    lo = v["host", r, m]; md = vmed["host", r, m]
    if (r ~ /^node_/ && m == "call") { lo -= v["host", r, "base"]; md -= vmed["host", r, "base"] }
    return sprintf("%.1f / %.1f", lo, md)
  }
  function m4_ins(r) {   # exact executed instructions per call, icount, call - base + the baseline own
    if (!(("m4f", r, "call") in v) || !(kind[r] in bins) || ipt == 0) return ""
    return (v["m4f", r, "call"] - v["m4f", r, "base"]) * ipt + bins[kind[r]] * per_call(r)
  }
  function m4_cyc(r) { return (r in tcalls) && tcyc[r] != "?" && tcalls[r] > 0 ? tcyc[r] / tcalls[r] : "" }
  END {
    print "# versor benchmark\n"
    print "One row per public routine (the integrator: per sample, after a few samples of the same input kind)."
    print "Host columns are " clk["host"] " ticks per call, min / median of " nreps["host"] " blocks of " ncalls["host"] " calls; the Cortex-M4F"
    print "columns come from QEMU and from a pipeline model, not from silicon (see How each figure is obtained).\n"
    print "| routine | host thr | host lat | host call | host Ir/call | M4F bytes | M4F instr/call | M4F cycles/call |"
    print "|---|--:|--:|--:|--:|--:|--:|--:|"
    for (i = 1; i <= nr; i++) {
      r = rows[i]; s = sym(r)
      printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", r,
        hm(r, "thr"), hm(r, "lat"), hm(r, "call"),
        (r in cg) ? cg[r] : "-", (s in bytes) ? bytes[s] : "-", f1(m4_ins(r)), f1(m4_cyc(r))
    }
    print "\n## Cortex-M4F targets (gcc -O2 -ffp-contract=fast -fno-math-errno)\n"
    print "| routine | target | M4F instr/call | M4F cycles/call (llvm-mca) | worst call (llvm-mca) | met | notes |"
    print "|---|---|--:|--:|--:|---|---|"
    tgt("quat_mul", 23, 28, "<= 23 instructions, <= 28 cycles")
    tgt("quat_rotate", 24, 27, "<= 24 instructions, <= 27 cycles")
    tgt("quat_normalize", 0, 45, "<= 45 cycles, exact to 2 eps", 2)
    tgt("quat_to_mat3", 0, 36, "<= 36 cycles")
    tgt("quat_from_mat3", 0, 80, "<= 80 cycles")
    tgt("quat_from_mat3_orthonormal", 0, 80, "<= 80 cycles")
    r = "floor_from_mat3"
    printf "| %s | (a yardstick, not a routine) | %s | %s | %s | - | the least work of from_mat3'"'"'s contract on one pivot (bench.c: K + I, one power step, the normalisation; no pivot choice, check or fallback) |\n", \
      r, f1(m4_ins(r)), f1(m4_cyc(r)), (r in tmax) ? tmax[r] : "?"
    tgt("att_dtheta_coning2", 0, 120, "<= 120 cycles per sample")
    print "\n## How each figure is obtained\n"
    print "- **host thr**: " clk["host"] " ticks per call, independent calls over 256 inputs, routine inlined where its header"
    print "  inlines it (throughput). **host lat**: each call takes the previous result (a dependency chain;"
    print "  conversions as round trips, from_mat3(to_mat3(q)) on from_mat3, likewise on to_euler and to_rotvec)."
    print "  **host call**: the external copy in libversor.a through a function pointer (by-value quaternions cross the x86-64"
    print "  ABI in packed XMM pairs, which is why the small routines are inline). Min and median of the blocks."
    print "  Every host column includes its loop (the pointer call, argument loads, result stores): a call"
    print "  loop of an empty function costs about 6 ticks, so the smallest routines read near that floor."
    print "  The lat chains of the round trips stay on their first input (from_mat3(to_mat3(q)) returns q:"
    print "  only the w pivot), and lat normalize includes a quat_add to keep the chain moving."
    print "  rdtsc counts at the constant TSC rate, not core cycles."
    print "- **host Ir/call**: `valgrind --tool=callgrind`, inclusive instructions per call of the external copy"
    print "  (callees included), exact; the count includes the thr and lat loops where the routine is not"
    print "  inlined (from_mat3: 250.6 in the call loop, 248.0 in the lat chain, reported 249.8)."
    print "- **M4F bytes**: `nm -S` of the -O2 Cortex-M4F library, the function alone (callees not included)."
    printf "- **M4F instr/call**: exact executed instructions, mean over 256 random inputs: QEMU mps2-an386 with\n"
    printf "  `-icount shift=0` (one instruction per virtual ns), SysTick at the 25 MHz SYSCLK as the clock\n"
    printf "  (calibrated with a counted loop: %.3f instructions per tick), the routine called through a pointer\n", ipt
    print "  4096 times minus the same loop calling an empty function of the same signature, plus that"
    print "  function'"'"'s own straight-line instructions. Includes the return, not the caller'"'"'s argument moves."
    print "- **M4F cycles/call**: `llvm-mca-14 -mtriple=thumbv7em-none-eabihf -mcpu=cortex-m4 -iterations=1` on the"
    print "  instruction stream QEMU actually executed (`-singlestep -d exec`), callees such as sinf included:"
    print "  each of 8 calls modelled from an empty pipeline and averaged; the integrator'"'"'s samples (below) as one"
    print "  back-to-back stream, per sample (and each sample alone, from an empty pipeline, for its worst"
    print "  sample). Calls are modelled as the branches they are (llvm-mca would charge 100 cycles). The"
    print "  cycles are over the first 8 inputs, the instructions over all 256, so a data-dependent row"
    print "  can differ between the two columns (from_mat3_orthonormal: w is the pivot in 2 of the 8"
    print "  traced calls, about 40 % of random inputs; w costs 67 cycles, the others 78-79)."
    print "  A static model: no flash wait states, no branch-taken refill (1-3 cycles a taken branch, the"
    print "  return included), and an FPU more pipelined than the documents say: llvm-mca-14 issues one"
    print "  multiply-add per cycle and overlaps a VDIV with a VSQRT, where gcc'"'"'s own Cortex-M4 pipeline"
    print "  description holds the FPU 3 cycles per multiply-add and 14 per divide or square root, and"
    print "  ARM'"'"'s TRM lists VFMA at 3 cycles (less when chained accumulations forward). So quat_mul,"
    print "  rotate and to_mat3 (12, 12 and 10 multiply-adds) and normalize (a square root and a divide)"
    print "  can cost more on silicon: their verdicts below are in llvm-mca'"'"'s model, the one the targets"
    print "  are stated in. DWT CYCCNT on a board is the truth (the same bench.c prints it there)."
    print "- **node_classic_sample, node_fd_sample**: vsr_node_push_frame on one IMU sample'"'"'s frames (classic:"
    print "  TIME, GYRO, ACCEL; FD: one frame), a 1 kHz stream continuing from call to call, the node past its"
    print "  start-up on CONING2; the loop encodes each sample, and the baseline encodes the same and pushes"
    print "  into an empty function, so every column is per sample net of the encoding (host call: call - base)."
    print "  The records are not popped (the full queue drops its oldest: three instructions)."
    print "- **floor_from_mat3**: a yardstick in bench.c, not a library routine: the arithmetic that from_mat3'"'"'s"
    print "  contract (the nearest rotation) cannot do without, on the w pivot and with the library'"'"'s signature"
    print "  (the matrix by value): Bar-Itzhack'"'"'s K + I, one power step on Shepperd'"'"'s column, the normalisation."
    print "  No pivot choice, no check, no fallback, so it is wrong near pi and far from a rotation; its cost"
    print "  is a lower bound for any routine with that contract built this way."
    print "- **quat_from_mat3_defect1e-5, _defect1e-4, _far**: from_mat3 on DCMs with drift (each entry of a rotation"
    print "  off by up to 1e-5: the fast path; 1e-4: the fast path or the rank-one steps, about half each) and on matrices with entries"
    print "  uniform in [-1, 1] (far from any rotation: mostly the Jacobi sweeps)."
    print "  The first four inputs have their largest component in w, x, y and z in turn, so the 8 calls"
    print "  take every branch of Shepperd'"'"'s pivot. **worst call**: the slowest of the 8 (the integrator: the"
    print "  slowest of its samples, each modelled alone); a target is met only when the mean and every"
    print "  call are within it. The integrator'"'"'s verdict gives both: CONING2 computes an update on every"
    print "  second sample and adds it on the next, and renormalises once every 64 updates, measured on one"
    print "  add and applied on the next. Each integrator row traces one renormalisation period, so its mean"
    print "  holds one: 128 samples (64 updates of 2), 192 for CONING3 (64 of 3); the node rows 128 samples."
  }
  function tgt(r, imax, cmax, text, emax,   ins, cyc, mean_ok, all_ok, ok, worst, note) {
    ins = m4_ins(r); cyc = m4_cyc(r); mean_ok = 1
    if (imax > 0 && (ins == "" || ins + 0 > imax + 0.05)) mean_ok = 0
    if (cyc == "" || cyc + 0 > cmax + 0.05) mean_ok = 0
    # every modelled call within the target, not only their mean (for the
    # integrator, every sample: the mean is of one back-to-back stream, the
    # worst of the samples modelled one by one)
    worst = (r in tmax) && tmax[r] != "" && tcalls[r] > 0 ? (r ~ /^att_/ ? ((r in pmax) ? pmax[r] : "?") : tmax[r]) : "?"
    all_ok = worst != "?" && worst + 0 <= cmax
    ok = mean_ok && all_ok ? "yes" : "NO"
    if (r ~ /^att_/) ok = "mean " (mean_ok ? "yes" : "NO") ", every sample " (all_ok ? "yes" : "NO")
    note = ""
    if (r in dead) note = "2 of the instructions are a dead `sub sp`/`add sp` pair gcc 12 leaves around by-value float aggregates (gone when inlined)" \
                          ((r in nodead) ? "; the same calls without it: " f1(ins - 2) " instructions, " nodead[r] " cycles (llvm-mca)" : "")
    if (r in pdist) note = (note == "" ? "" : note "; ") "samples one by one: " pdist[r] " cycles"
    if (emax > 0) {   # an accuracy target too: the target unit run'"'"'s measure, when make test-target has run
      note = (note == "" ? "" : note "; ") "accuracy: " \
        ((r in unit) ? unit[r] " eps, target " emax " (make test-target, normalize_unit_err)" : "not measured: run make test-target, then make bench")
      if (!(r in unit)) ok = "? (accuracy)"
      else if (unit[r] + 0 > emax) ok = "NO"
    }
    printf "| %s | %s | %s | %s | %s | %s | %s |\n", r, text, f1(ins), f1(cyc), worst, ok, note
  }'
flags_table
asm_table
