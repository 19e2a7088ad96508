# host_sim/vcan-run: run a command where vcan0/vcan1 exist (natively in a
# network namespace, or in a QEMU TCG VM with a Debian kernel). `make vm`
# prepares build/vm (kept by `make clean`); vcan-run also does it on first use.

VM_DIR   := $(BUILD)/vm
VCAN_RUN := host_sim/vcan-run

.PHONY: vm test-vcan
vm: $(VM_DIR)/initramfs.cpio

$(VM_DIR)/initramfs.cpio: host_sim/vm/build.sh host_sim/vm/init
	host_sim/vm/build.sh $(VM_DIR)

# can-utils (cansend, candump, cangen) runs inside the sandbox from the host.
test-vcan: vm
	@$(APT) can-utils qemu-system-x86 busybox-static python3
	tests/vm/test_vcan.sh

TEST_TARGETS += test-vcan
