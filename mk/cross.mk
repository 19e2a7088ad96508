# Cross builds of the library: every src/*.c with the library's strict flags
# at -Os for five microcontroller targets, linked into the image a firmware
# calling every public function would hold (against the target's libm, libc
# and libgcc), then a size / stack / symbol report (tools/firmware/
# cross-report.sh, cross-image.py) printed and written to build/cross/report.md.
# Fails when the objects or the linked image hold double-precision or
# long-double code, the heap, stdio, assert or errno state, or when the stack
# of a public function cannot be bounded; the report is written either way and
# the failures are printed one a line, with the way each symbol got in.

CROSS         := $(BUILD)/cross
CROSS_TARGETS := m0plus m4f m7 m33 rv32imf
CROSS_PKGS    := gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi \
                 gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf gawk
CROSS_REPORT  := tools/firmware/cross-report.sh

CROSS_CC_m0plus  := arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb
CROSS_CC_m4f     := arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CROSS_CC_m7      := arm-none-eabi-gcc -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
CROSS_CC_m33     := arm-none-eabi-gcc -mcpu=cortex-m33 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
CROSS_CC_rv32imf := riscv64-unknown-elf-gcc --specs=picolibc.specs -march=rv32imf_zicsr -mabi=ilp32f
CROSS_BIN_m0plus  := arm-none-eabi-
CROSS_BIN_m4f     := arm-none-eabi-
CROSS_BIN_m7      := arm-none-eabi-
CROSS_BIN_m33     := arm-none-eabi-
CROSS_BIN_rv32imf := riscv64-unknown-elf-
# The link picks the multilib: for RV32 gcc knows it as plain rv32imf.
CROSS_LD_m0plus  := $(CROSS_CC_m0plus)
CROSS_LD_m4f     := $(CROSS_CC_m4f)
CROSS_LD_m7      := $(CROSS_CC_m7)
CROSS_LD_m33     := $(CROSS_CC_m33)
# picolibc.ld's default flash region is 64 KB: the images are measured, not
# fitted to a part, so it is made 1 MB (the canary image with stdio, and the
# library's own image at 52 KB, came near or past 64 KB).
CROSS_LD_rv32imf := riscv64-unknown-elf-gcc --specs=picolibc.specs -march=rv32imf -mabi=ilp32f -Wl,--defsym=__flash_size=0x100000

CROSS_FLAGS   := $(LIB_FLAGS) -Os -fstack-usage
# No start files, no entry (-e 0): the roots are the EXTERN()s of roots.ld,
# every public function, and --gc-sections drops what none of them reaches.
# An unresolved symbol is a warning, so that the scan can name it and say
# what wanted it.
CROSS_LDFLAGS := -nostartfiles -Wl,--gc-sections -Wl,-e,0 -Wl,--cref -Wl,--warn-unresolved-symbols

# One object directory per target; the .su/.ci files land next to the objects.
define CROSS_RULES
CROSS_OBJS_$(1) := $$(patsubst src/%.c,$(CROSS)/$(1)/%.o,$$(LIB_SRCS))
$(CROSS)/$(1)/%.o: src/%.c $(LIB_HDRS) | cross-deps
	@mkdir -p $$(@D)
	$$(CROSS_CC_$(1)) $$(CROSS_FLAGS) $$(CPPFLAGS) -c $$< -o $$@
$(CROSS)/$(1)/image.elf: $$(CROSS_OBJS_$(1)) $(CROSS_REPORT)
	@$(CROSS_REPORT) roots $$(CROSS_BIN_$(1)) '^vsr_' $$(CROSS_OBJS_$(1)) > $(CROSS)/$(1)/roots.ld
	$$(CROSS_LD_$(1)) $(CROSS_LDFLAGS) -Wl,-Map=$(CROSS)/$(1)/image.map -o $$@ \
	  $$(CROSS_OBJS_$(1)) $(CROSS)/$(1)/roots.ld -lm 2> $(CROSS)/$(1)/link.log || { cat $(CROSS)/$(1)/link.log >&2; exit 1; }
# The TSV is kept when the scan fails: `cross` writes the report, then fails.
$(CROSS)/$(1)/report.tsv: $(CROSS)/$(1)/image.elf $(CROSS_REPORT) tools/firmware/cross-image.py
	@printf 'meta\t$(1)\t%s\n' "$$(CROSS_CC_$(1))" > $$@.tmp
	@$(CROSS_REPORT) scan $(1) $$(CROSS_BIN_$(1)) $$< $$(CROSS_OBJS_$(1)) >> $$@.tmp || true
	@mv $$@.tmp $$@
endef
$(foreach t,$(CROSS_TARGETS),$(eval $(call CROSS_RULES,$(t))))

.PHONY: cross cross-deps test-cross
cross-deps:
	@$(APT) $(CROSS_PKGS)

cross: $(foreach t,$(CROSS_TARGETS),$(CROSS)/$(t)/report.tsv)
	@$(CROSS_REPORT) table $^ > $(CROSS)/report.md
	@cat $(CROSS)/report.md
	@echo "cross: wrote $(CROSS)/report.md"
	@$(CROSS_REPORT) explain $^ > $(CROSS)/failures.txt
	@if [ -s $(CROSS)/failures.txt ]; then cat $(CROSS)/failures.txt >&2; \
	  echo "cross: FAILED on $$(cut -d' ' -f2 $(CROSS)/failures.txt | tr -d : | sort -u | tr '\n' ' ')($$(wc -l < $(CROSS)/failures.txt) lines above, in $(CROSS)/failures.txt and the report)" >&2; exit 1; fi

