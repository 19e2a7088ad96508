# Soak (issue 7): N samples through the node logic in-process (no bus), with
# the coning scenario's analytic truth and host_sim's double reference of the
# same algorithm; see tests/host/soak.c for what it checks.
#
#   make soak [SOAK_N=1e8]   coning and constant rate, classic and CAN FD: 1e8
#                            samples each (27.8 h at 1 kHz: 23 u32 us wraps)
#   make test-soak           1e6 samples of each (in make test)

SOAK_N      ?= 1e8
SOAK_TEST_N ?= 1e6
SOAK_BIN    := $(BUILD)/host/soak
SOAK_SRCS   := tests/host/soak.c host_sim/scenario.c host_sim/rng.c host_sim/reference.c

$(SOAK_BIN): $(SOAK_SRCS) $(wildcard host_sim/*.h) $(LIB) $(wildcard include/versor/*.h) mk/soak.mk
	@mkdir -p $(@D)
	$(HOST_CC) -std=gnu11 -Wall -Wextra -Werror -O2 -g $(CPPFLAGS) -Ihost_sim -o $@ $(SOAK_SRCS) $(LIB) -lm

# Four runs, two at a time (2 cores): {coning, constant rate} x {classic, FD};
# each prints its summary line (also in build/soak/*.txt), all must pass.
define soak_run
	@mkdir -p $(BUILD)/soak; start=$$(date +%s); status=0; \
	 for sc in coning constant; do \
	   for e in classic fd; do $(SOAK_BIN) $(1) $$e $$sc > $(BUILD)/soak/$$e-$$sc.txt 2> $(BUILD)/soak/$$e-$$sc.log & done; \
	   for j in $$(jobs -p); do wait $$j || status=1; done; \
	   for e in classic fd; do cat $(BUILD)/soak/$$e-$$sc.txt; \
	     grep -q " ok$$" $(BUILD)/soak/$$e-$$sc.txt || { status=1; echo "soak $$e $$sc failed:"; tail -5 $(BUILD)/soak/$$e-$$sc.log; }; done; \
	 done; echo "soak: $(1) samples x 4 runs in $$(( $$(date +%s) - start )) s"; exit $$status
endef

.PHONY: soak test-soak
soak: $(SOAK_BIN)
	$(call soak_run,$(SOAK_N))
test-soak: $(SOAK_BIN)
	$(call soak_run,$(SOAK_TEST_N))

TEST_TARGETS += test-soak
