# The README's ten-line example must compile with the library's strict flags
# and do what its last comment says (roll grows from 0.1 to 1.1 rad).

README_EX := $(BUILD)/readme/example.c

$(README_EX): README.md mk/readme.mk
	@mkdir -p $(@D)
	@awk '/^## Ten lines/ { sec = 1 } sec && /^```c/ { inb = 1; next } inb && /^```/ { exit } \
	  inb && /^#include/ { print; next } inb { body = body "    " $$0 "\n" } \
	  END { print "#include <math.h>\n#include <stdio.h>\nint main(void);\nint main(void)\n{"; printf "%s", body; \
	        print "    printf(\"readme example: roll %.6f pitch %.6f yaw %.6f\\n\", (double)e.roll, (double)e.pitch, (double)e.yaw);"; \
	        print "    (void)g_b;"; \
	        print "    int ok = fabsf(e.roll - 1.1f) < 1e-4f;"; \
	        print "    printf(\"%d passed, %d failed\\n\", ok, !ok);"; print "    return !ok;\n}" }' README.md > $@

.PHONY: test-readme
test-readme: $(README_EX) $(LIB)
	$(HOST_CC) -std=c99 $(WARN) -Wno-double-promotion $(CPPFLAGS) -o $(BUILD)/readme/example $< $(LIB) -lm
	$(BUILD)/readme/example

TEST_TARGETS += test-readme
