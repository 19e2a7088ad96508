#!/usr/bin/env python3
"""Mutation testing of the library against the host unit suite.

Each mutant is one small textual change to one code line of a src/*.c file
(a relational, arithmetic or logical operator swapped, a condition negated,
a constant changed, a counter or call statement removed, a bool result
inverted). The mutated file is written to a copy under build/mutate/, only
its object is rebuilt, the unit binary is relinked from the prebuilt test
and library objects, and the suite runs with a timeout. Outcomes:

  killed     the suite failed (or crashed)
  timeout    the suite did not finish in time (counted as killed)
  survived   the suite passed: a gap in the tests, or an equivalent mutant
  stillborn  the mutant did not compile (-Werror): not counted

Score = (killed + timeout) / (killed + timeout + survived). The tracked files
are never modified. Survivors listed in tests/mutate_equivalent.txt (triaged:
equivalent, rounding-only, caught by the sanitizer build, ...) are reported
apart from the open ones.

  python3 tests/mutate.py [FILE...] [--max N] [--seed S] [--jobs J] [--list]
                          [--survivors-of build/mutate/results.tsv]

writes build/mutate/report.md (every survivor) and build/mutate/results.tsv
(every mutant). Deterministic for a given seed and file list.
"""

import argparse
import concurrent.futures
import os
import queue
import random
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENT_FILE = ROOT / "tests" / "mutate_equivalent.txt"
OUTCOMES = ("killed", "timeout", "survived", "stillborn")


@dataclass(frozen=True)
class Mutant:
    file: str        # repository-relative path, e.g. src/att.c
    line: int        # 1-based
    col: int         # 0-based column of the change
    op: str          # operator name, e.g. "rel < -> <="
    original: str    # the original line (no newline)
    mutated: str     # the mutated line (no newline)

    @property
    def key(self):
        """Identifies the mutant independently of its line number."""
        return (self.file, self.original.strip(), self.mutated.strip())


@dataclass
class Result:
    mutant: Mutant
    outcome: str
    same_object: bool = False   # the compiler made identical code: surely equivalent here
    detail: str = ""


# ---- masking: which characters are code ----------------------------------

def mask_code(lines):
    """The lines with comments and string/char literals blanked to spaces
    (same length), and preprocessor lines (with their continuations) blanked
    entirely, so that operators only ever see code."""
    out, in_block, in_pp = [], False, False
    for text in lines:
        if in_pp or (not in_block and text.lstrip().startswith("#")):
            in_pp = text.rstrip().endswith("\\")
            out.append(" " * len(text))
            continue
        chars, i = list(text), 0
        while i < len(text):
            if in_block:
                if text.startswith("*/", i):
                    chars[i] = chars[i + 1] = " "
                    in_block, i = False, i + 2
                    continue
                chars[i] = " "
                i += 1
            elif text.startswith("/*", i):
                in_block = True
                chars[i] = chars[i + 1] = " "
                i += 2
            elif text.startswith("//", i):
                chars[i:] = " " * (len(text) - i)
                break
            elif text[i] in "\"'":
                i = blank_literal(text, chars, i)
            else:
                i += 1
        out.append("".join(chars))
    return out


def blank_literal(text, chars, start):
    """Blanks the string or char literal starting at start (quotes kept);
    returns the index after it."""
    quote, i = text[start], start + 1
    while i < len(text) and text[i] != quote:
        step = 2 if text[i] == "\\" else 1
        for j in range(i, min(i + step, len(text))):
            chars[j] = " "
        i += step
    return i + 1


# ---- the operators ---------------------------------------------------------
#
# Each operator takes (masked line, original line, context) and yields
# (column, name, mutated line). The masked line finds the places; the
# original is spliced at the same columns.

KEYWORDS = {"return", "sizeof", "case", "if", "while", "for", "switch", "else", "do", "goto",
            "char", "short", "int", "long", "float", "double", "void", "signed", "unsigned",
            "const", "volatile", "static", "inline", "extern", "struct", "union", "enum", "bool"}


