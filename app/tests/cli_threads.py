#!/usr/bin/python3
"""A thread count above the machine's cores is capped at the cores with a one-line note: `--threads
96000` once crashed in libgomp (and 50000 ended in "Thread creation failed"). The capped run computes
what a run with exactly the cores does, bit for bit.

The same for an SPH scene's `gravity.threads = 100000`.

Usage: cli_threads.py DISKGRAV SCENES_DIR"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe, scenes = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="diskgrav_threads_")
failures = []
cores = len(os.sched_getaffinity(0))
inp = os.path.join(tmp, "in.h5")
with h5py.File(inp, "w") as f:
    x = (np.arange(64) - 31.5) / 32
    f["sigma"] = np.maximum(0.0, 1 - x[None, :] ** 2 - x[:, None] ** 2)
    for k, v in {"grid": "cartesian", "x0": -1.0, "y0": -1.0, "hx": 1 / 32, "hy": 1 / 32}.items():
        f.attrs[k] = v


def potential(threads, out):
    return subprocess.run([exe, "potential", "--input", inp, "--output", os.path.join(tmp, out), "--planner",
                           "estimate", "--threads", str(threads)], capture_output=True, text=True, timeout=120,
                          env={k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"})


def phi(out):
    with h5py.File(os.path.join(tmp, out), "r") as f:
        return f["phi"][...], int(f.attrs["threads"])


exact = potential(cores, "exact.h5")
if exact.returncode != 0 or exact.stderr:
    failures.append(f"--threads {cores}: rc={exact.returncode} stderr={exact.stderr!r}")
for threads in (96000, 50000, cores + 1):
    r = potential(threads, f"t{threads}.h5")
    lines = r.stderr.strip().splitlines()
    if r.returncode != 0 or len(lines) != 1 or "note:" not in lines[0] or f"using {cores}" not in lines[0]:
        failures.append(f"--threads {threads}: rc={r.returncode} stderr={r.stderr!r}")
        continue
    capped, recorded = phi(f"t{threads}.h5")
    reference, _ = phi("exact.h5")
    if recorded != cores or not np.array_equal(capped, reference):
        failures.append(f"--threads {threads}: threads attribute {recorded}, phi equal: "
                        f"{np.array_equal(capped, reference)}")

r = subprocess.run([exe, "sph", os.path.join(scenes, "hot-disk.toml"), "--set", "particles=2000", "--set", "t_end=0.05",
                    "--set", "gravity.threads=100000", "--quiet", "--out", os.path.join(tmp, "sph")],
                   capture_output=True, text=True, timeout=120)
notes = [l for l in r.stderr.splitlines() if l.startswith("diskgrav: note:")]
if r.returncode != 0 or len(notes) != 1 or f"using {cores}" not in notes[0]:
    failures.append(f"sph gravity.threads=100000: rc={r.returncode} stderr={r.stderr!r}")

shutil.rmtree(tmp, ignore_errors=True)
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
