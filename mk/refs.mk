# Reference vectors from scipy (an implementation independent of versor),
# committed as tests/ref_scipy.h so that the same tests run on bare metal.
#   make refs       regenerate tests/ref_scipy.h
#   make test-refs  check that the committed header is what the script makes

REFS_GEN := tools/refs/gen_scipy_refs.py

.PHONY: refs test-refs
refs: $(VENV)/.stamp
	$(PY) $(REFS_GEN) > tests/ref_scipy.h
	@echo "refs: wrote tests/ref_scipy.h"

test-refs: $(VENV)/.stamp
	@mkdir -p $(BUILD)/refs
	$(PY) $(REFS_GEN) > $(BUILD)/refs/ref_scipy.h
	@if cmp -s $(BUILD)/refs/ref_scipy.h tests/ref_scipy.h; then \
	  echo "refs: tests/ref_scipy.h matches scipy's output: 1 passed, 0 failed"; \
	else echo "refs: tests/ref_scipy.h differs from a fresh generation (make refs): 0 passed, 1 failed"; \
	  diff $(BUILD)/refs/ref_scipy.h tests/ref_scipy.h | head -5; exit 1; fi

TEST_TARGETS += test-refs
