#!/bin/bash
# bench_population.sh: the population engine's figures (make bench), each measured in this run:
# fingers per second on one thread, two threads and two MPI ranks (the parallel efficiencies
# against the one-thread rate; each time the faster of two runs), a Saltelli design's time on two
# cores, and the peak memory.
# Prints "bench: NAME VALUE UNIT" lines.
set -e
FC=${FINGERCAP:-./fingercap}
D=$(mktemp -d /tmp/fc_bench_pop_XXXXXX)
trap 'rm -rf "$D"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none

# ten parameters (each around the human set's value), the flexed posture's exact static palmar maximum and the coupling slope
params() {
  cat <<'P'
[param P.mcp]
dist = normal 12 1.2 9..15
[param P.pip]
dist = normal 6.5 0.65 4.5..8.5
[param ID.mcp]
dist = uniform 1.5..2.5
[param IP.mcp]
dist = uniform 3..5
[param L.mcp]
dist = uniform 6..8
[param joint.mcp.K]
dist = lognormal 580 0.3
[param joint.pip.K]
dist = lognormal 290 0.3
[param joint.dip.K]
dist = lognormal 120 0.3
[param ED.fmax]
dist = normal 87.9 10 60..110
[param FDP.fmax]
dist = normal 143.5 14 100..190
[output palmar]
kind = maxforce
direction = palmar
posture = flexed
[output slope]
kind = coupling_slope
P
}
pop() { printf '[population]\nname = b\nmodel = human\nfingers = %s\nseed = 1\nthreads = 1\n' "$1"; params; }

calc() { awk "BEGIN { print $* }"; }
secs() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null; t1=$(date +%s.%N); calc "$t1 - $t0"; }
# the faster of two runs (each run writes over the last's output): single runs of one binary on this
# shared machine differ by up to 1.8x, the reference runs as much as the parallel ones
best2() { local a b; a=$(secs "$@"); b=$(secs "$@"); awk "BEGIN { a = $a; b = $b; print (a < b ? a : b) }"; }

# enough fingers (about 15 s on one thread) that a run is at scale: mpirun's start (about 0.4 s),
# in the two-rank time, is then a few per cent of it. The count comes from a 1000-finger run's rate
# on this machine (5000 at least): a fixed count sized for a slower machine let the start weigh 10 %
pop 1000 > "$D/p.ini"
N=$(calc "int(15 * 1000 / $(secs "$FC" population "$D/p.ini" --out "$D/t0" --threads 1 --force) / 1000 + 0.5) * 1000")
[ "$N" -ge 5000 ] || N=5000
printf 'bench: population_fingers %s (about 15 s on one thread here)\n' "$N"
pop $N > "$D/p.ini"
t1=$(best2 "$FC" population "$D/p.ini" --out "$D/t1" --threads 1 --force)
t2=$(best2 "$FC" population "$D/p.ini" --out "$D/t2" --threads 2 --force)
r1=$(calc "$N / $t1"); r2=$(calc "$N / $t2")
printf 'bench: population_fingers_per_s_1t %.1f 1/s\n' "$r1"
printf 'bench: population_fingers_per_s_2t %.1f 1/s\n' "$r2"
printf 'bench: population_efficiency_2t %.0f %%\n' "$(calc "100 * $r2 / (2 * $r1)")"
# the machine's own ceiling for two-way parallel work: two independent one-thread runs at once
# against one alone (the two cores of a virtual machine share a physical core's resources or a
# cache, so that no two-way run here reaches 100 %)
pair() { "$FC" population "$D/p.ini" --out "$D/c1" --threads 1 --force > /dev/null & "$FC" population "$D/p.ini" --out "$D/c2" --threads 1 --force > /dev/null; wait; }
tp=$(best2 pair)
ceil=$(calc "100 * $t1 / $tp")
printf 'bench: machine_two_process_efficiency %.0f %% (two independent one-thread runs at once against one alone: the ceiling of a two-way run here)\n' "$ceil"
if command -v mpirun > /dev/null && "$FC" --version | grep -q "mpi yes"; then
  tm=$(best2 mpirun --oversubscribe -np 2 "$FC" population "$D/p.ini" --out "$D/m2" --threads 1 --force)
  rm=$(calc "$N / $tm")
  printf 'bench: population_fingers_per_s_2ranks %.1f 1/s\n' "$rm"
  e2=$(calc "100 * $rm / (2 * $r1)")
  printf 'bench: population_efficiency_2ranks %.0f %% (target >= 90; the whole mpirun, its start included)\n' "$e2"
  printf 'bench: population_efficiency_2ranks_of_ceiling %.0f %% (the same against the two independent runs)\n' "$(calc "100 * $e2 / $ceil")"
  cmp -s <(grep -v '^#' "$D/t1/fingers.csv") <(grep -v '^#' "$D/m2/fingers.csv") && echo "bench: population_2ranks_identical yes" || echo "bench: population_2ranks_identical NO"
