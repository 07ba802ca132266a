#!/usr/bin/env python3
"""The hot Maclaurin disk over two outer rotations (issue 4): the runs of scripts/sph-hot-disk.

Per run (one per grid), from diagnostics.json:
  profile     sigma(r) in 0.1-wide bins over [0.5, 1.6] (area-weighted means of the diagnostics' radial
              bins), each record against t = 0: the largest relative change |d sigma / sigma| over the
              bins, per record (the same measure as the CTest HotDisk.*; inside 0.5 the disk drains into
              the accretion radius, outside 1.6 the free rim spreads); also over the wider [0.3, 1.8]
  drift       |dL/L| and |dE/E| of the diagnostics (removed amounts included: the accreted and lost
              particles' angular momentum and energy are in the totals)
  mass        particles + accreted + lost against the initial mass (exact bookkeeping); accreted and
              lost mass as fractions of the disk
  Q           Toomre Q at t = 0 at r = 0.5, 1.0, 1.5 (kappa from the particles' v_phi(r), c^2 = gamma* T)
  transport   (runs whose records carry the FlowProfile keys) at r = 0.3, 0.5, 1.0: the particles'
              velocity dispersion about the mean flow over c, and the angular momentum the forces and
              the random motions carry outwards as alphas (a last table in hot_disk.md, transport.png)

Writes OUT/hot_disk.json, OUT/hot_disk.md, OUT/hot_disk.png (and OUT/transport.png). A RUN_DIR is a fresh
run's folder (diagnostics.json) or a study's compact OUT/runs/ID (series.h5, entered by
scripts/import_series.py; the tables name the run by the manifest's descriptive name).

Usage: /usr/bin/python3 scripts/plot_sph_hot_disk.py OUT_DIR RUN_DIR [RUN_DIR ...]
"""
import json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from dgplot.charts import chunks, legend_panel, save
from dgplot.files import git_commit, write_atomically
from dgplot.manifest import load_series
from dgplot.scene import grid_step, local_state, scene_sha256, scene_value

BOUND = 0.05                 # "within a few percent": the CTest's bound, over [0.5, 1.6]
RANGES = {"inner": (0.5, 1.6), "wide": (0.3, 1.8)}
Q_RADII = (0.5, 1.0, 1.5)
T_END = 32.0                 # scripts/sph-hot-disk's run.t_end; a run restarted past it (rows 23-24) is "continued"


def continued(t_end):
    """Whether a run went on past the script's t = 32 (its last record is then reported too)."""
    return t_end > T_END + 0.5


def binned(series, rec, lo, hi, width=0.1):
    """Area-weighted sigma in bins [lo, lo + width), ... up to hi."""
    r = np.array(series["axes"]["r"])
    sig = np.array(rec["sigma_r"])
    edges = np.arange(lo, hi + 1e-9, width)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (r >= a) & (r < b)
        out.append(float(np.sum(sig[sel] * r[sel]) / np.sum(r[sel])))
    return edges, np.array(out)


def relative_change(series, lo, hi):
    """Bin edges and, per record, each bin's sigma / sigma(t = 0) - 1 (records x bins)."""
    edges, first = binned(series, series["records"][0], lo, hi)
    return edges, np.array([binned(series, rec, lo, hi)[1] / first - 1 for rec in series["records"]])


def profile_change(series, lo, hi):
    """Per record, the largest relative change over the bins of [lo, hi)."""
    return np.max(np.abs(relative_change(series, lo, hi)[1]), axis=1).tolist()


def front(series, lo=0.3, hi=2.0, level=0.05):
    """Where a change runs: for each 0.1 bin of [lo, hi), the first record time at which its sigma has
    changed by more than `level` against t = 0, and the sign of that change (None: never)."""
    edges, change = relative_change(series, lo, hi)
    out = []
    for a, col in zip(edges[:-1], change.T):
        hit = np.flatnonzero(np.abs(col) > level)
        k = int(hit[0]) if hit.size else None
        out.append({"r": round(float(a), 2), "time": None if k is None else series["records"][k]["time"],
                    "sign": None if k is None else ("+" if col[k] > 0 else "-")})
    return out


