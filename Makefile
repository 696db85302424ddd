# make test | make demo | make bench — each sets up what is missing first: the system libraries
# (apt), a Python 3.12 virtual environment in .venv, and this project installed into it.

VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# LeRobot 0.6 needs Python >= 3.12: pyenv's newest 3.12, else a python3.12 on PATH that runs
# (pyenv's shim for python3.12 is on PATH even where it refuses to run).
PYTHON312 ?= $(shell for p in $$(ls -d $$(pyenv root 2>/dev/null)/versions/3.12*/bin/python 2>/dev/null | sort -V -r) python3.12; do \
	$$p -c 'import sys; assert sys.version_info[:2] == (3, 12)' 2>/dev/null && { command -v $$p; break; }; done)

.PHONY: setup system-packages test demo bench

system-packages:
	@bash scripts/system_packages.sh

$(PY):
	@test -n "$(PYTHON312)" || { echo "Python 3.12 not found: install it (e.g. pyenv install 3.12) or set PYTHON312=/path/to/python3.12"; exit 1; }
	@echo "creating $(VENV) with $(PYTHON312)"
	@$(PYTHON312) -m venv $(VENV)
	@$(PY) -m pip install -q --upgrade pip

$(STAMP): pyproject.toml | $(PY)
	@echo "installing lerobot-crash and its dependencies into $(VENV) (LeRobot, torch, MuJoCo: a few minutes the first time)"
	@$(PY) -m pip install -q -e '.[test]'
	@touch $(STAMP)

setup: system-packages $(STAMP)

test: setup
	$(PY) -m pytest -q

demo: setup
	$(VENV)/bin/lerobot-crash demo

bench: setup
	$(VENV)/bin/lerobot-crash bench
