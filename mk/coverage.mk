# Line and condition coverage of the library by the host unit tests
# (tests/coverage.py): src/*.c built at -O0 with clang's source-based
# coverage (every header inline then runs through its external definition in
# src/), the unit tests linked against it and run once, and llvm-cov's export
# checked: every line run, every condition both true and false, or exempt
# with a reason in tests/coverage_exempt.txt.
#
#   make test-coverage    run it; build/coverage/report.md has the table and every item

COV           := $(BUILD)/coverage
COV_OBJS      := $(patsubst src/%.c,$(COV)/%.o,$(LIB_SRCS))
COV_CC        := clang-14
LLVM_PROFDATA := llvm-profdata-14
LLVM_COV      := llvm-cov-14
COV_FLAGS     := -fprofile-instr-generate -fcoverage-mapping

.PHONY: cov-deps test-coverage
cov-deps:
	@$(APT) clang-14 llvm-14 libclang-rt-14-dev

$(COV)/%.o: src/%.c $(LIB_HDRS) | cov-deps
	@mkdir -p $(@D)
	$(COV_CC) $(LIB_FLAGS) -O0 $(COV_FLAGS) $(CPPFLAGS) -c $< -o $@

# UNIT_DEPS comes from mk/test.mk, read after this file: $$ (the Makefile's
# .SECONDEXPANSION), or the test sources would not be prerequisites at all.
$(COV)/unit: $$(UNIT_DEPS) $(COV_OBJS) | cov-deps
	$(COV_CC) $(TEST_CFLAGS) -O0 -o $@ $(UNIT_MAIN) $(COV_OBJS) -fprofile-instr-generate -lm

test-coverage: $(COV)/unit
	@rm -f $(COV)/unit.profraw
	@LLVM_PROFILE_FILE=$(COV)/unit.profraw $(COV)/unit > $(COV)/unit.log || { tail -20 $(COV)/unit.log; exit 1; }
	@tail -1 $(COV)/unit.log
	@$(LLVM_PROFDATA) merge -sparse -o $(COV)/unit.profdata $(COV)/unit.profraw
	@$(LLVM_COV) export -format=text -instr-profile $(COV)/unit.profdata $(COV)/unit > $(COV)/export.json
	@$(LLVM_COV) export -format=lcov -instr-profile $(COV)/unit.profdata $(COV)/unit > $(COV)/export.lcov
	python3 tests/coverage.py $(COV)/export.json $(COV)/export.lcov tests/coverage_exempt.txt $(COV)/report.md

TEST_TARGETS += test-coverage
