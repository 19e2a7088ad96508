#!/usr/bin/env python3
"""Checks on the cross build of the library (mk/cross.mk, make cross).

    cross-image.py objects <target> <binutils-prefix> <obj>...
    cross-image.py image <target> <binutils-prefix> <image.elf> <root-regex> <obj>...

`objects` lists the forbidden symbols each object references itself (nm -u):
`bad <target> <symbol> <why> <object>`.  `image` checks the LINKED image:

the library's objects linked against the target's libm, libc and
libgcc with every public function kept (--gc-sections, each one an EXTERN),
map and --cref next to it (<image>.map).  Prints TSV lines for
cross-report.sh's table:

  isize  <target> <text incl. rodata> <data> <bss>        what the image holds
  bad    <target> <symbol> <why> <how it got in>           forbidden in the image
  stack  <target> <bytes> <chain> <outside> <note>         deepest chain, all code
  frame  <target> <bytes> <function>                       largest single frame
  sudiff <target> <function> <disassembly> <.su>           the two frames differ
  fail   <target> <function> <reason>                      stack cannot be bounded

and exits 1 when a forbidden symbol is in the image or the stack of a public
function cannot be bounded (indirect call, recursion, unbounded dynamic
frame).

Frames come from the disassembly (objdump -d) of the image: every stack
pointer decrement in a function (push, vpush, stmdb/vstmdb sp!, str [sp,#-n]!,
sub sp / add sp with a negative constant, RISC-V add sp,sp,-n and the frame
a `jal t0, __riscv_save_N` sets up), summed, which bounds a straight prologue
and over-counts a duplicated one.  Where gcc's .su gives the same function
the larger figure counts and the difference is listed (.su leaves out the
`sub sp, #n` for by-value struct arguments split between registers and the
stack).  Calls are bl/blx/jal to a symbol and branches to another function
(a tail call is counted as a call); a fall-through into the next symbol is a
call too.  Returns: bx lr, pop {..pc}, ldr pc, [sp], #4, Thumb-1's
`pop {rN}; bx rN`, RISC-V ret; a RISC-V `jr` through a table whose first
entry lies in the function is a switch.  Anything else through a register
fails the check.
"""
import bisect
import collections
import os
import re
import subprocess
import sys

# Forbidden in a float-only, heap-free, stdio-free image.
DOUBLE_LIBM = """sin cos tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh
exp exp2 expm1 log log2 log10 log1p pow sqrt cbrt hypot fabs floor ceil round
trunc fmod remainder remquo copysign fmin fmax fdim fma ldexp frexp modf scalbn
scalbln ilogb logb nearbyint rint lrint llrint lround llround nextafter
nexttoward erf erfc tgamma lgamma sincos nan""".split()
HEAP = """malloc free calloc realloc reallocarray aligned_alloc memalign
posix_memalign valloc pvalloc strdup strndup _malloc_r _free_r _calloc_r
_realloc_r _memalign_r _strdup_r _strndup_r sbrk _sbrk _sbrk_r""".split()
STDIO_EXTRA = """stdin stdout stderr __sinit __sfp __iob __stdout __stderr
_fwalk _fwalk_reent __sfvwrite_r __swsetup_r __swbuf_r __smakebuf_r""".split()
STDIO_RE = re.compile(r'^_?_?(v?[fsd]?n?i?printf|v?[fs]?i?scanf|f?puts|f?putc|putchar'
                      r'|f?getc|getchar|fopen|fdopen|fclose|fflush|fread|fwrite|fgets'
                      r'|fseek|ftell|setvbuf)(_r|_unlocked)?$')
ASSERT = {'__assert_func', '__assert', '__assert_fail', '__assert_no_args'}
REENT = {'_impure_ptr', '_global_impure_ptr', 'impure_data', '__errno', 'errno',
         '__getreent', '_reent_data'}


