# Host unit tests: every tests/test_<suite>.c defines `void suite_<suite>(void)`;
# the runner (tests/main.c) calls them in file-name order. The same sources
# build for the Cortex-M4F target (mk/target.mk), so they must stay portable:
# no files, no fork, output through printf only.

UNIT_SRCS   := $(sort $(wildcard tests/test_*.c))
UNIT_SUITES := $(patsubst tests/test_%.c,%,$(UNIT_SRCS))
TEST_CFLAGS := -std=c99 -Wall -Wextra -Werror -Wno-double-promotion -g -Iinclude -Itests -I$(BUILD)/tests
UNIT        := $(BUILD)/tests/unit
UNIT_SAN    := $(BUILD)/tests/unit-san
SAN_FLAGS   := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

$(BUILD)/tests/suites.def: $(UNIT_SRCS) mk/test.mk
	@mkdir -p $(@D)
	@printf '%s\n' $(foreach s,$(UNIT_SUITES),'VT_SUITE($(s))') > $@.tmp
	@cmp -s $@.tmp $@ && rm $@.tmp || mv $@.tmp $@

# Support files: every tests/*.c that is not a suite (vt.c, main.c, ref.c, ...).
UNIT_SUPPORT := $(filter-out $(UNIT_SRCS),$(sort $(wildcard tests/*.c)))
UNIT_MAIN := $(UNIT_SRCS) $(UNIT_SUPPORT)
UNIT_DEPS := $(UNIT_MAIN) $(wildcard tests/*.h include/versor/*.h) $(BUILD)/tests/suites.def

# The optimised run links build/libversor.a (the library's own flags); the
# sanitizer run compiles the library again with instrumentation.
$(UNIT): $(UNIT_DEPS) $(LIB)
	$(HOST_CC) $(TEST_CFLAGS) $(OPT) -o $@ $(UNIT_MAIN) $(LIB) -lm

SAN_OBJS := $(patsubst src/%.c,$(BUILD)/san/%.o,$(LIB_SRCS))
$(BUILD)/san/%.o: src/%.c $(wildcard include/versor/*.h)
	@mkdir -p $(@D)
	$(HOST_CC) $(LIB_FLAGS) -O1 $(SAN_FLAGS) $(CPPFLAGS) -c $< -o $@

$(UNIT_SAN): $(UNIT_DEPS) $(SAN_OBJS)
	$(HOST_CC) $(TEST_CFLAGS) -O1 $(SAN_FLAGS) -o $@ $(UNIT_MAIN) $(SAN_OBJS) -lm

.PHONY: test-unit test-unit-san
test-unit: $(UNIT)
	$(UNIT)
test-unit-san: $(UNIT_SAN)
	UBSAN_OPTIONS=print_stacktrace=1 $(UNIT_SAN)

TEST_TARGETS += test-unit test-unit-san

# The measured error bounds (the `measure` lines of the unit tests) as a table.
.PHONY: bounds
bounds: $(UNIT)
	@mkdir -p $(BUILD)/bench
	@$(UNIT) | awk 'BEGIN { print "| suite | quantity | worst measured | unit |"; print "|---|---|---|---|" } \
	  /^measure / { u = $$5; for (i = 6; i <= NF; i++) u = u " " $$i; printf "| %s | %s | %s | %s |\n", $$2, $$3, $$4, u }' \
	  | tee $(BUILD)/bench/bounds.md
