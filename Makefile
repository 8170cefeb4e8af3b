# paci — set-up and checks. On a fresh machine: `make demo`, then `make test`.
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
EXAMPLES := examples/customization_a.yaml examples/customization_b.yaml

.PHONY: demo test lint typecheck unit bench schemas goldens lock clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[dev]'
	touch $(STAMP)

## demo: create the environment, validate both examples, compile them and print the tables
demo: $(STAMP)
	$(BIN)/paci validate --table $(EXAMPLES)
	mkdir -p out
	$(BIN)/paci compile examples/customization_a.yaml -o out/customization_a.plan.json
	$(BIN)/paci compile examples/customization_b.yaml -o out/customization_b.plan.json

## test: lint, type checks and the whole test suite
test: lint typecheck unit

lint: $(STAMP)
	$(BIN)/ruff check paci_cli tests benchmarks tools
	$(BIN)/ruff format --check paci_cli tests benchmarks tools

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(BIN)/pytest

## bench: run the benchmarks, write benchmarks/results.json
bench: $(STAMP)
	$(BIN)/python benchmarks/run.py --out benchmarks/results.json

## schemas: rewrite the committed JSON Schemas
schemas: $(STAMP)
	$(BIN)/paci schema -o schemas
	$(BIN)/python tools/write_diagnostics_doc.py

## goldens: rewrite the expected diagnostics of the invalid task-file corpus
goldens: $(STAMP)
	$(BIN)/python tools/update_goldens.py

## lock: refresh constraints.txt from the current environment
lock: $(STAMP)
	(echo "# Versions paci was tested with (pip freeze of the test environment). Refresh: make lock"; \
	 $(BIN)/python -m pip freeze --exclude-editable --disable-pip-version-check) > constraints.txt

clean:
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache
