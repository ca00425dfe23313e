# The two commands of the README. Both set everything up themselves:
# system packages for off-screen rendering, a virtualenv in .venv, the project with its extras.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test setup sysdeps

demo: setup
	$(BIN)/python scripts/solve_and_simulate.py --force

test: setup
	$(BIN)/python -m pytest
	$(BIN)/ruff check .

setup: sysdeps $(STAMP)

sysdeps:
	@bash scripts/install_system_deps.sh

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade --quiet pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)