def orbital_period(series, lo=0.3, hi=2.0, width=0.1):
    """2 pi r / v_phi at t = 0 in each 0.1 bin of [lo, hi) (the front table's bins): the mean over the
    diagnostics' radial bins that hold particles (v_phi > 0)."""
    r = np.array(series["axes"]["r"])
    vphi = np.array(series["records"][0]["vphi_r"])
    out = []
    for a in np.arange(lo, hi - 1e-9, width):
        sel = (r >= a) & (r < a + width) & (vphi > 0)
        out.append(float(np.mean(2 * math.pi * r[sel] / vphi[sel])) if sel.any() else None)
    return out


def mass_beyond(series, rec, r0):
    """Particle mass outside radius r0 from the record's azimuthally averaged sigma(r)."""
    r = np.array(series["axes"]["r"])
    sel = r > r0
    return float(2 * math.pi * np.sum(np.array(rec["sigma_r"])[sel] * r[sel]) * (r[1] - r[0]))


def rayleigh_unstable_beyond(series, lo=0.5, step=0.05):
    """The first radius from r = lo, in steps of 0.05, up to 0.15 inside the disk radius, where kappa^2 at
    t = 0 (local_state: the slope of j^2 = (r v_phi)^2 fitted over +-0.15) is negative: the rotation
    curve is Rayleigh-unstable there. None if kappa^2 > 0 throughout."""
    for c in np.arange(lo, scene_value(series, "disk.radius") - 0.15 + 1e-9, step):
        if local_state(series, float(c))["kappa2"] < 0:
            return float(round(c, 2))
    return None


def toomre_q(series, c):
    st = local_state(series, c)
    c2 = scene_value(series, "disk.gamma") * st["T"]
    return math.sqrt(max(st["kappa2"], 0.0) * c2) / (math.pi * st["sigma"])


TRANSPORT_RADII = (0.3, 0.5, 1.0)
TRANSPORT_WINDOW = (2.0, 8.0)   # the time average of the stresses: after the inner disk has disordered


def band_mean(series, rec, key, r0, power=1, half=0.05):
    """Mass-weighted mean of a per-bin record key (to the power) over the diagnostics' bins within
    r0 +- half (empty bins hold 0 and weigh nothing)."""
    r = np.array(series["axes"]["r"])
    sel = np.abs(r - r0) < half
    w = np.array(rec["sigma_r_mass"])[sel] * r[sel]
    return float(np.sum(w * np.array(rec[key])[sel] ** power) / np.sum(w)) if np.sum(w) > 0 else 0.0


def force_flux(series, rec, r0):
    """The angular momentum per unit time that the forces carry out through r0: minus the torque on
    every bin inside it (pair forces are central; diagnostics.hpp, FlowProfile)."""
    r = np.array(series["axes"]["r"])
    dr = r[1] - r[0]
    return -float(np.sum(np.array(rec["torque_r"])[r + dr / 2 <= r0 + 1e-9]))


def transport(series):
    """What carries the angular momentum (records with the FlowProfile keys; None before them):
    per radius of TRANSPORT_RADII and record, the particles' velocity dispersion over c = T*^(1/2), the
    forces' stress as an alpha, F / (2 pi r^2 sigma T*), and the Reynolds stress's,
    <dv_r dv_phi> / T*; their means over TRANSPORT_WINDOW; and the first time the dispersion passes
    0.05 c at each radius."""
    recs = series["records"]
    if "torque_r" not in recs[0]:
        return None
    r = np.array(series["axes"]["r"])
    t = np.array([q["time"] for q in recs])

    def sigma_t(q, r0):  # sigma T* in the band (area-weighted, as the stresses' normalisation)
        sel = np.abs(r - r0) < 0.05
        return float(np.sum((np.array(q["sigma_r_mass"]) * np.array(q["temperature_r"]) * r)[sel]) / np.sum(r[sel]))

    out = {"radii": list(TRANSPORT_RADII), "window": list(TRANSPORT_WINDOW), "dispersion_over_c": {},
           "alpha_force": {}, "alpha_reynolds": {}}
    for r0 in TRANSPORT_RADII:
        disp, af, ar = [], [], []
        for q in recs:
            T = band_mean(series, q, "temperature_r", r0)
            disp.append(math.sqrt(band_mean(series, q, "dispersion_r", r0, power=2) / T) if T > 0 else 0.0)
            st = sigma_t(q, r0)
            af.append(force_flux(series, q, r0) / (2 * math.pi * r0 ** 2 * st) if st > 0 else 0.0)
            ar.append(band_mean(series, q, "reynolds_r", r0) / T if T > 0 else 0.0)
        out["dispersion_over_c"][str(r0)] = disp
        out["alpha_force"][str(r0)] = af
        out["alpha_reynolds"][str(r0)] = ar
    win = (t >= TRANSPORT_WINDOW[0] - 1e-6) & (t <= TRANSPORT_WINDOW[1] + 1e-6)
    out["alpha_force_mean"] = {k: float(np.mean(np.array(v)[win])) for k, v in out["alpha_force"].items()}
    out["alpha_reynolds_mean"] = {k: float(np.mean(np.array(v)[win])) for k, v in out["alpha_reynolds"].items()}
    out["dispersion_passes_0.05_at"] = {k: next((float(a) for a, d in zip(t, v) if d > 0.05), None)
                                        for k, v in out["dispersion_over_c"].items()}
    return out


