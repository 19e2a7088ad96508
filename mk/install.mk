# How other projects take versor in.
#  - make install PREFIX=... [DESTDIR=...]: headers, build/libversor.a and a
#    pkg-config file (versor.pc) for host use.
#  - CMakeLists.txt: the `versor` library target for firmware projects;
#    test-cmake builds it for Cortex-M4F with cmake/arm-none-eabi-m4f.cmake,
#    then builds cmake/example (add_subdirectory) and runs it under QEMU.
#  - test-install installs into a scratch prefix and builds a program with
#    `pkg-config --cflags --libs versor`.

PREFIX      ?= /usr/local
INCLUDEDIR  ?= $(PREFIX)/include
LIBDIR      ?= $(PREFIX)/lib
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
# One version, in CMakeLists.txt's project().
VERSOR_VERSION := $(shell awk '/^project.versor VERSION / { print $$3 }' CMakeLists.txt)

.PHONY: install test-install test-cmake cmake-deps
install: $(LIB)
	install -d $(DESTDIR)$(INCLUDEDIR)/versor $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 644 include/versor/*.h $(DESTDIR)$(INCLUDEDIR)/versor/
	install -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/libversor.a
	printf '%s\n' 'prefix=$(PREFIX)' 'includedir=$(INCLUDEDIR)' 'libdir=$(LIBDIR)' '' \
	  'Name: versor' 'Description: C99 single-precision attitude (quaternion) library' \
	  'Version: $(VERSOR_VERSION)' 'Cflags: -I$${includedir}' 'Libs: -L$${libdir} -lversor -lm' \
	  > $(DESTDIR)$(PKGCONFIGDIR)/versor.pc
	@echo "install: versor $(VERSOR_VERSION) in $(DESTDIR)$(PREFIX)"

# A scratch prefix; the program rotates a vector and checks the result.
TEST_PREFIX := $(abspath $(BUILD))/install-test
test-install:
	@$(APT) pkg-config
	@rm -rf $(TEST_PREFIX)
	@$(MAKE) --no-print-directory install PREFIX=$(TEST_PREFIX) > /dev/null
	@printf '%s\n' '#include <stdio.h>' '#include "versor/versor.h"' 'int main(void) {' \
	  '  vsr_vec3 v = vsr_quat_rotate(vsr_quat_from_axis_angle(vsr_vec3_make(0.0f, 0.0f, 1.0f), 1.5707964f), vsr_vec3_make(1.0f, 0.0f, 0.0f));' \
	  '  printf("rotated: %.6f %.6f %.6f\n", (double)v.x, (double)v.y, (double)v.z);' \
	  '  return fabsf(v.x) < 1e-6f && fabsf(v.y - 1.0f) < 1e-6f && fabsf(v.z) < 1e-6f ? 0 : 1; }' \
	  > $(TEST_PREFIX)/use.c
	$(HOST_CC) -std=c99 -Wall -Werror -o $(TEST_PREFIX)/use $(TEST_PREFIX)/use.c \
	  $$(PKG_CONFIG_PATH=$(TEST_PREFIX)/lib/pkgconfig pkg-config --cflags --libs versor)
	$(TEST_PREFIX)/use
	@echo "test-install: pkg-config versor $$(PKG_CONFIG_PATH=$(TEST_PREFIX)/lib/pkgconfig pkg-config --modversion versor) builds and runs"

CMAKE_M4F    := $(BUILD)/cmake-m4f
CMAKE_EX     := $(BUILD)/cmake-example
CMAKE_TC     := $(abspath cmake/arm-none-eabi-m4f.cmake)
cmake-deps:
	@$(APT) cmake gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm

test-cmake: | cmake-deps
	cmake -S . -B $(CMAKE_M4F) -DCMAKE_TOOLCHAIN_FILE=$(CMAKE_TC) -DCMAKE_BUILD_TYPE=Release \
	  -DVERSOR_STRICT_WARNINGS=ON > $(CMAKE_M4F).log
	cmake --build $(CMAKE_M4F) -j2 >> $(CMAKE_M4F).log
	@# every src/*.c is in the archive, compiled for the hard-float ABI
	@want=$$(ls src/*.c | wc -l); got=$$(arm-none-eabi-ar t $(CMAKE_M4F)/libversor.a | wc -l); \
	  [ "$$want" = "$$got" ] || { echo "test-cmake: $$got objects in libversor.a, want $$want"; exit 1; }
	@arm-none-eabi-readelf -A $(CMAKE_M4F)/libversor.a | grep -q 'Tag_ABI_VFP_args: VFP registers' || \
	  { echo "test-cmake: libversor.a is not hard-float"; exit 1; }
	@echo "test-cmake: $(CMAKE_M4F)/libversor.a: $$(ls src/*.c | wc -l) objects, Cortex-M4F hard-float"
	cmake -S cmake/example -B $(CMAKE_EX) -DCMAKE_TOOLCHAIN_FILE=$(CMAKE_TC) -DCMAKE_BUILD_TYPE=Release \
	  -DVERSOR_STRICT_WARNINGS=ON > $(CMAKE_EX).log
	cmake --build $(CMAKE_EX) -j2 >> $(CMAKE_EX).log
	timeout 60 $(QEMU_M4F) -kernel $(CMAKE_EX)/example.elf

TEST_TARGETS += test-cmake test-install
