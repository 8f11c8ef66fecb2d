# fingercap: build, install dependencies, test, benchmark, run.
#   make deps   install the Debian packages the build and tests need (a no-op when present)
#   make        build ./fingercap
#   make check  run the test suite
#   make bench  run the benchmarks
#   make run    deps + build + the main job (results under outputs/)
#   make validate  the validation experiments and their report (outputs/validation/report.md)

DEBIAN_PKGS := gcc g++ make pkg-config libgsl-dev libinih-dev libcmocka-dev libglpk-dev libcgal-dev libgmp-dev \
               libmpfr-dev libplplot-dev libpng-dev libnlopt-dev

CC      ?= cc
CFLAGS  ?= -O2 -g
CXX     ?= g++
CXXFLAGS ?= -O2 -g
COMMON  := -Wall -Wextra -Isrc -Ianalysis -fopenmp
CFLAGS  += -std=c11 -D_DEFAULT_SOURCE $(COMMON) -Werror=implicit-function-declaration \
           -DFC_POSTURE_DIR='"$(CURDIR)/postures"' -DFC_MODEL_DIR='"$(CURDIR)/analysis/models"'
CXXFLAGS += -std=c++17 $(COMMON) -DCGAL_DISABLE_ROUNDING_MATH_CHECK
PKGS    := gsl inih plplot libpng nlopt
LDLIBS  := $(shell pkg-config --libs $(PKGS) 2>/dev/null || echo -lgsl -lgslcblas -linih -lplplot -lpng16 -lnlopt) -lglpk -lgmp -lmpfr -lm
CFLAGS  += $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
LD      := $(CXX) -fopenmp

LIB_SRC := $(filter-out src/main.c,$(wildcard src/*.c)) $(wildcard analysis/*.c)
LIB_OBJ := $(LIB_SRC:.c=.o) src/fc_hull.o
TEST_SRC := $(wildcard tests/test_*.c) tests/run_tests.c
TEST_OBJ := $(TEST_SRC:.c=.o)
HDRS    := $(wildcard src/*.h) $(wildcard analysis/*.h) tests/fc_test.h

.PHONY: all deps check bench run validate calibrate clean

all: fingercap

deps:
	@missing=""; for p in $(DEBIAN_PKGS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present"; fi

src/%.o: src/%.c $(HDRS)
	$(CC) $(CFLAGS) -c $< -o $@

analysis/%.o: analysis/%.c $(HDRS)
	$(CC) $(CFLAGS) -c $< -o $@

src/fc_hull.o: src/fc_hull.cpp src/fc_hull.h
	$(CXX) $(CXXFLAGS) -c $< -o $@

tests/%.o: tests/%.c $(HDRS)
	$(CC) $(CFLAGS) -c $< -o $@

src/libfingercap.a: $(LIB_OBJ)
	ar rcs $@ $^

fingercap: src/main.o src/libfingercap.a
	$(LD) -o $@ $^ $(LDLIBS)

tests/run_tests: $(TEST_OBJ) src/libfingercap.a
	$(LD) -o $@ $^ $(LDLIBS) -lcmocka

tests/bench: tests/bench.o src/libfingercap.a
	$(LD) -o $@ $^ $(LDLIBS)

# check and run install what is missing first, then build in a fresh make (so that pkg-config
# sees the packages just installed)
check:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap tests/run_tests
	@cd tests && FINGERCAP=../fingercap ./run_tests

bench:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory tests/bench
	./tests/bench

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
	  mkdir -p analysis/models/$$n && cp outputs/fit/$$n/*.ini outputs/fit/$$n/*.md outputs/fit/$$n/*.csv outputs/fit/$$n/*.png analysis/models/$$n/ || exit 1; \
	done

clean:
	rm -f src/*.o src/*.a analysis/*.o tests/*.o tests/run_tests tests/bench fingercap