def analyse(d):
    s, name = load_series(d)
    recs = s["records"]
    first, last = recs[0], recs[-1]
    m0 = first["mass"]["total"]
    return {
        "name": name,
        "solver": s["solver"],
        "h": grid_step(s),
        "temperature_exponent": scene_value(s, "disk.temperature_exponent", 1.0),  # runs before the key: 1
        "inner_taper": scene_value(s, "disk.inner_taper", 0.0),                    # runs before the key: none
        "inner_boundary": scene_value(s, "sph.inner_boundary", 0.0),               # runs before the key: none
        "held": s["initial"].get("inner_boundary_held", 0),
        "outer_boundary": scene_value(s, "sph.outer_boundary", 0.0),               # runs before the key: none
        "held_outer": s["initial"].get("outer_boundary_held", 0),
        "boundary_spin": scene_value(s, "sph.boundary_spin", "free"),                # runs before the key: free
        "alpha": scene_value(s, "sph.alpha"),
        "balsara": scene_value(s, "sph.balsara"),
        "cullen_dehnen": scene_value(s, "sph.cullen_dehnen", False),                # runs before the key: off
        "integral_gradients": scene_value(s, "sph.integral_gradients", False),      # runs before the key: off
        "central_mass": scene_value(s, "disk.central_mass"),
        "disk_mass": scene_value(s, "disk.mass"),
        "T0": scene_value(s, "disk.temperature"),
        "eta": scene_value(s, "sph.eta"),
        "dt_max": scene_value(s, "run.dt_max"),
        "particles": first["particles"],
        "glass_steps": scene_value(s, "particles.glass_steps", 0),                   # runs before the key: rings
        "t_end": last["time"],
        "steps": last["step"],
        "Q_t0": {str(c): toomre_q(s, c) for c in Q_RADII},
        "time": [r["time"] for r in recs],
        "profile_change": {k: profile_change(s, *v) for k, v in RANGES.items()},
        "front_5pc": front(s),
        "orbital_period": orbital_period(s),
        "dL_over_L": [r["drift"]["angular_momentum"] for r in recs],
        "dE_over_E": [r["drift"]["energy"] for r in recs],
        "mass_error": abs(last["mass"]["total"] - m0) / m0,
        "rim_clamped_fraction": s["initial"]["rim_clamped_fraction"],
        "rayleigh_unstable_beyond": rayleigh_unstable_beyond(s),
        "sound_speed_t0": {str(c): math.sqrt(scene_value(s, "disk.gamma") * local_state(s, c)["T"]) for c in (1.5, 1.8)},
        "mass_beyond_2": {str(t): mass_beyond(s, min(recs, key=lambda r: abs(r["time"] - t)), 2.0) for t in (0.0, 8.0, 16.0, 32.0)},
        "energy_bound_passed_at": next((r["time"] for r in recs if abs(r["drift"]["energy"]) > scene_value(s, "run.max_energy_drift")), None),
        "accreted_fraction": last["mass"]["accreted"] / m0,
        "lost_fraction": last["mass"]["lost"] / m0,
        "profiles": {str(t): binned(s, min(recs, key=lambda r: abs(r["time"] - t)), 0.3, 1.8)[1].tolist()
                     for t in (0.0, 8.0, 16.0, 24.0, 32.0) + ((last["time"],) if continued(last["time"]) else ())},
        "transport": transport(s),
        "scene_sha256": scene_sha256(s),
        "run_git_commit": s["provenance"].get("git_commit"),
    }


