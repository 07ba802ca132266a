#!/usr/bin/python3
"""The key accuracy table from results/accuracy/accuracy.json: both solvers head to head at the same
cell size (the largest n the cylindrical rows reach, on the matched grid), for the disks and the
kernels/methods a user chooses between (Phi L2, force p90, observed orders, solve seconds), written to
summary.md (atomically) and nowhere else; scripts/readme-table copies it into the README on request.
Usage: summarize_accuracy.py accuracy.json summary.md"""
import json
import math
import os
import sys

if len(sys.argv) != 3:
    sys.exit(__doc__)
src, dst = sys.argv[1:3]
doc = json.load(open(src))
rows = doc["rows"]
nmax = max(r["n"] for r in rows)


def fmt_order(o):
    return "" if o is None or (isinstance(o, float) and math.isnan(o)) else f"{o:.2f}"


DISKS = ["clumps", "gaussian", "maclaurin", "uniform"]
CHOICES = [("cartesian", "paper"), ("cartesian", "integrated"), ("cartesian", "lattice"),
           ("cylindrical", "sor o2"), ("cylindrical", "direct o2"), ("cylindrical", "direct o8")]
cyl_ns = [r["n"] for r in rows if r.get("solver") == "cylindrical"]
nmax = max(cyl_ns) if cyl_ns else nmax
lines = ["| disk | solver | kernel / method | grid | relative L2 error of Phi | order | force error p90 | order "
         "| SOR iterations | solve s |", "|---|---|---|---|---:|---:|---:|---:|---:|---:|"]
for disk in DISKS:
    for solver, kernel in CHOICES:
        for r in rows:
            if r["disk"] == disk and r.get("solver", "cartesian") == solver and r["kernel"] == kernel and r["n"] == nmax:
                lines.append(f"| {disk} | {solver} | {kernel} | {r.get('grid', '')} | {r['phi_l2']:.2e} | "
                             f"{fmt_order(r['order_phi'])} | {r['g_p90']:.2e} | {fmt_order(r['order_g90'])} | "
                             f"{r.get('iterations', 0) or ''} | {r['solve_seconds']:.3f} |")
prov = doc["provenance"]
caption = (f"Measured by `scripts/run` (`diskgrav accuracy`, accelerations `{doc['config']['accel']}`) at commit "
           f"`{prov['git_commit'][:12]}` on {prov['cpu_model']}, {prov['threads']} threads; both solvers at the same cell "
           f"size h = 2 extent / {nmax} (cylindrical: the matched grid nr x nphi x nz, a cold start; `o2`/`o8`: the "
           f"multipole order of its boundary); orders from n = {nmax // 2}. Full table: [accuracy.md](accuracy.md).")
table = caption + "\n\n" + "\n".join(lines) + "\n"
with open(dst + ".tmp", "w") as f:
    f.write("# Key accuracy table\n\n" + table)
os.replace(dst + ".tmp", dst)

