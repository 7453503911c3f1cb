# nvhlib — build, test and book targets (GNU make).
# Everything runs inside .venv, which is created from requirements.lock on demand.

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:
MAKEFLAGS += --no-builtin-rules

PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
# The book needs only the library and the book tools: a fresh clone builds it without
# the test, MF4 and Dask extras (playwright alone is a 55 MB download), and computes
# the scoreboard while pip installs the book tools.
CORE_STAMP := $(VENV)/.installed-core
BOOK_STAMP := $(VENV)/.installed-book
# The same list as the "book" extra of pyproject.toml, installed without reinstalling nvhlib.
BOOK_TOOLS := "jupyter-book>=1.0.4,<2" numpydoc sphinx-mathjax-offline==0.0.2
SCOREBOARD := book/_generated/scoreboard.html
SCOREBOARD_DEPS := $(shell find src/nvhlib data -type f \( -name '*.py' -o -name '*.json' -o -name '*.csv' \) 2>/dev/null)
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
RUFF := $(VENV)/bin/ruff
# Every numerical run goes through .ci/pinned_kernels.py: OpenBLAS's and numpy's AVX2
# kernels on any x86-64 CPU, so that a CPU with AVX-512 computes the same last bits as
# the machine that recorded the notebooks' outputs (nbval compares them digit by digit).
PINNED := $(PY) .ci/pinned_kernels.py
PYTEST := $(PINNED) $(VENV)/bin/pytest
JB := $(VENV)/bin/jupyter-book
JUPYTER := $(PINNED) $(VENV)/bin/jupyter
EXTRAS := dev,mf4,dask
NB_TIMEOUT ?= 600
# Notebooks `make determinism` runs twice: every chapter and effect page unless given.
NOTEBOOKS ?= $(sort $(wildcard notebooks/*.ipynb notebooks/effects/*.ipynb))
# pytest-xdist workers: one per core (the machines have 2).
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

# Only lint folders that exist, so a missing folder is not a lint failure.
LINT_PATHS := $(wildcard src tests benchmarks examples .ci/*.py book/_ext)

# Notebooks need the inline backend (figures in the book); only library tests use Agg.
export PYTHONHASHSEED := 0
# One BLAS thread per process: the parallelism is in the workers (pytest-xdist, the
# diagnosis sweep), the matrices are small, so more threads only contend for the cores
# (a diagnosis runs 10 % slower two workers at a time); and the round-off then does not
# depend on the machine's core count (it moves a glued 1e-7 error bound of chapter 03
# in its ninth digit).
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: help venv lint docstrings bad-input test book notebooks determinism determinism-changed verify-notebooks bench browser-check lock clean distclean

help: ## List the targets with a one-line description
	@echo "Usage: make <target>"
	@echo
	@grep -hE '^[a-zA-Z_.-]+:.*## ' $(MAKEFILE_LIST) \
	  | awk 'BEGIN {FS = ":.*## "} {printf "  %-14s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml requirements.lock
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install -c requirements.lock -e ".[$(EXTRAS)]"
	touch $(CORE_STAMP) && touch $(BOOK_STAMP) && touch $@

# The full environment contains the book's; `make book` alone installs only the library
# (then, in parallel with the scoreboard, the book tools).
$(CORE_STAMP): pyproject.toml requirements.lock
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install --no-compile -c requirements.lock -e .
	touch $@

$(BOOK_STAMP): $(CORE_STAMP)
	$(PIP) install --no-compile -c requirements.lock $(BOOK_TOOLS)
	touch $@

$(SCOREBOARD): $(CORE_STAMP) $(SCOREBOARD_DEPS)
	mkdir -p $(@D)
	$(PINNED) $(PY) -m nvhlib reproduce --html --exit-zero > $@.tmp
	mv $@.tmp $@

venv: $(STAMP) ## Create/refresh .venv from requirements.lock (re-runs when pyproject.toml or the lock change)

define LINT_STEPS
	$(RUFF) check $(LINT_PATHS)
	$(RUFF) format --check $(LINT_PATHS)
endef

lint: $(STAMP) ## ruff check and ruff format --check over src, tests, benchmarks, .ci
	$(LINT_STEPS)

docstrings: $(STAMP) ## numpydoc validation of every public object of nvhlib (also part of make test)
	MPLBACKEND=Agg $(PYTEST) -q tests/test_docstrings.py

bad-input: $(STAMP) ## Bad-input corpus, CLI errors, loader and property tests (also part of make test)
	MPLBACKEND=Agg $(PYTEST) -q tests/test_bad_input.py tests/test_cli.py \
	  tests/test_measurement.py tests/test_properties.py tests/test_safety.py

test: $(STAMP) ## ruff, library tests (incl. docstring, safety, bad-input checks), doctests, nbval
	$(LINT_STEPS)
	MPLBACKEND=Agg $(PYTEST) -q -n $(JOBS) --dist loadgroup tests
	MPLBACKEND=Agg $(PYTEST) -q -n $(JOBS) --doctest-modules src/nvhlib
	$(PYTEST) -q -n $(JOBS) --dist loadfile --nbval --nbval-current-env \
	  --nbval-sanitize-with .nbval_sanitize.cfg notebooks/

book: ## Build the Jupyter Book from the committed notebook outputs into _build/html (installs only the book's part of .venv)
	$(MAKE) --no-print-directory --output-sync=target -j2 $(BOOK_STAMP) $(SCOREBOARD)
	$(PY) book/_ext/api_pages.py
	$(JB) build . -W -n --keep-going
	@echo
	@echo "Book built: $(CURDIR)/_build/html/index.html"

notebooks: $(STAMP) ## Re-execute every notebook in place so stored outputs match re-execution
	$(JUPYTER) nbconvert --to notebook --execute --inplace \
	  --ExecutePreprocessor.timeout=$(NB_TIMEOUT) \
	  --ExecutePreprocessor.kernel_name=python3 \
	  notebooks/*.ipynb

determinism: $(STAMP) ## Execute notebooks twice (NOTEBOOKS=..., default all) and diff their text outputs
	@if [ -z "$(strip $(NOTEBOOKS))" ]; then echo "determinism: no notebook to check"; exit 0; fi; \
	tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	for run in 1 2; do \
	  echo "== run $$run"; \
	  for nb in $(NOTEBOOKS); do \
	    $(JUPYTER) nbconvert --to notebook --execute --log-level=WARN \
	      --output-dir "$$tmp/run$$run/$$(dirname "$$nb")" \
	      --ExecutePreprocessor.timeout=$(NB_TIMEOUT) \
	      --ExecutePreprocessor.kernel_name=python3 "$$nb"; \
	  done; \
	done; \
	$(PY) .ci/compare_notebook_outputs.py "$$tmp/run1" "$$tmp/run2"

determinism-changed: $(STAMP) ## make determinism on the notebooks not in .ci/verified_notebooks.sha256 (CI)
	@nbs=$$($(PY) .ci/changed_notebooks.py); \
	$(MAKE) --no-print-directory determinism NOTEBOOKS="$$nbs"

verify-notebooks: $(STAMP) ## nbval on the unverified notebooks (or VERIFY="nb ..."); on success record their hashes
	@nbs="$(strip $(or $(VERIFY),$$($(PY) .ci/changed_notebooks.py)))"; \
	if [ -z "$$nbs" ]; then echo "verify-notebooks: every notebook is verified"; exit 0; fi; \
	$(PYTEST) -q -n $(JOBS) --dist loadfile --nbval --nbval-current-env \
	  --nbval-sanitize-with .nbval_sanitize.cfg $$nbs && \
	$(PY) .ci/changed_notebooks.py --mark $$nbs

bench: $(STAMP) ## Run every benchmarks/*.py script
	@shopt -s nullglob; scripts=(benchmarks/*.py); \
	if [ $${#scripts[@]} -eq 0 ]; then echo "No benchmark scripts in benchmarks/."; fi; \
	for f in "$${scripts[@]}"; do echo "== $$f"; $(PINNED) $(PY) "$$f"; done

browser-check: $(STAMP) ## Check the built book in headless Chromium (offline); the check's self-test runs first
	$(PY) .ci/browser_check.py --self-test
	$(PY) .ci/browser_check.py

lock: ## Regenerate requirements.lock from a fresh temporary venv
	rm -rf .venv-lock
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/pip install -e ".[$(EXTRAS)]"
	{ sed -n '/^#/p' requirements.lock; .venv-lock/bin/pip freeze --exclude-editable; } > requirements.lock.new
	mv requirements.lock.new requirements.lock
	rm -rf .venv-lock

clean: ## Remove _build and caches (keeps .venv)
	rm -rf _build .pytest_cache .ruff_cache .hypothesis .nvhlib_cache
	find . -path ./$(VENV) -prune -o \( -name __pycache__ -o -name .ipynb_checkpoints -o -name '*.egg-info' \) -type d -print0 \
	  | xargs -0 rm -rf

distclean: clean ## clean, and also remove .venv
	rm -rf $(VENV)
