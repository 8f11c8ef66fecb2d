# fingercap: the build. Its other parts are included from src/mk/: deps.mk (packages), install.mk,
# tests.mk (check, sweep), fuzz.mk, bench.mk, run.mk (run, validate, calibrate).
#   make deps   install the Debian packages the build and tests need (a no-op when present)
#   make        build (every object, library and binary under build/; ./fingercap a link to build/fingercap)
#   make check  run the test suite (SANITIZE=1: on the ASan + UBSan build, leaks checked)
#   make sweep  the solver over 20000 random loadings (SWEEP_CASES=100000 for more)
#   make fuzz   every parser under AFL++ for FUZZ_SECONDS each
#   make check-outputs  make run, then no output may hold a non-finite number
#   make bench  run the benchmarks
#   make run    deps + build + the main job (results under outputs/)
#   make validate  the validation experiments and their report (outputs/moment_arm_study/report.md)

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
# libmicrohttpd, wslay, PLplot and libhdf5 are compiled against but not linked: the server opens the one (dlopen,
# by its soname) when it starts, a figure the other when it is begun, so that no other command
# pays for GnuTLS, which libmicrohttpd brings, nor for PLplot's fonts and drivers (fc_http.c, fc_plot.c)
PKGS    := gsl inih plplot libpng nlopt libmicrohttpd nettle
LINKPKGS := gsl inih libpng nlopt nettle
LDLIBS  := $(shell pkg-config --libs $(LINKPKGS) 2>/dev/null || echo -lgsl -lgslcblas -linih -lpng16 -lnlopt -lnettle) -lglpk -lgmp -lmpfr -lm -lpthread -ldl
CFLAGS  += $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# the soname of package $(1)'s library $(2) (lib$(2).so), or $(3) when it cannot be read
soname = $(or $(shell objdump -p $$(pkg-config --variable=libdir $(1) 2>/dev/null)/lib$(2).so 2>/dev/null | sed -n 's/^ *SONAME *//p'),$(3))
MHD_SONAME := $(call soname,libmicrohttpd,microhttpd,libmicrohttpd.so.12)
PLPLOT_SONAME := $(call soname,plplot,plplot,libplplot.so.17)
HDF5_SONAME := $(call soname,hdf5,hdf5,libhdf5_serial.so.103)
# wslay has no pkg-config file: its library as the compiler finds it
WSLAY_SONAME := $(or $(shell objdump -p $$($(CC) -print-file-name=libwslay.so) 2>/dev/null | sed -n 's/^ *SONAME *//p'),libwslay.so.1)
LINK    ?= $(CXX)
LDFLAGS += $(OPENMP) $(SANFLAGS)
# the program links the libraries whose static archives Debian's -dev packages ship (GSL, GLPK
# with its SuiteSparse parts, GMP, MPFR, inih, libpng, zlib, nettle, libstdc++), so that a command
# does not spend its start loading a dozen shared objects: solve end to end 4.4 ms instead of 7 ms
# (STATIC_DEPS=0: all shared; a library without its archive, such as NLopt, stays shared). The
# shared library libfingercap.so, which Python loads, links them all shared.
ifeq ($(SANITIZE),1)
STATIC_DEPS ?= 0
endif
STATIC_DEPS ?= 1
PROG_LIBS := gsl gslcblas inih png16 nlopt nettle glpk colamd amd suitesparseconfig ltdl mpfr gmp z
ifeq ($(STATIC_DEPS),1)
static_or_shared = $(if $(filter /%,$(shell $(CC) -print-file-name=lib$(1).a)),$(shell $(CC) -print-file-name=lib$(1).a),-l$(1))
PROG_LDLIBS := -static-libstdc++ -static-libgcc $(foreach l,$(PROG_LIBS),$(call static_or_shared,$(l))) -lm -lpthread -ldl
else
PROG_LDLIBS := $(LDLIBS)
endif

