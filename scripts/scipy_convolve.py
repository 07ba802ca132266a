#!/usr/bin/python3
"""The Cartesian solve as a user would otherwise write it: the paper's free-space convolution
Phi_p = -sum_s q_s K(x_p - x_s), q_s = sigma_s h^2, K = 1/r and K(0) = 1 / (0.5 h) (docs/method.md §2.2), with
scipy.signal.fftconvolve on the doubled (Hockney) grid: the kernel array holds K at every offset
(-n .. n-1) h of the 2n x 2n grid, and the n x n block of the linear convolution that belongs to the
grid's own cells is Phi. Per size it

  - checks the result against `diskgrav potential --kernel paper` on the same density (an HDF5 input
    written here, docs/file-formats.md): max |Phi_scipy - Phi_diskgrav| / max |Phi| <= --tol;
  - times fftconvolve alone (kernel array and charges built beforehand, as diskgrav's solve time
    excludes its kernel spectrum), the median of --repeats calls; fftconvolve is single-threaded, so
    the row says threads 1 (diskgrav is run with --threads 1 for the check, and its own solve time
    is printed beside, not written as a row);
  - measures the peak resident memory of a process that does only that size (each size in its own
    child process, since the high-water mark only grows).

Writes a JSON list of rows {"solver": "scipy.signal.fftconvolve", "precision": "double", "n", "threads": 1,
"ranks": 1, "seconds", "fftw_pair_seconds": null, "peak_rss_bytes", "repeats", "check_max_rel_diff",
"provenance"} to --json, for scripts/scaling to merge into results/scaling/scaling.json. Exit status 1
when a check fails.

Usage: scripts/scipy_convolve.py [--sizes 512,1024,2048] [--repeats 5] [--json OUT] [--build DIR | --diskgrav EXE]
                                 [--tol 1e-10]
"""
import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np
import scipy
import scipy.signal

from dgplot.files import ROOT, git_commit, write_atomically

SOLVER = "scipy.signal.fftconvolve"


def grid(n):
    """The square [-1, 1]^2 in n x n cells: corner, spacing."""
    return -1.0, 2.0 / n


def density(n):
    """A reproducible positive density with structure at every scale."""
    return np.random.default_rng(20261214 + n).random((n, n)) ** 3


def kernel_array(n, h):
    """K = 1/r at the offsets (-n .. n-1) h of the doubled grid, K(0) = 1 / (0.5 h)."""
    d = (np.arange(2 * n) - n) * h
    r = np.hypot(d[None, :], d[:, None])
    r[n, n] = 0.5 * h
    return 1.0 / r


def scipy_phi(sigma, K, h):
    n = sigma.shape[0]
    full = scipy.signal.fftconvolve(sigma * (h * h), K, mode="full")
    # full[p + n] = sum_s q_s K[p - s + n]: offset (p - s) h.
    return -full[n:2 * n, n:2 * n]


def diskgrav_phi(exe, sigma, x0, h, tmp):
    inp, out = os.path.join(tmp, "in.h5"), os.path.join(tmp, "out.h5")
    with h5py.File(inp, "w") as f:
        f["sigma"] = sigma
        f.attrs.update({"grid": "cartesian", "x0": x0, "y0": x0, "hx": h, "hy": h})
    r = subprocess.run([exe, "potential", "--input", inp, "--output", out, "--kernel", "paper", "--planner",
                        "estimate", "--threads", "1"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise RuntimeError("diskgrav potential failed: " + r.stderr.strip())
    with h5py.File(out) as f:
        return f["phi"][...], float(f.attrs["seconds"])


def one_size(n, repeats):
    """Child process: time one size; report seconds, peak RSS and the result's path."""
    x0, h = grid(n)
    sigma = density(n)
    K = kernel_array(n, h)
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        phi = scipy_phi(sigma, K, h)
        times.append(time.perf_counter() - t)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: KiB
    return phi, float(np.median(times)), peak


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", "--sizes", dest="n", default="512,1024,2048", help="sizes n (n x n cells)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder holding app/diskgrav")
    ap.add_argument("--diskgrav", help="the diskgrav program (default: BUILD/app/diskgrav)")
    ap.add_argument("--tol", type=float, default=1e-10)
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)  # internal: one size, result to --out
    ap.add_argument("--out", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        phi, seconds, peak = one_size(a.child, a.repeats)
        np.save(a.out, phi)
        print(json.dumps({"seconds": seconds, "peak_rss_bytes": peak}))
        return 0
    exe = a.diskgrav or os.path.join(a.build, "validation", "diskgrav")
    if a.repeats < 1:
        sys.exit("--repeats must be at least 1")
    ns = [int(v) for v in a.n.split(",") if v]
    if a.json:  # fail on a missing folder before the run
        if not os.path.isdir(os.path.dirname(os.path.abspath(a.json))):
            sys.exit(f"{a.json}: folder does not exist")
    provenance = {"git_commit": git_commit(), "cpu_model": cpu_model(), "cores": os.cpu_count(),
                  "python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                  "threads": 1, "ranks": 1, "timestamp_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                  "method": "scipy.signal.fftconvolve(sigma h^2, K on the 2n x 2n doubled grid, mode='full'), the "
                            "n x n block of the grid's own cells; timing: fftconvolve alone, median of repeats, each "
                            "size in its own process; checked against diskgrav potential --kernel paper --planner "
                            "estimate --threads 1"}
    rows, failed = [], 0
    with tempfile.TemporaryDirectory(prefix="diskgrav_scipy_") as tmp:
        for n in ns:
            out = os.path.join(tmp, f"phi{n}.npy")
            env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
            r = subprocess.run([sys.executable, os.path.abspath(__file__), "--child", str(n), "--repeats",
                                str(a.repeats), "--out", out], capture_output=True, text=True, env=env)
            if r.returncode != 0:
                sys.exit(f"n = {n}: timing child failed: {r.stderr.strip()}")
            timing = json.loads(r.stdout.strip().splitlines()[-1])
            phi = np.load(out)
            x0, h = grid(n)
            ref, dg_seconds = diskgrav_phi(exe, density(n), x0, h, tmp)
            diff = float(np.max(np.abs(phi - ref)) / np.max(np.abs(ref)))
            ok = diff <= a.tol
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} n = {n}: scipy fftconvolve {timing['seconds']:.4f} s (median of "
                  f"{a.repeats}, 1 thread, peak RSS {timing['peak_rss_bytes'] / 2**20:.0f} MiB); diskgrav potential "
                  f"--threads 1 solve {dg_seconds:.4f} s; max relative difference {diff:.2e} (bound {a.tol:g})")
            rows.append({"solver": SOLVER, "precision": "double", "n": n, "threads": 1, "ranks": 1,
                         "seconds": timing["seconds"], "fftw_pair_seconds": None,
                         "peak_rss_bytes": timing["peak_rss_bytes"], "repeats": a.repeats,
                         "check_max_rel_diff": diff, "provenance": provenance})
    if a.json:
        write_atomically(a.json, json.dumps(rows, indent=1) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
