#!/bin/bash
# names.sh: every function (and object) the library exports starts with its file's first word
# (fc_forces_write in src/analysis/forces/fc_forces_io.c starts with fc_forces; in src/analysis/
# that word is the folder's name), or is one of the families the "Names" section of docs/layout.md lists
# with a reason (its lines "- `FILE`: `PATTERN`, `PATTERN` ..."). Reads the objects of the plain
# build (build/, or $1). Exit 1, naming each other export.
cd "$(dirname "$0")/.." || exit 2
B=${1:-build}
declare -A allow
while IFS= read -r line; do
  f=$(sed -n 's/^- `\(src\/[^`]*\)`: .*/\1/p' <<<"$line")
  [ -n "$f" ] || continue
  allow[$f]="${allow[$f]} $(grep -o '`fc_[a-z0-9_]*\*\?`\|`fingercap_\*`' <<<"${line#*: }" | tr -d '`' | tr '\n' ' ')"
done < <(sed -n '/^### Names/,/^## /p' docs/layout.md)
bad=0
n=0
for src in src/core/*.c src/adapters/*.c src/adapters/*.cpp src/analysis/*/*.c src/api/*.c; do
  o="$B/${src%.*}.o"
  [ -f "$o" ] || continue
  stem=$(basename "${src%.*}")
  case "$src" in
    src/analysis/*) w="fc_$(basename "$(dirname "$src")")" ;;
    *) w=$(sed -E 's/^(fc_[a-z0-9]+).*/\1/' <<<"$stem") ;;
  esac
  for s in $(nm -g --defined-only "$o" | awk '$2 ~ /^[TDRB]$/ {print $3}' | grep -v '^_Z\|^DW\.'); do
    n=$((n + 1))
    [[ $s == "$w" || $s == "$w"_* ]] && continue
    ok=0
    for p in ${allow[$src]}; do [[ $s == $p ]] && ok=1; done
    [ $ok = 1 ] || { echo "names: $src exports $s, which neither starts with ${w}_ nor is listed in the Names section of docs/layout.md"; bad=1; }
  done
done
[ $bad = 0 ] && echo "names: the $n exports start with their file's first word or are listed families"
exit $bad
