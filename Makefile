# The README's two commands: `make demo` and `make test`. Both run `make setup` first.
SHELL := /bin/bash
.DEFAULT_GOAL := help
IN_ENV = source ./env.sh &&

.PHONY: help setup demo test lint unit rostest bench soak clean-cache

help:
	@echo "make demo   - the thesis campaign in the simulator (quick version), tables and plots in results/"
	@echo "make test   - lint + the whole test suite (pytest core tests and the rostest .test files)"
	@echo "make setup  - apt packages, venv and catkin workspace (idempotent; done by demo and test)"
	@echo "make lint   - vermin (Python 3.8), ruff, mypy (src/), catkin_lint"
	@echo "make bench  - benchmarks incl. one timed --full campaign, writes bench/results.json (its machine.bench_wall_s: how long)"
	@echo "make soak   - the benchmarks with 60 s load windows (euler_angles at 1 kHz for 60 s)"

setup:
	@bash tools/setup.sh

demo: setup
	@$(IN_ENV) rosrun dynamic_drive experiments --quick --out results

test: setup
	@bash tools/run_tests.sh

lint: setup
	@bash tools/run_tests.sh --lint-only

unit: setup
	@$(IN_ENV) python -m pytest -q -m "not ros" test

rostest: setup
	@$(IN_ENV) python -m pytest -q -m ros test

bench: setup
	@$(IN_ENV) python bench/run.py

soak: setup
	@$(IN_ENV) python bench/run.py --repeats 1 --seconds 60 --no-campaign

clean-cache:
	@. tools/common.sh && echo "removing $$DD_CACHE" && rm -rf "$$DD_CACHE"
