# svgshade: `make demo` sets everything up and shades the bundled drawing; `make test` runs the tests.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# Tests never write into the checkout (tests/conftest.py checks). Bytecode goes to a cache inside
# the venv, for the test workers and for every svgshade process the tests start; without one,
# each process compiled the package anew, and pytest rewrote the asserts of every module of
# every installed distribution that declares a pytest plugin (all of hypothesis and anyio).
# Plugins are not autoloaded: the two the tests use are named in pyproject.toml's addopts.
TEST_ENV := PYTHONDONTWRITEBYTECODE= PYTHONPYCACHEPREFIX=$(CURDIR)/$(VENV)/pycache PYTEST_DISABLE_PLUGIN_AUTOLOAD=1

.PHONY: demo test test-slow lint bench fuzz docs clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,lint]'
	# inkex for the extension's tests, without the PyGObject it declares (see pyproject.toml).
	$(BIN)/python -m pip install --quiet --no-deps 'inkex==1.4.1'
	# The tests' bytecode cache (TEST_ENV's PYTHONPYCACHEPREFIX) filled once, here: with a prefix
	# set Python reads bytecode from it alone, so on a fresh machine the first `make test` compiled
	# the standard library and every installed library again in each worker. (The standard
	# library's own tests and tools, which nothing imports, are left out.)
	$(TEST_ENV) $(BIN)/python -m compileall -q -j 0 -x '/(test|tests|idlelib|tkinter|lib2to3|turtledemo|ensurepip|site-packages)/' \
		"$$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_paths()["stdlib"])')" > /dev/null
	$(TEST_ENV) $(BIN)/python -m compileall -q -j 0 $(VENV)/lib svgshade cli > /dev/null
	touch $@

demo: $(BIN)/.installed
	$(BIN)/svgshade demo -o svgshade-demo

# The in-process tests, on both cores, each core taking tests from the other's queue once its
# own is done (worksteal: a few tests take seconds, and a core left idle at the end is wall
# time), each property test drawing half its examples; `make test-slow` runs the ones that
# start svgshade as its own process (serially: they time signals), then every property test
# with all its examples and every `long` case (a whole corpus animation; make test runs a smaller one).
test: $(BIN)/.installed
	SVGSHADE_EXAMPLES=0.5 $(TEST_ENV) $(BIN)/python -m pytest -q -n 2 --dist worksteal -m "not process and not timed and not long"

test-slow: $(BIN)/.installed
	$(TEST_ENV) $(BIN)/python -m pytest -q -m "process or timed"
	$(TEST_ENV) $(BIN)/python -m pytest -q -n 2 --dist worksteal -m "(property or long) and not process and not timed"

lint: $(BIN)/.installed
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/mypy --allow-untyped-defs --allow-incomplete-defs --allow-untyped-calls tests scripts svgshade/data/inkscape/svgshade_inkscape.py

bench: $(BIN)/.installed
	$(BIN)/python -m benchmarks.run

FUZZ_SECONDS ?= 300
fuzz: $(BIN)/.installed
	$(BIN)/python tests/fuzz_inputs.py --seconds $(FUZZ_SECONDS)

docs: $(BIN)/.installed
	$(BIN)/python -m pip install --quiet -e '.[docs]'
	$(BIN)/python scripts/make_pictures.py
	$(BIN)/python scripts/make_constructions.py
	$(BIN)/python scripts/make_inkscape_screenshot.py
	# The studio's screenshot, taken by its browser test in a real Chromium.
	SVGSHADE_WRITE_DOCS=1 $(TEST_ENV) $(BIN)/python -m pytest -q tests/test_studio_browser.py -k seed_drag
	# The site: README.md as its home page, the pages of docs/, the API from the docstrings.
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir site

clean:
	rm -rf $(VENV) svgshade-demo build site *.egg-info .mypy_cache .ruff_cache
