#!/usr/bin/python3
"""Speed-versus-accuracy chart of `diskgrav accuracy` JSON: one panel per disk, x = solve seconds,
y = relative L2 error of Phi, one line per Cartesian kernel and per cylindrical method (cold start), a
point per resolution (labelled with the Cartesian n it is matched to).
Usage: plot_accuracy.py accuracy.json accuracy.png"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
doc = json.load(open(src))
rows = doc["rows"]
disks = list(dict.fromkeys(r["disk"] for r in rows))
# One line per solver and kernel (Cartesian) or method (cylindrical).
def label(r):
    return r["kernel"] if r.get("solver", "cartesian") == "cartesian" else "cylindrical " + r["kernel"]


kernels = list(dict.fromkeys(label(r) for r in rows))
cols = min(4, len(disks))
nrows = math.ceil(len(disks) / cols)
fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.6 * nrows), squeeze=False)
colors = dict(zip(kernels, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
for ax, disk in zip(axes.flat, disks):
    for k in kernels:
        pts = sorted((r["n"], r["solve_seconds"], r["phi_l2"]) for r in rows if r["disk"] == disk and label(r) == k)
        if not pts:
            continue
        style = "s--" if k.startswith("cylindrical") else "o-"
        ax.loglog([p[1] for p in pts], [p[2] for p in pts], style, color=colors[k], label=k, ms=4)
        for n, t, e in pts:
            ax.annotate(str(n), (t, e), fontsize=6, xytext=(2, 2), textcoords="offset points")
    ax.set_title(disk, fontsize=10)
    ax.set_xlabel("solve seconds (potential)")
    ax.set_ylabel("relative L2 error of Phi")
    ax.grid(True, which="both", alpha=0.3)
for ax in list(axes.flat)[len(disks):]:
    ax.axis("off")
handles = [plt.Line2D([], [], color=colors[k], marker="s" if k.startswith("cyl") else "o",
                      ls="--" if k.startswith("cyl") else "-", ms=4, label=k) for k in kernels]
fig.legend(handles=handles, loc="lower right", fontsize=9, title="Cartesian kernel / cylindrical method",
           bbox_to_anchor=(0.98, 0.06))
prov = doc.get("provenance", {})
fig.suptitle(f"Speed vs accuracy ({prov.get('threads', '?')} threads, "
             f"{prov.get('cpu_model', '')}, commit {str(prov.get('git_commit', ''))[:10]})", fontsize=9)
fig.tight_layout()
fig.savefig(dst + ".tmp.png", dpi=120)
import os  # noqa: E402

os.replace(dst + ".tmp.png", dst)
