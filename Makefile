# Two commands do everything on a fresh machine:
#   make study   bootstrap the runtime environment (idempotent), run `snakemake --cores 2`
#   make test    bootstrap it with the development tools (idempotent), run the test suite
PYTHON ?= python3
VENV ?= .venv
CORES ?= 2
BIN := $(VENV)/bin
# Each stamp names the hash of its dependency spec: editing the spec re-installs, nothing
# else does. The runtime (requirements.txt, the package) is all `make study` installs; the
# development tools (requirements-dev.txt) come on top for `make test` and `make lint`.
STAMP := $(VENV)/.installed-$(shell cat requirements.txt pyproject.toml | sha256sum | cut -c1-16)
DEV_STAMP := $(VENV)/.dev-installed-$(shell cat requirements.txt requirements-dev.txt \
	pyproject.toml | sha256sum | cut -c1-16)

.PHONY: bootstrap bootstrap-dev study test lint bench clean-results

bootstrap: $(STAMP)

bootstrap-dev: $(DEV_STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	rm -f $(VENV)/.installed-*
	touch $@

# Both files in one pip call, so the tools resolve against the pinned runtime.
$(DEV_STAMP): requirements.txt requirements-dev.txt pyproject.toml | $(STAMP)
	$(BIN)/python -m pip install --quiet -r requirements.txt -r requirements-dev.txt
	rm -f $(VENV)/.dev-installed-*
	touch $@

study: bootstrap
	$(BIN)/snakemake --cores $(CORES)

test: bootstrap-dev
	$(BIN)/pytest -n $(CORES) --dist loadgroup --durations=25

lint: bootstrap-dev
	$(BIN)/ruff check src tests workflow/scripts benchmarks analysis scripts
	$(BIN)/ruff format --check src tests workflow/scripts benchmarks analysis scripts
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint

bench: bootstrap
	$(BIN)/python benchmarks/bench_learners.py

clean-results:
	rm -rf results/synthetic results/tables results/figures results/logs results/benchmarks
