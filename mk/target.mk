# The unit tests on an emulated Cortex-M4F: the same tests/test_*.c, vt.c,
# main.c and suites.def as the host (mk/test.mk), the library at -O2 with its
# own flags, linked with newlib-nano and the start-up code in tests/target/,
# run under QEMU's mps2-an386 with semihosting. QEMU's exit status is the
# runner's (0 only when every check passed; 3 on a fault; 124 on timeout).

ARM_CC       := arm-none-eabi-gcc
ARM_PKGS     := gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi
M4F_ARCH     := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
QEMU_M4F     := qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
                -semihosting-config enable=on,target=native
QEMU_TIMEOUT ?= 900

TGT          := $(BUILD)/target
TGT_LIB_OBJS := $(patsubst src/%.c,$(TGT)/lib/%.o,$(LIB_SRCS))
TGT_LIB      := $(TGT)/libversor.a
TGT_SUPPORT  := tests/target/startup.c tests/target/syscalls.c
# The runner's sources, as mk/test.mk's UNIT_MAIN (every tests/*.c: suites,
# vt.c, main.c and support files; this file is read before mk/test.mk).
TGT_UNIT_SRCS := $(sort $(wildcard tests/*.c))
TGT_UNIT_OBJS := $(patsubst tests/%.c,$(TGT)/tests/%.o,$(TGT_UNIT_SRCS) $(TGT_SUPPORT))
TGT_UNIT     := $(TGT)/unit.elf
# Library objects get one section per function so the link drops what the
# tests never call; printf needs -u _printf_float for %g in newlib-nano.
TGT_SECTIONS := -ffunction-sections -fdata-sections
TGT_LDFLAGS  := $(M4F_ARCH) -nostartfiles --specs=nano.specs -u _printf_float \
                -T tests/target/mps2-an386.ld -Wl,--gc-sections

.PHONY: arm-deps qemu-deps test-target
arm-deps:
	@$(APT) $(ARM_PKGS)
qemu-deps:
	@$(APT) qemu-system-arm

$(TGT)/lib/%.o: src/%.c $(wildcard include/versor/*.h) mk/target.mk | arm-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_ARCH) $(LIB_FLAGS) $(OPT) -g $(TGT_SECTIONS) $(CPPFLAGS) -c $< -o $@

$(TGT_LIB): $(TGT_LIB_OBJS) | arm-deps
	@rm -f $@
	arm-none-eabi-ar rcs $@ $^

$(TGT)/tests/%.o: tests/%.c $(BUILD)/tests/suites.def $(wildcard tests/*.h tests/target/*.h include/versor/*.h) | arm-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M4F_ARCH) $(TEST_CFLAGS) $(OPT) $(TGT_SECTIONS) -c $< -o $@

$(TGT_UNIT): $(TGT_UNIT_OBJS) $(TGT_LIB) tests/target/mps2-an386.ld
	$(ARM_CC) $(TGT_LDFLAGS) -Wl,-Map,$(TGT)/unit.map -o $@ $(TGT_UNIT_OBJS) $(TGT_LIB) -lm

# Prints the run as it goes, then the time and the exit status, and repeats
# the runner's summary so that the output still ends with "N passed, N failed".
test-target: $(TGT_UNIT) test-target-canary | qemu-deps
	@echo "target: $(TGT_UNIT) on qemu-system-arm -M mps2-an386 (Cortex-M4F)"
	@start=$$(date +%s.%N); \
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F) -kernel $(TGT_UNIT) | tee $(TGT)/unit.log; \
	status=$${PIPESTATUS[0]}; \
	awk -v s=$$status -v a=$$start -v b=$$(date +%s.%N) \
	  'BEGIN { printf "target: QEMU ran %.1f s, exit status %d%s\n", b - a, s, s == 124 ? " (timeout)" : "" }'; \
	tail -n 1 $(TGT)/unit.log; \
	exit $$status

# The runner's failure paths (tests/target/canary.c), checked before the
# suites run: a failing check must exit 1 with "1 passed, 1 failed", a fault
# must exit 3 with "FAULT:".
CANARY_SRCS := tests/target/canary.c tests/main.c tests/vt.c $(TGT_SUPPORT)
$(TGT)/canary/suites.def: mk/target.mk
	@mkdir -p $(@D)
	@echo 'VT_SUITE(canary)' > $@
$(TGT)/canary/fail.elf $(TGT)/canary/fault.elf: $(CANARY_SRCS) $(TGT)/canary/suites.def tests/vt.h \
    $(wildcard tests/target/*.h) tests/target/mps2-an386.ld | arm-deps
	$(ARM_CC) $(M4F_ARCH) $(TEST_CFLAGS:-I$(BUILD)/tests=-I$(TGT)/canary) $(OPT) \
	  $(if $(findstring fault,$(@F)),-DCANARY_FAULT) $(TGT_LDFLAGS) -o $@ $(CANARY_SRCS) -lm

.PHONY: test-target-canary
test-target-canary: $(TGT)/canary/fail.elf $(TGT)/canary/fault.elf | qemu-deps
	@for c in fail:1:'1 passed, 1 failed' fault:3:'FAULT: exception taken'; do \
	  name=$${c%%:*}; rest=$${c#*:}; want=$${rest%%:*}; text=$${rest#*:}; \
	  timeout 60 $(QEMU_M4F) -kernel $(TGT)/canary/$$name.elf > $(TGT)/canary/$$name.log 2>&1; s=$$?; \
	  if [ $$s -ne $$want ] || ! grep -q "$$text" $(TGT)/canary/$$name.log; then \
	    echo "target canary: $$name run exited $$s (want $$want) or lacks '$$text':"; cat $(TGT)/canary/$$name.log; exit 1; fi; \
	  echo "target canary: a deliberate $$name exits $$s with '$$text'"; done

# The same runner on an emulated Cortex-M7 (QEMU mps2-an500: the AN386 memory
# map, so the same linker script and start-up code), built as make cross
# builds the M7 (fpv5-sp-d16: the M7's single-precision FPU and its own
# instruction selection), with the library's and the tests' own flags.
M7_ARCH      := -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
QEMU_M7      := $(subst mps2-an386,mps2-an500,$(QEMU_M4F))
TGT_M7       := $(BUILD)/target-m7
TGT_M7_LIB   := $(patsubst src/%.c,$(TGT_M7)/lib/%.o,$(LIB_SRCS))
TGT_M7_TESTS := $(patsubst tests/%.c,$(TGT_M7)/tests/%.o,$(TGT_UNIT_SRCS) $(TGT_SUPPORT))
TGT_M7_UNIT  := $(TGT_M7)/unit.elf

$(TGT_M7)/lib/%.o: src/%.c $(wildcard include/versor/*.h) mk/target.mk | arm-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M7_ARCH) $(LIB_FLAGS) $(OPT) $(TGT_SECTIONS) $(CPPFLAGS) -c $< -o $@
$(TGT_M7)/tests/%.o: tests/%.c $(BUILD)/tests/suites.def $(wildcard tests/*.h tests/target/*.h include/versor/*.h) | arm-deps
	@mkdir -p $(@D)
	$(ARM_CC) $(M7_ARCH) $(TEST_CFLAGS) $(OPT) $(TGT_SECTIONS) -c $< -o $@
$(TGT_M7_UNIT): $(TGT_M7_TESTS) $(TGT_M7_LIB) tests/target/mps2-an386.ld
	$(ARM_CC) $(subst $(M4F_ARCH),$(M7_ARCH),$(TGT_LDFLAGS)) -o $@ $(TGT_M7_TESTS) $(TGT_M7_LIB) -lm

.PHONY: test-target-m7
test-target-m7: $(TGT_M7_UNIT) | qemu-deps
	@echo "target: $(TGT_M7_UNIT) on qemu-system-arm -M mps2-an500 (Cortex-M7)"
	@start=$$(date +%s.%N); \
	timeout $(QEMU_TIMEOUT) $(QEMU_M7) -kernel $(TGT_M7_UNIT) > $(TGT_M7)/unit.log 2>&1; \
	status=$$?; \
	awk -v s=$$status -v a=$$start -v b=$$(date +%s.%N) \
	  'BEGIN { printf "target-m7: QEMU ran %.1f s, exit status %d%s\n", b - a, s, s == 124 ? " (timeout)" : "" }'; \
	grep '^FAIL' $(TGT_M7)/unit.log || true; \
	tail -n 1 $(TGT_M7)/unit.log; \
	exit $$status

TEST_TARGETS += test-target test-target-m7
