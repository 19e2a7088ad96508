# The CAN IMU frames' DBC (tools/can/versor_imu.dbc) checked against the C codec.
#
#   make test-dbc   encode samples with the library (tests/host/dbc_frames.c),
#                   decode the frames with cantools through the DBC and compare
#                   every signal (tools/can/dbc_check.py); then pipe the frames
#                   in plain candump format through `python -m cantools decode`.
#
# The unit tests of the codec, assembler and node (tests/test_crc.c,
# test_can.c, test_node.c) run in test-unit / test-target.

CAN_DBC   := tools/can/versor_imu.dbc
CAN_OUT   := $(BUILD)/can
DBC_GEN   := $(CAN_OUT)/dbc_frames

$(DBC_GEN): tests/host/dbc_frames.c $(LIB) $(wildcard include/versor/*.h)
	@mkdir -p $(@D)
	$(HOST_CC) -std=c99 $(WARN) -O2 $(CPPFLAGS) -o $@ $< $(LIB) -lm

.PHONY: test-dbc
test-dbc: $(DBC_GEN) $(VENV)/.stamp
	$(DBC_GEN) $(CAN_OUT)/frames.log $(CAN_OUT)/candump.txt $(CAN_OUT)/expected.jsonl
	$(PY) tools/can/dbc_check.py $(CAN_DBC) $(CAN_OUT)/frames.log $(CAN_OUT)/expected.jsonl
	@# What the README shows: candump output piped into cantools decode.
	cat $(CAN_OUT)/candump.txt | $(PY) -m cantools decode $(CAN_DBC) > $(CAN_OUT)/decoded.txt
	$(PY) tools/can/decoded_check.py $(CAN_OUT)/candump.txt $(CAN_OUT)/decoded.txt

TEST_TARGETS += test-dbc
