# flapsym: `make regenerate` rebuilds and verifies generated/; `make test` runs the whole test suite.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup system-packages regenerate verify test report benchmark clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

# TeX Live, the Arm toolchain, QEMU and cppcheck for the report, embedded and MISRA tests: installed
# when missing and running as root, otherwise listed.
system-packages:
	@sh scripts/system-packages.sh

regenerate: setup
	$(BIN)/flapsym regenerate

verify: setup
	$(BIN)/flapsym verify

# The PDF of the derivations, in build/report/ (TeX Live from Debian; see README "The report").
report: setup system-packages
	$(BIN)/flapsym report --pdf

test: setup system-packages
	$(BIN)/flapsym regenerate --check
	$(BIN)/pytest

benchmark: setup
	$(BIN)/python benchmarks/pipeline.py
	$(BIN)/python benchmarks/schenato2003.py 3
	$(BIN)/python benchmarks/c_backend.py
	$(BIN)/python benchmarks/misra.py --before 40ced4b

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
