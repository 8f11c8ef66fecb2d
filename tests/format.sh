#!/bin/sh
# format.sh: the tree's C and C++ as clang-format (.clang-format) writes them; exit 1 naming each
# file that differs (clang-format -i FILE mends it), 2 when clang-format is missing (make deps).
cd "$(dirname "$0")/.." || exit 2
command -v clang-format > /dev/null || { echo "format: clang-format is missing (make deps installs it)"; exit 2; }
bad=0
for f in $(git ls-files 'src/*.c' 'src/*.h' 'src/*.cpp' 'tests/*.c' 'tests/*.h' 'docs/*.c' 2>/dev/null ||
           find src tests docs -name '*.[ch]' -o -name '*.cpp'); do
  clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || { echo "format: $f differs from clang-format's (clang-format -i $f)"; bad=1; }
done
long=$(for f in $(git ls-files 'src/*.c' 'src/*.h' 'src/*.cpp' 'tests/*.c' 'tests/*.h' 'docs/*.c'); do
  awk -v f="$f" 'length($0) > 120 { print f ":" FNR }' "$f"; done)
[ -z "$long" ] || { echo "format: lines over 120 columns:"; echo "$long"; bad=1; }
[ $bad = 0 ] && echo "format: every C file as clang-format writes it, no line over 120 columns"
exit $bad