def nearest(row, t):
    """The index of the record nearest time t."""
    return min(range(len(row["time"])), key=lambda i: abs(row["time"][i] - t))


def at(row, key, t):
    k = nearest(row, t)
    return row[key]["inner"][k] if key == "profile_change" else row[key][k]


def ring_cell(w, held):
    """A boundary ring's table cell: its width w and the particles it holds, or - for none."""
    return "-" if not w else f"{w:g} ({held})"


def table(rows):
    lines = ["| grid | h | M_disk, T0 | T ~ sigma^q, q | inner taper w | boundary rings w inner, outer (held) | alpha, switch | M_c, eta, dt_max | particles | start | t_end | steps | Q(0.5, 1.0, 1.5) at t = 0 | max abs(d sigma/sigma), [0.5, 1.6], "
             "at t = 2 / 4 / 8 / 16 / 24 / 32 | the same over [0.3, 1.8] at t_end | within 5 %? | abs(dL/L) at t_end | "
             "abs(dE/E) at t_end | accreted / lost mass | mass bookkeeping error |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        q = ", ".join(f"{v:.1f}" for v in r["Q_t0"].values())
        pc = " / ".join(f"{100 * at(r, 'profile_change', t):.1f} %" if t <= r["t_end"] + 1e-6 else "-"
                        for t in (2, 4, 8, 16, 24, 32))
        if continued(r["t_end"]):  # the light disk's two orbits take past t = 32: its last change too
            pc += f" (t = {r['t_end']:g}: {100 * r['profile_change']['inner'][-1]:.1f} %)"
        worst = max(r["profile_change"]["inner"])
        passed = next((t for t, c in zip(r["time"], r["profile_change"]["inner"]) if c >= BOUND), None)
        start = f"glass, {r['glass_steps']} steps" if r["glass_steps"] else "rings"
        ib = f"{ring_cell(r['inner_boundary'], r['held'])}, {ring_cell(r['outer_boundary'], r['held_outer'])}"
        if r["boundary_spin"] != "free":
            ib += f", {r['boundary_spin']} spin"
        lines.append(f"| {r['solver']} | {'-' if r['h'] is None else r['h']} | {r['disk_mass']:g}, {r['T0']:g} | {r['temperature_exponent']:g} | {r['inner_taper']:g} | "
                     f"{ib} | "
                     f"{r['alpha']:g}, {'Cullen-Dehnen' if r['cullen_dehnen'] else 'Balsara' if r['balsara'] else 'none'}{', integral gradients' if r['integral_gradients'] else ''} | {r['central_mass']:g}, {r['eta']:g}, {r['dt_max']:g} | {r['particles']} | "
                     f"{start} | {r['t_end']:g} | {r['steps']} | {q} | {pc} | "
                     f"{100 * r['profile_change']['wide'][-1]:.1f} % | {'yes' if worst < BOUND else '**no**'} "
                     f"(max {100 * worst:.1f} %{'' if passed is None else f', from t = {passed:.1f}'}) | {r['dL_over_L'][-1]:.1e} | {r['dE_over_E'][-1]:.1e} | "
                     f"{100 * r['accreted_fraction']:.2f} % / {100 * r['lost_fraction']:.2f} % | {r['mass_error']:.0e} |")
    lines += ["", "| run | clamped mass at t = 0 | j^2 = (r v_phi)^2 falls (kappa^2 < 0, Rayleigh-unstable) at t = 0 from r = | "
                  "c = (gamma* T)^(1/2) at r = 1.5, 1.8 | mass beyond r = 2 at t = 0 / 8 / 16 / 32 | "
                  "abs(dE/E) past run.max_energy_drift at |", "|---|---|---|---|---|---|"]
    for r in rows:
        c = ", ".join(f"{v:.2f}" for v in r["sound_speed_t0"].values())
        m = " / ".join(f"{v:.3f}" for v in r["mass_beyond_2"].values())
        passed = "-" if r["energy_bound_passed_at"] is None else f"t = {r['energy_bound_passed_at']:.1f}"
        ray = "-" if r["rayleigh_unstable_beyond"] is None else f"{r['rayleigh_unstable_beyond']:g}"
        lines.append(f"| {r['name']} | {100 * r['rim_clamped_fraction']:.1f} % | {ray} | {c} | {m} | {passed} |")
    lines += ["", "First time each 0.1-wide bin's sigma has changed by more than 5 % (sign of the change; bins "
                  "labelled by their inner edge):", "", "| run | " + " | ".join(f"{b['r']:g}" for b in rows[0]["front_5pc"]) + " |",
              "|---|" + "---|" * len(rows[0]["front_5pc"])]
    for r in rows:
        cells = ["-" if b["time"] is None else f"{b['time']:.1f} ({b['sign']})" for b in r["front_5pc"]]
        lines.append(f"| {r['name']} | " + " | ".join(cells) + " |")
    lines.append(f"| orbital period 2 pi r / v_phi at the bin centre, t = 0, {rows[0]['name']} | " +
                 " | ".join("-" if p is None else f"{p:.1f}" for p in rows[0]["orbital_period"]) + " |")
    tr = [r for r in rows if r["transport"]]
    if tr:
        t0 = tr[0]["transport"]
        w = "-".join(f"{v:g}" for v in t0["window"])
        lines += ["", "What carries the angular momentum (diagnostics' FlowProfile; docs/sph.md, Diagnostics). "
                      "Dispersion: the particles' rms velocity about their bin's mean flow over c = T*^(1/2), "
                      "within 0.05 of r; alpha_force = F / (2 pi r^2 sigma T*) with F the angular momentum per "
                      "unit time that pressure, viscosity and self-gravity carry out through r (minus the forces' "
                      f"torque inside r); alpha_Reynolds = <dv_r dv_phi> / T*; both averaged over t = {w}.", "",
                  "| run | dispersion / c at t = 1 / 2 / 4 / 8, " + ", ".join(f"r = {x:g}" for x in t0["radii"]) +
                  " | dispersion first above 0.05 c at t, " + " / ".join(f"{x:g}" for x in t0["radii"]) +
                  " | alpha_force, " + " / ".join(f"{x:g}" for x in t0["radii"]) +
                  " | alpha_Reynolds, " + " / ".join(f"{x:g}" for x in t0["radii"]) + " |",
                  "|---|" + "---|" * len(t0["radii"]) + "---|---|---|"]
        for r in tr:
            t = r["transport"]
            disp = [" / ".join(f"{t['dispersion_over_c'][str(x)][nearest(r, tt)]:.3f}" if tt <= r["t_end"] + 1e-6 else "-"
                               for tt in (1, 2, 4, 8)) for x in t["radii"]]
            first = " / ".join("-" if v is None else f"{v:.1f}" for v in t["dispersion_passes_0.05_at"].values())
            af = " / ".join(f"{v:.4f}" for v in t["alpha_force_mean"].values())
            ar = " / ".join(f"{v:.4f}" for v in t["alpha_reynolds_mean"].values())
            lines.append(f"| {r['name']} | " + " | ".join(disp) + f" | {first} | {af} | {ar} |")
    return "\n".join(lines) + "\n"


def transport_chart(out, rows, labels):
    """The particles' velocity dispersion against time at each transport radius, and the two stresses
    at r = 0.5, for the runs with FlowProfile records: one row of five panels per MAX_LINES runs."""
    runs = [(r, name) for r, name in zip(rows, labels) if r["transport"]]
    groups = chunks(runs)
    fig, axes = plt.subplots(len(groups), 6, figsize=(28, 4.0 * len(groups)), squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1, 1, 1, 1, 1.5]})
    for ax, group in zip(axes, groups):
        for k, (r, name) in enumerate(group):
            t, colour = r["transport"], f"C{k}"
            for a, x in zip(ax[:3], TRANSPORT_RADII):
                a.semilogy(r["time"], np.maximum(t["dispersion_over_c"][str(x)], 1e-4), color=colour, label=name)
            ax[3].plot(r["time"], t["alpha_force"]["0.5"], "-", color=colour)
            ax[4].plot(r["time"], t["alpha_reynolds"]["0.5"], "-", color=colour)
        for a, x in zip(ax[:3], TRANSPORT_RADII):
            a.set(xlabel="t", ylabel="velocity dispersion / c", title=f"particle disorder at r = {x:g}")
        ax[3].set(xlabel="t", ylabel="alpha_force", title="forces' stress at r = 0.5")
        ax[4].set(xlabel="t", ylabel="alpha_Reynolds", title="Reynolds stress (random motions), r = 0.5")
        for a in ax[3:]:
            a.axhline(0, color="k", lw=0.6)
        legend_panel(ax[5], ax[0])
    fig.tight_layout()
    save(fig, os.path.join(out, "transport.png"), dpi=90)


