# Two commands do all the set-up on a fresh machine:
#   make demo   - create .venv, install, train briefly on the SUMO roundabout (libsumo) and evaluate
#   make test   - create .venv if missing, install, run the whole test suite (slow tests included)
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test test-fast lint bench networks mutation clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	# CPU build of PyTorch first: a plain 'torch' would pull a multi-GB CUDA build
	$(PY) -m pip install --quiet torch==2.13.0 -c constraints.txt
	$(PY) -m pip install --quiet -e ".[dev,highway,sweep,multiagent,video]" -c constraints.txt
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/python -m agents.demo

test: $(STAMP)
	$(PY) -m pytest -q

test-fast: $(STAMP)
	$(PY) -m pytest -q -m "not slow"

lint: $(STAMP)
	$(VENV)/bin/ruff check . && $(VENV)/bin/ruff format --check .

bench: $(STAMP)
	$(PY) -m tools.bench --json bench.json && $(PY) -m tools.bench_report bench.json --out docs/benchmarks.md

# mutation testing of the scoring modules (docs/testing.md); slow, not part of CI
mutation: $(STAMP)
	$(PY) -m pip install --quiet -e ".[mutation]" -c constraints.txt
	cd $(CURDIR) && $(VENV)/bin/mutmut run --max-children 2; $(VENV)/bin/mutmut results

networks: $(STAMP)
	$(PY) -m tools.build_networks

clean:
	rm -rf $(VENV) runs .pytest_cache mutants