def splice(text, start, end, new):
    return text[:start] + new + text[end:]


def previous_token(masked, pos):
    """The non-space character before pos and the word ending there (if any)."""
    j = pos - 1
    while j >= 0 and masked[j] == " ":
        j -= 1
    if j < 0:
        return "", ""
    m = re.search(r"[\w.]+$", masked[: j + 1])
    return masked[j], (m.group(0) if m else "")


def is_binary_position(masked, pos):
    """True when the operator at pos has a left operand on this line: an
    identifier, a number, ')' or ']' that is not a keyword, a type word or a
    number's exponent (1e-6f)."""
    ch, word = previous_token(masked, pos)
    if not ch or not (ch.isalnum() or ch in "_)]"):
        return False
    if word in KEYWORDS or word.endswith("_t"):
        return False
    return not re.fullmatch(r"(\d[\w.]*[eEpP]|0[xX][\w.]*[pP])", word or "")


RELATIONAL = {"<": ["<=", ">="], "<=": ["<", ">"], ">": [">=", "<="], ">=": [">", "<"],
              "==": ["!="], "!=": ["=="]}
RELATIONAL_RE = re.compile(r"(?<![<>=!\-])(<=|>=|==|!=|<|>)(?![<>=])")


def op_relational(masked, text, ctx):
    for m in RELATIONAL_RE.finditer(masked):
        for new in RELATIONAL[m.group(1)]:
            yield m.start(), f"rel {m.group(1)} -> {new}", splice(text, m.start(), m.end(), new)


ARITH = {"+": "-", "-": "+", "*": "/", "/": "*"}
ARITH_RE = re.compile(r"(?<![+\-*/=<>!&|^%])([+\-*/])(=?)(?![+\-*/=>])")


def op_arithmetic(masked, text, ctx):
    for m in ARITH_RE.finditer(masked):
        op, assign = m.group(1), m.group(2)
        if not is_binary_position(masked, m.start()):
            continue
        after = masked[m.end(): m.end() + 1]
        if op == "*" and not assign and masked[m.start() - 1: m.start()] == " " and (after.isalnum() or after in "_("):
            continue   # "T *name" or "x *p": a declarator or a dereference, not a product
        new = ARITH[op] + assign
        yield m.start(), f"arith {op}{assign} -> {new}", splice(text, m.start(), m.end(), new)


def op_logical(masked, text, ctx):
    for m in re.finditer(r"&&|\|\|", masked):
        new = "||" if m.group(0) == "&&" else "&&"
        yield m.start(), f"logic {m.group(0)} -> {new}", splice(text, m.start(), m.end(), new)


def matching_paren(masked, open_pos):
    """Index of the ')' closing the '(' at open_pos on this line, or -1."""
    depth = 0
    for i in range(open_pos, len(masked)):
        if masked[i] == "(":
            depth += 1
        elif masked[i] == ")":
            depth -= 1
            if depth == 0:
                return i
    return -1


def op_negate_if(masked, text, ctx):
    for m in re.finditer(r"\bif\s*\(", masked):
        open_pos = m.end() - 1
        close = matching_paren(masked, open_pos)
        if close < 0:
            continue   # the condition goes on to the next line
        cond = text[open_pos + 1: close]
        yield m.start(), "negate if", splice(text, open_pos + 1, close, f"!({cond})")


INT_RE = re.compile(r"(?<![\w.])(\d+)([uUlL]*)(?![\w.])")
FLOAT_RE = re.compile(r"(?<![\w.])(\d+)\.(0*)([fF])(?![\w.])")
SMALL_INT = 256


def int_replacements(value):
    """0 -> 1; 1 -> 0, 2; a small n -> n - 1, n + 1; larger ones are left alone."""
    if value == 0:
        return [1]
    if value <= SMALL_INT:
        return [value - 1, value + 1]
    return []


