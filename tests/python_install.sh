#!/bin/sh
# python_install.sh: the Python package as a user installs it: `pip install ./python` into a fresh
# virtual environment (with the system's site packages, for Debian's numpy), offline (--no-index:
# nothing may be downloaded), then used from another folder: it solves, loads a fitted params.ini by
# its path and computes a paralysed force set, each equal to the command line's.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d /tmp/fc_pyinstall_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "python install test: FAIL: $*" >&2; exit 1; }
/usr/bin/python3 -m venv --system-site-packages "$tmp/venv" || fail "python3 -m venv (python3-venv)"
before=$(cd "$top" && git status --porcelain --ignored python 2>/dev/null | grep -v '__pycache__' || true)
"$tmp/venv/bin/pip" install -q --no-index --no-cache-dir "$top/python" > "$tmp/pip.log" 2>&1 || { cat "$tmp/pip.log"; fail "pip install ./python"; }
after=$(cd "$top" && git status --porcelain --ignored python 2>/dev/null | grep -v '__pycache__' || true)
[ "$before" = "$after" ] || fail "the install left files in python/: $after"
cd "$tmp"
"$tmp/venv/bin/python" - "$top" > "$tmp/py.txt" <<'PY' || fail "the installed package: $(cat "$tmp/py.txt")"
import json, os, subprocess, sys
top = sys.argv[1]
import fingercap
assert os.path.dirname(fingercap.__file__).startswith(sys.prefix), fingercap.__file__  # the installed copy
exe = os.path.join(top, "fingercap")
def cli(*a):
    return json.loads(subprocess.run([exe, *a], check=True, capture_output=True, text=True).stdout)
s = fingercap.Model.builtin("human").solve(start="flexed", FDP="weight:10")
ref = cli("solve", "--from", "flexed", "FDP=weight:10", "--json")
assert abs(s.angles_deg[1] - ref["q_deg"]["mcp"]) < 1e-9
r = fingercap.fit(os.path.join(top, "analysis", "calibration", "act-fit.ini"), quick=True, threads=2)
m = fingercap.Model.load(r.params)
f = m.forces("key_pinch", without="LUM,DI,PI")
rf = cli("forces", "--model", r.params, "--posture", "key_pinch", "--samples", "1", "--without", "LUM,DI,PI", "--json")
assert abs(f.compliant.volume_N3 - rf["compliant"]["volume_N3"]) <= 1e-9 * rf["compliant"]["volume_N3"]
print("solve mcp %.4f deg; fitted set %s; paralysed compliant volume %.6g N^3" % (s.angles_deg[1], m.checksum, f.compliant.volume_N3))
PY
echo "python install test: passed ($(cat "$tmp/py.txt"))"
