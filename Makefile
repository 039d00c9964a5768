# flapsym: `make regenerate` rebuilds and verifies generated/; `make test` runs the whole test suite.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup setup-digest system-packages regenerate verify test report docs benchmark clean

# flapsym._native (the Python API's compiled module) is built from generated/c and generated/python: the
# environment is set up again when the content of what builds it changes (a sha256 of those files, in the
# stamp), not their times: a regenerate that rewrites a file with the same bytes reinstalls nothing.
SETUP_INPUTS = pyproject.toml setup.py build_native.py flapsym/runtime/native_sources.py \
	$(sort $(wildcard generated/c/src/*.c generated/c/include/flapsym/*.h generated/python/*))
SETUP_DIGEST = sha256sum $(SETUP_INPUTS) | sha256sum | cut -d' ' -f1

setup:
	@digest=$$($(SETUP_DIGEST)); \
	if [ -x $(BIN)/python ] && [ "$$(cat $(STAMP) 2>/dev/null)" = "$$digest" ]; then exit 0; fi; \
	set -e; sh scripts/build-tools.sh $(PYTHON); \
	echo "$(PYTHON) -m venv $(VENV) && $(BIN)/pip install --quiet -e '.[test]'"; \
	$(PYTHON) -m venv $(VENV); \
	$(BIN)/pip install --quiet --upgrade pip; \
	$(BIN)/pip install --quiet -e '.[test]'; \
	echo "$$digest" > $(STAMP)

# The digest `setup` compares with its stamp (tests/test_setup.py).
setup-digest:
	@$(SETUP_DIGEST)

# TeX Live, the Arm toolchain, QEMU and cppcheck for the report, embedded and MISRA tests: installed
# when missing and running as root, otherwise listed.
system-packages:
	@sh scripts/system-packages.sh

# The Arm toolchain and QEMU: the cortex_m4 backend measures the C library on the Cortex-M4 (system-packages).
regenerate: setup system-packages
	$(BIN)/flapsym regenerate

verify: setup
	$(BIN)/flapsym verify

# The PDF of the derivations, in build/report/ (TeX Live from Debian; see README "The report").
report: setup system-packages
	$(BIN)/flapsym report --pdf

# The API reference from the docstrings (warnings are errors), and its examples run.
docs: setup
	$(BIN)/sphinx-build -W --keep-going -q -b html docs build/docs
	$(BIN)/sphinx-build -W -q -b doctest docs build/docs-doctest

# `flapsym regenerate --check --fill-cache` runs beside the tests: when the sources changed it derives into
# the cache (a plain --check writes nothing), and the tests' one regeneration (tests/conftest.py) waits for it
# and reuses that derivation. A stale generated/ is reported after the tests (each file, its first differing
# line, the fix) and fails the run.
# The tests run on every core, a test file per worker at a time (its fixtures are built once), in the
# order tests/conftest.py gives (the longest files first; xdist would otherwise start the files with most tests).
test: setup system-packages
	@mkdir -p build; $(BIN)/flapsym regenerate --check --fill-cache > build/regenerate-check.log 2>&1 & check_pid=$$!; \
	tests=0; $(BIN)/pytest -n auto --dist loadfile --no-loadscope-reorder || tests=$$?; \
	check=0; wait $$check_pid || check=$$?; \
	if [ $$check != 0 ]; then cat build/regenerate-check.log >&2; fi; \
	if [ $$tests != 0 ]; then exit 1; fi; \
	if [ $$check != 0 ]; then echo "tests passed, but \`flapsym regenerate --check\` failed (exit $$check, see above)" >&2; exit 1; fi

# The C benchmark's C++ peers: the `bench` extra (wrenfold, SymForce), g++ and Eigen; SLEEF for the sine and
# cosine benchmark (Debian, installed as root when missing; without them they are reported as skipped).
benchmark: setup
	$(BIN)/pip install --quiet -e '.[bench]'
	@if ! command -v g++ >/dev/null 2>&1 || [ ! -f /usr/include/eigen3/Eigen/Core ] \
			|| ! ls /usr/include/sleef.h /usr/include/*/sleef.h >/dev/null 2>&1; then \
		if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
			apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
				g++ libeigen3-dev libsleef-dev >/dev/null \
				|| echo "warning: apt-get could not install g++ libeigen3-dev libsleef-dev" >&2; \
		else echo "the C++ peers need the Debian packages g++ libeigen3-dev (and SLEEF libsleef-dev)" >&2; fi; \
	fi
	$(BIN)/python benchmarks/pipeline.py
	$(BIN)/python benchmarks/schenato2003.py 3
	$(BIN)/python benchmarks/c_backend.py --write
	$(BIN)/python benchmarks/c_analysis.py
	$(BIN)/python benchmarks/sine_cosine.py
	$(BIN)/python benchmarks/folded.py --write
	$(BIN)/python benchmarks/misra.py --write --before 40ced4b
	$(BIN)/python benchmarks/python_api.py --write
	$(BIN)/python benchmarks/floquet.py --write

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