# The checks are part of `make cross` (it fails on a forbidden symbol or an
# unbounded stack); test-cross also proves both scans can fail, with the
# double helpers of the soft-float M0+, the single-precision M4F and RV32IMF:
# tools/firmware/forbidden.c must be refused by the object-level scan for each
# reason, and tools/firmware/forbidden-link.c, linked as the library is, by
# the image check with a line naming each call below: what the linker pulls in
# for them only the linked image shows (fmaf and the uint64 -> float helper
# reference nothing forbidden themselves).
CROSS_CANARY := m0plus m4f rv32imf
CROSS_LINK_NAMES_m0plus  := sinl strdup __assert_func fmaf __aeabi_ul2f
CROSS_LINK_NAMES_m4f     := sinl strdup __assert_func
CROSS_LINK_NAMES_rv32imf := sinl strdup __assert_func __floatundisf
CROSS_IMAGE := tools/firmware/cross-image.py

.PHONY: test-cross-canary
test-cross: test-cross-canary cross
test-cross-canary: | cross-deps
	@mkdir -p $(CROSS)/canary
	@for t in $(CROSS_CANARY); do \
	  d=$(CROSS)/canary/$$t; mkdir -p $$d; \
	  case $$t in m0plus) cc="$(CROSS_CC_m0plus)"; ld="$(CROSS_LD_m0plus)"; b=$(CROSS_BIN_m0plus); names="$(CROSS_LINK_NAMES_m0plus)";; \
	    m4f) cc="$(CROSS_CC_m4f)"; ld="$(CROSS_LD_m4f)"; b=$(CROSS_BIN_m4f); names="$(CROSS_LINK_NAMES_m4f)";; \
	    rv32imf) cc="$(CROSS_CC_rv32imf)"; ld="$(CROSS_LD_rv32imf)"; b=$(CROSS_BIN_rv32imf); names="$(CROSS_LINK_NAMES_rv32imf)";; esac; \
	  $$cc -std=c99 -Os -fstack-usage -c tools/firmware/forbidden.c -o $$d/forbidden.o || exit 1; \
	  if python3 $(CROSS_IMAGE) objects $$t $$b $$d/forbidden.o > $$d/forbidden.tsv; then \
	    echo "test-cross: $$t: the object scan passed tools/firmware/forbidden.c"; exit 1; fi; \
	  for why in 'double-precision helper' 'double libm function' 'heap' 'stdio'; do \
	    grep -q "	$$why	" $$d/forbidden.tsv || { echo "test-cross: $$t: no '$$why' found in forbidden.c"; exit 1; }; done; \
	  echo "test-cross: $$t: forbidden.c refused: $$(gawk -F'\t' '{ printf "%s%s", n++ ? ", " : "", $$3 }' $$d/forbidden.tsv)"; \
	  $$cc -std=c99 -Os -fstack-usage -c tools/firmware/forbidden-link.c -o $$d/link.o || exit 1; \
	  $(CROSS_REPORT) roots $$b '^canary_' $$d/link.o > $$d/roots.ld; \
	  $$ld $(CROSS_LDFLAGS) -Wl,-Map=$$d/image.map -o $$d/image.elf $$d/link.o $$d/roots.ld -lm 2> $$d/link.log || \
	    { cat $$d/link.log; exit 1; }; \
	  if python3 $(CROSS_IMAGE) image $$t $$b $$d/image.elf '^canary_' $$d/link.o > $$d/image.tsv; then \
	    echo "test-cross: $$t: the image check passed tools/firmware/forbidden-link.c"; exit 1; fi; \
	  for n in $$names; do \
	    line=$$(gawk -F'\t' -v n="$$n" '$$1 != "bad" { next } $$3 == n { print $$3 " (" $$4 ")"; exit } \
	      { k = split($$5, way, "; "); for (i = 1; i <= k; i++) if (index(way[i], "link.o > " n " [")) { print $$3 " (" $$4 "): " way[i]; exit } }' $$d/image.tsv); \
	    [ -n "$$line" ] || { echo "test-cross: $$t: the image check names no symbol pulled in by $$n (forbidden-link.c)"; exit 1; }; \
	    echo "test-cross: $$t: forbidden-link.c: $$n refused: $$line" | cut -c1-240; done; \
	  for why in 'canary_vla	stack pointer set from' 'canary_vla	.su: dynamic frame' 'indirect call' 'recursion: canary_' 'canary_self	recursion: canary_self > canary_self'; do \
	    grep -q "^fail	.*$$why" $$d/image.tsv || { echo "test-cross: $$t: the stack check did not fail on '$$why' (forbidden-link.c)"; exit 1; }; done; \
	  echo "test-cross: $$t: forbidden-link.c: stack refused: canary_vla's dynamic frame, canary_recurse's and canary_self's recursion, stdio's indirect calls"; \
	done

TEST_TARGETS += test-cross
