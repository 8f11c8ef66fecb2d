#!/bin/sh
# layers.sh: every file includes headers of its own layer or of the layers below it only:
#   src/core      the model core: the C library, GSL and inih, and its own headers
#   src/adapters  the outside libraries' adapters: the core's headers and its own
#   src/analysis  the analyses, one folder a concern (src/analysis/*/), one layer: the core's, the
#                 adapters' and the analysis folders' (and the public fingercap.h)
#   src/api       the public C API (src/fingercap.h): the analyses and everything below them
#   src/cli       the command line: everything
# (the build compiles each layer with only these include paths, so a wrong include also fails
# to build; this names it). Exit 1, listing each wrong include.
cd "$(dirname "$0")/.." || exit 2
bad=0
check() { # layer folder(s) (one word, blank-separated), allowed folders...
  layer=$1; shift
  for f in $(for d in $layer; do echo "$d"/*.c "$d"/*.cpp "$d"/*.h; done); do
    [ -e "$f" ] || continue
    for h in $(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$f"); do
      ok=0
      for d in $layer "$@"; do [ -e "$d/$h" ] && ok=1; done
      [ $ok = 1 ] || { echo "layers: $f includes \"$h\", which is not in $layer or below it"; bad=1; }
    done
  done
}
check src/core
check src/adapters src/core
ANALYSIS=$(ls -d src/analysis/*/ | sed 's:/$::' | tr '\n' ' ')
[ -z "$(ls src/analysis/*.c src/analysis/*.h 2>/dev/null)" ] || { echo "layers: source files directly in src/analysis (each belongs in its concern's folder)"; bad=1; }
check "$ANALYSIS" src/core src/adapters src
check src/api src/core src/adapters $ANALYSIS src
check src/cli src/core src/adapters $ANALYSIS src
# the core links the C library, GSL and inih only
if grep -lE '#include <(glpk|plplot|png|nlopt|microhttpd|CGAL|omp)' src/core/* 2>/dev/null; then echo "layers: the core includes an outside library beyond GSL and inih"; bad=1; fi
[ $bad = 0 ] && echo "layers: core <- adapters <- analysis <- api, cli, no include against the order"
exit $bad
