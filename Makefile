# Everything sets itself up: `make demo` and `make test` create .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test

.PHONY: demo ref test bench clean fprime-venv

# F Prime's own tools (fprime-tools 3.5.0, FPP 2.2.0: the framework's requirements.txt) in a venv
# of their own, for the C++ build tests; without the framework the tests skip (CI: fail).
FPRIME_ROOT  ?= ../shared/fprime
FPRIME_VENV  := .venv-fprime
FPRIME_STAMP := $(FPRIME_VENV)/.installed

$(FPRIME_STAMP):
	@if [ -f $(FPRIME_ROOT)/requirements.txt ]; then \
	  $(PYTHON) -m venv $(FPRIME_VENV) && \
	  $(FPRIME_VENV)/bin/pip install --quiet --upgrade pip && \
	  $(FPRIME_VENV)/bin/pip install --quiet -r $(FPRIME_ROOT)/requirements.txt && \
	  touch $(FPRIME_STAMP); \
	else \
	  echo "no F Prime at $(FPRIME_ROOT) (set FPRIME_ROOT): the C++ build tests will skip"; \
	fi

fprime-venv: $(FPRIME_STAMP)

# the demo needs the project only; the test extras (fprime-gds, mypy, omega, ...) come with `make test`
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -e .
	touch $(STAMP)

$(TEST_STAMP): $(STAMP)
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(TEST_STAMP)

demo: $(STAMP)
	$(BIN)/fprimepy demo rescap --out out/rescap

ref: $(STAMP)
	$(BIN)/fprimepy run topologies/ref.yaml --duration 5

test: $(TEST_STAMP) fprime-venv
	$(BIN)/ruff check fprimepy components tests tools
	$(BIN)/ruff format --check fprimepy components tests tools
	$(BIN)/mypy
	$(BIN)/pytest -n auto --dist loadgroup

bench: $(TEST_STAMP)
	for b in tools/bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(FPRIME_VENV) build *.egg-info
