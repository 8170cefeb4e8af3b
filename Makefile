# paci — set-up and checks. On a fresh machine: `make demo`, then `make test`.
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
EXAMPLES := examples/customization_a.yaml examples/customization_b.yaml

.PHONY: demo test lint typecheck unit bench schemas goldens traces sweep-paper hov-example paper lock clean

$(STAMP): pyproject.toml constraints.txt paci_cli/__init__.py
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[dev]'
	touch $(STAMP)

PAPER_CASES := --confirm-after 2 --quiet

## demo: create the environment; validate and compile both examples; run the paper's three
## interaction cases (and case 3 waiting, for comparison) and print them side by side
demo: $(STAMP)
	$(BIN)/paci validate --table $(EXAMPLES)
	mkdir -p out
	$(BIN)/paci compile examples/customization_a.yaml -o out/customization_a.plan.json
	$(BIN)/paci compile examples/customization_b.yaml -o out/customization_b.plan.json
	for c in 1 2 3; do \
	  $(BIN)/paci run out/customization_a.plan.json --human examples/traces/case$$c.csv \
	    --out out/case$$c $(PAPER_CASES) || exit $$?; done
	$(BIN)/paci run out/customization_a.plan.json --human examples/traces/case3.csv \
	  --out out/case3-waiting --behavior transfer-A-C=unlimited_time_stop $(PAPER_CASES)
	$(BIN)/paci compare out/case1 out/case2 out/case3 out/case3-waiting
	$(BIN)/paci report out/case1 out/case2 out/case3 out/case3-waiting -o out/report \
	  --plan out/customization_a.plan.json
	@echo "report: out/report/index.html"

## sweep-paper: the paper's campaign (Fig. 11): five d, nine R, 20 executions of segment 5;
## the forearm approaches the path at 0.2 m/s from 0.3 m, 4 cm between two 5 Hz samples, and
## lies across it 1 s into the segment, so the robot first sees it near its reaction distance t
## (measured: the separation at the first stop follows t up to about 0.21 m, then stays there)
sweep-paper: $(STAMP)
	mkdir -p out
	$(BIN)/paci compile examples/customization_a.yaml -o out/customization_a.plan.json --quiet
	$(BIN)/paci sweep out/customization_a.plan.json --segment transfer-A-C \
	  --obstruct at=0.5,start=1.0,duration=15,speed=0.2,distance=0.3 \
	  --grid d=0.02:0.10:5 --grid R=0.05:0.25:9 --repeats 20 --seed 0 --out out/sweep-paper

## paper: the case study's numbers as docs/paper.md sets them beside the paper's (JSON)
paper: $(STAMP)
	$(BIN)/python tools/paper_numbers.py

## hov-example: regenerate examples/hov (traces with seeded variation, volumes from half)
hov-example: $(STAMP)
	$(BIN)/python tools/make_hov_example.py

## traces: regenerate examples/traces (the paper's interaction cases) from customization A
traces: $(STAMP)
	mkdir -p out
	$(BIN)/paci compile examples/customization_a.yaml -o out/customization_a.plan.json --quiet
	$(BIN)/paci trace out/customization_a.plan.json -o examples/traces/case1.csv
	$(BIN)/paci trace out/customization_a.plan.json -o examples/traces/case2.csv \
	  --segment transfer-A-C --at 0.5 --start 0.5 --duration 2.5
	$(BIN)/paci trace out/customization_a.plan.json -o examples/traces/case3.csv \
	  --segment transfer-A-C --at 0.5 --start 0.5 --duration 15

## test: lint, type checks and the whole test suite
test: lint typecheck unit

lint: $(STAMP)
	$(BIN)/ruff check paci_cli tests benchmarks tools
	$(BIN)/ruff format --check paci_cli tests benchmarks tools
	$(BIN)/lint-imports

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(BIN)/pytest --cov=paci_cli --cov-report=term:skip-covered

## bench: run the benchmarks, print the table, write benchmarks/results.json (docs/benchmarks.md);
## BENCH_ARGS: e.g. "--repeats 3"; a partial run (--quick, --only) prints only:
## `$(BIN)/python benchmarks/run.py --quick --only compile`
BENCH_ARGS ?=
bench: $(STAMP)
	$(BIN)/python -m compileall -q paci_cli benchmarks
	$(BIN)/python benchmarks/run.py --out benchmarks/results.json $(BENCH_ARGS)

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
	rm -rf $(VENV) .mypy_cache .pytest_cache .ruff_cache out

## sensing-example: regenerate examples/sensing (the operator motion as ROS 1/ROS 2 bags and CSV)
.PHONY: sensing-example
sensing-example: $(STAMP)
	$(BIN)/python tools/make_sensing_example.py
