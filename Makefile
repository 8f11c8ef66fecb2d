# fingercap: build, install dependencies, test, benchmark, run.
#   make deps   install the Debian packages the build and tests need (a no-op when present)
#   make        build (every object, library and binary under build/; ./fingercap a link to build/fingercap)
#   make check  run the test suite (SANITIZE=1: on the ASan + UBSan build, leaks checked)
#   make sweep  the solver over 20000 random loadings (SWEEP_CASES=100000 for more)
#   make fuzz   every parser under AFL++ for FUZZ_SECONDS each
#   make check-outputs  make run, then no output may hold a non-finite number
#   make bench  run the benchmarks
#   make run    deps + build + the main job (results under outputs/)
#   make validate  the validation experiments and their report (outputs/validation/report.md)

DEBIAN_PKGS := gcc g++ make pkg-config libgsl-dev libinih-dev libcmocka-dev libglpk-dev libcgal-dev libgmp-dev \
               libmpfr-dev libplplot-dev plplot-driver-cairo fonts-dejavu-core libpng-dev libnlopt-dev libmicrohttpd-dev nettle-dev libopenmpi-dev openmpi-bin chromium python3-numpy \
               python3-pytest python3-matplotlib
# the fuzzers (make fuzz) and the sanitizers' leak checker (make check SANITIZE=1)
TOOL_PKGS   := afl++ clang libclang-rt-14-dev

