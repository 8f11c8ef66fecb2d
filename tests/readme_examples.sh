#!/bin/sh
# readme_examples.sh: the README's worked examples run as written: each block of its "Three worked
# examples" section that starts with "$ ./fingercap ..." is run from the top of the tree (its output
# folder removed first), must succeed, and must print every line the README shows under it.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
tmp=$(mktemp -d /tmp/fc_readme_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "README examples: FAIL: $*" >&2; exit 1; }
# the blocks: block N's command in $tmp/cmdN, the lines shown in $tmp/shownN
awk -v d="$tmp" '
  /^## Three worked examples/ { on = 1; next }
  /^## / && on { on = 0 }
  on && /^```/ { if (inb) { inb = 0; next } inb = 1; first = 1; next }
  on && inb && first { first = 0; if ($0 ~ /^\$ \.\/fingercap /) { n++; sub(/^\$ /, ""); print > (d "/cmd" n) } else inb = 0; next }
  on && inb && n { print > (d "/shown" n) }
' README.md
n=$(ls "$tmp" | grep -c '^cmd' || true)
[ "$n" -ge 3 ] || fail "found $n example commands in README.md, expected 3"
for c in "$tmp"/cmd*; do
  k=${c##*/cmd}
  cmd=$(cat "$c")
  out=$(echo "$cmd" | sed -n 's/.*--out \([^ ]*\).*/\1/p')
  [ -n "$out" ] && rm -rf "$out"
  sh -c "$cmd" > "$tmp/got$k" 2> "$tmp/err$k" || fail "'$cmd' failed: $(cat "$tmp/err$k")"
  while IFS= read -r line; do
    grep -qxF -- "$line" "$tmp/got$k" || fail "'$cmd' did not print the README's line: $line"
  done < "$tmp/shown$k"
  [ -n "$out" ] && rm -rf "$out"
  echo "README example $k: $(head -c 60 "$c")... as shown"
done
echo "README examples: passed ($n)"
