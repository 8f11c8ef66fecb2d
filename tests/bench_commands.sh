#!/bin/bash
# bench_commands.sh: whole commands beside their kernels, each a ratio from this run: reach end to end
# (tables and figures written) against the same reach computing only (--json, nothing written); the
# solve command end to end (process start included) against the solve's kernel, the median of runs.
set -euo pipefail
exe=${FINGERCAP:-./fingercap}
tmp=$(mktemp -d /tmp/fc_bench_cmd_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
t() { local s e; s=$(date +%s.%N); "$@" > /dev/null 2>&1; e=$(date +%s.%N); echo "$e - $s" | bc -l; }
median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
for n in 100000 1000000; do
  full=$(t "$exe" reach --samples $n --threads 1 --out "$tmp/r$n" --force)
  kern=$(t "$exe" reach --samples $n --threads 1 --json)
  printf 'bench: reach_%d_end_to_end_s %.2f s (computing alone %.2f s: ratio %.2f; the target: at most 1.5 x + 0.3 s)\n' \
    $n "$full" "$kern" "$(echo "$full / $kern" | bc -l)"
done
solve=$(for i in $(seq 20); do t "$exe" solve FDP=weight:10; done | median)
printf 'bench: solve_command_ms %.1f ms (median of 20, process start included)\n' "$(echo "$solve * 1000" | bc -l)"
