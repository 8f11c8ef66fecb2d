#!/bin/sh
# dict.sh TARGET: an AFL++ dictionary for a fuzz target, from its seeds (every section name, key and
# word they hold) and the tokens every reader must refuse or take apart (non-decimal numbers,
# ranges, delimiters); written to stdout. Made afresh by `make fuzz`, so it follows the seeds.
t=$1
[ -d tests/fuzz/corpus/"$t" ] || { echo "dict.sh: no seeds for $t" >&2; exit 2; }
cat tests/fuzz/corpus/"$t"/* | LC_ALL=C tr -c 'A-Za-z0-9_.:/+-' '\n' | LC_ALL=C grep -E '^[A-Za-z_/-][A-Za-z0-9_.:/+-]{1,40}$' |
  LC_ALL=C sort -u | head -400 | sed 's/.*/"&"/'
for tok in '[' ']' '=' ' = ' '..' ',' '#' ';' '\n' '0x1p2' 'nan' 'inf' '-1e308' '1e308' '1e-300' '%00' '%2e%2e/' \
  '\r\n' 'HTTP/1.1' 'Host: ' 'Origin: ' '===' '=== s0/' '=== s1/'; do
  printf '"%s"\n' "$tok"
done
