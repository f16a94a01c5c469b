# Two commands on a fresh clone: `make run` and `make test`. Each sets up .venv on first use.
# PYTHON unset: .venv is made with the fastest Python 3.11+ found here (tools/pick_python.py prints why)
PYTHON ?=
VENV := .venv
PY := $(VENV)/bin/python
STAMP_RUN := $(VENV)/.stamp-run
STAMP_TEST := $(VENV)/.stamp-test
STAMP_BENCH := $(VENV)/.stamp-bench
ARGS ?=

.PHONY: run test bench soak clean

$(PY):
	@py="$(PYTHON)"; [ -n "$$py" ] || py=$$(python3 tools/pick_python.py) || py=python3; \
	echo "making $(VENV) with $$py"; "$$py" -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip

$(STAMP_RUN): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e .
	touch $@

$(STAMP_TEST): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e '.[test]'
	touch $@ $(STAMP_RUN)

$(STAMP_BENCH): pyproject.toml | $(PY)
	$(PY) -m pip install -q -e '.[test,bench]'
	touch $@ $(STAMP_TEST) $(STAMP_RUN)

run: $(STAMP_RUN)
	$(PY) -m console ui $(ARGS)

# Real-clock tests (marked realtime) run last, alone: beside a busy suite their SCHED_FIFO engines
# were held off for tens of ms on a fully loaded 2-CPU VM. (Exit 5: ARGS selected none of a phase.)
test: $(STAMP_TEST)
	$(PY) -m pytest -n 2 -m "not realtime" $(ARGS) || [ $$? -eq 5 ]
	$(PY) -m pytest -p no:xdist -m realtime $(ARGS) || [ $$? -eq 5 ]

bench: $(STAMP_BENCH)
	$(PY) -m console bench $(ARGS)

# The long serial soak (issue 20): the real engine on the real clock, over a pty to the card
# emulator, the whole task list ROUNDS times (the seed's logo included); prints runs, faults and
# the largest frame gap per task state.
ROUNDS ?= 3
soak: $(STAMP_TEST)
	MILL_SOAK_ROUNDS=$(ROUNDS) $(PY) -m pytest -p no:xdist -s tests/serial/test_serial_soak.py $(ARGS)

clean:
	rm -rf $(VENV)
