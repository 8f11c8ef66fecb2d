# fuzz.mk: every parser under AFL++ with AddressSanitizer (make fuzz).

# fuzzing (AFL++, persistent mode): every parser's harness (tests/fuzz/fuzz.c) built with
# afl-clang-fast and ASan (AFL_USE_ASAN=1) under build/fuzz/, run FUZZ_SECONDS per target from the
# seed corpus of tests/fuzz/corpus/TARGET/ with a dictionary made from those seeds
# (tests/fuzz/dict.sh); prints each target's executions and new paths, and fails when a target
# found a crash or a hang (kept in build/fuzz/out/TARGET/default/crashes, hangs), ran no input, or
# found no new path (a harness that stops at its set-up tests nothing). A crash replays with any
# build: build/fuzz/tests/fuzz/fuzz TARGET < FILE (run from the repository's top folder).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := params posture analysis bounds protocol design fit fitcsv population specimens checkpoint shards \
  options spec request wsframe http
# merging writes the whole run's tables, report and figures per input: six times the time
FUZZ_SLOW := shards
fuzz:
	@$(MAKE) --no-print-directory tool-deps web-deps
	@[ -f build/fuzz/.asan ] || { rm -rf build/fuzz; mkdir -p build/fuzz; touch build/fuzz/.asan; }
	@AFL_USE_ASAN=1 $(MAKE) --no-print-directory B=build/fuzz/ CC=afl-clang-fast LINK=afl-clang-fast++ OPENMP= build/fuzz/tests/fuzz/fuzz
	@fail=0; for t in $(FUZZ_TARGETS); do \
	  secs=$(FUZZ_SECONDS); case " $(FUZZ_SLOW) " in *" $$t "*) secs=$$(( $(FUZZ_SECONDS) * 6 ));; esac; \
	  rm -rf build/fuzz/out/$$t; mkdir -p build/fuzz/out; \
	  sh tests/fuzz/dict.sh $$t > build/fuzz/out/$$t.dict || { fail=1; continue; }; \
	  AFL_SKIP_CPUFREQ=1 AFL_NO_UI=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_AFFINITY=1 \
	    afl-fuzz -V $$secs -t 2000 -m none -x build/fuzz/out/$$t.dict -i tests/fuzz/corpus/$$t -o build/fuzz/out/$$t \
	    -- build/fuzz/tests/fuzz/fuzz $$t > build/fuzz/out/$$t.log 2>&1 \
	    || { echo "fuzz $$t: afl-fuzz failed (build/fuzz/out/$$t.log)"; tail -5 build/fuzz/out/$$t.log; fail=1; continue; }; \
	  st=build/fuzz/out/$$t/default/fuzzer_stats; \
	  execs=$$(sed -n 's/^execs_done *: *//p' $$st); \
	  found=$$(sed -n 's/^corpus_found *: *//p' $$st); \
	  seeds=$$(ls tests/fuzz/corpus/$$t | wc -l); \
	  crashes=$$(ls build/fuzz/out/$$t/default/crashes 2>/dev/null | grep -vc README); \
	  hangs=$$(ls build/fuzz/out/$$t/default/hangs 2>/dev/null | wc -l); \
	  echo "fuzz $$t: $$execs inputs in $$secs s with ASan, $$found new paths from $$seeds seeds, $$crashes crashes, $$hangs hangs"; \
	  [ "$$crashes" = 0 ] && [ "$$hangs" = 0 ] || fail=1; \
	  [ "$${execs:-0}" -gt 0 ] && [ "$${found:-0}" -gt 0 ] || { echo "fuzz $$t: ran no input or found no new path: it tests nothing"; fail=1; }; \
	done; exit $$fail
