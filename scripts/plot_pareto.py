#!/usr/bin/python3
"""The speed-versus-accuracy charts of issue 5 from `diskgrav accuracy` JSON (scripts/pareto runs both).

One panel per analytic disk; x = solve seconds (the harness's own phase timer: the potential solve
alone), y = the relative L2 error of Phi (pareto_phi.png) or the force error (pareto_force.png: the
90th percentile over the cells inside the disk of |g - g_exact| / |g_exact|, the harness's g_p90).
One line per solver / kernel / precision, and for the cylindrical solver per mode: cold SOR to the
tolerance, the direct method, and warm SOR with each fixed budget after the rigid turn of the density;
a point per resolution. Writes, into OUTDIR:

  pareto.json       the plotted series, the Pareto fronts and the fastest configuration per accuracy
                    level, with the source's provenance and this script's own
  pareto_phi.png, pareto_force.png
  summary.md        from the data: which solver wins for which accuracy, per disk

Usage: plot_pareto.py accuracy.json OUTDIR
"""
import json
import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dgplot.charts import save  # noqa: E402
from dgplot.files import ROOT, git_commit, write_atomically  # noqa: E402

FORCE = "g_p90"
FORCE_TEXT = ("g_p90: the 90th percentile of |g - g_exact| / |g_exact| over the cells inside the disk "
              "(infinite disks: within half the extent of the origin)")
METRICS = {"phi": ("phi_l2", "relative L2 error of Phi"), "force": (FORCE, "force error |dg| / |g|, 90th percentile")}
PHI_LEVELS = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8]
FORCE_LEVELS = [1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5]
NOISE = 1.5  # timings within this factor of the fastest count as tied (shared 2-core machine)


def precision(r):
    return r.get("precision") or "double"


def mode(r):
    """Cylindrical mode: cold, direct, warm N; empty for Cartesian rows."""
    if r["solver"] != "cylindrical":
        return ""
    if r.get("start") == "warm":
        return f"warm {r['budget']}"
    return "direct" if r["kernel"].startswith("direct") else "cold"


def series_key(r):
    return (r["solver"], r["kernel"], precision(r), mode(r))


def label(key, precisions):
    solver, kernel, prec, m = key
    text = f"cartesian {kernel}" if solver == "cartesian" else f"cylindrical {kernel}" + (
        f" {m}" if m and m != "direct" else "")
    # The precision of the transforms where the data has several (the cylindrical solver is double only).
    if prec != "double" or (len(precisions) > 1 and solver == "cartesian"):
        text += f" ({prec})"
    return text


def style(key, cart_colors):
    solver, kernel, prec, m = key
    single = prec != "double"
    if solver == "cartesian":
        return dict(color=cart_colors[kernel], marker="o", ls="--" if single else "-",
                    mfc="none" if single else cart_colors[kernel], ms=4, lw=1.2)
    if m == "cold":
        return dict(color="black", marker="s", ls="-", ms=4, lw=1.2)
    if m == "direct":
        return dict(color="0.55", marker="D", ls="-", ms=4, lw=1.2)
    budget = int(m.split()[1])
    shade = {1: "#f4a261", 5: "#e76f51", 15: "#9b2226"}.get(budget, "#bc4749")
    return dict(color=shade, marker="^", ls=":", ms=5, lw=1.4)


def point(r):
    return {"n": r["n"], "grid": r.get("grid", ""), "seconds": r["solve_seconds"], "phi_l2": r["phi_l2"],
            FORCE: r[FORCE], "iterations": r.get("iterations", 0), "setup_seconds": r.get("setup_seconds")}


def front(points, metric):
    """Pareto front: points no other point beats in both time and error, fastest first."""
    out, best = [], math.inf
    for p in sorted(points, key=lambda p: (p["seconds"], p[metric])):
        if p[metric] is not None and p[metric] < best:
            out.append(p)
            best = p[metric]
    return out


def family(s):
    """The panel a series is drawn in: the Cartesian kernels per precision, the cylindrical methods."""
    return "cylindrical" if s["solver"] != "cartesian" else f"cartesian, {s['precision']}"


