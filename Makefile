# Everything sets itself up: `make demo` and `make test` create .venv on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test

# A venv and an install into it, through uv (a fast installer from PyPI, which the machine's pip
# puts into the venv): uv downloads and unpacks in parallel, several times faster than pip on a
# cold machine, and the venv is made without pip's own bootstrap (uv adds pip to it). Where that
# cannot be done (no pip beside python3, or uv fails), the venv is made the usual way and pip
# does the same install. $(1): the venv folder, $(2): what to install.
define venv_install
	$(PYTHON) -m venv --without-pip $(1) && \
	  $(PYTHON) -m pip --python $(1)/bin/python install --quiet uv && \
	  VIRTUAL_ENV=$(abspath $(1)) $(1)/bin/uv pip install --quiet pip $(2) \
	|| { $(PYTHON) -m venv --clear $(1) && $(1)/bin/pip install --quiet --upgrade pip && \
	     $(1)/bin/pip install --quiet $(2); }
endef

# Into the venv $(1) made by venv_install: uv if it is there, else pip.
define add_install
	if [ -x $(1)/bin/uv ]; then VIRTUAL_ENV=$(abspath $(1)) $(1)/bin/uv pip install --quiet $(2); \
	else $(1)/bin/pip install --quiet $(2); fi
endef

.PHONY: demo ref test bench clean fprime-venv

# F Prime's own tools (fprime-tools 3.5.0, FPP 2.2.0: the framework's requirements.txt) in a venv
# of their own, for the C++ build tests; without the framework the tests skip (CI: fail). Their
# fprime-cli imports pkg_resources, which setuptools 81 dropped and a venv made without pip lacks.
FPRIME_ROOT  ?= ../shared/fprime
FPRIME_VENV  := .venv-fprime
FPRIME_STAMP := $(FPRIME_VENV)/.installed

$(FPRIME_STAMP):
	@if [ -f $(FPRIME_ROOT)/requirements.txt ]; then \
	  $(call venv_install,$(FPRIME_VENV),'setuptools<81' -r $(FPRIME_ROOT)/requirements.txt) && \
	  touch $(FPRIME_STAMP); \
	else \
	  echo "no F Prime at $(FPRIME_ROOT) (set FPRIME_ROOT): the C++ build tests will skip"; \
	fi

fprime-venv: $(FPRIME_STAMP)

# the demo needs the project only; the test extras (fprime-gds, mypy, omega, ...) come with `make test`
$(STAMP): pyproject.toml
	$(call venv_install,$(VENV),-e .)
	touch $(STAMP)

$(TEST_STAMP): $(STAMP)
	$(call add_install,$(VENV),-e '.[test]')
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
