# make test / make demo do all set-up on a fresh Debian 12 machine (as root),
# and are quick no-ops for the set-up part once it has been done.
#
#   1. Debian packages (only those missing; `apt-get update` only if needed):
#        libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri   -> headless EGL + llvmpipe
#        libgomp1                                      -> OpenMP for Numba's parallel loops
#        libglx-mesa0 xvfb xauth                       -> the viewer's window (GLX), and a virtual X
#                                                         display (xvfb-run) for its test
#        python3 python3-venv                          -> only to create .venv
#   2. .venv (python3 -m venv) if missing; `pip install -r requirements.txt` and the project itself
#      (editable, so `.venv/bin/python my_scene.py` imports pipeline from any folder) whenever
#      requirements.txt or pyproject.toml is newer than .venv/.requirements.stamp.
#   3. run the tests / the demo comparison.

SHELL := /bin/bash
.DEFAULT_GOAL := test

PYTHON ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
STAMP := $(VENV)/.requirements.stamp
PYTEST_ARGS ?=

# The minimal set for moderngl's headless EGL backend (glcontext dlopens
# libEGL.so.1 and libGL.so.1, found via ctypes.util.find_library):
#   libegl1         libEGL.so.1 (glvnd dispatcher)
#   libegl-mesa0    Mesa's EGL vendor library (does NOT pull in the drivers)
#   libgl1          libGL.so.1 (glvnd), which glcontext loads GL entry points from
#   libgl1-mesa-dri swrast_dri.so, i.e. llvmpipe
#   libgomp1        OpenMP, Numba's threading layer for the parallel raster loop
#   libglx-mesa0    Mesa's GLX vendor library: the viewer's glfw window (python -m pipeline view)
#   xvfb xauth      xvfb-run: the virtual X display the viewer's test draws its window on
APT_PACKAGES := libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libgomp1 libglx-mesa0 xvfb xauth

# Compiled Numba kernels go here (`make clean` removes it).
export NUMBA_CACHE_DIR ?= $(CURDIR)/.cache/numba

SUDO := $(shell [ "$$(id -u)" = 0 ] || command -v sudo)

.PHONY: test demo clean setup system-deps

test: setup
	$(VPY) -m pytest -q $(PYTEST_ARGS)

demo: setup
	$(VPY) -m pipeline compare tests/scenes/demo.py --out demo_output

setup: system-deps $(STAMP)

system-deps:
	@if ! command -v dpkg-query >/dev/null 2>&1; then \
	  echo "make: no dpkg here; install Mesa EGL/GL ($(APT_PACKAGES) on Debian) yourself" >&2; \
	  exit 0; \
	fi; \
	missing=""; \
	for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' "$$p" 2>/dev/null | grep -q 'install ok installed' \
	    || missing="$$missing $$p"; \
	done; \
	if [ ! -x $(VPY) ]; then \
	  if ! command -v $(PYTHON) >/dev/null 2>&1; then \
	    missing="$$missing python3 python3-venv"; \
	  elif ! $(PYTHON) -c 'import ensurepip, venv' >/dev/null 2>&1; then \
	    missing="$$missing python3-venv"; \
	  fi; \
	fi; \
	if [ -n "$$missing" ]; then \
	  echo "make: installing Debian packages:$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
	    --no-install-recommends $$missing; \
	fi

$(VPY): | system-deps
	$(PYTHON) -m venv $(VENV)

$(STAMP): requirements.txt pyproject.toml | $(VPY)
	$(VPY) -m pip install -q -r requirements.txt
	$(VPY) -m pip install -q --no-deps --no-build-isolation -e .
	touch $@

clean:
	rm -rf demo_output compare_output .cache
