#!/usr/bin/python3
"""Speed-versus-accuracy chart of `diskgrav accuracy` JSON: two panels per disk (the Cartesian kernels;
the cylindrical methods, cold start), x = solve seconds, y = relative L2 error of Phi, one line per
kernel or method, a point per resolution (labelled with the Cartesian n it is matched to).
Usage: plot_accuracy.py accuracy.json accuracy.png"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from dgplot.charts import save  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
doc = json.load(open(src))
rows = doc["rows"]
disks = list(dict.fromkeys(r["disk"] for r in rows))
# One line per solver and kernel (Cartesian) or method (cylindrical).
def label(r):
    return r["kernel"] if r.get("solver", "cartesian") == "cartesian" else "cylindrical " + r["kernel"]


kernels = list(dict.fromkeys(label(r) for r in rows))
# Two panels per disk (a column): the Cartesian kernels above, the cylindrical methods below, the same
# axes, so that no panel holds more than about six lines (dgplot.charts).
families = ["Cartesian kernels", "cylindrical methods"]
cols = min(4, len(disks))
nrows = math.ceil(len(disks) / cols)
fig, axes = plt.subplots(2 * nrows, cols, figsize=(4.2 * cols, 3.2 * 2 * nrows), squeeze=False)
panel = {}
for i, disk in enumerate(disks):
    top, bottom = axes[2 * (i // cols)][i % cols], axes[2 * (i // cols) + 1][i % cols]
    bottom.sharex(top)
    bottom.sharey(top)
    panel[(families[0], disk)], panel[(families[1], disk)] = top, bottom
for ax in list(axes.flat):
    if ax not in panel.values():
        ax.axis("off")
colors = dict(zip(kernels, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
for disk in disks:
    for k in kernels:
        pts = sorted((r["n"], r["solve_seconds"], r["phi_l2"]) for r in rows if r["disk"] == disk and label(r) == k)
        if not pts:
            continue
        cyl = k.startswith("cylindrical")
        ax = panel[(families[cyl], disk)]
        ax.loglog([p[1] for p in pts], [p[2] for p in pts], "s--" if cyl else "o-", color=colors[k], label=k, ms=4)
        for n, t, e in pts:
            ax.annotate(str(n), (t, e), fontsize=6, xytext=(2, 2), textcoords="offset points")
    for family in families:
        ax = panel[(family, disk)]
        ax.set_title(f"{disk}: {family}", fontsize=9)
        ax.set_xlabel("solve seconds (potential)")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylabel("relative L2 error of Phi")
        ax.legend(fontsize=6)
prov = doc.get("provenance", {})
fig.suptitle(f"Speed vs accuracy ({prov.get('threads', '?')} threads, "
             f"{prov.get('cpu_model', '')}, commit {str(prov.get('git_commit', ''))[:10]})", fontsize=9)
fig.tight_layout()
save(fig, dst, dpi=110)
