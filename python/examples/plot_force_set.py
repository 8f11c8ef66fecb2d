"""Plot the compliant and static fingertip force sets of the human index finger at the flexed
posture (three projections), with matplotlib:

    python3 python/examples/plot_force_set.py [OUT.png]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fingercap  # noqa: E402


def hull2(p):
    """the convex hull of points in the plane, in order (Andrew's monotone chain)"""
    pts = sorted(map(tuple, p))
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lo, hi = [], []
    for q in pts:
        while len(lo) >= 2 and cross(lo[-2], lo[-1], q) <= 0:
            lo.pop()
        lo.append(q)
    for q in reversed(pts):
        while len(hi) >= 2 and cross(hi[-2], hi[-1], q) <= 0:
            hi.pop()
        hi.append(q)
    return np.array(lo[:-1] + hi[:-1])


m = fingercap.Model.builtin("human")
f = m.forces("flexed", contact="pin")
fig, axes = plt.subplots(1, 3, figsize=(12, 4))
for ax, (i, j, name) in zip(axes, [(0, 1, "x-y"), (0, 2, "x-z"), (1, 2, "y-z")]):
    for s, colour, label in [(f.compliant, "tab:blue", "compliant"), (f.torque_map, "tab:orange", "static (torque map)")]:
        if s is None:
            continue
        h = hull2(s.vertices_N[:, [i, j]])
        ax.fill(h[:, 0], h[:, 1], alpha=0.3, color=colour, label=label)
    ax.set_xlabel("f_%s (N)" % "xyz"[i]); ax.set_ylabel("f_%s (N)" % "xyz"[j]); ax.set_title(name); ax.set_aspect("equal")
axes[0].legend()
fig.suptitle("fingercap %s, model %s (%s): %s" % (fingercap.version(), m.name, m.checksum, f.command), fontsize=8)
out = sys.argv[1] if len(sys.argv) > 1 else "force_set.png"
fig.savefig(out, dpi=120, metadata={"Software": "fingercap %s" % fingercap.version(), "Comment": f.command})
print(out)