def why_forbidden(sym):
    """The reason a symbol may not be in the image, or None."""
    for kind, name in (('double-precision', 'df'), ('long-double', 'tf')):
        if (re.match(r'^__(add|sub|mul|div|neg|eq|ne|lt|le|gt|ge|unord|cmp|powi)%s[0-9]$' % name, sym)
                or re.match(r'^__(extend|trunc)(hf|sf|df|tf|xf)(hf|sf|df|tf|xf)2$', sym) and name in sym[-5:-1]
                or re.match(r'^__fix(uns)?%s(si|di|ti)$' % name, sym)
                or re.match(r'^__float(un)?(si|di|ti)%s$' % name, sym)):
            return kind + ' helper'
    if sym.startswith('__aeabi_d') or re.match(r'^__aeabi_[a-z0-9]*2d$', sym):
        return 'double-precision helper'
    if sym in DOUBLE_LIBM or sym in ('__ieee754_' + d for d in DOUBLE_LIBM):
        return 'double libm function'
    if sym.endswith('l') and sym[:-1].lstrip('_') in DOUBLE_LIBM:
        return 'long-double libm function'
    if re.match(r'^__(kernel|ieee754|math)_[a-z0-9_]*l$', sym):
        return 'long-double libm function'
    if re.match(r'^__(kernel|ieee754|math)_[a-z0-9_]*[^f0-9_]$', sym) or sym == '__rem_pio2':
        return 'double libm function'
    if sym in HEAP:
        return 'heap'
    if sym in STDIO_EXTRA or STDIO_RE.match(sym):
        return 'stdio'
    if sym in ASSERT:
        return 'assert'
    if sym in REENT:
        return 'errno / reent state'
    return None


NOT_LOADED = ('.debug', '.comment', '.ARM.attributes', '.riscv.attributes', '.stab', '.note')


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def short(path):
    """libm.a(lib_a-sf_fma.o) for an archive member, att.o for an object."""
    m = re.match(r'^(.*?)([^/]+\.a)\((.*)\)$', path)
    return '%s(%s)' % (m.group(2), m.group(3)) if m else os.path.basename(path)


class Map:
    """What ld's -Map/--cref file says: why each archive member came in,
    where each input section went, who defines and references a symbol."""

    def __init__(self, path):
        self.reason = {}              # member -> (file that referenced, symbol)
        self.sections = []            # (start, end, input file) with code or data
        self.cref = {}                # symbol -> [defining file, referencing files...]
        part, pending, sym, name = None, None, None, ''

        for line in open(path):
            line = line.rstrip('\n')
            if line.startswith('Archive member included'):
                part = 'members'; continue
            if line.startswith('Linker script and memory map'):
                part = 'memory'; continue
            if line.startswith('Cross Reference Table'):
                part = 'cref'; continue
            if line.startswith(('Discarded input sections', 'Memory Configuration')):
                part = None; continue
            if part == 'members':
                m = re.match(r'^\s+(\S.*) \((\S+)\)$', line)
                if m and pending:
                    self.reason[pending] = (m.group(1), m.group(2)); pending = None
                elif line and not line[0].isspace():
                    pending = line.split()[0]
            elif part == 'memory':
                # An input section: " .text  0xaddr 0xsize file", the name
                # alone on the line before when it is long.  Debug and
                # attribute sections sit at address 0 and are left out.
                m = re.match(r'^ (\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+) (\S.*)$', line)
                n = re.match(r'^ (\S+)$', line)
                if n:
                    name = n.group(1)
                elif m:
                    name = m.group(1) or name
                    if int(m.group(3), 16) > 0 and not name.startswith(NOT_LOADED):
                        a = int(m.group(2), 16)
                        self.sections.append((a, a + int(m.group(3), 16), m.group(4)))
            elif part == 'cref':
                m = re.match(r'^(\S+)\s+(\S+)$', line)
                if m and m.group(1) != 'Symbol':
                    sym = m.group(1); self.cref[sym] = [m.group(2)]
                elif sym and re.match(r'^\s+\S+$', line):
                    self.cref[sym].append(line.strip())
        self.sections.sort()

    def file_at(self, addr):
        for a, e, f in self.sections:
            if a <= addr < e:
                return f
        return None

    def route(self, path, seen=()):
        """How an input file came into the image: obj > sym [member] > ..."""
        if path not in self.reason or path in seen:
            return short(path)
        by, sym = self.reason[path]
        return '%s > %s [%s]' % (self.route(by, seen + (path,)), sym, short(path))

    def how(self, sym, addr=None):
        """Every way a symbol's definition is reached, for a failure line."""
        refs = self.cref.get(sym)
        if not refs:                  # a local symbol: the member that holds it
            f = self.file_at(addr) if addr is not None else None
            return '%s > %s (local)' % (self.route(f), sym) if f else 'not in the map'
        define, users = refs[0], refs[1:]
        ways = ['%s > %s [%s]' % (self.route(u), sym, short(define)) for u in users]
        return '; '.join(ways) if ways else 'defined in %s, referenced by no file' % short(define)


