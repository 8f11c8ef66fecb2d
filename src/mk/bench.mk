# bench.mk: the benchmarks (make bench, make bench-instr).

bench:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory $(B)tests/bench $(B)tests/sweep fingercap
	FC_BENCH_ZONOTOPE=$(B)bench_zonotope.txt ./$(B)tests/bench
	./$(B)tests/sweep --cases $(SWEEP_CASES) --seed $(SWEEP_SEED) --bench
	FINGERCAP=./fingercap bash tests/bench_population.sh
	FINGERCAP=./fingercap bash tests/bench_commands.sh
	@$(MAKE) --no-print-directory $(B)src/libfingercap.so
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="python3-scipy python3-cvxopt" > /dev/null 2>&1 || true
	FC_BENCH_ZONOTOPE=$(B)bench_zonotope.txt FINGERCAP_LIB=$(CURDIR)/$(B)src/libfingercap.so \
	  /usr/bin/python3 tests/bench_python.py python
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="libmujoco-dev" > /dev/null 2>&1 || true
	@if [ -f /usr/include/mujoco/mujoco.h ] && $(MAKE) --no-print-directory $(B)tests/bench_mujoco > /dev/null; then \
	  ./$(B)tests/bench_mujoco; else echo "bench: mujoco skipped (libmujoco-dev is not installed, or did not build)"; fi
	node tests/browser/explore.mjs --bench

# the solver's instructions a solve (valgrind's callgrind): steady where times on a shared machine are not
bench-instr:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory install-pkgs PKGLIST="valgrind"
	@$(MAKE) --no-print-directory $(B)tests/bench_instr
	BENCH_INSTR=$(CURDIR)/$(B)tests/bench_instr bash tests/bench_instr.sh
