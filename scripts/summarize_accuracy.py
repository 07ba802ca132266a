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


lines = [f"| disk | kernel | n | relative L2 error of Phi | order | force error p90 | order | solve s | solve / FFTW pair |",
         "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
for r in rows:
    if r["n"] != nmax:
        continue
    lines.append(f"| {r['disk']} | {r['kernel']} | {r['n']} | {r['phi_l2']:.2e} | {fmt_order(r['order_phi'])} | "
                 f"{r['g_p90']:.2e} | {fmt_order(r['order_g90'])} | {r['solve_seconds']:.3f} | "
                 f"{r['solve_seconds'] / r['fftw_pair_seconds']:.2f} |")
prov = doc["provenance"]
caption = (f"Measured by `scripts/run` (`diskgrav accuracy`, accelerations `{doc['config']['accel']}`) at commit "
           f"`{prov['git_commit'][:12]}` on {prov['cpu_model']}, {prov['threads']} threads; orders from n = {nmax // 2} "
           f"to {nmax}. Full table: [results/accuracy/accuracy.md](results/accuracy/accuracy.md).")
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
