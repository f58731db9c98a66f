# FM-Planner: the two commands of the README, and the steps they are made of.
#   make demo   run the main job (the full mission in the embedded simulator;
#               AUTOPILOT=px4: on a real PX4 SITL)
#   make test   run every test
# Both install what is missing first (idempotent): ./.venv from requirements.txt,
# then `colcon build` into ./install.

SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
ROOT := $(CURDIR)
ENV := source $(ROOT)/scripts/env.sh
PYTEST_ARGS ?=

.PHONY: all setup testdeps llama build test test-unit demo benchmark clean

all: build

setup:
	@scripts/setup_env.sh

# pytest, ray, ... (requirements-test.txt): only `make test` waits for them.
testdeps: setup
	@scripts/setup_env.sh --test

# llama-cpp-python (compiled once, then cached): only the tests and benchmarks that serve
# the model over HTTP need it, so the demo never waits for it.
llama: setup
	@scripts/build_llama_cpp.sh

build: setup
	@scripts/build.sh

test: build testdeps llama
	@$(ENV) && python -m pytest $(PYTEST_ARGS)

test-unit: build testdeps
	@$(ENV) && python -m pytest -m "not node and not e2e" $(PYTEST_ARGS)

# AUTOPILOT=px4: the same mission on a real PX4 SITL, found through FMP_PX4_SITL (a folder
# with run-sih.sh; the PX4 build is the user's, beside the project: no default path)
AUTOPILOT ?= sim
demo: build
	@$(ENV) && if [ "$(AUTOPILOT)" = px4 ]; then \
	  if [ -z "$${FMP_PX4_SITL:-}" ]; then \
	    echo "make demo AUTOPILOT=px4: set FMP_PX4_SITL to your PX4 SITL folder (with run-sih.sh)" >&2; \
	    exit 2; fi; \
	  scripts/demo.sh --autopilot px4-sitl $(DEMO_ARGS); \
	else scripts/demo.sh $(DEMO_ARGS); fi

benchmark: build
	@$(ENV) && python -m fm_planner_core.benchmark $(BENCH_ARGS)

clean:
	rm -rf build install log
