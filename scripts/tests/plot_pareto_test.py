#!/usr/bin/python3
"""scripts/plot_pareto.py on hand-made `diskgrav accuracy` rows: one line per solver / kernel / precision /
cylindrical mode (warm budgets apart), the fastest configuration per accuracy level with ties inside the
timing noise, a cylindrical win where only it reaches a level, and the warm table (an axisymmetric disk's
warm rows recognised as starting converged). No solver runs here."""
import json
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_pareto_")


def row(disk, solver, kernel, n, seconds, phi, g, precision=None, start=None, budget=None):
    r = {"solver": solver, "disk": disk, "kernel": kernel, "n": n, "grid": f"{n}x{n}", "solve_seconds": seconds,
         "phi_l2": phi, "g_p90": g, "iterations": 0, "setup_seconds": 0.0, "mass_outside_grid": 0.0,
         "start": start, "budget": budget}
    if precision:
        r["precision"] = precision
    return r


rows = [
    # clumps: single precision as accurate as double at n = 64 and faster; double wins below 1e-3.
    row("clumps", "cartesian", "lattice", 64, 1.0e-4, 8e-4, 5e-2, "double"),
    row("clumps", "cartesian", "lattice", 64, 0.7e-4, 9e-4, 5e-2, "single"),
    row("clumps", "cartesian", "lattice", 128, 4.0e-4, 5e-5, 1e-2, "double"),
    row("clumps", "cartesian", "lattice", 128, 3.0e-4, 2e-4, 1e-2, "single"),
    row("clumps", "cartesian", "paper", 64, 1.1e-4, 2e-2, 2e-1, "double"),
    # The cylindrical solver alone reaches a force error of 1e-3.
    row("clumps", "cylindrical", "sor o2", 64, 2e-2, 1.5e-3, 8e-4, start="cold"),
    row("clumps", "cylindrical", "direct o2", 64, 1e-2, 1.5e-3, 8e-4),
    row("clumps", "cylindrical", "sor o2", 64, 1e-3, 1.7e-3, 3e-2, start="warm", budget=1),
    row("clumps", "cylindrical", "sor o2", 64, 1e-2, 1.5e-3, 9e-4, start="warm", budget=15),
    # maclaurin: warm rows equal to the direct one (a turn changes nothing).
    row("maclaurin", "cartesian", "lattice", 64, 1e-4, 4e-4, 3e-3, "double"),
    row("maclaurin", "cylindrical", "direct o2", 64, 3e-3, 4.9e-4, 1.2e-3),
    row("maclaurin", "cylindrical", "sor o2", 64, 6e-3, 4.9e-4, 1.2e-3, start="cold"),
    row("maclaurin", "cylindrical", "sor o2", 64, 1e-3, 4.9e-4, 1.2e-3, start="warm", budget=1),
]
doc = {"provenance": {"git_commit": "0" * 40, "threads": 2, "cores": 2, "cpu_model": "test"},
       "config": {"kernels": ["lattice", "paper"], "n": [64, 128], "cylindrical_max_n": 64, "multipole_orders": [2],
                  "tol": 1e-8, "warm_iterations": [1, 15], "warm_rotation": 0.01},
       "rows": rows}
src = os.path.join(tmp, "accuracy.json")
json.dump(doc, open(src, "w"))
r = subprocess.run([sys.executable, script, src, tmp], capture_output=True, text=True, timeout=120)
failures = []
if r.returncode != 0:
    print("FAIL plot_pareto.py:", r.stderr)
    sys.exit(1)
for f in ("pareto.json", "pareto_phi.png", "pareto_force.png", "summary.md"):
    if not os.path.getsize(os.path.join(tmp, f)):
        failures.append(f"{f} empty")
out = json.load(open(os.path.join(tmp, "pareto.json")))
labels = {s["label"] for s in out["series"] if s["disk"] == "clumps"}
want = {"cartesian lattice (double)", "cartesian lattice (single)", "cartesian paper (double)",
        "cylindrical sor o2 cold", "cylindrical direct o2", "cylindrical sor o2 warm 1", "cylindrical sor o2 warm 15"}
if labels != want:
    failures.append(f"series labels {sorted(labels)} != {sorted(want)}")


def level(disk, metric, value):
    return next(t for t in out["fastest_per_level"][disk][metric] if abs(t["level"] - value) < 1e-15 * value)


t = level("clumps", "phi", 1e-3)
if (t["fastest"]["label"], t["fastest"]["n"]) != ("cartesian lattice (single)", 64):
    failures.append(f"Phi <= 1e-3 winner {t['fastest']}")
if {x["label"] for x in t["within_noise"]} != {"cartesian lattice (double)"}:  # 1e-4 s within 1.5 x 0.7e-4 s
    failures.append(f"Phi <= 1e-3 ties {t['within_noise']}")
t = level("clumps", "phi", 1e-4)
if (t["fastest"]["label"], t["fastest"]["n"]) != ("cartesian lattice (double)", 128) or t["fastest_cylindrical"]:
    failures.append(f"Phi <= 1e-4: {t}")
t = level("clumps", "force", 1e-3)
if t["fastest"]["label"] != "cylindrical direct o2" or t["fastest_cartesian"] is not None:
    failures.append(f"force <= 1e-3: {t}")
front = [(p["label"], p["n"]) for p in out["fronts"]["clumps"]["phi"]]
if front != [("cartesian lattice (single)", 64), ("cartesian lattice (double)", 64), ("cartesian lattice (single)", 128),
             ("cartesian lattice (double)", 128)]:
    failures.append(f"Phi front {front}")
md = open(os.path.join(tmp, "summary.md")).read()
for text in ("**cartesian lattice (single)**", "cylindrical direct o2 n = 64",
             "For the axisymmetric disks (maclaurin)", "| clumps | 64 | 64x64 | 15 |"):
    if text not in md:
        failures.append(f"summary.md lacks {text!r}")
for f in failures:
    print("FAIL", f)
print(f"{'ok' if not failures else 'FAILED'}: plot_pareto.py on {len(rows)} hand-made rows")
sys.exit(1 if failures else 0)
