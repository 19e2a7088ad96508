# Host simulation harness (host_sim/): the simulator and the node's host main,
# and their tests. Host code may use double and Linux headers.
#
#   make host        build/host/versor-sim, build/host/versor-node
#   make test-host   scenarios' truth, IMU error model, fault injector (no CAN needed)
#   make test-e2e    simulator -> vcan0 -> node, through host_sim/vcan-run

HOST_CFLAGS  := -std=gnu11 -Wall -Wextra -Werror -O2 -g $(CPPFLAGS) -Ihost_sim
HOST_BUILD   := $(BUILD)/host
HOST_HDRS    := $(wildcard host_sim/*.h)

# The harness's own modules (telemetry.c belongs to mk/lcm.mk).
SIM_CORE_SRCS := host_sim/rng.c host_sim/scenario.c host_sim/imu_model.c host_sim/faults.c
SIM_CORE_OBJS := $(patsubst host_sim/%.c,$(HOST_BUILD)/obj/%.o,$(SIM_CORE_SRCS))

$(HOST_BUILD)/obj/%.o: host_sim/%.c $(HOST_HDRS) $(wildcard include/versor/*.h)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) -c $< -o $@

# ---- host-only tests --------------------------------------------------------

TEST_HOST_BIN := $(HOST_BUILD)/test_host

$(TEST_HOST_BIN): host_sim/tests/test_host.c tests/vt.c tests/vt.h $(SIM_CORE_OBJS)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) -Itests -o $@ host_sim/tests/test_host.c tests/vt.c $(SIM_CORE_OBJS) -lm

.PHONY: host test-host test-e2e
test-host: $(TEST_HOST_BIN)
	$(TEST_HOST_BIN)

TEST_TARGETS += test-host
