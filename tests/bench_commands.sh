#!/bin/bash
# bench_commands.sh: whole commands beside their kernels, each a ratio from this run: reach end to end
# (tables and figures written) against the same reach computing only (--json, nothing written), on 1
# and 2 threads; forces end to end (--out: tables, report and figures; --json: nothing written)
# against the forces computing alone (--json --samples 0: the tangent and exact sets, no nonlinear
# samples); the solve command end to end (process start included), the median of runs.
set -euo pipefail
exe=${FINGERCAP:-./fingercap}
tmp=$(mktemp -d /tmp/fc_bench_cmd_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# a command's wall time in seconds (bash's clock: no process of its own inside the interval)
t() { local s e; s=$EPOCHREALTIME; "$@" > /dev/null 2>&1; e=$EPOCHREALTIME; echo "$e - $s" | bc -l; }
median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
for th in 1 2; do
  for n in 100000 1000000; do
    full=$(t "$exe" reach --samples $n --threads $th --out "$tmp/r$n" --force)
    kern=$(t "$exe" reach --samples $n --threads $th --json)
    printf 'bench: reach_%d_%dt_end_to_end_s %.2f s (computing alone %.2f s, %.0f %% of it: ratio %.2f; the target: at most 1.5 x + 0.3 s)\n' \
      $n $th "$full" "$kern" "$(echo "100 * $kern / $full" | bc -l)" "$(echo "$full / $kern" | bc -l)"
  done
done
full=$(t "$exe" reach --samples 1000000 --threads 1 --table hdf5 --out "$tmp/rh" --force)
printf 'bench: reach_1000000_1t_hdf5_end_to_end_s %.2f s (the samples as samples.h5)\n' "$full"
fk=$(for i in 1 2 3; do t "$exe" forces --json --samples 0; done | median)
fj=$(for i in 1 2 3; do t "$exe" forces --json; done | median)
fo=$(for i in 1 2 3; do t "$exe" forces --out "$tmp/f" --force; done | median)
printf 'bench: forces_json_end_to_end_ms %.0f ms (the sets alone, --samples 0: %.0f ms; the rest is the nonlinear set'"'"'s samples)\n' \
  "$(echo "$fj * 1000" | bc -l)" "$(echo "$fk * 1000" | bc -l)"
printf 'bench: forces_out_end_to_end_ms %.0f ms (ratio to --json %.2f: the tables, report and figures)\n' \
  "$(echo "$fo * 1000" | bc -l)" "$(echo "$fo / $fj" | bc -l)"
# the solve command end to end as a program starts it (posix_spawn, as Python's subprocess and
# most launchers do), and from this shell's loop, whose fork of itself comes on top
spawn=$(/usr/bin/python3 - "$exe" <<'PY'
import os, statistics, sys, time
null = os.open(os.devnull, os.O_WRONLY)
ts = []
for _ in range(20):
    t0 = time.perf_counter()
    pid = os.posix_spawn(sys.argv[1], [sys.argv[1], "solve", "FDP=weight:10"], os.environ,
                         file_actions=[(os.POSIX_SPAWN_DUP2, null, 1), (os.POSIX_SPAWN_DUP2, null, 2)])
    os.waitpid(pid, 0)
    ts.append(time.perf_counter() - t0)
print(statistics.median(ts))
PY
)
solve=$(for i in $(seq 20); do t "$exe" solve FDP=weight:10; done | median)
printf 'bench: solve_command_ms %.1f ms (median of 20, started by posix_spawn, process start included; target 5; from a bash loop %.1f ms)\n' \
  "$(echo "$spawn * 1000" | bc -l)" "$(echo "$solve * 1000" | bc -l)"
