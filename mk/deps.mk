# Project-local Python environment and the LCM installation it carries.
#
#   make deps     create .venv (python3 -m venv) and install tools/requirements.txt
#
# Other fragments depend on $(VENV)/.stamp: it exists once the venv holds every
# pinned package, and is rebuilt when tools/requirements.txt changes.
#
# The lcm wheel (1.5.3) installs a whole LCM prefix inside site-packages
# (bin/lcm-gen, bin/lcm-logger, include/lcm/*.h, lib/liblcm.a, share/java/lcm.jar).
# The stamp rule points the symlink $(VENV)/lcm-prefix at it, so the paths
# below do not depend on the Python version. Exported variables:
#
#   LCM_PREFIX     the LCM prefix inside the venv ($(VENV)/lcm-prefix)
#   LCM_CFLAGS     compiler flags for <lcm/lcm.h>
#   LCM_LIBS       link flags: static liblcm.a + glib (pkg-config) + pthread
#   LCM_GEN        the lcm-gen binary
#   LCM_LOGGER     the lcm-logger binary
#   LCM_LOGPLAYER  the lcm-logplayer binary
#   LCM_JAR        lcm.jar (Java runtime + lcm-spy classes)
#
# Recipes that use them must list $(VENV)/.stamp as a prerequisite.

VENV_STAMP    := $(VENV)/.stamp
LCM_PREFIX    := $(VENV)/lcm-prefix
LCM_CFLAGS    := -I$(LCM_PREFIX)/include
# Deferred: pkg-config answers only once libglib2.0-dev is installed (by the stamp rule).
LCM_LIBS       = $(LCM_PREFIX)/lib/liblcm.a $(or $(shell pkg-config --libs glib-2.0 2>/dev/null),-lglib-2.0) -lpthread
LCM_GEN       := $(LCM_PREFIX)/bin/lcm-gen
LCM_LOGGER    := $(LCM_PREFIX)/bin/lcm-logger
LCM_LOGPLAYER := $(LCM_PREFIX)/bin/lcm-logplayer
LCM_JAR       := $(LCM_PREFIX)/share/java/lcm.jar

.PHONY: deps
deps: $(VENV_STAMP)

$(VENV_STAMP): tools/requirements.txt
	@python3 -c 'import venv, ensurepip' 2>/dev/null || { \
	  echo "deps: python3 has no venv/ensurepip module, installing python3-venv"; \
	  $(APT) python3-venv; }
	@$(APT) pkg-config libglib2.0-dev
	@if [ ! -x $(PY) ]; then echo "deps: creating the virtual environment $(VENV) ($$(python3 --version))"; \
	  python3 -m venv $(VENV); fi
	@echo "deps: installing tools/requirements.txt into $(VENV)"
	@$(PY) -m pip install --disable-pip-version-check -q -r tools/requirements.txt
	@site=$$($(PY) -c 'import lcm, os; print(os.path.dirname(os.path.dirname(lcm.__file__)))') && \
	  test -x "$$site/bin/lcm-gen" -a -f "$$site/lib/liblcm.a" -a -f "$$site/include/lcm/lcm.h" || \
	  { echo "deps: the lcm wheel lacks bin/lcm-gen, lib/liblcm.a or include/lcm/lcm.h under $$site" >&2; exit 1; } && \
	  ln -sfn "$$(realpath --relative-to=$(VENV) "$$site")" $(LCM_PREFIX) && \
	  echo "deps: LCM prefix $(LCM_PREFIX) -> $$site"
	@touch $@
