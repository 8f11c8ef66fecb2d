#!/bin/sh
# install_test.sh: make install into a staging folder (DESTDIR), then as a user of the install:
# the example program docs/example/solve.c built with `pkg-config --cflags --libs fingercap` and run
# (the library finds its data relative to its prefix, not the build folder), its answer equal to
# the command line's; the installed fingercap run from the staged prefix with the source tree out
# of reach; the man page there; make uninstall leaves nothing behind.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
stage=$(mktemp -d /tmp/fc_install_XXXXXX)
trap 'rm -rf "$stage"' EXIT
prefix=/opt/fingercap
fail() { echo "install test: FAIL: $*" >&2; exit 1; }
make -s -C "$top" install DESTDIR="$stage" PREFIX="$prefix" > "$stage/install.log" 2>&1 || { cat "$stage/install.log"; fail "make install"; }
root="$stage$prefix"
for f in bin/fingercap lib/libfingercap.so lib/libfingercap.so.0 include/fingercap.h lib/pkgconfig/fingercap.pc \
         share/man/man1/fingercap.1 share/fingercap/postures/flexed.ini share/fingercap/models/edc_eip.ini \
         share/fingercap/models/act-fit/params.ini share/fingercap/web/index.html share/fingercap/web/node_modules/three/build/three.module.js \
         share/doc/fingercap/model.md share/doc/fingercap/population.md share/doc/fingercap/README.md; do
  [ -e "$root/$f" ] || fail "$f not installed"
done
# the man page documents every command the program lists, each with its options, and groff reads it without a warning
man1="$root/share/man/man1/fingercap.1"
for c in $("$top/fingercap" --help | sed -n 's/^  fingercap \([a-z]*\) .*/\1/p'); do
  grep -q "^\.SS $c\$" "$man1" || fail "the man page has no section for $c"
done
[ "$(grep -c '^\.TP' "$man1")" -gt 100 ] || fail "the man page lists fewer than 100 options"
if command -v groff > /dev/null; then
  w=$(groff -man -Tutf8 -ww -z "$man1" 2>&1) || fail "groff: $w"
  [ -z "$w" ] || fail "groff warns about the man page: $w"
fi
# the soname
readelf -d "$root/lib/libfingercap.so" | grep -q 'SONAME.*libfingercap.so.0' || fail "no soname libfingercap.so.0"
# the example, built as a user builds it
export PKG_CONFIG_PATH="$root/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$stage"
cflags=$(pkg-config --cflags fingercap) libs=$(pkg-config --libs fingercap)
cc -std=c11 -Wall -Wextra -Werror "$top/docs/example/solve.c" $cflags $libs -o "$stage/solve" || fail "the example does not build with pkg-config"
# run it from elsewhere, so that no relative path of the source tree can help
cd "$stage"
out=$(LD_LIBRARY_PATH="$root/lib" ./solve) || fail "the example failed: $out"
ref=$("$top/fingercap" solve --from flexed FDP=weight:10 --json | sed -n 's/.*"mcp": \([-0-9.e]*\).*/\1/p' | head -1)
mcp=$(echo "$out" | sed -n 's/.*mcp \([-0-9.]*\) pip.*/\1/p')
awk -v a="$mcp" -v b="$ref" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-3) }' || fail "the example's MCP $mcp is not the command line's $ref"
# the typed call gives the same MCP angle
tmcp=$(echo "$out" | sed -n 's/^typed: mcp \([-0-9.]*\) deg.*/\1/p')
[ -n "$tmcp" ] || fail "the example's typed solve printed nothing"
awk -v a="$tmcp" -v b="$ref" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-3) }' || fail "the typed solve's MCP $tmcp is not the command line's $ref"
# the installed program finds its postures and models under its prefix
"$root/bin/fingercap" solve --from key_pinch --model act-fit FDP=weight:5 > "$stage/s.txt" || fail "the installed fingercap cannot find its postures or models"
grep -q "status: converged" "$stage/s.txt" || fail "the installed fingercap's solve"
# uninstall
make -s -C "$top" uninstall DESTDIR="$stage" PREFIX="$prefix" > /dev/null || fail "make uninstall"
left=$(find "$stage$prefix" -type f | wc -l)
[ "$left" = 0 ] || fail "make uninstall left $left files: $(find "$stage$prefix" -type f | head -3)"
echo "install test: passed (staged install, example via pkg-config: $out)"
