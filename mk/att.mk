# Attitude integration (issue 3): the accuracy benchmark against the analytic
# coning truth (bench/accuracy.c, host only, double reference allowed there).
# The unit tests (tests/test_att.c) run with test-unit / test-target.
#
#   make bench-accuracy   prints the table and writes build/bench/accuracy.md

BENCH_ACC     := $(BUILD)/bench/accuracy
BENCH_ACC_MD  := $(BUILD)/bench/accuracy.md

$(BENCH_ACC): bench/accuracy.c host_sim/dmath.h $(LIB) $(wildcard include/versor/*.h)
	@mkdir -p $(@D)
	$(HOST_CC) -std=c99 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O2 $(CPPFLAGS) -Ihost_sim -o $@ $< $(LIB) -lm

.PHONY: bench-accuracy
bench-accuracy: $(BENCH_ACC)
	@start=$$(date +%s.%N); $(BENCH_ACC) $(BENCH_ACC_MD); status=$$?; \
	awk -v a=$$start -v b=$$(date +%s.%N) 'BEGIN { printf "bench-accuracy: %.1f s, table in $(BENCH_ACC_MD)\n", b - a }'; \
	exit $$status

# `make bench` (mk/bench.mk) is "cycle and accuracy benchmarks": add this one.
bench: bench-accuracy
