#!/bin/sh
# scan_outputs.sh [DIR]: every table, report and JSON file under DIR (default outputs/) holds only
# finite numbers: no field or word "nan", "inf" or "infinity" (any case, any sign) outside a
# table's comment lines. Lists each offending line and exits 1; exits 0 when all is clean.
dir=${1:-outputs}
[ -d "$dir" ] || { echo "scan_outputs: $dir: no such folder (run make run first)" >&2; exit 2; }
bad=0
pat='(^|[^A-Za-z0-9_])[-+]?(nan|inf|infinity)($|[^A-Za-z0-9_])'
for f in $(find "$dir" -type f \( -name '*.csv' -o -name '*.md' -o -name '*.json' -o -name '*.txt' -o -name '*.ini' \) | sort); do
  case "$f" in
    *.csv) hits=$(grep -v '^#' "$f" | grep -niE "$pat" | head -3) ;;
    *) hits=$(grep -niE "$pat" "$f" | head -3) ;;
  esac
  if [ -n "$hits" ]; then echo "$f:"; echo "$hits" | sed 's/^/  /'; bad=1; fi
done
n=$(find "$dir" -type f | wc -l)
if [ $bad = 0 ]; then echo "scan_outputs: $n files under $dir/, no non-finite number"; fi
exit $bad
