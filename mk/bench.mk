# make bench: bench/bench.c timed on the host (rdtsc, callgrind instruction
# counts) and on an emulated Cortex-M4F (QEMU -icount instruction counts, an
# executed-instruction trace fed to llvm-mca); bench/report.sh joins them into
# one table, printed and written to build/bench/cycles.md.
# (Read before mk/target.mk: its variables are used in recipes only, and the
# target objects are named by path in prerequisites.)

BENCH        := $(BUILD)/bench
BENCH_PKGS   := valgrind llvm-14 qemu-system-arm gcc-arm-none-eabi libnewlib-arm-none-eabi \
                binutils-arm-none-eabi gawk
BENCH_CFLAGS := -std=c99 -O2 -ffp-contract=fast -fno-math-errno -Wall -Wextra -Werror -g $(CPPFLAGS)
BENCH_TGT_LIB := $(BUILD)/target/libversor.a
BENCH_TGT_RT := $(BUILD)/target/tests/target/startup.o $(BUILD)/target/tests/target/syscalls.o
# A coarse clock under QEMU (SysTick: 40 instructions a tick): 16 passes over
# the inputs per block; QEMU is deterministic, so 3 blocks suffice.
BENCH_M4F_DEFS := -DBENCH_PASSES=16 -DBENCH_REPS=3

# The flag sets compared in the report's "Compiler flags" section.
BENCH_FLAGSETS := none contract errno both
BENCH_FLAGS_none     :=
BENCH_FLAGS_contract := -ffp-contract=fast
BENCH_FLAGS_errno    := -fno-math-errno
BENCH_FLAGS_both     := -ffp-contract=fast -fno-math-errno

.PHONY: bench bench-deps bench-flags bench-asm
bench-deps:
	@$(APT) $(BENCH_PKGS)

$(BENCH)/host: bench/bench.c $(LIB) $(wildcard include/versor/*.h) | bench-deps
	@mkdir -p $(@D)
	$(HOST_CC) $(BENCH_CFLAGS) -o $@ $< $(LIB) -lm

$(BENCH)/bench-m4f.elf: bench/bench.c $(BENCH_TGT_LIB) $(BENCH_TGT_RT) $(wildcard include/versor/*.h) | bench-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_ARCH) $(BENCH_CFLAGS) $(BENCH_M4F_DEFS) -c $< -o $(BENCH)/bench-m4f.o
	$(ARM_CC) $(TGT_LDFLAGS) -o $@ $(BENCH)/bench-m4f.o $(BENCH_TGT_RT) $(BENCH_TGT_LIB) -lm

$(BENCH)/trace-m4f.elf: bench/bench.c $(BENCH_TGT_LIB) $(BENCH_TGT_RT) $(wildcard include/versor/*.h) | bench-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_ARCH) $(BENCH_CFLAGS) -DBENCH_TRACE -c $< -o $(BENCH)/trace-m4f.o
	$(ARM_CC) $(TGT_LDFLAGS) -o $@ $(BENCH)/trace-m4f.o $(BENCH_TGT_RT) $(BENCH_TGT_LIB) -lm

bench-flags: | bench-deps
	@mkdir -p $(BENCH)/flags
	@set -e; i=0; for k in $(BENCH_FLAGSETS); do \
	  case $$k in none) f="$(BENCH_FLAGS_none)";; contract) f="$(BENCH_FLAGS_contract)";; \
	    errno) f="$(BENCH_FLAGS_errno)";; both) f="$(BENCH_FLAGS_both)";; esac; \
	  echo "$$f" > $(BENCH)/flags/$$i.flags; : > $(BENCH)/flags/$$i.dis; \
	  for src in src/quat.c src/rotate.c; do \
	    $(ARM_CC) $(M4F_ARCH) -std=c99 -O2 -DVSR_NO_ASM $$f $(CPPFLAGS) -c $$src -o $(BENCH)/flags/$$i.o; \
	    arm-none-eabi-objdump -d --no-show-raw-insn $(BENCH)/flags/$$i.o >> $(BENCH)/flags/$$i.dis; \
	  done; i=$$((i + 1)); done

# The routines types.h hand-orders for the Cortex-M4F (VSR_ASM_M_FMA), built as
# the library builds them, with and without -DVSR_NO_ASM: the report models
# both external copies' straight-line code (the "Hand-ordered" section).
bench-asm: | bench-deps
	@mkdir -p $(BENCH)/asm
	@set -e; for v in asm c; do : > $(BENCH)/asm/$$v.dis; \
	  for src in src/rotate.c src/dcm.c; do \
	    $(ARM_CC) $(M4F_ARCH) $(LIB_FLAGS) $(OPT) $(CPPFLAGS) $$([ $$v = c ] && echo -DVSR_NO_ASM) \
	      -c $$src -o $(BENCH)/asm/$$v.o; \
	    arm-none-eabi-objdump -d --no-show-raw-insn $(BENCH)/asm/$$v.o >> $(BENCH)/asm/$$v.dis; \
	  done; done

bench: $(BENCH)/host $(BENCH)/bench-m4f.elf $(BENCH)/trace-m4f.elf bench-flags bench-asm
	@echo "bench: host (rdtsc)"; $(BENCH)/host > $(BENCH)/host.txt
	@echo "bench: host under valgrind --tool=callgrind"; rm -rf $(BENCH)/cg; mkdir -p $(BENCH)/cg
	@valgrind --tool=callgrind --callgrind-out-file=$(BENCH)/cg/cg.out --dump-after=bench_row_done \
	  $(BENCH)/host > /dev/null 2> $(BENCH)/cg/valgrind.log
	@echo "bench: Cortex-M4F on qemu-system-arm -M mps2-an386 -icount shift=0"
	@timeout $(QEMU_TIMEOUT) $(QEMU_M4F) -icount shift=0 -kernel $(BENCH)/bench-m4f.elf > $(BENCH)/m4f.txt
	@echo "bench: Cortex-M4F instruction trace (-singlestep -d exec) for llvm-mca"
	@timeout $(QEMU_TIMEOUT) $(QEMU_M4F) -singlestep -d exec,nochain -D $(BENCH)/trace.log \
	  -kernel $(BENCH)/trace-m4f.elf > $(BENCH)/trace.txt
	@arm-none-eabi-objdump -d --no-show-raw-insn $(BENCH)/bench-m4f.elf > $(BENCH)/m4f.dis
	@arm-none-eabi-objdump -d --no-show-raw-insn $(BENCH)/trace-m4f.elf > $(BENCH)/trace.dis
	@arm-none-eabi-nm $(BENCH)/trace-m4f.elf > $(BENCH)/trace.sym
	@arm-none-eabi-nm -S --defined-only $(BENCH_TGT_LIB) > $(BENCH)/m4f.sym
	@UNIT_LOG=$(BUILD)/target/unit.log bench/report.sh $(BENCH) > $(BENCH)/cycles.md
	@cat $(BENCH)/cycles.md
	@echo "bench: wrote $(BENCH)/cycles.md"
