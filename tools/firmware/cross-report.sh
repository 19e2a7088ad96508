#!/usr/bin/env bash
# Size, stack and symbol checks for one cross build of the library (mk/cross.mk).
#
#   cross-report.sh scan <target> <binutils-prefix> <obj>...   -> TSV on stdout
#   cross-report.sh table <tsv>...                             -> report.md on stdout
#
# `scan` exits 1 when an object references a double-precision helper
# (__aeabi_d*, __aeabi_*2d, __*df* from libgcc), a double libm function
# (sin, sqrt, atan2, ... without the f suffix), the heap, or stdio.
set -euo pipefail

# Double-precision libm entry points: the float versions end in f.
DOUBLE_LIBM='sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh
exp exp2 expm1 log log2 log10 log1p pow sqrt cbrt hypot fabs floor ceil round
trunc fmod remainder remquo copysign fmin fmax fdim fma ldexp frexp modf scalbn
scalbln ilogb logb nearbyint rint lrint llrint lround llround nextafter
nexttoward erf erfc tgamma lgamma sincos nan'
HEAP_STDIO='malloc free calloc realloc aligned_alloc printf puts putchar fputc
fputs fwrite fprintf sprintf snprintf vprintf vfprintf vsprintf vsnprintf
iprintf siprintf fopen fclose fflush fread fgets getchar scanf sscanf stdin
stdout stderr _impure_ptr __stdout __stderr'

scan() {
  local target=$1 bin=$2; shift 2
  local objs=("$@") bad=0
  # Sizes: the sum over the objects (what the library adds to an image).
  "${bin}size" -t "${objs[@]}" | gawk -v t="$target" 'END { printf "size\t%s\t%d\t%d\t%d\n", t, $1, $2, $3 }'
  # Public functions and their code bytes (Thumb/RISC-V, from the symbol table).
  "${bin}nm" -S --defined-only "${objs[@]}" 2>/dev/null |
    gawk -v t="$target" 'NF == 4 && $3 ~ /^[Tt]$/ && $4 ~ /^vsr_/ { printf "fn\t%s\t%s\t%d\n", t, $4, strtonum("0x" $2) }'
  # Stack: per-function frames (.su) and the deepest chain through the call
  # graph (.ci, gcc -fcallgraph-info=su); callees outside the library are
  # listed, not counted.
  local ci=() o
  for o in "${objs[@]}"; do ci+=("${o%.o}.ci"); done
  gawk -v t="$target" '
    /^node:/ {
      title = $0; sub(/.*title: "/, "", title); sub(/".*/, "", title)
      if (match($0, /\\n[0-9]+ bytes/)) {
        b = substr($0, RSTART + 2, RLENGTH - 2); sub(/ bytes/, "", b)
        frame[title] = b + 0; defined[title] = 1
        if ($0 ~ /dynamic/) dyn[title] = 1
      }
    }
    /^edge:/ {
      s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
      d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
      if (!((s, d) in seen)) { seen[s, d] = 1; ncallee[s]++; callee[s, ncallee[s]] = d }
    }
    function depth(f,   i, c, best, bp, dd) {
      if (f in memo) return memo[f]
      if (f in onstack) { recursive = 1; return 0 }
      onstack[f] = 1; best = 0; bp = ""
      for (i = 1; i <= ncallee[f]; i++) {
        c = callee[f, i]
        if (!(c in defined)) { ext[c] = 1; continue }
        dd = depth(c)
        if (dd > best) { best = dd; bp = path[c] }
      }
      delete onstack[f]
      memo[f] = frame[f] + best; path[f] = f (bp == "" ? "" : " > " bp)
      return memo[f]
    }
    END {
      wf = ""; wd = ""
      for (f in defined) depth(f)
      for (f in defined) {
        if (wf == "" || frame[f] > frame[wf]) wf = f
        if (wd == "" || depth(f) > depth(wd)) wd = f
      }
      e = ""; soft = 0
      for (c in ext) if (c ~ /^__aeabi_f|^__[a-z]+sf[0-9]$/) soft = 1; else e = e (e == "" ? "" : " ") c
      if (soft) e = e (e == "" ? "" : " ") "soft-float-helpers"
      n = split(e, a, " "); asort(a); e = ""; for (i = 1; i <= n; i++) e = e (i > 1 ? ", " : "") a[i]
      printf "stack\t%s\t%d\t%s\t%d\t%s\t%s\t%s\n", t, frame[wf], wf, depth(wd), path[wd], e == "" ? "none" : e, \
             (recursive ? "recursion" : "") (length(dyn) ? " dynamic" : "")
    }' "${ci[@]}"
  # Forbidden references, per object.
  local lib_re heap_re
  lib_re="^($(echo $DOUBLE_LIBM | tr ' ' '|'))$"
  heap_re="^($(echo $HEAP_STDIO | tr ' ' '|'))$"
  for o in "${objs[@]}"; do
    "${bin}nm" -u "$o" | gawk -v t="$target" -v o="$o" -v lib="$lib_re" -v heap="$heap_re" '
      { s = $NF; why = "" }
      s ~ /^__aeabi_d/ || s ~ /^__aeabi_[a-z0-9]*2d$/ || s == "__aeabi_f2d" { why = "double-precision helper" }
      s ~ /^__[a-z0-9]*df[a-z0-9]*$/ { why = "double-precision helper" }
      s ~ lib  { why = "double libm function" }
      s ~ heap { why = "heap or stdio" }
      why != "" { printf "bad\t%s\t%s\t%s\t%s\n", t, o, s, why; bad = 1 }
      END { exit bad }' || bad=1
  done
  return $bad
}

