# Two commands for a fresh machine: `make demo` and `make test`.
# Both first run the same idempotent set-up: system packages, a venv, the package with all extras.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.artiplan-setup
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PYTEST_WORKERS ?= 2
EGL_PACKAGES := libegl1 libgl1-mesa-dri
BUILD_PACKAGES := cmake g++

.PHONY: setup demo test lint typecheck unit docs fuzz

$(STAMP): pyproject.toml Makefile
	@# gringo for the ASP checks; cmake and g++ build the ROS 2 interfaces; libegl1 and libgl1-mesa-dri for MuJoCo's headless (EGL) rendering.
	@{ command -v gringo && dpkg -s $(EGL_PACKAGES) $(BUILD_PACKAGES); } >/dev/null 2>&1 || \
	  { $(SUDO) apt-get update -qq && $(SUDO) apt-get install -y -qq gringo $(EGL_PACKAGES) $(BUILD_PACKAGES); }
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[all]'
	@touch $(STAMP)

# The ROS 2 interface package (ros/artiplan_interfaces) built from the PyPI wheels with plain
# CMake into the venv's prefix (about a minute); again only when its files change.
ROS_IFACES := $(shell find ros/artiplan_interfaces -type f) ros/build_interfaces.sh
ROS_STAMP  := $(VENV)/.artiplan-interfaces

$(ROS_STAMP): $(ROS_IFACES) | $(STAMP)
	@echo "building the ROS 2 interfaces (artiplan_interfaces)"
	@sh ros/build_interfaces.sh $(VENV)
	@touch $(ROS_STAMP)

# Bytecode for every module, also where PYTHONDONTWRITEBYTECODE is set: otherwise each
# `artiplan` process compiles ~75 modules again (0.05-0.1 s CPU of a small task's 0.2 s).
setup: $(STAMP) $(ROS_STAMP)
	@$(BIN)/python -m compileall -q src/artiplan

demo: setup
	$(BIN)/artiplan demo

lint: setup
	$(BIN)/ruff check src tests

typecheck: setup
	$(BIN)/mypy src/artiplan

unit: setup
	$(BIN)/pytest -n $(PYTEST_WORKERS) tests

# The site (docs/, mkdocs.yml) into site/; --strict: a broken link, a missing page or an
# API reference that does not resolve fails the build.
docs: setup
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

test: lint typecheck docs unit

# The long fuzz run (docs/how-to/fuzz.md); the short one (200 cases) is part of `make test`.
FUZZ_CASES  ?= 5000
FUZZ_SEED   ?= 1
FUZZ_BUDGET ?= 10800
TERIYAKI    := ../shared/external/teriyaki

fuzz: setup
	$(BIN)/artiplan fuzz --cases $(FUZZ_CASES) --seed $(FUZZ_SEED) --budget $(FUZZ_BUDGET) \
	    --jobs $(PYTEST_WORKERS) --timeout 20 --memory 2000 --corpus tests/fixtures/pddl \
	    $(if $(wildcard $(TERIYAKI)/domains),--teriyaki $(TERIYAKI)) -o fuzz-report
