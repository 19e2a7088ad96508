# Mutation testing: how many small faults in src/*.c the host unit suite
# detects (tests/mutate.py). Not part of `make test` (10 to 20 minutes for all
# mutants on two cores); the unmutated suite must pass first.
#
#   make mutate                          every mutant of every src/*.c
#   make mutate MUTATE_FILES=src/node.c  some files only
#   make mutate MUTATE_MAX=300 MUTATE_SEED=7   a fixed-seed sample
#
# Writes build/mutate/report.md (the score per file and every survivor, those
# triaged in tests/mutate_equivalent.txt apart) and build/mutate/results.tsv
# (every mutant and its outcome). Open survivors are gaps to close or triage.

MUTATE_FILES ?=
MUTATE_MAX   ?=
MUTATE_SEED  ?= 1
MUTATE_JOBS  ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: mutate
mutate: $(BUILD)/tests/suites.def
	python3 tests/mutate.py --build $(BUILD) --cc "$(HOST_CC)" --lib-flags "$(LIB_FLAGS) $(OPT) $(CPPFLAGS)" \
	  --test-flags "$(TEST_CFLAGS) $(OPT)" --seed $(MUTATE_SEED) --jobs $(MUTATE_JOBS) \
	  $(if $(MUTATE_MAX),--max $(MUTATE_MAX)) $(MUTATE_FILES)