def op_constant(masked, text, ctx):
    for m in INT_RE.finditer(masked):
        for new in int_replacements(int(m.group(1))):
            yield m.start(), f"const {m.group(1)} -> {new}", splice(text, m.start(1), m.end(1), str(new))
    for m in FLOAT_RE.finditer(masked):
        value = int(m.group(1))
        if value in (0, 1):   # 0.0f -> 1.0f, 1.0f -> 2.0f
            yield m.start(), f"const {value}.0f -> {value + 1}.0f", splice(text, m.start(1), m.end(1), str(value + 1))
    for m in re.finditer(r"\b(true|false)\b", masked):
        new = "false" if m.group(1) == "true" else "true"
        yield m.start(), f"bool {m.group(1)} -> {new}", splice(text, m.start(), m.end(), new)


LVALUE = r"[A-Za-z_]\w*(?:\s*(?:->|\.)\s*\w+|\[[^\];]*\])*"
COUNTER_RE = re.compile(rf"(?:\+\+|--){LVALUE}\s*;|{LVALUE}\s*(?:\+\+|--)\s*;|{LVALUE}\s*[+\-|]=[^;=][^;]*;")
CALL_RE = re.compile(r"[A-Za-z_]\w*\s*\(")


def statement_start(masked, pos):
    """True when a statement can start at pos: line start, after ; { } or
    else; after ')' (the body of an if, for or while) it needs braces."""
    ch, word = previous_token(masked, pos)
    return ch in ("", ";", "{", "}", ")") or word == "else"


def removal(masked, text, start, end):
    """The line without the statement [start, end) (a "(void)" cast before it
    included): an empty block where it was the body of an if/for/while/else."""
    cast = re.search(r"\(\s*void\s*\)\s*$", masked[:start])
    if cast:
        start = cast.start()
    ch, word = previous_token(masked, start)
    return splice(text, start, end, "{}" if ch == ")" or word == "else" else "")


def op_remove_counter(masked, text, ctx):
    for m in COUNTER_RE.finditer(masked):
        if statement_start(masked, m.start()):
            yield m.start(), "remove update", removal(masked, text, m.start(), m.end())


def op_remove_call(masked, text, ctx):
    for m in CALL_RE.finditer(masked):
        name = m.group(0).rstrip("( ")
        if name in KEYWORDS or not statement_start(masked, m.start()):
            continue
        close = matching_paren(masked, m.end() - 1)
        rest = masked[close + 1:] if close >= 0 else ""
        if close >= 0 and rest.lstrip().startswith(";"):
            end = close + 1 + rest.index(";") + 1
            yield m.start(), f"remove call {name}", removal(masked, text, m.start(), end)


def op_negate_return(masked, text, ctx):
    if not ctx["bool_function"]:
        return
    for m in re.finditer(r"\breturn\s+(?!true\b|false\b)([^;]+);", masked):
        expr = text[m.start(1): m.end(1)]
        yield m.start(), "negate bool return", splice(text, m.start(1), m.end(1), f"!({expr})")


OPERATORS = (op_relational, op_arithmetic, op_logical, op_negate_if, op_constant,
             op_remove_counter, op_remove_call, op_negate_return)


# ---- generation ------------------------------------------------------------

FUNC_RE = re.compile(r"^(?:(?:static|inline|extern|VSR_\w+)\s+)*([A-Za-z_]\w*)\s*\**\s*[A-Za-z_]\w*\s*\(")


def function_contexts(masked_lines):
    """Per line: whether it lies in a function returning bool (a definition
    header at brace depth 0 sets it, for one-line bodies too)."""
    depth, is_bool, ctx = 0, False, []
    for masked in masked_lines:
        if depth == 0:
            m = FUNC_RE.match(masked)
            if m:
                is_bool = m.group(1) == "bool"
        ctx.append({"bool_function": is_bool})
        depth += masked.count("{") - masked.count("}")
    return ctx


