# Host simulation harness (host_sim/): the simulator and the node's host main,
# and their tests. Host code may use double and Linux headers.
#
#   make host        build/host/versor-sim, build/host/versor-node
#   make test-host   scenarios' truth, IMU error model, fault injector, CAN frame conversion (no CAN needed)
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

# ---- the binaries -------------------------------------------------------------

SIM_BIN   := $(HOST_BUILD)/versor-sim
NODE_BIN  := $(HOST_BUILD)/versor-node
CANIO_OBJ := $(HOST_BUILD)/obj/canio.o
REF_OBJ   := $(HOST_BUILD)/obj/reference.o

# The telemetry module and generated LCM types come from mk/lcm.mk, which is
# read after this file: its variables are expanded late ($$, the Makefile's
# .SECONDEXPANSION).
$(HOST_BUILD)/obj/versor_sim.o $(HOST_BUILD)/obj/versor_node.o: HOST_CFLAGS += $(TELEMETRY_CFLAGS)
$(HOST_BUILD)/obj/versor_sim.o $(HOST_BUILD)/obj/versor_node.o: $$(LCMGEN_C_HDRS)

$(SIM_BIN): $(HOST_BUILD)/obj/versor_sim.o $(SIM_CORE_OBJS) $(CANIO_OBJ) $(REF_OBJ) $$(TELEMETRY_OBJS) $(LIB)
	$(HOST_CC) -o $@ $^ $(TELEMETRY_LIBS) -lm

$(NODE_BIN): $(HOST_BUILD)/obj/versor_node.o $(CANIO_OBJ) $$(TELEMETRY_OBJS) $(LIB)
	$(HOST_CC) -o $@ $^ $(TELEMETRY_LIBS) -lm

host: $(SIM_BIN) $(NODE_BIN)

# ---- host-only tests --------------------------------------------------------

TEST_HOST_BIN := $(HOST_BUILD)/test_host

$(TEST_HOST_BIN): host_sim/tests/test_host.c tests/vt.c tests/vt.h $(SIM_CORE_OBJS) $(REF_OBJ) $(CANIO_OBJ) $(LIB)
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) -Itests -o $@ host_sim/tests/test_host.c tests/vt.c $(SIM_CORE_OBJS) $(REF_OBJ) $(CANIO_OBJ) $(LIB) -lm

.PHONY: host test-host test-e2e
test-host: $(TEST_HOST_BIN)
	$(TEST_HOST_BIN)

# ---- end to end, over a real vcan0 (host_sim/vcan-run: natively or in a VM) ----

E2E_DIR := $(BUILD)/e2e
test-e2e: $(SIM_BIN) $(NODE_BIN) $$(RECORD_BIN) tools $$(VENV_STAMP)
	host_sim/vcan-run -- host_sim/tests/e2e.sh $(E2E_DIR)
	$(PY) host_sim/tests/e2e_check.py $(E2E_DIR)

TEST_TARGETS += test-host test-e2e
