# tests.mk: the test suite (make check), the staged install test, the Python package's tests, the
# output scan and the solver sweep.

# a staged install (DESTDIR), the example program built against it with pkg-config and run, the
# installed program run from there (its data found relative to its prefix), then uninstalled
check-install: $(if $(filter build/,$(B)),fingercap)
	@tests/install_test.sh

# the Python package over the shared library: pytest compares every call with the command line
python-check: $(B)src/libfingercap.so $(B)fingercap
	@cd python && FINGERCAP=$(CURDIR)/$(B)fingercap FINGERCAP_LIB=$(CURDIR)/$(B)src/libfingercap.so /usr/bin/python3 -m pytest -q -p no:cacheprovider tests

# check and run install what is missing first, then build in a fresh make (so that pkg-config
# sees the packages just installed). Every part runs (the C groups, the browser test, the fuzz
# seeds replayed, the layout checks, the install and Python tests) before check fails, naming
# the parts that failed. SANITIZE=1: the same suite on the sanitized build (every
# fingercap the tests start is the sanitized one too); a sanitizer report fails the test. The
# one long RK4 integration (minutes under the sanitizers) is left to the plain run.
check:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory $(B)fingercap $(B)tests/run_tests $(B)tests/sweep $(B)tests/fuzz/fuzz $(if $(filter build/,$(B)),fingercap)
	@failed=""; \
	( cd tests && FINGERCAP=$(CURDIR)/$(B)fingercap SWEEP=$(CURDIR)/$(B)tests/sweep $(if $(filter 1,$(SANITIZE)),FC_SKIP_RK4=1) \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 $(CURDIR)/$(B)tests/run_tests ) || failed="$$failed C-tests"; \
	ASAN_OPTIONS=detect_leaks=1 node tests/browser/explore.mjs --fingercap $(CURDIR)/$(B)fingercap || failed="$$failed browser"; \
	ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1 tests/fuzz/replay.sh $(B)tests/fuzz/fuzz || failed="$$failed fuzz-seeds"; \
	if [ "$(SANITIZE)" != 1 ]; then \
	  tests/layers.sh || failed="$$failed layers"; tests/format.sh || failed="$$failed format"; \
	  tests/names.sh $(B) || failed="$$failed names"; tests/readme_examples.sh || failed="$$failed readme-examples"; \
	  { $(MAKE) --no-print-directory $(B)src/libfingercap.so && tests/install_test.sh; } || failed="$$failed install"; \
	  $(MAKE) --no-print-directory python-check || failed="$$failed python"; \
	  tests/python_install.sh || failed="$$failed python-install"; \
	fi; \
	if [ -n "$$failed" ]; then echo "make check: failed:$$failed (every part ran; see above)"; exit 1; fi; \
	echo "make check: every part passed"

# the main job, then a scan of everything it wrote: no table, report or JSON file holds a
# non-finite number (tests/scan_outputs.sh)
check-outputs: run
	@tests/scan_outputs.sh outputs

# the solver over random loadings (tests/sweep.c): SWEEP_CASES cases from seed SWEEP_SEED; every
# case that does not converge is listed with the command line that repeats it
SWEEP_CASES ?= 20000
SWEEP_SEED ?= 1
sweep:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory $(B)tests/sweep
	./$(B)tests/sweep --cases $(SWEEP_CASES) --seed $(SWEEP_SEED)
