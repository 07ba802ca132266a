#!/usr/bin/python3
"""A full disk is exit 1 with one line that gives the system's reason, never a crash (HDF5's exit
handler once crashed after a failed close), and leaves no output, no temporary file and any earlier
result byte for byte. The disk fills by fault injection (enospc_shim.c: write/pwrite/writev fail with
ENOSPC after N bytes) at several N, always; and on a real 2 MB tmpfs where this machine lets us mount one.

Usage: cli_full_disk.py DISKGRAV ENOSPC_SHIM SCENES_DIR [MPIRUN...]
With a launcher (the cli_full_disk_mpi case) only rank 0's disk fills, under mpirun: every rank exits,
the job with 1, and rank 0 says why."""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe, shim, scenes = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
tmp = tempfile.mkdtemp(prefix="diskgrav_full_disk_")
failures = []


def density(path, n):
    x = (np.arange(n) - n / 2 + 0.5) / (n / 2)
    r2 = x[None, :] ** 2 + x[:, None] ** 2
    with h5py.File(path, "w") as f:
        f["sigma"] = np.where(r2 < 0.8, 1 - r2, 0.0)
        for k, v in {"grid": "cartesian", "x0": -1.0, "y0": -1.0, "hx": 2.0 / n, "hy": 2.0 / n}.items():
            f.attrs[k] = v
    return path


def potential(inp, out, env=None):
    return subprocess.run([exe, "potential", "--input", inp, "--output", out, "--planner", "estimate",
                           "--threads", "1"], capture_output=True, text=True, timeout=120, env=env)


def shimmed(after):
    return dict(os.environ, LD_PRELOAD=shim, DISKGRAV_ENOSPC_AFTER=str(after))


def expect_full(name, r, folder, expected_entries, earlier=None):
    """exit 1, one line naming ENOSPC's reason, exactly EXPECTED_ENTRIES in FOLDER, EARLIER kept."""
    lines = r.stderr.strip().splitlines()
    entries = sorted(os.listdir(folder))
    if r.returncode != 1 or len(lines) != 1 or "No space left on device" not in r.stderr:
        failures.append(f"{name}: rc={r.returncode} stderr={r.stderr!r}")
    if entries != sorted(expected_entries):
        failures.append(f"{name}: left {entries}, expected {sorted(expected_entries)}")
    if earlier is not None:
        path, data = earlier
        with open(path, "rb") as f:
            if f.read() != data:
                failures.append(f"{name}: the earlier result {path} changed")


def finish():
    shutil.rmtree(tmp, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


if len(sys.argv) > 4:
    launcher = sys.argv[4].split()
    work = os.path.join(tmp, "mpi")
    os.mkdir(work)
    inp, out = density(os.path.join(work, "in.h5"), 64), os.path.join(work, "out.h5")
    r = potential(inp, out)
    with open(out, "rb") as f:
        earlier = f.read()
    for after in (0, 50_000):
        rank0_shim = (f'if [ "$OMPI_COMM_WORLD_RANK" = 0 ]; then export LD_PRELOAD={shim} '
                      f'DISKGRAV_ENOSPC_AFTER={after}; fi; exec "$0" "$@"')
        r = subprocess.run(launcher + ["sh", "-c", rank0_shim, exe, "potential", "--input", inp, "--output", out,
                                       "--planner", "estimate", "--threads", "1"],
                           capture_output=True, text=True, timeout=120)
        ours = [l for l in r.stderr.splitlines() if l.startswith("diskgrav:")]
        entries = sorted(os.listdir(work))
        with open(out, "rb") as f:
            kept = f.read() == earlier
        if r.returncode != 1 or len(ours) != 1 or "No space left on device" not in ours[0] or not kept or \
                entries != ["in.h5", "out.h5"]:
            failures.append(f"mpi N={after}: rc={r.returncode} ours={ours} left={entries} earlier kept={kept}")
    finish()

# --- fault injection: every N, over an earlier result and into a new name ---------------------------
work = os.path.join(tmp, "shim")
os.mkdir(work)
inp = density(os.path.join(work, "in.h5"), 64)  # three 32 KiB fields: 50 000 bytes fail mid-file
out = os.path.join(work, "out.h5")
r = potential(inp, out)
if r.returncode != 0:
    failures.append(f"earlier result: rc={r.returncode} stderr={r.stderr!r}")
with open(out, "rb") as f:
    earlier = f.read()
for after in (0, 1000, 50_000):
    expect_full(f"shim N={after} over an earlier result", potential(inp, out, shimmed(after)), work,
                ["in.h5", "out.h5"], (out, earlier))
    expect_full(f"shim N={after} new name", potential(inp, os.path.join(work, "new.h5"), shimmed(after)),
                work, ["in.h5", "out.h5"])
# The shim itself passes a run that fits (so the cases above fail for the disk, not for the shim).
r = potential(inp, os.path.join(work, "fits.h5"), shimmed(10**9))
if r.returncode != 0 or r.stderr or not os.path.exists(os.path.join(work, "fits.h5")):
    failures.append(f"shim with room: rc={r.returncode} stderr={r.stderr!r}")

# SPH snapshots go through the same file layer: a full disk mid-snapshot leaves no temporary file.
run_dir = os.path.join(tmp, "sph")
r = subprocess.run([exe, "sph", os.path.join(scenes, "hot-disk.toml"), "--set", "particles=2000",
                    "--set", "t_end=0.05", "--quiet", "--out", run_dir], capture_output=True, text=True,
                   timeout=300, env=shimmed(50_000))
left = [f for f in os.listdir(run_dir) if ".tmp." in f] if os.path.isdir(run_dir) else []
if r.returncode != 1 or "No space left on device" not in r.stderr or left or r.returncode < 0:
    failures.append(f"sph under the shim: rc={r.returncode} stderr={r.stderr[-400:]!r} left={left}")

# --- a real full disk: a 2 MB tmpfs -----------------------------------------------------------------
small = os.path.join(tmp, "small")
os.mkdir(small)
mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", small], capture_output=True,
                         text=True).returncode == 0
if not mounted:
    print("note: cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN): the real-disk part is skipped")
else:
    try:
        big = density(os.path.join(tmp, "big.h5"), 512)  # 2 MiB per field: refused from its size
        expect_full("tmpfs, output larger than the disk", potential(big, os.path.join(small, "o.h5")), small, [])
        mid = density(os.path.join(tmp, "mid.h5"), 160)  # 200 KiB per field: fits, until the filler
        r = potential(mid, os.path.join(small, "o.h5"))
        if r.returncode != 0:
            failures.append(f"tmpfs earlier result: rc={r.returncode} stderr={r.stderr!r}")
        with open(os.path.join(small, "o.h5"), "rb") as f:
            earlier_small = f.read()
        with open(os.path.join(small, "filler"), "wb") as f:  # leaves room for two fields, not three
            f.write(b"\0" * (2 * 1024 * 1024 - len(earlier_small) - 450 * 1024))
        expect_full("tmpfs, disk full mid-file", potential(mid, os.path.join(small, "o.h5")), small,
                    ["filler", "o.h5"], (os.path.join(small, "o.h5"), earlier_small))
    finally:
        subprocess.run(["umount", small])

finish()