def run_labels(rows):
    """The parts of the run folders' names (grid, N, --set) that are not common to all rows."""
    parts = [r["name"].split("-") for r in rows]
    common = set.intersection(*(set(p) for p in parts)) if len(rows) > 1 else set()
    return ["-".join(t for t in p if t not in common) or r["name"] for p, r in zip(parts, rows)]


def chart(out, rows):
    """sigma(r) at t = 0 and later, the profile change against time, where sigma has fallen by 5 %
    (each bin up to r = 1.2 at the first time it has) and the drift of L and E: one row of four panels
    per MAX_LINES runs (dgplot.charts), the row's runs named beside it."""
    groups = chunks(list(zip(rows, run_labels(rows))))
    fig, axes = plt.subplots(len(groups), 5, figsize=(25, 4.0 * len(groups)), squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1, 1, 1, 1.5]})
    edges = np.arange(0.3, 1.8 + 1e-9, 0.1)
    mid = 0.5 * (edges[:-1] + edges[1:])
    for ax, group in zip(axes, groups):
        for k, (r, name) in enumerate(group):
            colour = f"C{k}"
            for t, prof in r["profiles"].items():
                if float(t) in (0.0, r["t_end"]) or (float(t) < r["t_end"] and len(rows) <= 3):
                    ax[0].plot(mid, prof, color=colour, alpha=1 if float(t) else 0.35)
            ax[1].plot(r["time"], 100 * np.array(r["profile_change"]["inner"]), color=colour, label=name)
            fell = [(b["time"], b["r"]) for b in r["front_5pc"] if b["sign"] == "-" and b["r"] <= 1.2 + 1e-9]
            if fell:
                t, rb = zip(*sorted(fell))
                ax[2].plot(t, rb, marker="o", ms=3, color=colour)
            ax[3].semilogy(r["time"], np.maximum(r["dL_over_L"], 1e-12), color=colour)
            ax[3].semilogy(r["time"], np.maximum(r["dE_over_E"], 1e-12), "--", color=colour, alpha=0.5)
        ax[0].set(xlabel="r", ylabel="sigma (0.1 bins)", title="sigma(r) at t = 0 (faint) and later")
        ax[1].axhline(100 * BOUND, color="k", lw=0.8)
        ax[1].set(xlabel="t", ylabel="max |d sigma / sigma| (%)", title="profile change against t = 0, [0.5, 1.6]")
        ax[2].set(xlabel="first time the bin's sigma fell by 5 %", ylabel="bin (inner edge), r <= 1.2",
                  title="where sigma has fallen by 5 %")
        ax[3].set(xlabel="t", title="|dL/L|, |dE/E| (dashed), removed amounts in")
        legend_panel(ax[4], ax[1])
    ns = sorted({r["particles"] for r in rows})
    disks = ", ".join(sorted({f"M_disk = {r['disk_mass']:g}, T0 = {r['T0']:g}" for r in rows}))
    fig.suptitle(f"hot disk ({disks}; no rings), N = {', '.join(map(str, ns))}, to t = {max(r['t_end'] for r in rows):g}")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    save(fig, os.path.join(out, "hot_disk.png"), dpi=90)


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: plot_sph_hot_disk.py OUT_DIR RUN_DIR [RUN_DIR ...]")
    out = sys.argv[1]
    rows = [analyse(d) for d in sys.argv[2:]]
    os.makedirs(out, exist_ok=True)
    chart(out, rows)
    if any(r["transport"] for r in rows):
        transport_chart(out, rows, run_labels(rows))
    write_atomically(os.path.join(out, "hot_disk.md"), table(rows))
    write_atomically(os.path.join(out, "hot_disk.json"),
                     json.dumps({"git_commit": git_commit(), "bound": BOUND, "runs": rows}, indent=1))


if __name__ == "__main__":
    main()
