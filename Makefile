PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test test-all lint bench clean clean-kernels

# the demo needs the package alone; the tests also need the dev and sweep extras
RUN_STAMP := $(VENV)/.installed-run

$(VENV)/bin/python:
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "need $(PYTHON) on PATH (or: make PYTHON=python3 ...)"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(RUN_STAMP): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e .
	touch $(RUN_STAMP)

$(STAMP): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e ".[dev,sweep]"
	touch $(STAMP) $(RUN_STAMP)

demo: $(RUN_STAMP)
	$(BIN)/scaledskin reproduce --out results

# TEST_WORKERS processes run the test files side by side (pytest-xdist; each file's tests,
# and its module fixtures, stay on one); TEST_WORKERS=0 runs them in this process
TEST_WORKERS ?= 2
TEST_PARALLEL := $(if $(filter 0,$(TEST_WORKERS)),,-n $(TEST_WORKERS) --dist loadfile)

test: $(STAMP)
	$(BIN)/python -m pytest $(TEST_PARALLEL)

# the slow tests too (the 1,000 generated design files, ...)
test-all: $(STAMP)
	$(BIN)/python -m pytest -m "" $(TEST_PARALLEL)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks examples

# The benchmark runs in its own environment: OpenSeesPy 3.8 (the peer) loads on Python 3.12,
# not on the project's 3.11. BENCH_PYTHON=/path/to/python3.12 overrides the search below;
# BENCH_ARGS="--quick" or "--only B1,B2" are passed to benchmarks/run.py.
BENCH_VENV := .venv-bench
BENCH_STAMP := $(BENCH_VENV)/.installed
ifeq ($(origin BENCH_PYTHON), undefined)
BENCH_PYTHON := $(shell for p in python3.12 $$(pyenv root 2>/dev/null)/versions/3.12*/bin/python3.12; do \
	"$$p" -c '' >/dev/null 2>&1 && { command -v "$$p"; break; }; done)
endif

$(BENCH_STAMP): pyproject.toml
	@test -n "$(BENCH_PYTHON)" || { echo "make bench: no working Python 3.12 (tried python3.12 and \
	\$$(pyenv root)/versions/3.12*/bin/python3.12); OpenSeesPy 3.8 needs one. Set BENCH_PYTHON=." >&2; exit 2; }
	$(BENCH_PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(BENCH_VENV)/bin/python -m pip install --quiet -e ".[bench,sweep]" "openseespy>=3.8"
	@$(BENCH_VENV)/bin/python -c "import openseespy.opensees" >/dev/null 2>&1 || { echo "make bench: \
	openseespy does not load in $(BENCH_VENV) ($(BENCH_PYTHON)); on Debian/Ubuntu: apt-get install -y \
	libblas3 liblapack3" >&2; exit 2; }
	touch $(BENCH_STAMP)

bench: $(BENCH_STAMP)
	$(BENCH_VENV)/bin/python benchmarks/run.py $(BENCH_ARGS)

clean:
	rm -rf $(VENV) results
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete

# numba caches compiled kernels beside their sources and re-checks only each function's own
# file: after editing a compiled function that others in another module call (rigid.py's
# place, say), drop the caches
clean-kernels:
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
