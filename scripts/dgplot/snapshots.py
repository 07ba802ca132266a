"""A run folder's HDF5 snapshots (docs/design.md "Files"): their index by time and the log10 sigma map
drawn from one."""
import os

import h5py
import numpy as np


def snapshot_index(d):
    """{time rounded to 1e-6: path} of the snapshot_*.h5 files in run folder d (none: {})."""
    snaps = {}
    for n in sorted(os.listdir(d)) if os.path.isdir(d) else []:
        if n.startswith("snapshot_") and n.endswith(".h5"):
            with h5py.File(os.path.join(d, n)) as f:
                snaps[round(float(f.attrs["time"]), 6)] = os.path.join(d, n)
    return snaps


def sigma_map(path, extent=2.3, n=400):
    """log10 sigma on an n x n image: particle mass per pixel, smoothed by a Gaussian of the median
    smoothing length's scale (the SPH kernel's standard deviation is about h / 3)."""
    from scipy.ndimage import gaussian_filter
    with h5py.File(path) as f:
        x, y, m, h = f["x"][:], f["y"][:], f["m"][:], f["h"][:]
    px = 2 * extent / n
    w, _, _ = np.histogram2d(x, y, bins=n, range=[[-extent, extent], [-extent, extent]], weights=m)
    sig = gaussian_filter(w / px ** 2, sigma=max(np.median(h) / 3 / px, 0.5))
    with np.errstate(divide="ignore"):
        return np.log10(sig.T)


def load_run(d):
    """(diagnostics dict, snapshot index) of run folder d (dgplot.manifest.load_series)."""
    from .manifest import load_series
    return load_series(d)[0], snapshot_index(d)
