# versor — the single entry point. `make help` lists the targets.
# Each concern adds its rules in mk/<concern>.mk (included below) and appends
# its test target to TEST_TARGETS; `make test` runs them in order and stops
# at the first failure.

SHELL       := /bin/bash
BUILD       := build
VENV        := .venv
PY          := $(VENV)/bin/python
APT         := tools/deps/apt.sh

CC          ?= cc
HOST_CC     := $(CC)
WARN        := -Wall -Wextra -Wpedantic -Wdouble-promotion -Wconversion \
               -Wfloat-conversion -Wfloat-equal -Wshadow -Wstrict-prototypes \
               -Wmissing-prototypes -Werror
# The library's recommended flags (README "Compiler flags"): no errno from
# sqrtf, FMA contraction allowed (ISO -std=c99 turns it off otherwise).
LIB_FLAGS   := -std=c99 $(WARN) -fno-math-errno -ffp-contract=fast
OPT         ?= -O2
CPPFLAGS    += -Iinclude

LIB_SRCS    := $(sort $(wildcard src/*.c))
# what a library object depends on: the public headers and src/'s own
LIB_HDRS    := $(wildcard include/versor/*.h src/*.h)
LIB_OBJS    := $(patsubst src/%.c,$(BUILD)/obj/%.o,$(LIB_SRCS))
LIB         := $(BUILD)/libversor.a

TEST_TARGETS :=

.PHONY: all lib test help clean distclean
all: lib
lib: $(LIB)

$(BUILD)/obj/%.o: src/%.c $(LIB_HDRS) | $(BUILD)/obj
	$(HOST_CC) $(LIB_FLAGS) $(OPT) $(CPPFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/obj:
	@mkdir -p $@

# mk/*.mk are read in name order: a prerequisite defined in a later file is
# written $$(VAR), expanded a second time once every file is read.
.SECONDEXPANSION:
-include $(sort $(wildcard mk/*.mk))

# Runs every registered test target, the fast library checks first; the
# first failure stops it.
TEST_FIRST  := test-unit test-unit-san test-coverage test-refs test-readme test-target test-target-m4f-c test-target-m0plus test-target-m7 test-target-m33 test-target-rv32imf test-cross test-cmake \
               test-install test-dbc test-host test-tools test-vcan test-e2e test-sim \
               test-hostile test-valgrind test-fuzz test-soak
TEST_ORDER   = $(foreach t,$(TEST_FIRST),$(filter $(t),$(TEST_TARGETS))) $(filter-out $(TEST_FIRST),$(TEST_TARGETS))
test:
	@n=0; for t in $(TEST_ORDER); do \
	  echo "==> make $$t"; \
	  if ! $(MAKE) --no-print-directory $$t; then \
	    echo "==> make test: $$t failed"; echo "targets: $$n passed, 1 failed"; exit 1; fi; \
	  n=$$((n + 1)); done; \
	echo "==> make test: every test target passed"; echo "targets: $$n passed, 0 failed"

help:
	@echo "make                build $(LIB)"
	@echo "make test           every test ($(words $(TEST_TARGETS)) targets: $(TEST_TARGETS))"
	@echo "make sim            the main job: simulator -> vcan0 -> node -> LCM (SCENARIO=, DURATION=, SIM_ARGS=)"
	@echo "make bench          cycles per call (host, Cortex-M4F) and the integration accuracy table"
	@echo "make bench-accuracy the integration accuracy table alone (build/bench/accuracy.md)"
	@echo "make bounds         the unit tests' measured error bounds (build/bench/bounds.md)"
	@echo "make cross          cross builds for Cortex-M0+/M4F/M7/M33 and RV32IMF (build/cross/report.md)"
	@echo "make test-unit      the unit tests on the host (test-unit-san: under ASan+UBSan); any make test-<x> alone"
	@echo "make test-coverage  line and condition coverage of the library by the unit tests (build/coverage/report.md)"
	@echo "make test-target    the unit tests on an emulated Cortex-M4F (QEMU mps2-an386; test-target-m4f-c / -m0plus / -m7 / -m33 / -rv32imf)"
	@echo "make fuzz           libFuzzer harnesses (FUZZ_SECONDS=20 each; fuzz-<name> one of $(FUZZ_NAMES);"
	@echo "                    FUZZ_STRICT=1 stops on known findings too; fuzz-seeds writes the seed corpus fuzz/corpus)"
	@echo "make soak           1e8 samples through the node logic (SOAK_N=)"
	@echo "make mutate         mutation testing of src/*.c against the unit tests (build/mutate/report.md;"
	@echo "                    MUTATE_FILES=, MUTATE_MAX= and MUTATE_SEED= to sample; not part of make test)"
	@echo "make host / tools   the simulation binaries / the LCM tools and types (lcmgen: the types only;"
	@echo "                    tools-test-log: rerecord the tools' test log; lcm-spy-jar: the types for lcm-spy)"
	@echo "make bench-flags    the compiler-flag table of make bench alone"
	@echo "make deps / vm      the project venv (.venv) / the QEMU VM for vcan (build/vm)"
	@echo "make refs           regenerate tests/ref_scipy.h from scipy"
	@echo "make install        headers, libversor.a and versor.pc into PREFIX"
	@echo "make clean          remove build/ (keeps .venv and build/vm: make distclean)"

clean:
	rm -rf $(filter-out $(BUILD)/vm,$(wildcard $(BUILD)/*))

distclean:
	rm -rf $(BUILD) $(VENV)