# Open MPI (distributed population runs): used when pkg-config finds it (make deps installs it),
# MPI=0 to build without; never in the sanitizer build (its leaks are Open MPI's). Its adapter is
# a module of its own (fingercap-mpi.so, beside the program), which the command line opens only
# when an MPI launcher started it: neither the library nor a plain command ever loads MPI.
ifeq ($(SANITIZE),1)
MPI ?= 0
endif
MPI     ?= $(shell pkg-config --exists ompi-c 2>/dev/null && echo 1 || echo 0)
ifeq ($(MPI),1)
MPI_CFLAGS := -DFC_HAVE_MPI $(shell pkg-config --cflags ompi-c)
MPI_LIBS   := $(shell pkg-config --libs ompi-c)
endif
LIB_SRC := $(wildcard src/core/*.c) $(filter-out src/adapters/fc_mpi.c src/adapters/fc_mpi_module.c,$(wildcard src/adapters/*.c)) $(wildcard src/analysis/*/*.c) $(wildcard src/api/*.c)
# the MPI module, opened by the program only under an MPI launcher (fc_mpi.c)
MPI_MODULE := $(if $(filter 1,$(MPI)),$(B)fingercap-mpi.so)
LIB_OBJ := $(addprefix $(B),$(LIB_SRC:.c=.o) src/adapters/fc_hull.o)
TEST_SRC := $(wildcard tests/test_*.c) tests/run_tests.c
TEST_OBJ := $(addprefix $(B),$(TEST_SRC:.c=.o))
.DEFAULT_GOAL := all
-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(B)src/adapters/fc_mpi.d $(patsubst %.c,$(B)%.d,$(wildcard src/cli/*.c)) $(B)tests/bench.d $(B)tests/sweep.d $(B)tests/fuzz/fuzz.d

.PHONY: all lib install uninstall check-install python-check deps web-deps tool-deps install-pkgs check check-outputs bench bench-instr run validate calibrate clean sweep fuzz

all: $(B)fingercap $(B)src/libfingercap.so $(B)fingercap.1 $(if $(filter build/,$(B)),fingercap)

# the top-level ./fingercap of the plain build: a link to build/fingercap
ifeq ($(B),build/)
fingercap: build/fingercap
	ln -sf build/fingercap $@
endif

VERSION := $(shell sed -n 's/^\#define FC_VERSION "\(.*\)"/\1/p' src/core/fc_model.h)
SOVER   := 0
lib: $(B)src/libfingercap.so

$(B)src/core/%.o: src/core/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_CORE) -c $< -o $@

$(B)src/adapters/%.o: src/adapters/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) -c $< -o $@

$(B)src/adapters/fc_plot.o: src/adapters/fc_plot.c Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) -DFC_PLPLOT_SONAME='"$(PLPLOT_SONAME)"' -c $< -o $@

# HDF5 tables: compiled against libhdf5's headers, the library opened when a table is written
$(B)src/adapters/fc_h5.o: src/adapters/fc_h5.c Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) $(shell pkg-config --cflags hdf5 2>/dev/null || echo -I/usr/include/hdf5/serial) -DFC_HDF5_SONAME='"$(HDF5_SONAME)"' -c $< -o $@

$(B)src/adapters/fc_http.o: src/adapters/fc_http.c Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) -DFC_MHD_SONAME='"$(MHD_SONAME)"' -DFC_WSLAY_SONAME='"$(WSLAY_SONAME)"' -c $< -o $@

$(B)fingercap-mpi.so: src/adapters/fc_mpi_module.c src/adapters/fc_comm.h Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_ADAPTERS) $(MPI_CFLAGS) -shared -o $@ $< $(MPI_LIBS)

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
$(B)fingercap: $(CLI_OBJ) $(B)src/adapters/fc_mpi.o $(B)src/libfingercap.a | $(MPI_MODULE)
	$(LINK) $(LDFLAGS) -o $@ $^ $(PROG_LDLIBS)

$(B)tests/run_tests: $(TEST_OBJ) $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lcmocka

$(B)tests/bench: $(B)tests/bench.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# MuJoCo beside the solve (make bench, where Debian's libmujoco-dev is installed)
$(B)tests/bench_mujoco: $(B)tests/bench_mujoco.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lmujoco

$(B)tests/bench_instr: $(B)tests/bench_instr.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# the model core as its own library (GSL, inih and the C library only); the sweep links it alone
CORE_OBJ := $(addprefix $(B),$(patsubst %.c,%.o,$(wildcard src/core/*.c)))
CORE_LIBS := $(shell pkg-config --libs gsl inih 2>/dev/null || echo -lgsl -lgslcblas -linih) -lm -lpthread
$(B)src/core/libfingercap-core.a: $(CORE_OBJ)
	rm -f $@ && ar rcs $@ $^

$(B)tests/sweep: $(B)tests/sweep.o $(B)src/core/libfingercap-core.a
	$(CC) $(CFLAGS) -o $@ $^ $(CORE_LIBS)

$(B)tests/fuzz/fuzz: $(B)tests/fuzz/fuzz.o $(B)src/cli/fc_opts.o $(B)src/libfingercap.a
	$(LINK) $(LDFLAGS) -o $@ $^ $(LDLIBS)

clean:
	rm -rf build fingercap

include src/mk/deps.mk src/mk/install.mk src/mk/tests.mk src/mk/fuzz.mk src/mk/bench.mk src/mk/run.mk
