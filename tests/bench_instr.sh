#!/bin/bash
# bench_instr.sh: instructions a solve (valgrind's callgrind, counting inside the solving function
# only) for the solver's workloads of tests/bench.c: from rest, warm from a far start, along a path,
# from a neighbouring finger, and six sensitivities of a state. Prints "bench: NAME VALUE UNIT" lines.
set -e
BIN=${BENCH_INSTR:-./tests/bench_instr}
D=$(mktemp -d /tmp/fc_bench_instr_XXXXXX)
trap 'rm -rf "$D"' EXIT
for mode in cold far path neighbour sens; do
  case $mode in cold) fn=fc_solve ;; sens) fn=fc_sens_state ;; *) fn=fc_solve_warm ;; esac
  valgrind --tool=callgrind --callgrind-out-file="$D/cg.out" --toggle-collect="$fn" "$BIN" "$mode" > "$D/out" 2> "$D/err"
  ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$D/err")
  n=$(sed -n 's/^\(solves\|states\) \([0-9]*\).*/\2/p' "$D/out")
  it=$(sed -n 's/.*, \([0-9.]*\) iterations/\1/p' "$D/out")
  printf 'bench: instructions_%s %.1f k (a %s; %s)\n' "$mode" "$(awk "BEGIN { print $ir / $n / 1000 }")" \
    "$([ $mode = sens ] && echo 'state, six parameters' || echo solve)" "$([ -n "$it" ] && echo "$it Newton iterations" || echo "$fn")"
done