class Func:
    def __init__(self, addr, name):
        self.addr, self.name, self.ins = addr, name, []
        self.frame, self.calls, self.problems, self.dynamic = 0, [], [], False


ARM_REG_LIST = re.compile(r'\{([^}]*)\}')


def arm_list_bytes(lst):
    n = 0
    for part in lst.split(','):
        part = part.strip()
        r = re.match(r'([rsd])(\d+)-[rsd](\d+)$', part)
        if r:
            n += (int(r.group(3)) - int(r.group(2)) + 1) * (8 if r.group(1) == 'd' else 4)
        elif part:
            n += 8 if part.startswith('d') else 4
    return n


def parse_objdump(text, arch):
    sep = '@' if arch == 'arm' else ' # '
    funcs = []
    for line in text.splitlines():
        m = re.match(r'^([0-9a-f]+) <(.+)>:$', line)
        if m:
            funcs.append(Func(int(m.group(1), 16), m.group(2)))
            continue
        m = re.match(r'^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$', line)
        if m and funcs:
            args, _, note = m.group(3).partition(sep)
            funcs[-1].ins.append((int(m.group(1), 16), m.group(2), args.strip(), note.strip()))
    for i, f in enumerate(funcs):
        f.end = funcs[i + 1].addr if i + 1 < len(funcs) else (f.ins[-1][0] + 4 if f.ins else f.addr)
    return funcs


ARM_NO_DEST = re.compile(r'^(str|cmp|cmn|tst|teq|push|pop|b|cb|tb|vstr|vpush|vstm|stm|vcmp|it|nop|dmb|dsb|isb|svc|bkpt)')
RISCV_NO_DEST = re.compile(r'^(s[bhw]$|fs[wd]$|b|j|ret|tail|call|c\.s|ecall|ebreak|fence)')


def forget(known, op, args, no_dest):
    """An instruction that writes its first operand ends what was known of it."""
    if no_dest.match(op):
        return
    reg = args.split(',')[0].strip()
    known.pop(reg, None)
    known.get('sp-copies', set()).discard(reg)


def target_of(args):
    m = re.search(r'\b([0-9a-f]+) <([^>]+)>', args)
    return int(m.group(1), 16) if m else None


