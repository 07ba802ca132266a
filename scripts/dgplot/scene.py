"""A run's scene and records, read from its diagnostics dict (json.load of diagnostics.json, or
series.read): scene values, the grid, the provenance hash, the record at a time, the local state."""
import hashlib
import tomllib

import numpy as np

_REQUIRED = object()


def scene_value(series, key, default=_REQUIRED):
    """A scene value of the run (its merged scene TOML), key as "section.leaf"; `default` for runs made
    before the key existed."""
    section, leaf = key.split(".")
    table = tomllib.loads(series["scene_toml"])[section]
    return table[leaf] if default is _REQUIRED else table.get(leaf, default)


def grid_step(series):
    """The run's grid step: the Cartesian cell or the cylinder's hr (None without gravity)."""
    if series["solver"] not in ("cartesian", "cylindrical"):
        return None
    return scene_value(series, "gravity.cell" if series["solver"] == "cartesian" else "gravity.hr")


def grid_label(series):
    """The grid in words: "cartesian h=0.016", "cylindrical hr=0.02 nphi=256", "none"."""
    if series["solver"] == "cartesian":
        return f"cartesian h={grid_step(series)}"
    if series["solver"] == "cylindrical":
        return f"cylindrical hr={grid_step(series)} nphi={scene_value(series, 'gravity.nphi', None)}"
    return series["solver"]


def label(series, particles):
    h = grid_step(series)
    return f"{series['scene']} ({series['solver']} h={h}, N={particles})"


def scene_sha256(series):
    """The run's provenance hash: SHA-256 of its merged scene TOML."""
    return hashlib.sha256(series["scene_toml"].encode()).hexdigest()


def seed_of(series):
    return scene_value(series, "particles.seed")


def record_at(series, t):
    best = min(series["records"], key=lambda r: abs(r["time"] - t))
    return best if abs(best["time"] - t) < 1e-6 else None


def local_state(series, c, rec=None):
    """sigma, kappa^2 and T at radius c from a record (default t = 0): kappa^2 = (1/r^3) d(j^2)/dr,
    j = r v_phi, from a straight-line fit of j^2 within +-0.15 of c (bins without particles left out);
    sigma the unperturbed Maclaurin profile, T the record's."""
    rec = rec or series["records"][0]
    r = np.array(series["axes"]["r"])
    sig = np.array(series["axes"]["sigma_unperturbed"])
    vphi = np.array(rec["vphi_r"])
    T = np.array(rec["temperature_r"])
    sel = (vphi > 0) & (abs(r - c) < 0.15)
    slope = np.polyfit(r[sel], (r[sel] * vphi[sel]) ** 2, 1)[0]
    k = int(np.argmin(abs(r - c)))
    return {"r": c, "sigma": float(sig[k]), "kappa2": float(slope / c ** 3), "T": float(np.mean(T[sel]))}
