# The main job: simulator -> vcan0 -> firmware node -> LCM, recorded, exported,
# plotted and summarised (host_sim/run-sim, inside host_sim/vcan-run).
#   make sim [LIVE=1] [SCENARIO=default|coning|tumble|constant|static|mixed|replay|FILE] [DURATION=30] [SIM_ARGS="--fd ..."]
#   make test-sim   a short --fast variant whose log is checked (tools/sim-summary --check)

SCENARIO ?= default
DURATION ?= 30
SIM_ARGS ?=
RECORD_BIN := $(BUILD)/host/versor-record
SIM_DEPS := host tools $(RECORD_BIN)

.PHONY: sim test-sim
sim: $(SIM_DEPS)
	host_sim/run-sim --scenario $(SCENARIO) --duration $(DURATION) $(if $(LIVE),--live) $(SIM_ARGS)

# Throttled so that the emulated VM keeps every LCM message even on a loaded
# machine; the full-rate checks are the end-to-end tests (test-e2e).
test-sim: $(SIM_DEPS)
	host_sim/run-sim --scenario mixed --duration 2 --fast --check --out $(BUILD)/sim-test
	host_sim/run-sim --scenario coning --duration 2 --fast --fd --check --max-error-deg 0.01 --out $(BUILD)/sim-test-fd -- --imu ideal

TEST_TARGETS += test-sim

# Re-records the committed test log, after node_health_t or another type
# changed: a real run-sim recording (default scenario, 0.6 s, with drop,
# corrupt, dup and reorder faults and a foreign burst of 6 frames, so that CRC, identifier,
# duplicate and incomplete rejects, gaps and lost samples show). test-tools
# records its own synthetic log (tools/tests/make-test-log.py) on every run.
# No --check: with samples lost, fewer than 99 % of them join truth.
TOOLS_TEST_LOG_RUN := $(BUILD)/tools-test-log-run
.PHONY: tools-test-log
tools-test-log: $(SIM_DEPS)
	host_sim/run-sim --scenario default --duration 0.6 --out $(TOOLS_TEST_LOG_RUN) \
	  -- --fault drop=0.01,corrupt=0.02,dup=0.02,reorder=0.01,burst=6
	cp $(TOOLS_TEST_LOG_RUN)/run.lcmlog $(TOOLS_TEST_LOG)

# The recorder make sim uses (lcm-logger with an unbounded subscription queue).
$(RECORD_BIN): host_sim/versor_record.c $(VENV)/.stamp
	@mkdir -p $(@D)
	$(HOST_CC) -std=gnu11 -Wall -Wextra -Werror -O2 $(LCM_CFLAGS) -o $@ $< $(LCM_LIBS)
