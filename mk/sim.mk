# The main job: simulator -> vcan0 -> firmware node -> LCM, recorded, exported,
# plotted and summarised (host_sim/run-sim, inside host_sim/vcan-run).
#   make sim [SCENARIO=mixed] [DURATION=30] [SIM_ARGS="--fd ..."]
#   make test-sim   a short --fast variant whose log is checked (tools/sim-summary --check)

SCENARIO ?= mixed
DURATION ?= 30
SIM_ARGS ?=
SIM_DEPS := host tools

.PHONY: sim test-sim
sim: $(SIM_DEPS)
	host_sim/run-sim --scenario $(SCENARIO) --duration $(DURATION) $(SIM_ARGS)

# Throttled so that the emulated VM keeps every LCM message even on a loaded
# machine; the full-rate checks are the end-to-end tests (test-e2e).
test-sim: $(SIM_DEPS)
	host_sim/run-sim --scenario mixed --duration 2 --fast --check --out $(BUILD)/sim-test -- --max-rate 200
	host_sim/run-sim --scenario coning --duration 2 --fast --fd --check --max-error-deg 0.01 --out $(BUILD)/sim-test-fd -- --imu ideal --max-rate 200

TEST_TARGETS += test-sim
