# svgshade: `make demo` sets everything up and shades the bundled drawing; `make test` runs the tests.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: demo test bench fuzz docs clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

demo: $(BIN)/.installed
	$(BIN)/svgshade demo -o svgshade-demo

test: $(BIN)/.installed
	$(BIN)/python -m pytest -q

bench: $(BIN)/.installed
	$(BIN)/python benchmarks/bench_shade.py
	$(BIN)/python benchmarks/bench_job.py

FUZZ_SECONDS ?= 300
fuzz: $(BIN)/.installed
	$(BIN)/python tests/fuzz_inputs.py --seconds $(FUZZ_SECONDS)

docs: $(BIN)/.installed
	$(BIN)/python docs/make_pictures.py

clean:
	rm -rf $(VENV) svgshade-demo build *.egg-info
