#!/bin/sh
# replay.sh FUZZ: every seed of tests/fuzz/corpus replayed through the harness FUZZ (a plain or
# sanitized build: `make check` replays them, so each seed runs under the sanitizers and no seed
# is refused where it should reach its reader's end), from the repository's top folder. Each
# must exit 0; a harness that ran no input exits 3 and fails here.
fz=${1:?usage: replay.sh FUZZ}
n=0
bad=0
for d in tests/fuzz/corpus/*/; do
  t=$(basename "$d")
  for f in "$d"*; do
    n=$((n + 1))
    if ! timeout 60 "$fz" "$t" < "$f" > /dev/null 2> /tmp/fc_replay_$$.txt; then
      echo "fuzz seed $t/$(basename "$f"): the harness failed:"; tail -5 /tmp/fc_replay_$$.txt
      bad=$((bad + 1))
    fi
  done
done
rm -f /tmp/fc_replay_$$.txt
echo "fuzz seeds: $n replayed, $bad failed"
[ "$bad" = 0 ]
