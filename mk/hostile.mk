# Hostile traffic and memcheck (issue 7).
#
#   make test-hostile    versor-sim's valid stream + versor-hostile's flood on one
#                        vcan0 (host_sim/vcan-run), both encodings; the node's
#                        counters against what was injected, exactly,
#                        and the frame account of its last VERSOR_HEALTH on LCM
#                        (host_sim/tests/hostile_check.py; table in build/hostile/summary.md)
#   make test-valgrind   valgrind memcheck: the node logic in-process (the soak,
#                        2e4 samples, both encodings) and versor-node on vcan0
#                        under a short stream with hostile traffic

HOSTILE_BIN := $(HOST_BUILD)/versor-hostile
HOSTILE_DIR := $(BUILD)/hostile

$(HOSTILE_BIN): host_sim/tests/hostile.c $(CANIO_OBJ) $(HOST_BUILD)/obj/rng.o $(LIB) $(HOST_HDRS) $(wildcard include/versor/*.h)
	$(HOST_CC) $(HOST_CFLAGS) -o $@ host_sim/tests/hostile.c $(CANIO_OBJ) $(HOST_BUILD)/obj/rng.o $(LIB) -lm

.PHONY: test-hostile test-valgrind
test-hostile: $(SIM_BIN) $(NODE_BIN) $(HOSTILE_BIN) $$(RECORD_BIN) tools $$(VENV_STAMP)
	host_sim/vcan-run -- host_sim/tests/hostile.sh $(HOSTILE_DIR)
	$(PY) host_sim/tests/hostile_check.py $(HOSTILE_DIR)

VALGRIND     := valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --track-origins=yes -q
VALGRIND_DIR := $(BUILD)/valgrind

test-valgrind: $$(SOAK_BIN) $(SIM_BIN) $(NODE_BIN) $(HOSTILE_BIN)
	@$(APT) valgrind
	@mkdir -p $(VALGRIND_DIR)
	$(VALGRIND) $(SOAK_BIN) 2e4 classic coning > $(VALGRIND_DIR)/soak-classic.txt && cat $(VALGRIND_DIR)/soak-classic.txt
	$(VALGRIND) $(SOAK_BIN) 2e4 fd constant > $(VALGRIND_DIR)/soak-fd.txt && cat $(VALGRIND_DIR)/soak-fd.txt
	host_sim/vcan-run -- host_sim/tests/valgrind_node.sh $(VALGRIND_DIR)

TEST_TARGETS += test-hostile test-valgrind