def analyse_arm(f, words, containing):
    """Frame and calls of one Thumb function."""
    known = {}                                  # register -> constant (literal loads)
    table = {}                                  # register -> table it was loaded from
    last_pop = None
    for a, op, args, note in f.ins:
        op = re.sub(r'\.(n|w)$', '', op)
        dec = 0
        forget(known, op, args, ARM_NO_DEST)
        if op in ('push', 'vpush'):
            dec = arm_list_bytes(ARM_REG_LIST.search(args).group(1))
        elif op in ('stmdb', 'vstmdb') and args.startswith('sp!'):
            dec = arm_list_bytes(ARM_REG_LIST.search(args).group(1))
        elif op == 'str' and re.search(r'\[sp, #-(\d+)\]!', args):
            dec = int(re.search(r'\[sp, #-(\d+)\]!', args).group(1))
        elif op in ('sub', 'subw') and re.match(r'sp, (sp, )?#(\d+)', args):
            dec = int(re.match(r'sp, (sp, )?#(\d+)', args).group(2))
        elif op in ('add', 'addw') and re.match(r'sp, (sp, )?#-(\d+)', args):
            dec = int(re.match(r'sp, (sp, )?#-(\d+)', args).group(2))
        elif re.match(r'^(add|sub|mov)s?$', op) and re.match(r'sp, (sp, )?(r\d+|ip|fp)$', args):
            reg = re.match(r'sp, (sp, )?(r\d+|ip|fp)$', args).group(2)
            val = known.get(reg)
            if op == 'mov' and reg in known.get('sp-copies', ()):
                pass                            # sp restored from a copy of itself
            elif val is not None and op == 'add' and val < 0:
                dec = -val
            elif val is not None and op == 'sub' and val > 0:
                dec = val
            elif val is None:
                f.dynamic = True
                f.problems.append('stack pointer set from %s at %x (`%s %s`)' % (reg, a, op, args))
        f.frame += dec
        # Constants and stack-pointer copies held in registers.
        m = re.match(r'^(r\d+|ip), \[pc, #\d+\]', args) if op == 'ldr' else None
        if m:
            lit = re.match(r'^\(([0-9a-f]+) <', note)
            w = words.get(int(lit.group(1), 16)) if lit else None
            known[m.group(1)] = w - (1 << 32) if w is not None and w >= 1 << 31 else w
        m = re.match(r'^(r\d+), \[(r\d+), r\d+\]$', args) if op == 'ldr' else None
        if m and known.get(m.group(2)) is not None:
            table[m.group(1)] = known[m.group(2)] & 0xffffffff
        m2 = re.match(r'^(r\d+|ip), #(-?\d+)', args)
        if op in ('movs', 'mov', 'movw') and m2:
            known[m2.group(1)] = int(m2.group(2))
        elif op in ('mov', 'add') and re.match(r'^(r\d+|ip), sp(, #\d+)?$', args):
            known.setdefault('sp-copies', set()).add(args.split(',')[0])
        # Control flow.
        t = target_of(args)
        if op in ('bl', 'blx') and t is not None:
            if not (f.addr <= t < f.end):
                f.calls.append(containing(t))
            elif t == f.addr:
                f.calls.append(f.addr)          # calls itself (a far branch never goes to the entry)
        elif re.match(r'^b(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?$', op) and t is not None:
            if not (f.addr <= t < f.end):
                f.calls.append(containing(t))
        elif op in ('cbz', 'cbnz', 'tbb', 'tbh'):
            pass
        elif re.match(r'^bx(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le)?$', op):
            reg = args.strip()
            if reg != 'lr' and reg != last_pop:
                f.problems.append('indirect branch `%s %s` at %x' % (op, args, a))
        elif op == 'blx':
            f.problems.append('indirect call `%s %s` at %x' % (op, args, a))
        elif op == 'ldr' and args.startswith('pc,') and not args.startswith('pc, [sp]'):
            f.problems.append('indirect branch `%s %s` at %x' % (op, args, a))
        elif op == 'mov' and args.startswith('pc,'):
            entry = words.get(table.get(args.split(',')[1].strip(), -1))
            if entry is None or not (f.addr <= (entry & ~1) < f.end):
                f.problems.append('indirect branch `%s %s` at %x' % (op, args, a))
        m = re.match(r'^\{(r\d+)\}$', args) if op == 'pop' else None
        last_pop = m.group(1) if m else (last_pop if op in ('add', 'adds') and args.startswith('sp') else None)
    return f


def analyse_riscv(f, containing, save_frames, words):
    known = {}
    for k, (a, op, args, note) in enumerate(f.ins):
        dec = 0
        forget(known, op, args, RISCV_NO_DEST)
        m = re.match(r'^sp,sp,(-?\d+)$', args)
        if op in ('add', 'addi', 'c.addi', 'c.addi16sp') and m and int(m.group(1)) < 0:
            dec = -int(m.group(1))
        elif op in ('add', 'sub') and re.match(r'^sp,sp,([a-z]+\d*)$', args):
            reg = args.split(',')[2]
            val = known.get(reg)
            if val is None:
                f.dynamic = True
                f.problems.append('stack pointer set from %s at %x (`%s %s`)' % (reg, a, op, args))
            elif (op == 'add' and val < 0) or (op == 'sub' and val > 0):
                dec = abs(val)
        elif op == 'mv' and args.startswith('sp,'):
            if args.split(',')[1] not in known.get('sp-copies', ()):
                f.dynamic = True
                f.problems.append('stack pointer set from a register at %x (`%s %s`)' % (a, op, args))
        f.frame += dec
        m = re.match(r'^([a-z]+\d*),(-?\d+)$', args)
        if op == 'li' and m:
            known[m.group(1)] = int(m.group(2))
        elif op == 'lui' and re.match(r'^([a-z]+\d*),(0x[0-9a-f]+)$', args):
            r, v = args.split(',')
            known[r] = int(v, 16) << 12
        elif op in ('add', 'addi') and re.match(r'^([a-z]+\d*),sp,\d+$', args):
            known.setdefault('sp-copies', set()).add(args.split(',')[0])
        elif op in ('mv',) and re.match(r'^([a-z]+\d*),sp$', args):
            known.setdefault('sp-copies', set()).add(args.split(',')[0])
        t = target_of(args)
        if op == 'jal' and args.startswith('t0,') and t is not None:
            f.frame += save_frames.get(t, 0)    # __riscv_save_N: the frame it sets up
            if t not in save_frames:
                f.problems.append('jal t0 to %x, not a __riscv_save_N' % t)
        elif op in ('jal', 'call') and t is not None:
            if not (f.addr <= t < f.end):
                f.calls.append(containing(t))
            elif t == f.addr:
                f.calls.append(f.addr)          # calls itself
        elif (op in ('j', 'tail') or op.startswith('b')) and t is not None:
            if not (f.addr <= t < f.end):
                f.calls.append(containing(t))
        elif op == 'ret' or (op == 'jr' and args in ('ra', 't0')):
            pass
        elif op in ('jr', 'jalr', 'c.jr', 'c.jalr'):
            if op == 'jr' and jump_table(f, k, words):
                continue
            f.problems.append('indirect %s `%s %s` at %x' % ('call' if 'jalr' in op else 'branch', op, args, a))
    return f


