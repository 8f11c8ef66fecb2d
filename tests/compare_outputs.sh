#!/bin/bash
# tests/compare_outputs.sh A B: two outputs/ folders (make run of two commits) compared file by file
# apart from provenance: text files without their provenance lines (version, command line,
# checksum) and the wall-clock times a report states, PNG images by their decoded pixels. Lists
# every file that differs or exists on one side only; exit status 1 if any does.
set -u
A=$(cd "$1" && pwd) B=$(cd "$2" && pwd)
bad=0
strip() { grep -v -e 'command' -e '^# fingercap' -e 'fingercap [0-9]' -e 'fnv1a64' "$1" | sed -E 's/ [0-9.]+ s\.$/ (time) s./'; }
pixels() {
  python3 - "$1" <<'PY'
import sys, struct, zlib, hashlib
d = open(sys.argv[1], 'rb').read(); i = 8; z = b''
while i < len(d):
    n = struct.unpack('>I', d[i:i + 4])[0]
    if d[i + 4:i + 8] == b'IDAT': z += d[i + 8:i + 8 + n]
    i += 12 + n
sys.stdout.write(hashlib.sha256(zlib.decompress(z)).hexdigest())
PY
}
while IFS= read -r f; do
  if [ ! -f "$B/$f" ]; then echo "only in $A: $f"; bad=1; continue; fi
  case "$f" in
    *.png) [ "$(pixels "$A/$f")" = "$(pixels "$B/$f")" ] || { echo "pixels differ: $f"; bad=1; } ;;
    */.fingercap-output) ;;
    *) cmp -s <(strip "$A/$f") <(strip "$B/$f") || { echo "differs: $f"; bad=1; } ;;
  esac
done < <(cd "$A" && find . -type f | sort)
while IFS= read -r f; do [ -f "$A/$f" ] || { echo "only in $B: $f"; bad=1; }; done < <(cd "$B" && find . -type f | sort)
[ $bad = 0 ] && echo "compare_outputs: the same apart from provenance"
exit $bad