else
  echo "bench: population_fingers_per_s_2ranks (not built with MPI)"
fi

# Saltelli with N base samples over the ten parameters: N (10 + 2) evaluations on two cores
S=500
{ printf '[population]\nname = s\nmodel = human\nfingers = 1\nseed = 1\nthreads = 2\n'; params; printf '[sobol]\nsamples = %s\nbootstrap = 100\n' $S; } > "$D/s.ini"
ts=$(secs "$FC" population "$D/s.ini" --out "$D/s")
printf 'bench: sobol_n%s_s %.1f s (%s evaluations, two threads)\n' $S "$ts" $((S * 12))
if [ "${FC_BENCH_FULL:-0}" = 1 ]; then
  # the whole design: N = 10^4 base samples, 1.2e5 evaluations (about 2 minutes on two cores)
  { printf '[population]\nname = s\nmodel = human\nfingers = 1\nseed = 1\nthreads = 2\n'; params; printf '[sobol]\nsamples = 10000\nbootstrap = 100\n'; } > "$D/s4.ini"
  ts4=$(secs "$FC" population "$D/s4.ini" --out "$D/s4")
  printf 'bench: sobol_1e5_s %.0f s (N = 10^4, 1.2e5 evaluations, two threads: measured)\n' "$ts4"
else
  printf 'bench: sobol_1e5_s %.0f s (N = 10^4, 1.2e5 evaluations: extrapolated from N = %s, the time being linear in the rows; FC_BENCH_FULL=1 measures it, about 2 minutes)\n' "$(calc "$ts * 10000 / $S")" $S
fi

# peak memory: the per-finger tables are streamed; what grows is one double per finger and output
rss() { python3 -c 'import resource,subprocess,sys; subprocess.run(sys.argv[1:],stdout=subprocess.DEVNULL,check=True); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$@"; }
mem_pop() { printf '[population]\nname = m\nmodel = human\nfingers = %s\nseed = 1\nthreads = 2\n[param P.mcp]\ndist = uniform 10..14\n[output slope]\nkind = coupling_slope\n' "$1"; }
mem_pop 2000 > "$D/m1.ini"; mem_pop 20000 > "$D/m2.ini"
k1=$(rss "$FC" population "$D/m1.ini" --out "$D/mm1"); k2=$(rss "$FC" population "$D/m2.ini" --out "$D/mm2")
printf 'bench: population_peak_rss_2e3_MB %.1f MB\n' "$(calc "$k1 / 1024")"
printf 'bench: population_peak_rss_2e4_MB %.1f MB\n' "$(calc "$k2 / 1024")"
# what grows with the fingers: one double per finger and output (for the percentiles), and as
# many again while they are sorted; the rest is streamed. 10^6 fingers: measured with
# FC_BENCH_FULL=1 (about 16 minutes on two cores), else the 2e4 run's peak plus that
if [ "${FC_BENCH_FULL:-0}" = 1 ]; then
  mem_pop 1000000 > "$D/m6.ini"
  k6=$(rss "$FC" population "$D/m6.ini" --out "$D/mm6")
  printf 'bench: population_peak_rss_1e6_MB %.1f MB (target < 200; a 10^6-finger run, measured)\n' "$(calc "$k6 / 1024")"
else
  printf 'bench: population_peak_rss_1e6_MB %.0f MB (target < 200; the peak of the 2e4 run plus 16 bytes per finger and output for the 980000 more: an estimate; FC_BENCH_FULL=1 runs it)\n' "$(calc "$k2 / 1024 + 16 * 980000 / 1048576")"
fi