def jump_table(f, k, words):
    """A switch: `jr rX` after `lw rX,0(..)` from a table (objdump names its
    address in a comment) whose first entry lies in the function."""
    for a, op, args, note in reversed(f.ins[max(0, k - 6):k]):
        m = re.match(r'^([0-9a-f]+) <', note)
        if m:
            entry = words.get(int(m.group(1), 16))
            return entry is not None and f.addr <= entry < f.end
    return False


def riscv_save_frames(funcs, by_addr):
    """Net stack each __riscv_save_N entry leaves set up for its caller."""
    frames = {}
    for f in funcs:
        if not f.name.startswith('__riscv_save_'):
            continue
        sp, t1, addr, steps = 0, 0, f.addr, 0
        ins = {a: (op, args) for g in funcs for a, op, args, note in g.ins
               if g.name.startswith('__riscv_save_')}
        while addr in ins and steps < 64:
            op, args = ins[addr]; steps += 1
            m = re.match(r'^sp,sp,(-?\d+)$', args)
            if op in ('add', 'addi') and m:
                sp -= int(m.group(1))
            elif op == 'li' and args.startswith('t1,'):
                t1 = int(args.split(',')[1])
            elif op == 'sub' and args == 'sp,sp,t1':
                sp += t1
            elif op == 'j':
                addr = target_of(args); continue
            elif op == 'jr':
                break
            addr += 4
        frames[f.addr] = sp
    return frames


def read_words(prefix, elf):
    """Every 32-bit word of the image's loaded sections, by address."""
    words = {}
    for line in run(prefix + 'objdump', '-s', elf).splitlines():
        m = re.match(r'^ ([0-9a-f]{4,}) ((?:[0-9a-f]{1,8} ){1,4})', line)
        if not m:
            continue
        a = int(m.group(1), 16)
        for i, w in enumerate(m.group(2).split()):
            if len(w) == 8:
                b = bytes.fromhex(w)
                words[a + 4 * i] = int.from_bytes(b, 'little')
    return words


def objects(target, prefix, *objs):
    status = 0
    for o in objs:
        for line in run(prefix + 'nm', '-u', o).splitlines():
            sym = line.split()[-1]
            why = why_forbidden(sym)
            if why:
                print('objbad\t%s\t%s\t%s\t%s references it' % (target, sym, why, os.path.basename(o)))
                status = 1
    return status