def chart(path, disks, series, metric, ytext, cart_colors, title):
    """One row of panels per disk (two disks a row), one panel per family of series (at most about six
    lines a panel, the axes of a disk shared), the legend in the last free panel."""
    families = list(dict.fromkeys(family(s) for s in sorted(series, key=lambda s: s["solver"] != "cartesian")))
    per_row = 2
    nrows = math.ceil((len(disks) + 1) / per_row)
    fig, axes = plt.subplots(nrows, per_row * len(families), figsize=(3.4 * per_row * len(families), 3.1 * nrows),
                             squeeze=False)
    handles, used = {}, set()
    for i, disk in enumerate(disks):
        row = axes[i // per_row][(i % per_row) * len(families):(i % per_row + 1) * len(families)]
        for ax in row[1:]:
            ax.sharex(row[0])
            ax.sharey(row[0])
        for ax, fam in zip(row, families):
            used.add(ax)
            for s in (s for s in series if s["disk"] == disk and family(s) == fam):
                key = (s["solver"], s["kernel"], s["precision"], s["mode"] or "")
                pts = [p for p in s["points"] if p[metric] is not None and p[metric] > 0]
                if not pts:
                    continue
                (line,) = ax.loglog([p["seconds"] for p in pts], [p[metric] for p in pts], label=s["label"],
                                    **style(key, cart_colors))
                handles.setdefault(s["label"], line)
                for p in (pts[0], pts[-1]):
                    ax.annotate(str(p["n"]), (p["seconds"], p[metric]), fontsize=5.5, xytext=(2, 2),
                                textcoords="offset points", color=line.get_color())
            ax.set_title(f"{disk}: {fam}", fontsize=9)
            ax.set_xlabel("solve seconds", fontsize=8)
            ax.set_ylabel(ytext, fontsize=7)
            ax.grid(True, which="both", alpha=0.25)
    rest = [ax for ax in axes.flat if ax not in used]
    for ax in rest:
        ax.axis("off")
    legend_ax = rest[0] if rest else axes.flat[-1]
    legend_ax.legend(handles=list(handles.values()), loc="center", fontsize=7, frameon=False, ncol=2,
                     title="n at the ends of each line", title_fontsize=7)
    fig.suptitle(title, fontsize=8.5)
    fig.tight_layout()
    save(fig, path, dpi=110)


def main():
    src, outdir = sys.argv[1], sys.argv[2]
    doc = json.load(open(src))
    rows = [r for r in doc["rows"] if r.get("solve_seconds", 0) > 0]
    disks = list(dict.fromkeys(r["disk"] for r in rows))
    precisions = sorted({precision(r) for r in rows})
    keys = list(dict.fromkeys(series_key(r) for r in rows))
    cart_kernels = list(dict.fromkeys(k[1] for k in keys if k[0] == "cartesian"))
    cart_colors = dict(zip(cart_kernels, ["#1f77b4", "#2ca02c", "#9467bd", "#17becf", "#bcbd22", "#8c564b"]))

    series = []
    for disk in disks:
        for key in keys:
            pts = sorted((point(r) for r in rows if r["disk"] == disk and series_key(r) == key), key=lambda p: p["n"])
            if pts:
                series.append({"disk": disk, "label": label(key, precisions), "solver": key[0], "kernel": key[1],
                               "precision": key[2], "mode": key[3] or None, "points": pts})

    prov = doc.get("provenance", {})
    run_info_path = os.path.join(outdir, "run_info.json")
    run_info = json.load(open(run_info_path)) if os.path.exists(run_info_path) else {}

    # ---- charts ----
    span = f"{min(r['n'] for r in rows)}..{max(r['n'] for r in rows)}"
    for name, (metric, ytext) in METRICS.items():
        title = (f"Speed vs accuracy: {ytext} (Cartesian n = {span}; cylindrical on the matched grids; warm = after a "
                 f"{doc['config'].get('warm_rotation', 0.01)} rad turn) -- {prov.get('threads', '?')} "
                 f"thread{'' if prov.get('threads') == 1 else 's'}, {prov.get('cpu_model', '')}, commit "
                 f"{str(prov.get('git_commit', ''))[:10]}")
        chart(os.path.join(outdir, f"pareto_{name}.png"), disks, series, metric, ytext, cart_colors, title)

    # Warm rows against their cold / direct rows on the same grid.
    warm = []
    for disk in disks:
        for r in rows:
            if r["disk"] == disk and r.get("start") == "warm":
                cold = next((c for c in rows if c["disk"] == disk and c["n"] == r["n"] and c.get("start") == "cold"
                             and c["kernel"] == r["kernel"]), None)
                direct = next((c for c in rows if c["disk"] == disk and c["n"] == r["n"]
                               and c["kernel"] == r["kernel"].replace("sor", "direct")), None)
                # The fastest Cartesian solve at least as accurate in both Phi and force.
                cart = [c for c in rows if c["disk"] == disk and c["solver"] == "cartesian"
                        and c["phi_l2"] <= r["phi_l2"] and c[FORCE] is not None and r[FORCE] is not None
                        and c[FORCE] <= r[FORCE]]
                best = min(cart, key=lambda c: c["solve_seconds"]) if cart else None
                warm.append({"disk": disk, "n": r["n"], "grid": r["grid"], "budget": r["budget"],
                             "cartesian_as_accurate": best and {"label": label(series_key(best), precisions),
                                                                "n": best["n"], "seconds": best["solve_seconds"],
                                                                "phi_l2": best["phi_l2"], FORCE: best[FORCE]},
                             "seconds": r["solve_seconds"], "phi_l2": r["phi_l2"], FORCE: r[FORCE],
                             "cold_seconds": cold and cold["solve_seconds"], "cold_phi_l2": cold and cold["phi_l2"],
                             "cold_" + FORCE: cold and cold[FORCE],
                             "direct_seconds": direct and direct["solve_seconds"],
                             "direct_phi_l2": direct and direct["phi_l2"], "direct_" + FORCE: direct and direct[FORCE]})

    # ---- fronts and winners ----
    # Disks whose warm solves start converged (a rigid turn of an axisymmetric disk changes nothing):
    # their warm rows measure k sweeps at the discretisation error, not a time step, and stay out of
    # the fronts and winner tables (they are drawn).
    converged = converged_warm_disks(warm)
    fronts, winners = {}, {}
    for disk in disks:
        pts = [dict(p, label=s["label"], solver=s["solver"]) for s in series if s["disk"] == disk
               and not (disk in converged and (s["mode"] or "").startswith("warm")) for p in s["points"]]
        fronts[disk], winners[disk] = {}, {}
        for name, (metric, _) in METRICS.items():
            fronts[disk][name] = [{"label": p["label"], "n": p["n"], "seconds": p["seconds"], metric: p[metric]}
                                  for p in front(pts, metric)]
            levels = PHI_LEVELS if name == "phi" else FORCE_LEVELS
            table = []
            for level in levels:
                ok = [p for p in pts if p[metric] is not None and p[metric] <= level]
                best = min(ok, key=lambda p: p["seconds"]) if ok else None
                cyl = [p for p in ok if p["solver"] == "cylindrical"]
                best_cyl = min(cyl, key=lambda p: p["seconds"]) if cyl else None
                cart = [p for p in ok if p["solver"] == "cartesian"]
                best_cart = min(cart, key=lambda p: p["seconds"]) if cart else None
                def brief(p):
                    return None if p is None else {"label": p["label"], "n": p["n"], "grid": p["grid"],
                                                   "seconds": p["seconds"], metric: p[metric]}
                # Other series whose fastest point at this level is within the timing noise of the winner
                # (Cartesian kernels at the same n cost the same FFT pair: which one is "fastest" is noise).
                ties = []
                if best:
                    for lab in dict.fromkeys(p["label"] for p in ok):
                        q = min((p for p in ok if p["label"] == lab), key=lambda p: p["seconds"])
                        if lab != best["label"] and q["seconds"] <= NOISE * best["seconds"]:
                            ties.append(brief(q))
                table.append({"level": level, "fastest": brief(best), "within_noise": ties,
                              "fastest_cartesian": brief(best_cart), "fastest_cylindrical": brief(best_cyl)})
            winners[disk][name] = table

    out = {"provenance": prov,
           "generated_by": {"script": "scripts/plot_pareto.py", "source": os.path.relpath(os.path.abspath(src), ROOT),
                            "git_commit": git_commit(),
                            "timestamp_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())},
           "run": run_info, "config": doc.get("config", {}),
           "x": "solve_seconds: the potential solve alone (Cartesian: median of 7 solves, 3 beyond 0.1 s; "
                "cylindrical: one solve; warm: the budgeted SOR solve alone)",
           "phi_metric": "phi_l2: ||Phi - Phi_exact||_2 / ||Phi_exact||_2 over all cells of the solver's own grid",
           "force_metric": FORCE, "force_metric_definition": FORCE_TEXT, "precisions": precisions,
           "mass_outside_grid": {d: max((r.get("mass_outside_grid") or 0) for r in rows if r["disk"] == d) for d in disks},
           "warm_starts_converged": converged, "single_vs_double": single_vs_double(rows),
           "series": series, "fronts": fronts, "fastest_per_level": winners, "warm": warm}
    write_atomically(os.path.join(outdir, "pareto.json"), json.dumps(out, indent=1) + "\n")
    write_atomically(os.path.join(outdir, "summary.md"), summary(out, disks))


def headline(out, disks):
    """A few levels per disk in one table: the fastest configuration and how much slower the fastest
    cylindrical one is."""
    L = ["| disk | Phi L2 <= 1e-3 | Phi L2 <= 1e-5 | g_p90 <= 1e-2 | g_p90 <= 1e-3 |", "|---|---|---|---|---|"]
    for disk in disks:
        cells = []
        for name, level in (("phi", 1e-3), ("phi", 1e-5), ("force", 1e-2), ("force", 1e-3)):
            t = next((t for t in out["fastest_per_level"][disk][name] if abs(t["level"] - level) < 1e-9 * level), None)
            f = t and t["fastest"]
            if not f:
                cells.append("none reaches it")
                continue
            c = t["fastest_cylindrical"]
            cyl = (f"; cylindrical: {c['label'].replace('cylindrical ', '')} n = {c['n']}, "
                   f"{c['seconds'] / f['seconds']:.0f}x slower" if c and c is not f and c["label"] != f["label"] else
                   "" if c else "; no cylindrical point")
            cells.append(f"{f['label']} n = {f['n']} ({f['seconds']:.2g} s){cyl}")
        L.append(f"| {disk} | " + " | ".join(cells) + " |")
    return "\n".join(L)


def ranges(table, metric_name):
    """Consecutive accuracy levels with the same winning series (and the same ties), as prose."""
    parts, cur = [], None
    for t in table:
        w = t["fastest"]
        who = None
        if w:
            ties = t["within_noise"]
            names = sorted({x["label"].replace(" (double)", "").replace(" (single)", "").replace("cartesian ", "")
                            for x in ties})
            who = w["label"] + (f"; {len(ties)} more within {NOISE:g}x: {', '.join(names)}" if ties else "")
        if cur and cur[0] == who:
            cur[2].append(t)
        else:
            cur = (who, t["level"], [t])
            parts.append(cur)
    text = []
    for who, _, ts in parts:
        lo, hi = ts[-1]["level"], ts[0]["level"]
        span = f"{metric_name} <= {hi:g}" if lo == hi else f"{metric_name} <= {hi:g} down to <= {lo:g}"
        if who is None:
            text.append(f"{span}: no measured configuration reaches it")
        else:
            ns = sorted({t["fastest"]["n"] for t in ts})
            name, _, tied = who.partition("; ")
            text.append(f"{span}: **{name}** (n = {', '.join(map(str, ns))}" + (f"; {tied})" if tied else ")"))
    return "; ".join(text)


def summary(out, disks):
    prov, run = out["provenance"], out["run"]
    cfg = out["config"]
    L = ["# Speed versus accuracy: which solver wins for which accuracy", ""]
    L.append(f"Generated by `scripts/pareto` (`diskgrav accuracy`, then `scripts/plot_pareto.py`) at commit "
             f"`{str(prov.get('git_commit', ''))[:12]}` ({prov.get('build_type', '')} build, {prov.get('compiler', '')}, "
             f"{prov.get('fftw_version', '')}), {prov.get('threads', '?')} thread(s) on {prov.get('cores', '?')} cores "
             f"({prov.get('cpu_model', '')}), {prov.get('timestamp_utc', '')}. Charts: `pareto_phi.png`, "
             f"`pareto_force.png`; data: `pareto.json` (the series plotted, fronts, fastest per level) and "
             f"`accuracy.json` / `accuracy.md` (the harness's rows).")
    L.append("")
    L.append(f"- Cartesian: every kernel ({', '.join(cfg.get('kernels', []))}) at n = "
             f"{', '.join(map(str, cfg.get('n', [])))}; precisions: {', '.join(out['precisions'])}"
             + ("" if "single" in out["precisions"] else " (this build's harness had no single precision)") + ".")
    L.append(f"- Cylindrical (matched grids up to n = {cfg.get('cylindrical_max_n')}, multipole order "
             f"{', '.join(map(str, cfg.get('multipole_orders', [])))}): cold SOR to tol {cfg.get('tol')}, the direct method, "
             f"and **warm** SOR: the density turned rigidly by {cfg.get('warm_rotation')} rad, solved from the converged "
             f"solution of the unturned density with exactly {', '.join(map(str, cfg.get('warm_iterations', [])))} "
             f"sweeps per harmonic, errors against the turned disk's exact potential.")
    L.append(f"- x: {out['x']}. y: {out['phi_metric']}; force: {out['force_metric_definition']}.")
    load = ""
    if run:
        load = (f" During this run the load average went from {run.get('loadavg_before', '?')} to "
                f"{run.get('loadavg_after', '?')} (1, 5, 15 min), and the study took {run.get('wall_seconds', '?')} s.")
    L.append(f"- **Timings are noisy**: measured on a 2-core virtual machine shared with other engineers' builds "
             f"and runs; they are quoted as measured, single runs of the study.{load} Differences below about 1.5x "
             f"between points are within that noise; the orders of magnitude between solvers are not."
             + (" Both solvers ran on one thread (scripts/pareto's default): on this oversubscribed machine a "
                "two-thread FFTW solve waits at each barrier for a descheduled thread, tens of milliseconds that "
                "swamp a 64^2 solve." if prov.get("threads") == 1 else ""))
    L.append("")
    L.append("## Who wins, from the data")
    L.append("")
    L.append(headline(out, disks))
    L.append("")
    L.append("The fastest measured configuration (any solver, kernel, precision, mode, resolution) whose error is at "
             f"or below each level; configurations whose time is within {NOISE:g}x of it are named as tied (all "
             "Cartesian kernels at one n cost the same FFT pair, so between them the timing decides nothing):")
    L.append("")
    for disk in disks:
        w = out["fastest_per_level"][disk]
        cut = out["mass_outside_grid"].get(disk, 0) or 0
        note = (f" (The disk is infinite: {cut:.1e} of its mass lies outside the grid, which bounds every solver's "
                f"Phi error against the untruncated disk's potential from below.)" if cut > 1e-6 else "")
        L.append(f"- **{disk}** — Phi: {ranges(w['phi'], 'Phi L2')}.  Force: {ranges(w['force'], FORCE)}.{note}")
    L.append("")
    # Where the cylindrical solver stands.
    lines = []
    for disk in disks:
        for name, metric in (("phi", "phi_l2"), ("force", FORCE)):
            for t in out["fastest_per_level"][disk][name]:
                c, k = t["fastest_cylindrical"], t["fastest_cartesian"]
                if c and k:
                    lines.append((disk, name, t["level"], c, k, c["seconds"] / k["seconds"]))
                elif c and not k:
                    lines.append((disk, name, t["level"], c, None, None))
    wins = [x for x in lines if x[4] is None or x[5] < 1]
    if wins:
        L.append("Levels where a cylindrical configuration is the fastest:")
        for disk, name, level, c, k, ratio in wins:
            L.append(f"- {disk}, {name} <= {level:g}: {c['label']} n = {c['n']} ({c['seconds']:.3g} s)"
                     + (f" vs {k['label']} n = {k['n']} ({k['seconds']:.3g} s)" if k else " (no Cartesian point reaches it)"))
    else:
        ratios = [x[5] for x in lines if x[5] is not None]
        if ratios:
            L.append(f"At no level on any disk is a cylindrical configuration the fastest: where both reach a level, "
                     f"the fastest cylindrical solve takes {min(ratios):.0f}x to {max(ratios):.0f}x (median "
                     f"{sorted(ratios)[len(ratios) // 2]:.0f}x) the time of the fastest Cartesian one.")
    L.append("")
    for disk in disks:
        L.append(f"### {disk}")
        L.append("")
        L.append("| Phi L2 <= | fastest | n | grid | s | Phi L2 | fastest cylindrical | n | s | Phi L2 | cyl / fastest |")
        L.append("|---:|---|---:|---|---:|---:|---|---:|---:|---:|---:|")
        for t in out["fastest_per_level"][disk]["phi"]:
            L.append(row_md(t, "phi_l2"))
        L.append("")
        L.append(f"| {FORCE} <= | fastest | n | grid | s | {FORCE} | fastest cylindrical | n | s | {FORCE} | cyl / fastest |")
        L.append("|---:|---|---:|---|---:|---:|---|---:|---:|---:|---:|")
        for t in out["fastest_per_level"][disk]["force"]:
            L.append(row_md(t, FORCE))
        L.append("")
        fr = out["fronts"][disk]["phi"]
        L.append("Pareto front (Phi): " + " → ".join(f"{p['label']} {p['n']} ({p['seconds']:.2g} s, {p['phi_l2']:.1e})"
                                                    for p in fr) + ".")
        L.append("")
    if "single" in out["precisions"]:
        L.append("## Single precision (Cartesian)")
        L.append("")
        L.append(single_text(out["single_vs_double"]))
        L.append("")
    L.append("## Warm starts (the paper's time-step iteration)")
    L.append("")
    L.append(warm_text(out["warm"]))
    L.append("")
    return "\n".join(L) + "\n"


def single_vs_double(rows):
    """Cartesian rows paired by disk, kernel and n across the two precisions."""
    pairs = []
    key = lambda r: (r["disk"], r["kernel"], r["n"])  # noqa: E731
    double = {key(r): r for r in rows if r["solver"] == "cartesian" and precision(r) == "double"}
    for r in rows:
        d = double.get(key(r))
        if r["solver"] == "cartesian" and precision(r) == "single" and d:
            pairs.append({"disk": r["disk"], "kernel": r["kernel"], "n": r["n"],
                          "single_seconds": r["solve_seconds"], "double_seconds": d["solve_seconds"],
                          "single_phi_l2": r["phi_l2"], "double_phi_l2": d["phi_l2"],
                          "single_" + FORCE: r[FORCE], "double_" + FORCE: d[FORCE]})
    return pairs


def single_text(pairs):
    if not pairs:
        return "No single-precision rows in the data."
    med = lambda v: sorted(v)[len(v) // 2]  # noqa: E731
    L = ["| n | median single / double solve time | range | pairs |", "|---:|---:|---|---:|"]
    for n in sorted({p["n"] for p in pairs}):
        v = [p["single_seconds"] / p["double_seconds"] for p in pairs if p["n"] == n]
        L.append(f"| {n} | {med(v):.2f} | {min(v):.2f} - {max(v):.2f} | {len(v)} |")
    L.append("")
    L.append("| disk | lowest single Phi L2 (kernel, n) | lowest double Phi L2 | largest single / double Phi L2 at n <= 256 |")
    L.append("|---|---|---:|---:|")
    for disk in dict.fromkeys(p["disk"] for p in pairs):
        ps = [p for p in pairs if p["disk"] == disk]
        best = min(ps, key=lambda p: p["single_phi_l2"])
        coarse = [p["single_phi_l2"] / p["double_phi_l2"] for p in ps if p["n"] <= 256]
        L.append(f"| {disk} | {best['single_phi_l2']:.1e} ({best['kernel']}, {best['n']}) | "
                 f"{min(p['double_phi_l2'] for p in ps):.1e} | {max(coarse):.2f} |" if coarse else "")
    L.append("")
    lo_single = min(p["single_phi_l2"] for p in pairs)
    lo_double = min(p["double_phi_l2"] for p in pairs)
    same = sum(1 for p in pairs if p["single_phi_l2"] <= 1.05 * p["double_phi_l2"])
    L.append(f"Single precision halves the memory of the transforms. In {same} of {len(pairs)} pairs its Phi error is "
             f"within 5 % of double's (the discretisation error dominates); its round-off sets a floor: the lowest "
             f"single-precision Phi L2 on any disk is {lo_single:.1e}, against {lo_double:.1e} in double. The tables "
             f"above choose between the precisions point by point; the time ratios are as noisy as the machine.")
    return "\n".join(L)


def row_md(t, metric):
    f, c = t["fastest"], t["fastest_cylindrical"]
    cells = [f"{t['level']:g}"]
    cells += [f["label"], str(f["n"]), f["grid"], f"{f['seconds']:.3g}", f"{f[metric]:.2e}"] if f else ["none"] + [""] * 4
    cells += [c["label"], str(c["n"]), f"{c['seconds']:.3g}", f"{c[metric]:.2e}", f"{c['seconds'] / f['seconds']:.0f}x"] \
        if c and f else ["none"] + [""] * 4
    return "| " + " | ".join(cells) + " |"


def warm_differences(warm):
    """Per disk: the largest relative difference of a warm row's Phi and force errors from the direct solve's."""
    out = {}
    for w in warm:
        if w["direct_phi_l2"] and w["direct_" + FORCE]:
            d = max(abs(w["phi_l2"] - w["direct_phi_l2"]) / w["direct_phi_l2"],
                    abs(w[FORCE] - w["direct_" + FORCE]) / w["direct_" + FORCE])
            out[w["disk"]] = max(out.get(w["disk"], 0.0), d)
    return out


def converged_warm_disks(warm):
    return [d for d, v in warm_differences(warm).items() if v < 1e-6]


def warm_text(warm):
    if not warm:
        return "No warm rows in the data."
    L = []
    diffs = warm_differences(warm)
    still = converged_warm_disks(warm)
    if still:
        L.append(f"For the axisymmetric disks ({', '.join(still)}) a rigid turn changes nothing: the warm solve starts "
                 f"converged, and every warm row's Phi and force errors equal the direct solve's on the same grid "
                 f"(largest relative difference {max(diffs[d] for d in still):.1e}). Their warm lines therefore show "
                 f"only the cost of k sweeps over all harmonics at the discretisation error, not a real time step; "
                 f"they are drawn but left out of the fronts and the tables above. The meaningful case is the "
                 f"non-axisymmetric `clumps` disk.")
        L.append("")
    L.append("| disk | n | grid | budget | warm s | warm Phi L2 | warm g_p90 | cold s | cold Phi L2 | cold g_p90 | "
             "warm s / cold s | fastest Cartesian as accurate in both | its s |")
    L.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for w in warm:
        if w["disk"] in still:
            continue
        L.append(f"| {w['disk']} | {w['n']} | {w['grid']} | {w['budget']} | {w['seconds']:.3g} | {w['phi_l2']:.2e} | "
                 f"{w[FORCE]:.2e} | {w['cold_seconds']:.3g} | {w['cold_phi_l2']:.2e} | {w['cold_' + FORCE]:.2e} | "
                 f"{w['seconds'] / w['cold_seconds']:.2f} | " +
                 (f"{w['cartesian_as_accurate']['label']} n = {w['cartesian_as_accurate']['n']} | "
                  f"{w['cartesian_as_accurate']['seconds']:.3g} |" if w["cartesian_as_accurate"] else "none | |"))
    L.append("")
    L.append("A budget is sweeps *per harmonic*: all nphi/2 + 1 harmonics get k sweeps, whereas a cold solve to the "
             "tolerance gives the high harmonics (whose equations are strongly diagonal) only a few, so a budget of 15 can "
             "cost as much as or more than a cold solve; 1 sweep is the cheap case.")
    return "\n".join(L)


if __name__ == "__main__":
    main()
