# Two commands do everything on a fresh machine:
#   make study   bootstrap the environment (idempotent) and run `snakemake --cores 2`
#   make test    bootstrap the environment (idempotent) and run the test suite
PYTHON ?= python3
VENV ?= .venv
CORES ?= 2
BIN := $(VENV)/bin
# The stamp names the hash of the dependency spec: editing it re-installs, nothing else does.
STAMP := $(VENV)/.installed-$(shell cat requirements.txt pyproject.toml | sha256sum | cut -c1-16)

.PHONY: bootstrap study test lint bench report clean-results

bootstrap: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	rm -f $(VENV)/.installed-*
	touch $@

study: bootstrap
	$(BIN)/snakemake --cores $(CORES)

test: bootstrap
	$(BIN)/pytest -n $(CORES) --dist loadfile

lint: bootstrap
	$(BIN)/ruff check src tests workflow/scripts benchmarks analysis
	$(BIN)/ruff format --check src tests workflow/scripts benchmarks analysis
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint

bench: bootstrap
	$(BIN)/python benchmarks/bench_learners.py

clean-results:
	rm -rf results/synthetic results/tables results/figures results/logs results/benchmarks
