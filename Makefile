# wtsim: `make run` runs the default simulation, `make test` runs the tests.
# Both create .venv and install the pinned dependencies on first use.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: run test bench clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml requirements.lock
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "need $(PYTHON) on PATH"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps rosco==2.10.6
	$(PY) -m pip install --quiet --no-deps -e .
	@echo "compiling the NREL 5-MW's plants once (wtsim warmup; minutes on a fresh machine)"
	$(VENV)/bin/wtsim warmup || echo "warm-up incomplete: those plants compile on their first run"
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/wtsim run --controller rosco --wind step:8,14@60 --tmax 120 --out runs/default

test: $(STAMP)
	$(PY) -m pytest -q -n 2 --dist loadfile

bench: $(STAMP)
	$(VENV)/bin/wtsim bench --out benchmarks/results.json

clean:
	rm -rf $(VENV) runs
