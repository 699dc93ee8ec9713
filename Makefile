# Contract: `make setup` builds everything from nothing (venv, pinned deps, colcon workspace);
# `source env.sh` then gives a shell with the venv, the overlay and loopback-only middleware.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
PKGS := parafoil_common parafoil_guidance parafoil_control parafoil_sim parafoil_foxglove parafoil_bringup
PKG_META := $(foreach p,$(PKGS),$(p)/package.xml $(p)/setup.py $(p)/setup.cfg $(wildcard $(p)/config/*)) $(shell find $(PKGS) -name "*.py" -not -path "*/test/*")
DEPS_STAMP := $(VENV)/.deps-$(shell cat requirements.in requirements.lock | sha1sum | cut -c1-12)
BUILD_STAMP := ros2_ws/install/.build-stamp

.PHONY: setup test land bench lint clean lock campaign results results-quick
setup: $(BUILD_STAMP)

$(DEPS_STAMP): requirements.in requirements.lock
	@test -x $(VENV)/bin/python || $(PY) -m venv $(VENV)
	$(VENV)/bin/python -m pip install -q --disable-pip-version-check 'setuptools==79.0.1' 'wheel==0.48.0'
	$(VENV)/bin/python -m pip install -q --disable-pip-version-check -r requirements.in -c requirements.lock
	@rm -f $(VENV)/.deps-* && touch $@

$(BUILD_STAMP): $(DEPS_STAMP) $(PKG_META)
	source $(VENV)/bin/activate && export AMENT_PREFIX_PATH=$$VIRTUAL_ENV && \
	  cd ros2_ws && colcon --log-base log build --symlink-install --event-handlers console_cohesion- 2>&1 | tail -3
	@touch $@

# The main job: a full simulated landing (see README).
land: setup
	source env.sh && ros2 run parafoil_bringup land

# The whole suite: lint + ROS-free unit tests + in-process node/integration tests.
test: setup
	source env.sh && ruff check . && python -m pytest

bench: setup
	source env.sh && python parafoil_guidance/benchmarks/bench_scp.py && python parafoil_sim/benchmarks/bench_plant.py

# The figures page (docs/results.md, results.json, the README's table), from the commands' JSON lines.
results: setup
	source env.sh && python -m parafoil_bringup.results

# The same in minutes, into runs/results_quick/ (8-run campaigns: a check, not the published figures).
results-quick: setup
	source env.sh && python -m parafoil_bringup.results --quick

campaign: setup
	source env.sh && ros2 run parafoil_bringup montecarlo --runs 600 --guidance both --jobs 2 --out runs/campaign

lock:
	$(VENV)/bin/python -m pip freeze --all > requirements.lock.new && echo "review requirements.lock.new"

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log
