"""bench_python.py: the Python package's calls per call (make bench): Model.forces at the flexed
posture, the default and one set, beside the C library's own call timed in the same run by
bench.c; Model.solve one load, and Model.solve_many of 10^4 loads per row; pycapacity's zonotope
method on the compliant map bench.c timed, where pycapacity can be imported. Medians."""
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, sys.argv[1] if len(sys.argv) > 1 else "python")
import fingercap  # noqa: E402


def median_s(f, n):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


m = fingercap.Model("human")
f_def = median_s(lambda: m.forces("flexed"), 40)
f_exact0 = median_s(lambda: m.forces("flexed", exact=False), 40)
one = median_s(lambda: m.solve(start="flexed", FDP="weight:10"), 400)
w = np.full((10000, len(m.tendons)), np.nan)
w[:, m.tendons.index("FDP")] = np.linspace(1, 30, 10000)
w[:, m.tendons.index("ED")] = 2
many = median_s(lambda: m.solve_many(w, start="flexed"), 3)
print(f"bench: python_forces_default_ms {f_def * 1e3:.3f} ms (Model.forces('flexed'); compare api_forces_default_ms)")
print(f"bench: python_forces_exact0_ms {f_exact0 * 1e3:.3f} ms (exact=False; compare api_forces_exact0_ms)")
print(f"bench: python_solve_us {one * 1e6:.1f} us (Model.solve, one load)")
print(f"bench: python_solve_many_us {many / 1e4 * 1e6:.2f} us a row (10^4 loads in one call; ratio to one solve "
      f"{one / (many / 1e4):.0f})")

# pycapacity's zonotope method (Gouttefarde and Krut's hyperplane shift method, then the vertices
# from the half-spaces through scipy's qhull) on the compliant force map bench.c used for
# zonotope_us in this run, where pycapacity can be imported (installed, or a source tree named by
# PYCAPACITY_SRC: it is not in Debian); checked to be the same polytope first
zfile = os.environ.get("FC_BENCH_ZONOTOPE")
if os.environ.get("PYCAPACITY_SRC"):
    sys.path.insert(0, os.environ["PYCAPACITY_SRC"])
try:
    from pycapacity import algorithms as pyc  # noqa: E402
except Exception as e:  # pycapacity, or one of its imports (cvxopt), missing
    pyc = None
    print(f"bench: pycapacity skipped ({type(e).__name__}: {e})")
if pyc is not None and zfile and os.path.exists(zfile):
    with open(zfile) as f:
        rows = [ln.split() for ln in f if not ln.startswith("#")]
    nt = int(rows[0][0])
    A = np.array([[float(x) for x in r] for r in rows[1:4]])
    lo, hi = np.array([float(x) for x in rows[4]]), np.array([float(x) for x in rows[5]])
    f0 = np.array([float(x) for x in rows[6]])
    t_ours = float(rows[7][0])
    ours = np.array([[float(x) for x in r] for r in rows[9:9 + int(rows[8][0])]]) - f0

    def pyc_zonotope():
        H, d = pyc.hyper_plane_shift_method(A, lo, hi)
        return pyc.hspace_to_vertex(H, d)

    V, _ = pyc_zonotope()
    u = np.random.default_rng(1).normal(size=(500, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    dev = np.max(np.abs((u @ V).max(axis=1) - (u @ ours.T).max(axis=1)))
    t_pyc = median_s(pyc_zonotope, 50)
    print(f"bench: pycapacity_zonotope_ms {t_pyc * 1e3:.3f} ms (hyper_plane_shift_method + hspace_to_vertex on the "
          f"compliant map of zonotope_us; the same polytope: supports within {dev:.1e} N over 500 directions)")
    print(f"bench: ratio_pycapacity_to_zonotope {t_pyc / t_ours:.1f} x (target 10)")