table() {
  gawk -F'\t' '
    FNR == 1 { nt++ }
    $1 == "meta"  { cc[$2] = $3 }
    $1 == "size"  { order[++n] = $2; text[$2] = $3; data[$2] = $4; bss[$2] = $5 }
    $1 == "fn"    { if (!($3 in fseen)) { fseen[$3] = 1; fns[++nf] = $3 }; fsz[$2, $3] = $4 }
    $1 == "stack" { wf[$2] = $3 " (" $4 ")"; wd[$2] = $5; wp[$2] = $6; ext[$2] = $7; note[$2] = $8 }
    $1 == "bad"   { bad[++nb] = "| " $2 " | " $3 " | `" $4 "` | " $5 " |" }
    END {
      print "# Cross builds of the library\n"
      print "gcc `-std=c99 -Os` with the library flags (`LIB_FLAGS`), `-fstack-usage -fcallgraph-info=su`."
      print "Sizes from `size` over the objects, function bytes from `nm -S`, stack from gcc'"'"'s .su/.ci files.\n"
      print "## Library size (bytes)\n"
      print "| target | compiler and flags | .text | .data | .bss |"
      print "|---|---|--:|--:|--:|"
      for (i = 1; i <= n; i++) { t = order[i]; printf "| %s | `%s` | %d | %d | %d |\n", t, cc[t], text[t], data[t], bss[t] }
      print "\n## Worst stack use (bytes)\n"
      print "Largest single frame, and the deepest call chain inside the library (frames summed along the"
      print "chain; callees outside the library, listed in the last column, come on top of it)."
      print "\n| target | largest frame | deepest chain | chain | callees outside the library |"
      print "|---|---|--:|---|---|"
      for (i = 1; i <= n; i++) { t = order[i]; printf "| %s | %s | %d%s | %s | %s |\n", t, wf[t], wd[t], note[t] == "" ? "" : " (" note[t] ")", wp[t], ext[t] }
      print "\n## Code bytes of every public function\n"
      h = "| function |"; s = "|---|"
      for (i = 1; i <= n; i++) { h = h " " order[i] " |"; s = s "--:|" }
      print h; print s
      for (j = 1; j <= nf; j++) {
        line = "| " fns[j] " |"
        for (i = 1; i <= n; i++) line = line " " (((order[i], fns[j]) in fsz) ? fsz[order[i], fns[j]] : "-") " |"
        print line
      }
      print "\n## Forbidden references (`nm -u`: double-precision helpers, double libm, heap, stdio)\n"
      if (nb == 0) print "None on any target."
      else { print "| target | object | symbol | why |"; print "|---|---|---|---|"; for (i = 1; i <= nb; i++) print bad[i] }
    }' "$@"
}

case "${1:-}" in
  scan) shift; scan "$@" ;;
  table) shift; table "$@" ;;
  *) echo "usage: $0 scan <target> <binutils-prefix> <obj>... | table <tsv>..." >&2; exit 2 ;;
esac
