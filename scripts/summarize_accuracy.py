#!/usr/bin/python3
"""Key table of the README from results/accuracy/accuracy.json: per disk, every kernel at the finest
resolution (Phi L2, force p90, observed orders, solve seconds), written to results/accuracy/summary.md
and between the README's accuracy-summary markers.
Usage: summarize_accuracy.py accuracy.json summary.md README.md"""
import json
import math
import os
import re
import sys

src, dst, readme = sys.argv[1:4]
doc = json.load(open(src))
rows = doc["rows"]
nmax = max(r["n"] for r in rows)


def fmt_order(o):
    return "" if o is None or (isinstance(o, float) and math.isnan(o)) else f"{o:.2f}"


lines = ["| solver | disk | kernel / method | n | grid | relative L2 error of Phi | order | force error p90 | order "
         "| solve s |", "|---|---|---|---:|---|---:|---:|---:|---:|---:|"]
# Per solver its finest resolution.
finest = {s: max(r["n"] for r in rows if r.get("solver", "cartesian") == s) for s in {r.get("solver", "cartesian") for r in rows}}
for r in rows:
    solver = r.get("solver", "cartesian")
    if r["n"] != finest[solver]:
        continue
    lines.append(f"| {solver} | {r['disk']} | {r['kernel']} | {r['n']} | {r.get('grid', '')} | {r['phi_l2']:.2e} | "
                 f"{fmt_order(r['order_phi'])} | {r['g_p90']:.2e} | {fmt_order(r['order_g90'])} | "
                 f"{r['solve_seconds']:.3f} |")
prov = doc["provenance"]
caption = (f"Measured by `scripts/run` (`diskgrav accuracy`, accelerations `{doc['config']['accel']}`) at commit "
           f"`{prov['git_commit'][:12]}` on {prov['cpu_model']}, {prov['threads']} threads; each solver at its finest "
           f"resolution, orders from the resolution before it; cylindrical: matched grid nr x nphi x nz, cold start. Full table: [results/accuracy/accuracy.md](results/accuracy/accuracy.md).")
table = caption + "\n\n" + "\n".join(lines) + "\n"
with open(dst + ".tmp", "w") as f:
    f.write("# Key accuracy table\n\n" + table)
os.replace(dst + ".tmp", dst)

text = open(readme).read()
new = re.sub(r"(<!-- accuracy-summary:begin -->\n).*?(<!-- accuracy-summary:end -->)",
             lambda m: m.group(1) + table + m.group(2), text, flags=re.S)
if new != text:
    with open(readme + ".tmp", "w") as f:
        f.write(new)
    os.replace(readme + ".tmp", readme)