def mutants_of_file(path):
    """Every mutant of one source file, in line, column, operator order."""
    rel = path.relative_to(ROOT).as_posix()
    lines = path.read_text().split("\n")
    masked_lines = mask_code(lines)
    found = []
    for number, (text, masked, ctx) in enumerate(zip(lines, masked_lines, function_contexts(masked_lines)), 1):
        if not masked.strip():
            continue
        for operator in OPERATORS:
            for col, name, mutated in operator(masked, text, ctx):
                if mutated != text:
                    found.append(Mutant(rel, number, col, name, text, mutated))
    found.sort(key=lambda m: (m.line, m.col, m.op))
    return dedupe(found)


def dedupe(mutants):
    """Drops a mutant that makes the same line as an earlier one."""
    seen, out = set(), []
    for m in mutants:
        if (m.line, m.mutated) not in seen:
            seen.add((m.line, m.mutated))
            out.append(m)
    return out


def survivors_of(tsv):
    """(file, line, mutated line) of the mutants that survived in an earlier
    results.tsv (of the same sources)."""
    keys = set()
    with open(tsv) as f:
        next(f)
        for row in f:
            file, line, _, outcome, _, _, mutated = row.rstrip("\n").split("\t")
            if outcome == "survived":
                keys.add((file, int(line), mutated))
    return keys


def select(mutants, max_n, seed):
    """All mutants, or max_n drawn with the seed (kept in file order)."""
    if max_n is None or max_n >= len(mutants):
        return mutants
    picked = sorted(random.Random(seed).sample(range(len(mutants)), max_n))
    return [mutants[i] for i in picked]


# ---- building and running --------------------------------------------------

def make_variable(name):
    """A variable of the project's Makefile, as make sees it."""
    out = subprocess.run(["make", "-s", "--no-print-directory", "--eval", "mutate-print-%: ; @echo $($*)",
                          f"mutate-print-{name}"], cwd=ROOT, capture_output=True, text=True, check=True)
    return out.stdout.strip()


def run(cmd, timeout=None):
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)


class Builder:
    """The mutation build tree: prebuilt test and library objects, and one
    scratch directory per worker for the mutated file, object and binary."""

    def __init__(self, args):
        self.cc = args.cc.split()
        # -Wno-parentheses: "a && b || c" is a fair mutant of "a || b || c";
        # warnings do not change the code, so unmutated objects stay identical.
        self.lib_flags = args.lib_flags.split() + ["-iquote", "src", "-Wno-parentheses"]
        self.test_flags = args.test_flags.split()
        self.build = args.build
        self.dir = ROOT / args.build / "mutate"
        self.lib_srcs = sorted((ROOT / "src").glob("*.c"))
        self.lib_objs = {}
        self.test_objs = []
        self.scratch = queue.Queue()
        self.timeout = args.timeout

    def compile(self, src, obj, flags):
        return run(self.cc + flags + ["-c", str(src), "-o", str(obj)])

    def prepare(self, jobs):
        """Builds suites.def (make's own rule), every test and library object,
        and the scratch directories."""
        subprocess.run(["make", "-s", "--no-print-directory", f"BUILD={self.build}", f"{self.build}/tests/suites.def"],
                       cwd=ROOT, check=True)
        for sub in ("lib", "tests"):
            (self.dir / sub).mkdir(parents=True, exist_ok=True)
        for src in self.lib_srcs:
            self.lib_objs[src.name] = self.dir / "lib" / (src.stem + ".o")
            self.check(self.compile(src, self.lib_objs[src.name], self.lib_flags), src)
        for src in sorted((ROOT / "tests").glob("*.c")):
            obj = self.dir / "tests" / (src.stem + ".o")
            self.check(self.compile(src, obj, self.test_flags), src)
            self.test_objs.append(obj)
        for w in range(jobs):
            work = self.dir / f"w{w}"
            shutil.rmtree(work, ignore_errors=True)
            work.mkdir()
            self.scratch.put(work)

    @staticmethod
    def check(proc, what):
        if proc.returncode != 0:
            sys.exit(f"mutate: building {what} failed:\n{proc.stdout}{proc.stderr}")

    def link(self, out, replace=None):
        """The unit binary from the test objects and the library objects, one
        of them replaced by (name, object)."""
        objs = dict(self.lib_objs)
        if replace:
            objs[replace[0]] = replace[1]
        return run(self.cc + self.test_flags + ["-o", str(out)] + [str(o) for o in self.test_objs]
                   + [str(objs[k]) for k in sorted(objs)] + ["-lm"])

    def baseline(self):
        """Links and runs the unmutated suite (it must pass); sets the timeout
        from its run time when none was given."""
        unit = self.dir / "unit"
        self.check(self.link(unit), "the unit binary")
        start = time.monotonic()
        proc = run([str(unit)], timeout=600)
        seconds = time.monotonic() - start
        if proc.returncode != 0:
            sys.exit("mutate: the unmutated suite fails:\n" + proc.stdout[-2000:])
        if self.timeout is None:
            self.timeout = max(5.0, 20.0 * seconds)
        return proc.stdout.strip().splitlines()[-1], seconds

    def evaluate(self, mutant):
        """Builds and runs one mutant in a free scratch directory."""
        work = self.scratch.get()
        try:
            return self.evaluate_in(mutant, work)
        finally:
            self.scratch.put(work)

    def evaluate_in(self, mutant, work):
        name = Path(mutant.file).name
        lines = (ROOT / mutant.file).read_text().split("\n")
        lines[mutant.line - 1] = mutant.mutated
        src, obj, unit = work / name, work / (Path(name).stem + ".o"), work / "unit"
        src.write_text("\n".join(lines))   # same basename: identical code gives an identical object
        proc = self.compile(src, obj, self.lib_flags)
        if proc.returncode != 0:
            return Result(mutant, "stillborn", detail=first_error(proc.stderr))
        if obj.read_bytes() == self.lib_objs[name].read_bytes():
            return Result(mutant, "survived", same_object=True)
        proc = self.link(unit, (name, obj))
        if proc.returncode != 0:
            return Result(mutant, "stillborn", detail=first_error(proc.stderr))
        try:
            proc = run([str(unit)], timeout=self.timeout)
        except subprocess.TimeoutExpired:
            return Result(mutant, "timeout")
        if proc.returncode != 0:
            return Result(mutant, "killed", detail=last_line(proc.stdout) or f"exit status {proc.returncode}")
        return Result(mutant, "survived")


