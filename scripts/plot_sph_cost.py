#!/usr/bin/env python3
"""The SPH step's cost by phase (scripts/sph-cost): each run's last timing piece (diagnostics.json,
docs/sph.md "Timing"), per step, into OUT/cost.md (the table), OUT/cost.json (every run's piece, scene
hash, particles, threads, commit) and OUT/cost.png (seconds per step, stacked by phase).
Usage: plot_sph_cost.py OUT RUN_DIR [RUN_DIR ...]"""
import io
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dgplot.files import git_commit, write_atomically  # noqa: E402
from dgplot.manifest import load_series  # noqa: E402
from dgplot.scene import scene_sha256  # noqa: E402

# The run phases, grouped as the table shows them (integrate: time step, kicks and drift).
GROUPS = [("density", ["density"]), ("viscosity switch", ["viscosity-switch"]), ("hydro forces", ["hydro-forces"]),
          ("gravity: deposit", ["gravity-deposit"]), ("gravity: solve", ["gravity-solve", "gravity-accelerations"]),
          ("gravity: interpolate", ["gravity-interpolate", "gravity-central"]),
          ("integrate, removal", ["integrate", "removal"])]


def run_row(path):
    s, name = load_series(path)
    piece = s["timing"][-1]
    steps = piece["last_step"] - piece["first_step"]
    if steps <= 0:
        raise SystemExit(f"plot_sph_cost.py: {path}: its timing piece has no steps")
    per_step = {g: sum(piece["phases"].get(k, 0.0) for k in keys) / steps for g, keys in GROUPS}
    # The wall time of the steps: the piece less its outputs (the t = 0 snapshot and record).
    stepping = piece["wall_seconds"] - piece["phases"].get("output", 0.0)
    return {"run": name, "scene": s["scene"], "solver": s["solver"],
            "particles": s["records"][0]["particles"], "threads": piece["threads"], "steps": steps,
            "seconds_per_step": stepping / steps, "per_step": per_step,
            "other_per_step": stepping / steps - sum(per_step.values()),
            "solver_phases_per_step": {k: v / steps for k, v in piece["solver_phases"].items()},
            "particle_updates_per_second": piece["particle_updates_per_second"],
            "placement_seconds": piece["placement_seconds"], "solver_setup_seconds": piece["solver_setup_seconds"],
            "scene_sha256": scene_sha256(s), "run_git_commit": s["provenance"]["git_commit"],
            "cpu_model": s["provenance"].get("cpu_model"), "piece": piece}


def label(r):
    grid = {"fig-cylindrical": "cylinder hr = 0.02", "fig-cartesian-h016": "Cartesian h = 0.016",
            "fig-cartesian-h008": "Cartesian h = 0.008"}.get(r["scene"], r["scene"])
    return f"{grid}, {r['particles'] // 1000}k, {r['threads']} thr"


def used(rows):
    """The phase groups some run spent time in (the viscosity switch only runs with Cullen-Dehnen)."""
    return [(g, k) for g, k in GROUPS if any(r["per_step"][g] > 0 for r in rows)]


def table(rows):
    groups = used(rows)
    head = ("| run | s / step | particle updates / s | " + " | ".join(g for g, _ in groups) +
            " | other | solver's own phases (s / step) | placement, solver set-up (s) |")
    lines = [head, "|" + "---|" * (len(groups) + 6)]
    for r in rows:
        total = r["seconds_per_step"]
        shares = " | ".join(f"{100 * r['per_step'][g] / total:.0f} %" for g, _ in groups)
        solver = ", ".join(f"{k} {v:.3g}" for k, v in sorted(r["solver_phases_per_step"].items(), key=lambda kv: -kv[1]))
        lines.append(f"| {label(r)} | {total:.3g} | {r['particle_updates_per_second']:.3g} | {shares} | "
                     f"{100 * r['other_per_step'] / total:.0f} % | {solver} | "
                     f"{r['placement_seconds']:.0f}, {r['solver_setup_seconds']:.2f} |")
    # Thread speed-up per phase, where a run has a 1-thread twin.
    twins = [(a, b) for a in rows for b in rows if a["scene"] == b["scene"] and a["particles"] == b["particles"]
             and a["threads"] == 1 and b["threads"] == 2]
    if twins:
        lines += ["", "Speed-up from 1 to 2 threads, per phase (1-thread seconds / 2-thread seconds):", "",
                  "| run | whole step | " + " | ".join(g for g, _ in groups) + " |",
                  "|" + "---|" * (len(groups) + 2)]
        for a, b in twins:
            cells = " | ".join(f"{a['per_step'][g] / b['per_step'][g]:.2f}" if b["per_step"][g] > 0 else "-"
                               for g, _ in groups)
            lines.append(f"| {label(a).rsplit(',', 1)[0]} | {a['seconds_per_step'] / b['seconds_per_step']:.2f} | "
                         f"{cells} |")
    return "\n".join(lines) + "\n"


def chart(rows, path):
    fig, ax = plt.subplots(figsize=(9, 0.5 * len(rows) + 1.5))
    names = [label(r) for r in rows]
    left = [0.0] * len(rows)
    for g, _ in used(rows) + [("other", None)]:
        w = [r["per_step"][g] if g != "other" else max(r["other_per_step"], 0.0) for r in rows]
        ax.barh(names, w, left=left, label=g)
        left = [a + b for a, b in zip(left, w)]
    ax.set_xlabel("wall seconds per step")
    ax.invert_yaxis()
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("SPH step by phase (the runs' own timers, scripts/sph-cost)")
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=110)
    plt.close(fig)
    write_atomically(path, png.getvalue())


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    out, paths = sys.argv[1], sys.argv[2:]
    rows = [run_row(p) for p in paths]
    os.makedirs(out, exist_ok=True)
    write_atomically(os.path.join(out, "cost.md"), table(rows))
    write_atomically(os.path.join(out, "cost.json"),
                     json.dumps({"git_commit": git_commit(), "runs": rows}, indent=1) + "\n")
    chart(rows, os.path.join(out, "cost.png"))
    print(table(rows))


if __name__ == "__main__":
    main()
