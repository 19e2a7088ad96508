# LCM types, generated code, the host telemetry module and the monitoring
# tools (tools/README.md). Exported for other fragments:
#
#   LCM_TYPES         tools/lcmtypes/*.lcm (package versor, one type a file)
#   LCMGEN_C_SRCS     generated C sources  build/lcmgen/c/versor_<type>.c
#   LCMGEN_C_HDRS     generated C headers  build/lcmgen/c/versor_<type>.h
#   LCMGEN_C_INC      include dir of those headers (build/lcmgen/c)
#   LCMGEN_PY         Python path holding the generated package `versor`
#   LCMGEN_PY_STAMP   file target: the generated Python package is up to date
#   TELEMETRY_CFLAGS  flags to compile against host_sim/telemetry.h and the types
#   TELEMETRY_OBJS    objects to link: build/host/telemetry.o + generated types
#   TELEMETRY_LIBS    link flags after TELEMETRY_OBJS (= $(LCM_LIBS))
#
#   make lcmgen       generate C and Python code for the types
#   make telemetry    build $(TELEMETRY_OBJS)
#   make tools        everything the tools need (venv, Python types, lcm-spy jar)
#   make test-tools   live LCM round trip + exporters on a recorded log

LCM_TYPES       := $(sort $(wildcard tools/lcmtypes/*.lcm))
LCM_TYPE_NAMES  := $(patsubst tools/lcmtypes/%.lcm,%,$(LCM_TYPES))
LCMGEN_DIR      := $(BUILD)/lcmgen
LCMGEN_C_INC    := $(LCMGEN_DIR)/c
LCMGEN_C_SRCS   := $(patsubst %,$(LCMGEN_C_INC)/versor_%.c,$(LCM_TYPE_NAMES))
LCMGEN_C_HDRS   := $(LCMGEN_C_SRCS:.c=.h)
LCMGEN_PY       := $(LCMGEN_DIR)/python
LCMGEN_PY_STAMP := $(LCMGEN_PY)/versor/.stamp
LCMGEN_JAR      := $(LCMGEN_DIR)/versor_types.jar

HOST_OBJ        := $(BUILD)/host
LCMGEN_C_OBJS   := $(patsubst $(LCMGEN_C_INC)/%.c,$(HOST_OBJ)/lcmgen/%.o,$(LCMGEN_C_SRCS))
TELEMETRY_CFLAGS := -Ihost_sim -isystem $(LCMGEN_C_INC) -isystem $(LCM_PREFIX)/include
TELEMETRY_OBJS  := $(HOST_OBJ)/telemetry.o $(LCMGEN_C_OBJS)
TELEMETRY_LIBS   = $(LCM_LIBS)
# Host code: C99 + POSIX, the house warnings (double is fine on the host).
TEL_CFLAGS      := -std=c99 -D_POSIX_C_SOURCE=200809L $(WARN) $(OPT) -g

.PHONY: lcmgen telemetry tools test-tools lcm-spy-jar

lcmgen: $(LCMGEN_C_SRCS) $(LCMGEN_PY_STAMP)

# One lcm-gen run writes every C file (grouped target).
$(LCMGEN_C_SRCS) $(LCMGEN_C_HDRS) &: $(LCM_TYPES) $(VENV_STAMP)
	@mkdir -p $(LCMGEN_C_INC)
	@echo "lcm-gen: C types -> $(LCMGEN_C_INC)"
	@$(LCM_GEN) -c --use-quotes-for-includes --c-cpath $(LCMGEN_C_INC) --c-hpath $(LCMGEN_C_INC) $(LCM_TYPES)
	@touch $(LCMGEN_C_SRCS) $(LCMGEN_C_HDRS)

$(LCMGEN_PY_STAMP): $(LCM_TYPES) $(VENV_STAMP)
	@rm -rf $(LCMGEN_PY)/versor && mkdir -p $(LCMGEN_PY)
	@echo "lcm-gen: Python types -> $(LCMGEN_PY)/versor"
	@$(LCM_GEN) -p --ppath $(LCMGEN_PY) $(LCM_TYPES)
	@touch $@

# Generated code is LCM's: compiled without the house warnings.
$(HOST_OBJ)/lcmgen/%.o: $(LCMGEN_C_INC)/%.c $(LCMGEN_C_HDRS)
	@mkdir -p $(@D)
	$(HOST_CC) -std=gnu99 -O2 -g -fPIC -isystem $(LCM_PREFIX)/include -I$(LCMGEN_C_INC) -c $< -o $@

$(HOST_OBJ)/telemetry.o: host_sim/telemetry.c host_sim/telemetry.h $(LCMGEN_C_HDRS)
	@mkdir -p $(@D)
	$(HOST_CC) $(TEL_CFLAGS) $(TELEMETRY_CFLAGS) -c $< -o $@

telemetry: $(TELEMETRY_OBJS)

$(LCMGEN_JAR): $(LCM_TYPES) $(VENV_STAMP) tools/lcm-spy
	@$(APT) openjdk-17-jdk-headless
	@$(PY) tools/lcm-spy --build-jar

lcm-spy-jar: $(LCMGEN_JAR)

tools: $(VENV_STAMP) $(LCMGEN_PY_STAMP) $(LCMGEN_JAR)

# ---- tests ---------------------------------------------------------------

TOOLS_TEST      := $(BUILD)/tools-test
TEL_PUBLISH     := $(TOOLS_TEST)/tel_publish
TOOLS_TEST_LOG  := tests/data/tools-test.lcmlog

$(TEL_PUBLISH): tools/tests/tel_publish.c $(TELEMETRY_OBJS) host_sim/telemetry.h
	@mkdir -p $(@D)
	$(HOST_CC) $(TEL_CFLAGS) $(TELEMETRY_CFLAGS) -o $@ $< $(TELEMETRY_OBJS) $(TELEMETRY_LIBS) -lm

# All LCM traffic of the tests stays inside a private network namespace
# (tools/tests/netns.sh) with a multicast route on its loopback.
# Xvfb + xwininfo let the test open lcm-spy's window for real.
test-tools: $(VENV_STAMP) $(LCMGEN_PY_STAMP) $(LCMGEN_JAR) $(TEL_PUBLISH)
	@$(APT) iproute2 xvfb x11-utils
	@$(PY) tools/tests/test_tools.py --tel-publish $(TEL_PUBLISH) \
	  --lcm-logger $(LCM_LOGGER) --lcm-logplayer $(LCM_LOGPLAYER) --log $(TOOLS_TEST_LOG) --workdir $(TOOLS_TEST)

# tools-test-log (re-records $(TOOLS_TEST_LOG)): mk/sim.mk, with the run-sim rules.

TEST_TARGETS += test-tools