def first_error(stderr):
    for line in stderr.splitlines():
        if "error" in line:
            return line.strip()
    return stderr.strip().splitlines()[0] if stderr.strip() else ""


def last_line(stdout):
    lines = stdout.strip().splitlines()
    return lines[-1] if lines else ""


# ---- reporting -------------------------------------------------------------

EQUIVALENT_HEAD = re.compile(r"^(\S+?\.c)(?::\d+)?: (.+)$")


def load_equivalents():
    """Triaged equivalent mutants, (file, original, mutated) -> reason, from
    blocks of three lines, "file:line: reason", "- original", "+ mutated",
    separated by blank lines ('#' lines are comments; the line number is a
    hint for the reader, the two code lines are the key)."""
    known = {}
    if not EQUIVALENT_FILE.exists():
        return known
    for block in EQUIVALENT_FILE.read_text().split("\n\n"):
        lines = [l for l in block.split("\n") if l and not l.startswith("#")]
        head = EQUIVALENT_HEAD.match(lines[0]) if len(lines) == 3 else None
        if head and lines[1].startswith("- ") and lines[2].startswith("+ "):
            known[(head.group(1), lines[1][2:].strip(), lines[2][2:].strip())] = head.group(2)
    return known


def tally(results):
    """Per file and overall: the count of each outcome."""
    table = {}
    for r in results:
        for key in (r.mutant.file, "total"):
            row = table.setdefault(key, dict.fromkeys(OUTCOMES + ("triaged",), 0))
            row[r.outcome] += 1
    return table


def score(row, open_only=False):
    """killed / (killed + survived), timeouts counted as killed; open_only:
    leaving out the triaged survivors."""
    detected = row["killed"] + row["timeout"]
    counted = detected + row["survived"] - (row["triaged"] if open_only else 0)
    return 100.0 * detected / counted if counted else float("nan")