# B: where objects and binaries go. The plain build puts them under build/ (./fingercap is a link to
# build/fingercap, so that the README's commands and make run find it);
# SANITIZE=1 builds everything again with AddressSanitizer and UndefinedBehaviorSanitizer (leak
# checking on) under build/sanitize/; the fuzzing build (make fuzz) is under build/fuzz/.
SANITIZE ?= 0
ifeq ($(SANITIZE),1)
B        := build/sanitize/
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
CFLAGS   := -O1 -g $(SANFLAGS)
CXXFLAGS := -O1 -g $(SANFLAGS)
endif
B       ?= build/
CC      ?= cc
CFLAGS  ?= -O2 -g
CXX     ?= g++
CXXFLAGS ?= -O2 -g
OPENMP  ?= -fopenmp
# -MMD -MP: every object's header dependencies, written beside it (.d) and read below
COMMON  := -Wall -Wextra $(OPENMP) -MMD -MP
# each layer sees only its own headers and those below it, so that a wrong include fails to build:
# the model core (src/core: model, parameters, kinematics, energy, solver, dynamics, postures, the
# INI reader, outputs), the adapters of the outside libraries (src/adapters), the analyses
# (src/analysis, with the public header src/fingercap.h), the command line (src/cli)
INC_CORE     := -Isrc/core
INC_ADAPTERS := $(INC_CORE) -Isrc/adapters
ANALYSIS_DIRS := $(sort $(dir $(wildcard src/analysis/*/*.c)))
INC_ANALYSIS := $(INC_ADAPTERS) $(patsubst %/,-I%,$(ANALYSIS_DIRS)) -Isrc
INC_ALL      := $(INC_ANALYSIS) -Isrc/cli
CFLAGS  += -std=c11 -D_DEFAULT_SOURCE $(COMMON) -Werror=implicit-function-declaration \
           -fPIC
CXXFLAGS += -std=c++17 $(COMMON) -fPIC -DCGAL_DISABLE_ROUNDING_MATH_CHECK
PKGS    := gsl inih plplot libpng nlopt libmicrohttpd nettle
LDLIBS  := $(shell pkg-config --libs $(PKGS) 2>/dev/null || echo -lgsl -lgslcblas -linih -lplplot -lpng16 -lnlopt -lmicrohttpd -lnettle) -lglpk -lgmp -lmpfr -lm -lpthread
CFLAGS  += $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
LINK    ?= $(CXX)
LDFLAGS += $(OPENMP) $(SANFLAGS)

# Open MPI (distributed population runs): used when pkg-config finds it (make deps installs it),
# MPI=0 to build without; never in the sanitizer build (its leaks are Open MPI's). Its adapter is
# linked into the command line only, so the library and its users never load MPI.
ifeq ($(SANITIZE),1)
MPI ?= 0
endif
MPI     ?= $(shell pkg-config --exists ompi-c 2>/dev/null && echo 1 || echo 0)
ifeq ($(MPI),1)
MPI_CFLAGS := -DFC_HAVE_MPI $(shell pkg-config --cflags ompi-c)
MPI_LIBS   := $(shell pkg-config --libs ompi-c)
endif
LIB_SRC := $(wildcard src/core/*.c) $(filter-out src/adapters/fc_mpi.c,$(wildcard src/adapters/*.c)) $(wildcard src/analysis/*/*.c) $(wildcard src/api/*.c)
LIB_OBJ := $(addprefix $(B),$(LIB_SRC:.c=.o) src/adapters/fc_hull.o)
TEST_SRC := $(wildcard tests/test_*.c) tests/run_tests.c
TEST_OBJ := $(addprefix $(B),$(TEST_SRC:.c=.o))
.DEFAULT_GOAL := all
-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(B)src/adapters/fc_mpi.d $(patsubst %.c,$(B)%.d,$(wildcard src/cli/*.c)) $(B)tests/bench.d $(B)tests/sweep.d $(B)tests/fuzz/fuzz.d

.PHONY: all lib install uninstall check-install python-check deps tool-deps install-pkgs check check-outputs bench bench-instr run validate calibrate clean sweep fuzz

all: $(B)fingercap $(B)src/libfingercap.so $(if $(filter build/,$(B)),fingercap)

# the top-level ./fingercap of the plain build: a link to build/fingercap
ifeq ($(B),build/)
fingercap: build/fingercap
	ln -sf build/fingercap $@
endif

VERSION := $(shell sed -n 's/^\#define FC_VERSION "\(.*\)"/\1/p' src/core/fc_model.h)
SOVER   := 0
lib: $(B)src/libfingercap.so

deps:
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="$(DEBIAN_PKGS)"
	@# the explorer's browser side (three.js) and its test driver (playwright-core), pinned in web/package-lock.json
	@command -v npm > /dev/null || $(MAKE) --no-print-directory install-pkgs PKGLIST="nodejs npm"
	@if [ ! -f web/node_modules/three/build/three.module.js ] || [ ! -d web/node_modules/playwright-core ]; then \
	  echo "installing web/node_modules (npm ci)"; cd web && npm ci --no-audit --no-fund --loglevel=error; fi

tool-deps:
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="$(TOOL_PKGS)"

install-pkgs:
	@missing=""; for p in $(PKGLIST); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present ($(words $(PKGLIST)))"; fi

$(B)src/core/%.o: src/core/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_CORE) -c $< -o $@

$(B)src/adapters/%.o: src/adapters/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) -c $< -o $@

$(B)src/adapters/fc_mpi.o: src/adapters/fc_mpi.c Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) $(MPI_CFLAGS) -c $< -o $@

$(B)src/adapters/fc_hull.o: src/adapters/fc_hull.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(INC_ADAPTERS) -c $< -o $@

$(B)src/analysis/%.o: src/analysis/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ANALYSIS) -c $< -o $@

$(B)src/api/%.o: src/api/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ANALYSIS) -c $< -o $@

$(B)src/cli/%.o: src/cli/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ALL) -c $< -o $@

$(B)tests/%.o: tests/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ALL) -c $< -o $@

$(B)src/libfingercap.a: $(LIB_OBJ)
	rm -f $@ && ar rcs $@ $^

# the shared library: only fingercap.h's functions exported, soname libfingercap.so.0
$(B)src/libfingercap.so.$(VERSION): $(LIB_OBJ) src/fingercap.map
	$(LINK) -shared -Wl,-soname,libfingercap.so.$(SOVER) -Wl,--version-script=src/fingercap.map $(LDFLAGS) -o $@ $(LIB_OBJ) $(LDLIBS)

$(B)src/libfingercap.so: $(B)src/libfingercap.so.$(VERSION)
	ln -sf libfingercap.so.$(VERSION) $(B)src/libfingercap.so.$(SOVER)
	ln -sf libfingercap.so.$(SOVER) $@

CLI_OBJ := $(addprefix $(B),$(patsubst %.c,%.o,$(wildcard src/cli/*.c)))
$(B)fingercap: $(CLI_OBJ) $(B)src/adapters/fc_mpi.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS) $(MPI_LIBS)

$(B)tests/run_tests: $(TEST_OBJ) $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lcmocka

$(B)tests/bench: $(B)tests/bench.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(B)tests/bench_instr: $(B)tests/bench_instr.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# the model core as its own library (GSL, inih and the C library only); the sweep links it alone
CORE_OBJ := $(addprefix $(B),$(patsubst %.c,%.o,$(wildcard src/core/*.c)))
CORE_LIBS := $(shell pkg-config --libs gsl inih 2>/dev/null || echo -lgsl -lgslcblas -linih) -lm -lpthread
$(B)src/core/libfingercap-core.a: $(CORE_OBJ)
	rm -f $@ && ar rcs $@ $^

$(B)tests/sweep: $(B)tests/sweep.o $(B)src/core/libfingercap-core.a
	$(CC) $(CFLAGS) -o $@ $^ $(CORE_LIBS)

$(B)tests/fuzz/fuzz: $(B)tests/fuzz/fuzz.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# make install PREFIX=/usr/local DESTDIR=: the program, the shared library (with its soname links),
# fingercap.h, fingercap.pc, the man page, and the data the program finds at run time relative to
# PREFIX (PREFIX/share/fingercap: postures, the shipped parameter sets, the explorer's page with its
# three.js). make uninstall removes exactly those.
PREFIX ?= /usr/local
SHARE  := $(DESTDIR)$(PREFIX)/share/fingercap
THREE_FILES := build/three.module.js examples/jsm/controls/OrbitControls.js examples/jsm/geometries/ConvexGeometry.js \
               examples/jsm/math/ConvexHull.js LICENSE package.json
install: $(B)fingercap $(B)src/libfingercap.so
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(SHARE)/postures $(SHARE)/models $(SHARE)/web
	install -m 755 $(B)fingercap $(DESTDIR)$(PREFIX)/bin/fingercap
	install -m 644 $(B)src/libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(SOVER)
	ln -sf libfingercap.so.$(SOVER) $(DESTDIR)$(PREFIX)/lib/libfingercap.so
	install -m 644 src/fingercap.h $(DESTDIR)$(PREFIX)/include/fingercap.h
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' src/fingercap.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/fingercap.pc
	install -m 644 docs/fingercap.1 $(DESTDIR)$(PREFIX)/share/man/man1/fingercap.1
	install -m 644 postures/*.ini $(SHARE)/postures/
	cp -R analysis/models/. $(SHARE)/models/
	install -m 644 web/index.html web/explore.js web/style.css web/THIRD_PARTY.md $(SHARE)/web/
	@for f in $(THREE_FILES); do install -D -m 644 web/node_modules/three/$$f $(SHARE)/web/node_modules/three/$$f || exit 1; done

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/fingercap $(DESTDIR)$(PREFIX)/lib/libfingercap.so $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(SOVER) \
	  $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/include/fingercap.h \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig/fingercap.pc $(DESTDIR)$(PREFIX)/share/man/man1/fingercap.1
	rm -rf $(SHARE)

# a staged install (DESTDIR), the example program built against it with pkg-config and run, the
# installed program run from there (its data found relative to its prefix), then uninstalled
check-install: $(if $(filter build/,$(B)),fingercap)
	@tests/install_test.sh

# the Python package over the shared library: pytest compares every call with the command line
python-check: $(B)src/libfingercap.so $(B)fingercap
	@cd python && FINGERCAP=$(CURDIR)/$(B)fingercap FINGERCAP_LIB=$(CURDIR)/$(B)src/libfingercap.so /usr/bin/python3 -m pytest -q tests

# check and run install what is missing first, then build in a fresh make (so that pkg-config
# sees the packages just installed). SANITIZE=1: the same suite on the sanitized build (every
# fingercap the tests start is the sanitized one too); a sanitizer report fails the test. The
# one long RK4 integration (minutes under the sanitizers) is left to the plain run.
check:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory $(B)fingercap $(B)tests/run_tests $(B)tests/sweep $(if $(filter build/,$(B)),fingercap)
	@cd tests && FINGERCAP=$(CURDIR)/$(B)fingercap SWEEP=$(CURDIR)/$(B)tests/sweep $(if $(filter 1,$(SANITIZE)),FC_SKIP_RK4=1) \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 $(CURDIR)/$(B)tests/run_tests
	@ASAN_OPTIONS=detect_leaks=1 node tests/browser/explore.mjs --fingercap $(CURDIR)/$(B)fingercap
	@if [ "$(SANITIZE)" != 1 ]; then tests/layers.sh && $(MAKE) --no-print-directory $(B)src/libfingercap.so && tests/install_test.sh && $(MAKE) --no-print-directory python-check; fi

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

# fuzzing (AFL++, persistent mode): every parser's harness (tests/fuzz/fuzz.c) built with
# afl-clang-fast under build/fuzz/, run FUZZ_SECONDS per target from the seed corpus of
# tests/fuzz/corpus/TARGET/; fails when a target found a crash or a hang (they are kept in
# build/fuzz/out/TARGET/default/crashes, hangs). A crash replays with any build:
# build/fuzz/tests/fuzz/fuzz TARGET < FILE.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := params posture analysis bounds protocol design fit fitcsv population spec request wsframe
fuzz:
	@$(MAKE) --no-print-directory tool-deps
	@$(MAKE) --no-print-directory B=build/fuzz/ CC=afl-clang-fast LINK=afl-clang-fast++ OPENMP= build/fuzz/tests/fuzz/fuzz
	@fail=0; for t in $(FUZZ_TARGETS); do \
	  rm -rf build/fuzz/out/$$t; mkdir -p build/fuzz/out; \
	  AFL_SKIP_CPUFREQ=1 AFL_NO_UI=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_AFFINITY=1 \
	    afl-fuzz -V $(FUZZ_SECONDS) -t 2000 -i tests/fuzz/corpus/$$t -o build/fuzz/out/$$t -- build/fuzz/tests/fuzz/fuzz $$t > build/fuzz/out/$$t.log 2>&1 \
	    || { echo "fuzz $$t: afl-fuzz failed (build/fuzz/out/$$t.log)"; tail -5 build/fuzz/out/$$t.log; fail=1; continue; }; \
	  execs=$$(sed -n 's/^execs_done *: *//p' build/fuzz/out/$$t/default/fuzzer_stats); \
	  crashes=$$(ls build/fuzz/out/$$t/default/crashes 2>/dev/null | grep -vc README); \
	  hangs=$$(ls build/fuzz/out/$$t/default/hangs 2>/dev/null | wc -l); \
	  echo "fuzz $$t: $$execs inputs in $(FUZZ_SECONDS) s, $$crashes crashes, $$hangs hangs"; \
	  [ "$$crashes" = 0 ] && [ "$$hangs" = 0 ] || fail=1; \
	done; exit $$fail

bench:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory $(B)tests/bench $(B)tests/sweep fingercap
	./$(B)tests/bench
	./$(B)tests/sweep --cases $(SWEEP_CASES) --seed $(SWEEP_SEED) --bench
	FINGERCAP=./fingercap bash tests/bench_population.sh
	node tests/browser/explore.mjs --bench

# the solver's instructions a solve (valgrind's callgrind): steady where times on a shared machine are not
bench-instr:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="valgrind"
	@$(MAKE) --no-print-directory $(B)tests/bench_instr
	BENCH_INSTR=$(CURDIR)/$(B)tests/bench_instr bash tests/bench_instr.sh

# the main job on the built-in default model: the example analyses of analysis/ (force polytopes,
# reachable set, coupling envelope) into outputs/NAME/, and the core checks into outputs/core/:
# every shipped posture solved locked and pinned, the example protocol simulated with both
# integrators, the example sequences with and without friction, and the parameter set itself
OUT := outputs/core
LOADS_LOCKED := ED=weight:10 DI=weight:5 PI=weight:5 FDP=free FDS=free LUM=free
LOADS_PIN := FDP=weight:20 ED=free FDS=free LUM=free DI=free PI=free
run:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	@# outputs/ from a fingercap that did not mark its folders (.fingercap-output): regenerated whole
	@if [ -d outputs ] && ! find outputs -name .fingercap-output | grep -q . && find outputs -mindepth 1 -type d | grep -q .; then \
	  echo "outputs/: folders of an older fingercap (unmarked), removed"; find outputs -mindepth 1 -maxdepth 1 -type d -exec rm -rf {} +; fi
	@mkdir -p $(OUT)
	./fingercap params --out $(OUT)/params_human.ini
	@for p in postures/*.ini; do n=$$(basename $$p .ini); \
	  echo "solve $$n"; \
	  ./fingercap solve --lock $$p $(LOADS_LOCKED) --json --out $(OUT)/locked_$$n.json || exit 1; \
	  ./fingercap solve --from $$p --contact pin $(LOADS_PIN) --out $(OUT)/pin_fdp20_$$n.txt || exit 1; \
	  ./fingercap solve --from $$p --contact weld $(LOADS_PIN) --json --out $(OUT)/weld_fdp20_$$n.json || exit 1; \
	done
	./fingercap simulate --integrator bdf --out $(OUT)/flex_extend_bdf.csv analysis/flex_extend.ini
	./fingercap simulate --integrator rk4 --sample 0.002 --out $(OUT)/flex_extend_rk4.csv analysis/flex_extend.ini
	@for s in analysis/multi_*.ini; do n=$$(basename $$s .ini); \
	  echo "sequence $$n"; \
	  ./fingercap sequence --out $(OUT)/$${n}_nofriction.csv $$s || exit 1; \
	  ./fingercap sequence --model act --friction --out $(OUT)/$${n}_friction.csv $$s || exit 1; \
	done
	./fingercap validate --force --out outputs/validation analysis/validate_*.ini
	@for a in analysis/forces_*.ini analysis/reach_*.ini analysis/coupling_*.ini analysis/map_*.ini analysis/fit_*.ini; do \
	  echo "analysis $$a"; ./fingercap run $$a --force > /dev/null || exit 1; \
	done
	@for d in analysis/design_*.ini; do echo "design $$d"; ./fingercap design $$d --force > /dev/null || exit 1; done
	@for p in analysis/population_*.ini; do echo "population $$p"; ./fingercap population $$p --force > /dev/null || exit 1; done
	./fingercap render --from flexed --contact pin FDP=weight:20 DI=weight:10 --out $(OUT)/render_flexed_pin.png
	./fingercap render --frames analysis/multi_ED_FDS_PI.ini --out outputs/frames_multi_ED_FDS_PI --force > /dev/null
	@echo "results in outputs/"

# the validation experiments of docs/model.md section 8 (analysis/validate_*.ini), with the human and
# brook sets, into outputs/validation/report.md
validate:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	./fingercap validate --force --out outputs/validation analysis/validate_*.ini

# the shipped calibrated sets: each fit file of analysis/calibration/ (with its data in
# analysis/calibration/data/) fitted into outputs/fit/NAME/, and its parameter file, report,
# tables and figures copied to analysis/models/NAME/, where --model NAME finds them
calibrate:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	@for f in analysis/calibration/*.ini; do n=$$(basename $$f .ini); \
	  echo "fit $$n"; ./fingercap fit $$f --force --threads 2 --out outputs/fit/$$n > /dev/null || exit 1; \
	  mkdir -p analysis/models/$$n/posterior && cp outputs/fit/$$n/*.ini outputs/fit/$$n/*.md outputs/fit/$$n/*.csv outputs/fit/$$n/*.png analysis/models/$$n/ && \
	  rm -f analysis/models/$$n/posterior/*.ini && cp outputs/fit/$$n/posterior/*.ini analysis/models/$$n/posterior/ || exit 1; \
	done
	@# the model classes compared on the same data (analysis/calibration/classes/SET-*.ini against SET-fit):
	@# each fitted, then ranked by cross-validated error into analysis/models/SET-fit/classes.md
	@for f in analysis/calibration/classes/*.ini; do n=$$(basename $$f .ini); \
	  echo "fit class $$n"; ./fingercap fit $$f --force --threads 2 --out outputs/fit/classes/$$n > /dev/null || exit 1; done
	@for s in human act; do \
	  { echo "# Model classes for \`$$s-fit\`, ranked by cross-validated error"; echo; \
	    echo "Each class is fitted by \`make calibrate\` to the same data with the same priors and settings; only what is free differs"; \
	    echo "(\`analysis/calibration/$$s-fit.ini\`, \`analysis/calibration/classes/$$s-*.ini\`). RMS of the scaled residuals (data in units of"; \
	    echo "their SD): training (fitted to every row) and cross-validated (each condition predicted by the fit made without it). A"; \
	    echo "class that lowers training error but not the cross-validated one fits noise, not the finger; with fewer values than free"; \
	    echo "parameters every class leaves most parameters to their priors (each report lists them)."; echo; \
	    echo "| class | free parameters | training RMS | cross-validated RMS | report |"; echo "|---|---|---|---|---|"; \
	    for r in outputs/fit/$$s-fit/report.md $$(for c in analysis/calibration/classes/$$s-*.ini; do echo outputs/fit/classes/$$(basename $$c .ini)/report.md; done); do \
	      awk -v r="$$r" '/^S: /{ match($$0, /training [0-9.]+/); tr = substr($$0, RSTART + 9, RLENGTH - 9); \
	        match($$0, /cross-validated [0-9.]+/); cv = substr($$0, RSTART + 16, RLENGTH - 16); \
	        match($$0, /with [0-9]+ free/); np = substr($$0, RSTART + 5, RLENGTH - 10); \
	        n = r; sub(/\/report.md$$/, "", n); sub(/.*\//, "", n); printf "%s|%s|%s|%s|%s\n", cv, n, np, tr, r }' "$$r"; \
	    done | sort -t'|' -k1,1g | awk -F'|' '{ printf "| `%s` | %s | %s | %s | `%s` |\n", $$2, $$3, $$4, $$1, $$5 }'; \
	  } > analysis/models/$$s-fit/classes.md; \
	  { echo; echo "## Model classes compared"; echo; tail -n +3 analysis/models/$$s-fit/classes.md; } >> analysis/models/$$s-fit/report.md; \
	  echo "ranked classes in analysis/models/$$s-fit/classes.md (and at the end of its report.md)"; done

clean:
	rm -rf build fingercap