def image(target, prefix, elf, root_re, *objs):
    imap = Map(os.path.splitext(elf)[0] + '.map')
    status = 0

    # Sizes of the image: loaded sections by flags (.text and .rodata count
    # as text, the linker script's .stack/.heap reservations do not).
    text = data = bss = 0
    for line in run(prefix + 'readelf', '-SW', elf).splitlines():
        m = re.match(r'^\s*\[\s*\d+\]\s+(\S+)\s+(\S+)\s+[0-9a-f]+\s+[0-9a-f]+\s+([0-9a-f]+)\s+\S+\s+([A-Z]*)', line)
        if not m or 'A' not in m.group(4) or m.group(1) in ('.stack', '.heap'):
            continue
        size = int(m.group(3), 16)
        if m.group(2) == 'NOBITS':
            bss += size
        elif 'W' in m.group(4):
            data += size
        else:
            text += size
    print('isize\t%s\t%d\t%d\t%d' % (target, text, data, bss))

    # Stack from the disassembly.
    arch = 'riscv' if 'riscv' in prefix else 'arm'
    funcs = parse_objdump(run(prefix + 'objdump', '-d', '--no-show-raw-insn', elf), arch)
    starts = [f.addr for f in funcs]
    by_addr = {f.addr: f for f in funcs}
    words = read_words(prefix, elf)

    def containing(addr):
        i = bisect.bisect_right(starts, addr) - 1
        if i >= 0 and addr < funcs[i].end:
            return funcs[i].addr
        outside.append(addr)          # no code there: an undefined (weak) symbol
        return None
    outside = []

    if arch == 'arm':
        for f in funcs:
            analyse_arm(f, words, containing)
    else:
        saves = riscv_save_frames(funcs, by_addr)
        for f in funcs:
            if f.addr not in saves and not f.name.startswith('__riscv_restore_'):
                analyse_riscv(f, containing, saves, words)
    for f in funcs:
        if None in f.calls:
            f.calls = [c for c in f.calls if c is not None]
            f.problems.append('call or branch to an address with no code (an undefined symbol)')
    # Fall-through into the next symbol (hand-written libgcc code). A bl to
    # the function's own code is gcc's Thumb-1 far branch (Cortex-M0+: no
    # long b), which does not come back: no fall-through after it.
    for i, f in enumerate(funcs[:-1]):
        code = [x for x in f.ins if not re.match(r'^(nop|\.word|\.short|\.byte|\.insn|udf)', x[1])]
        far = (arch == 'arm' and code and re.sub(r'\.(n|w)$', '', code[-1][1]) == 'bl'
               and target_of(code[-1][2]) is not None and f.addr <= target_of(code[-1][2]) < f.end)
        if code and not far and not ends_flow(arch, code[-1]) and funcs[i + 1].addr == f.end:
            f.calls.append(funcs[i + 1].addr)

    # Library objects, their .su frames and the names shown for them.
    lib_files = {os.path.realpath(o) for o in objs}
    su = {}
    for o in objs:
        s = os.path.splitext(o)[0] + '.su'
        if not os.path.exists(s):
            continue
        for line in open(s):
            name, size, kind = line.rstrip('\n').split('\t')
            su[(os.path.realpath(o), name.split(':')[-1])] = (int(size), kind)
    local = {p[-1] for p in (l.split() for l in run(prefix + 'nm', elf).splitlines())
             if len(p) == 3 and p[1] == 't'}
    label = {}
    for f in funcs:
        src = imap.file_at(f.addr)
        f.lib = src is not None and os.path.realpath(src) in lib_files
        f.src = src
        label[f.addr] = ('%s:%s' % (os.path.basename(src).replace('.o', '.c'), f.name)
                         if f.lib and f.name in local else f.name)
        if f.lib and (os.path.realpath(src), f.name) in su:
            size, kind = su[(os.path.realpath(src), f.name)]
            if size != f.frame:
                print('sudiff\t%s\t%s\t%d\t%d' % (target, label[f.addr], f.frame, size))
            if 'dynamic' in kind and 'bounded' not in kind:
                f.problems.append('.su: dynamic frame, not bounded')
            elif f.dynamic and 'bounded' in kind:
                f.problems = [p for p in f.problems if not p.startswith('stack pointer set')]
            f.frame = max(f.frame, size)

    def callers(addr):
        """The library's functions from which code at addr is reached
        through code outside the library only."""
        if addr not in by_addr or by_addr[addr].lib:
            return ''
        into = collections.defaultdict(set)
        for f in funcs:
            for c in f.calls:
                into[c].add(f.addr)
        seen, todo, found = {addr}, [addr], set()
        while todo:
            for g in into[todo.pop()]:
                if by_addr[g].lib:
                    found.add(label[g])
                elif g not in seen:
                    seen.add(g); todo.append(g)
        return ' (from %s)' % ', '.join(sorted(found)) if found else ''

    # Forbidden symbols in the image, with the way each one got in.
    syms, where = {}, {}
    for line in run(prefix + 'nm', elf).splitlines():
        p = line.split()
        syms[p[-1]] = p[-2]
        if len(p) == 3:
            where[p[-1]] = int(p[0], 16)
    for sym in sorted(syms):
        why = why_forbidden(sym)
        if syms[sym] == 'U':
            why = (why + ', ' if why else '') + 'undefined in the image'
        if why and syms[sym] not in ('w', 'v'):
            print('bad\t%s\t%s\t%s\t%s%s' % (target, sym, why, imap.how(sym, where.get(sym)),
                                              callers(where.get(sym))))
            status = 1


    memo, path, failures = {}, {}, set()

    def depth(a, stack=(), skip=None, memo=memo, path=path):
        """Deepest stack from a; functions whose name matches skip (a
        regex) are left out, with what only they call."""
        if a in memo:
            return memo[a]
        f = by_addr[a]
        if a in stack:
            chain = ' > '.join(label[x] for x in stack[stack.index(a):] + (a,))
            failures.add((label[a], 'recursion: ' + chain))
            return 0
        for p in f.problems:
            failures.add((label[a], p))
        best, bp = 0, ()
        for c in f.calls:
            if skip and re.search(skip, label[c]):
                continue
            d = depth(c, stack + (a,), skip, memo, path)
            if d > best or not bp:
                best, bp = d, path.get(c, (c,))
        memo[a] = f.frame + best
        path[a] = (a,) + bp
        return memo[a]

    roots = [f for f in funcs if f.lib and re.match(root_re, f.name) and f.name not in local]
    worst = None
    for f in roots:
        depth(f.addr)
        if worst is None or memo[f.addr] > memo[worst]:
            worst = f.addr
    if worst is None:
        print('fail\t%s\t-\tno public function in the image' % target)
        return 1
    reach = set()

    def walk(a):
        if a in reach:
            return
        reach.add(a)
        for c in by_addr[a].calls:
            walk(c)
    for f in roots:
        walk(f.addr)
    big = max(reach, key=lambda a: by_addr[a].frame)
    chain = ' > '.join('%s(%d)' % (label[a], by_addr[a].frame) for a in path[worst])
    outside = [label[a] for a in path[worst] if not by_addr[a].lib]
    print('stack\t%s\t%d\t%s\t%s\t%s' % (target, memo[worst], chain,
                                          ', '.join(outside) or 'none',
                                          'cannot be bounded' if failures else ''))
    print('frame\t%s\t%d\t%s' % (target, by_addr[big].frame, label[big]))
    # The same without the huge-argument reduction of sinf / cosf (Payne and
    # Hanek's __kernel_rem_pio2f, newlib and picolibc), which only angles
    # above about 201 rad (2^7 pi / 2) reach: what firmware whose angles stay
    # below that needs.
    memo2, path2, skip = {}, {}, r'__kernel_rem_pio2f$'
    worst2 = None
    for f in roots:
        depth(f.addr, (), skip, memo2, path2)
        if worst2 is None or memo2[f.addr] > memo2[worst2]:
            worst2 = f.addr
    if memo2[worst2] != memo[worst]:
        chain2 = ' > '.join('%s(%d)' % (label[a], by_addr[a].frame) for a in path2[worst2])
        print('stack2\t%s\t%d\t%s' % (target, memo2[worst2], chain2))
    for name, why in sorted(failures):
        print('fail\t%s\t%s\t%s' % (target, name, why))
        status = 1
    print('end\t%s' % target)      # the scan ran to the end (a crash leaves none)
    return status


def ends_flow(arch, ins):
    a, op, args, note = ins
    op = re.sub(r'\.(n|w)$', '', op)
    if arch == 'arm':
        return (op in ('b', 'bx', '.word', '.short', 'udf') or (op == 'pop' and 'pc' in args)
                or (op == 'ldr' and args.startswith('pc')) or (op == 'mov' and args.startswith('pc')))
    return op in ('ret', 'j', 'jr', 'tail', 'ebreak', 'unimp', '.word', '.insn', '.short')


if __name__ == '__main__':
    if len(sys.argv) < 4 or sys.argv[1] not in ('objects', 'image'):
        sys.exit(__doc__.split('\n\n')[1])
    sys.exit({'objects': objects, 'image': image}[sys.argv[1]](*sys.argv[2:]))