def summary_table(results, known):
    table = tally(results)
    for r in results:
        if r.outcome == "survived" and r.mutant.key in known:
            for key in (r.mutant.file, "total"):
                table[key]["triaged"] += 1
    head = "| file | mutants | killed | timeout | survived | (triaged) | stillborn | score | score without triaged |"
    rows = [head, "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for key in sorted(k for k in table if k != "total") + ["total"]:
        row = table[key]
        n = sum(row[o] for o in OUTCOMES)
        rows.append(f"| {key} | {n} | {row['killed']} | {row['timeout']} | {row['survived']} | "
                    f"{row['triaged']} | {row['stillborn']} | {score(row):.1f}% | {score(row, True):.1f}% |")
    return "\n".join(rows)


def survivor_entry(r, reason):
    m = r.mutant
    tags = [m.op] + (["identical object code"] if r.same_object else []) + ([reason] if reason else [])
    return f"- `{m.file}:{m.line}` ({'; '.join(tags)})\n  ```\n  - {m.original.strip()}\n  + {m.mutated.strip()}\n  ```"


def write_report(path, results, known, header):
    survivors = [r for r in results if r.outcome == "survived"]
    open_ = [r for r in survivors if r.mutant.key not in known]
    triaged = [r for r in survivors if r.mutant.key in known]
    parts = ["# Mutation testing report", "", header, "", summary_table(results, known), "",
             "Score = (killed + timeout) / (killed + timeout + survived); the last column leaves "
             "the triaged survivors out of the denominator. Stillborn mutants "
             "(not compiling) are not counted. `(triaged)`: survivors of `survived` listed in "
             "tests/mutate_equivalent.txt as no gap in the tests (equivalent, rounding only, "
             "caught by make test-unit-san, ...).", "",
             f"## Open survivors ({len(open_)})", ""]
    parts += [survivor_entry(r, None) for r in open_]
    parts += ["", f"## Survivors triaged in tests/mutate_equivalent.txt ({len(triaged)})", ""]
    parts += [survivor_entry(r, known[r.mutant.key]) for r in triaged]
    path.write_text("\n".join(parts) + "\n")


def write_results(path, results):
    with path.open("w") as f:
        f.write("file\tline\top\toutcome\tsame_object\toriginal\tmutated\n")
        for r in results:
            m = r.mutant
            f.write(f"{m.file}\t{m.line}\t{m.op}\t{r.outcome}\t{int(r.same_object)}\t"
                    f"{m.original.strip()}\t{m.mutated.strip()}\n")


# ---- main --------------------------------------------------------------------

def parse_args():
    p = argparse.ArgumentParser(description="Mutation testing of src/*.c against the host unit suite.")
    p.add_argument("files", nargs="*", help="source files to mutate (default: every src/*.c)")
    p.add_argument("--max", type=int, default=None, help="at most this many mutants, drawn with --seed")
    p.add_argument("--seed", type=int, default=1, help="seed of the --max draw (default 1)")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="mutants built and run at once")
    p.add_argument("--timeout", type=float, default=None, help="seconds per run (default: 20 x the unmutated run, >= 5)")
    p.add_argument("--survivors-of", metavar="TSV", help="only the mutants that survived in this earlier results.tsv")
    p.add_argument("--list", action="store_true", help="list the mutants and stop")
    p.add_argument("--from-results", metavar="TSV", help="rewrite the report from an earlier results.tsv, running nothing")
    p.add_argument("--build", default="build", help="the build directory (default build)")
    p.add_argument("--cc", default=None, help="compiler (default: the Makefile's HOST_CC)")
    p.add_argument("--lib-flags", default=None, help="library flags (default: LIB_FLAGS OPT CPPFLAGS)")
    p.add_argument("--test-flags", default=None, help="test flags (default: TEST_CFLAGS OPT)")
    p.add_argument("-v", "--verbose", action="store_true", help="print every mutant's outcome")
    return p.parse_args()


