# Everything sets itself up: `make demo` and `make test` create .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo ref test bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/fprimepy demo rescap --out out/rescap

ref: $(STAMP)
	$(BIN)/fprimepy run topologies/ref.yaml --duration 5

test: $(STAMP)
	$(BIN)/ruff check fprimepy components tests tools
	$(BIN)/ruff format --check fprimepy components tests tools
	$(BIN)/mypy
	$(BIN)/pytest

bench: $(STAMP)
	for b in tools/bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) build *.egg-info
