"""bench_python.py: the Python package's calls per call (make bench): Model.forces at the flexed
posture, the default and one set, beside the C library's own call timed in the same run by
bench.c; Model.solve one load, and Model.solve_many of 10^4 loads per row. Medians."""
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
