# fuzz.mk: every parser under AFL++ (make fuzz).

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