def fill_flags(args):
    """The compiler and flags the Makefile uses, unless given."""
    if args.cc is None:
        args.cc = make_variable("HOST_CC")
    if args.lib_flags is None:
        args.lib_flags = " ".join(make_variable(v) for v in ("LIB_FLAGS", "OPT", "CPPFLAGS"))
    if args.test_flags is None:
        args.test_flags = " ".join(make_variable(v) for v in ("TEST_CFLAGS", "OPT"))


def source_files(names):
    paths = [(ROOT / n).resolve() for n in names] if names else sorted((ROOT / "src").glob("*.c"))
    for p in paths:
        if p.parent != ROOT / "src" or p.suffix != ".c" or not p.exists():
            sys.exit(f"mutate: {p} is not a library source (src/*.c)")
    return paths


def run_all(builder, mutants, jobs, verbose):
    """Evaluates the mutants on jobs workers; results in mutant order."""
    results, start = [None] * len(mutants), time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(builder.evaluate, m): i for i, m in enumerate(mutants)}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            r = results[futures[future]] = future.result()
            if verbose:
                print(f"  {r.outcome:9} {r.mutant.file}:{r.mutant.line} {r.mutant.op}", flush=True)
            elif done % 100 == 0 or done == len(mutants):
                elapsed = time.monotonic() - start
                print(f"mutate: {done}/{len(mutants)} in {elapsed:.0f} s "
                      f"(about {elapsed / done * (len(mutants) - done):.0f} s left)", flush=True)
    return results


def results_from(tsv):
    """The results of an earlier run, from its results.tsv."""
    results = []
    with open(tsv) as f:
        next(f)
        for row in f:
            file, line, op, outcome, same, original, mutated = row.rstrip("\n").split("\t")
            results.append(Result(Mutant(file, int(line), 0, op, original, mutated), outcome, same == "1"))
    return results


def report_only(args):
    """--from-results: the table and report.md of an earlier run, with the current triage."""
    results = results_from(args.from_results)
    known = load_equivalents()
    out = ROOT / args.build / "mutate"
    out.mkdir(parents=True, exist_ok=True)
    write_report(out / "report.md", results, known, f"{len(results)} mutants, from {args.from_results}.")
    print(summary_table(results, known))
    return 0


def main():
    args = parse_args()
    if args.from_results:
        return report_only(args)
    everything = [m for p in source_files(args.files) for m in mutants_of_file(p)]
    if args.survivors_of:
        keys = survivors_of(args.survivors_of)
        everything = [m for m in everything if (m.file, m.line, m.mutated.strip()) in keys]
    mutants = select(everything, args.max, args.seed)
    if args.list:
        for m in mutants:
            print(f"{m.file}:{m.line}: {m.op}\n  - {m.original.strip()}\n  + {m.mutated.strip()}")
        print(f"{len(mutants)} of {len(everything)} mutants")
        return 0
    fill_flags(args)
    builder = Builder(args)
    builder.prepare(args.jobs)
    summary, seconds = builder.baseline()
    sampled = f"{len(mutants)} of {len(everything)} mutants (seed {args.seed})" if len(mutants) < len(everything) \
        else f"all {len(mutants)} mutants"
    print(f"mutate: unmutated suite: {summary} in {seconds:.2f} s; timeout {builder.timeout:.1f} s; "
          f"{sampled} on {args.jobs} workers", flush=True)
    start = time.monotonic()
    results = run_all(builder, mutants, args.jobs, args.verbose)
    known = load_equivalents()
    header = (f"{sampled} of {', '.join(sorted({m.file for m in mutants}))}; "
              f"run time {time.monotonic() - start:.0f} s, timeout {builder.timeout:.1f} s per run.")
    report = builder.dir / "report.md"
    write_report(report, results, known, header)
    write_results(builder.dir / "results.tsv", results)
    print(summary_table(results, known))
    print(f"mutate: survivors in {report.relative_to(ROOT)}, every mutant in "
          f"{(builder.dir / 'results.tsv').relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
