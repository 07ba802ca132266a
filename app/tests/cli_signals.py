#!/usr/bin/python3
"""SIGTERM, SIGINT and SIGHUP sent to `diskgrav potential` while it writes its output (a 2048^2 input,
about 100 MB out) end it by that signal and leave neither the temporary file nor a changed earlier
result (docs/reliability.md "Signals"). What no handler sees (SIGKILL) the next writer of the same name
cleans: it removes an unlocked ".NAME.tmp.*" whatever its PID and keeps one a live writer holds locked.

An SPH run, which handles Ctrl-C itself (cli_sph.py), leaves no temporary snapshot on SIGTERM either.

Usage: cli_signals.py DISKGRAV SCENES_DIR"""
import fcntl
import hashlib
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

exe, scenes = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="diskgrav_signals_")
failures = []
n = 2048
inp, out = os.path.join(tmp, "in.h5"), os.path.join(tmp, "out.h5")
with h5py.File(inp, "w") as f:
    x = (np.arange(n) - n / 2 + 0.5) / (n / 2)
    f["sigma"] = np.maximum(0.0, 1 - x[None, :] ** 2 - x[:, None] ** 2)
    for k, v in {"grid": "cartesian", "x0": -1.0, "y0": -1.0, "hx": 2.0 / n, "hy": 2.0 / n}.items():
        f.attrs[k] = v
command = [exe, "potential", "--input", inp, "--output", out, "--planner", "estimate", "--threads", "1"]


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def temporaries():
    return sorted(f for f in os.listdir(tmp) if ".tmp." in f)


r = subprocess.run(command, capture_output=True, text=True, timeout=120)
if r.returncode != 0:
    sys.exit(f"FAIL: earlier result: rc={r.returncode} stderr={r.stderr!r}")
earlier = digest(out)


def interrupt_mid_write(sig):
    """Starts the run, waits until its temporary file has data (HDF5 is writing), sends SIG. Returns
    (returncode, whether the signal went mid-write)."""
    p = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    temp = os.path.join(tmp, f".out.h5.tmp.{p.pid}")
    deadline = time.monotonic() + 100
    while p.poll() is None and time.monotonic() < deadline:
        try:
            if os.stat(temp).st_size > 0:
                os.kill(p.pid, sig)
                break
        except FileNotFoundError:
            pass
        time.sleep(0.0002)
    else:
        p.kill()
        p.wait()
        return p.returncode, False
    p.wait()
    return p.returncode, True


for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
    for attempt in range(3):  # the write takes a fraction of a second: retry if it finished first
        rc, mid_write = interrupt_mid_write(sig)
        if mid_write:
            break
    if not mid_write:
        failures.append(f"{sig.name}: never caught the run mid-write")
    elif rc != -sig:
        failures.append(f"{sig.name}: rc={rc}, expected death by the signal ({-sig})")
    if temporaries():
        failures.append(f"{sig.name}: left {temporaries()}")
    if digest(out) != earlier:
        failures.append(f"{sig.name}: the earlier result changed")

# A killed writer's temporary (no lock) is removed by the next writer of out.h5; a live writer's
# (holding an open-file-description lock, as diskgrav's own writers do) is kept.
stale, live = os.path.join(tmp, ".out.h5.tmp.999999999"), os.path.join(tmp, ".out.h5.tmp.888888888")
for path in (stale, live):
    with open(path, "wb") as f:
        f.write(b"half a file")
held = os.open(live, os.O_RDWR)
fcntl.fcntl(held, fcntl.F_OFD_SETLK, struct.pack("hhqqi4x", fcntl.F_WRLCK, os.SEEK_SET, 0, 0, 0))
r = subprocess.run(command, capture_output=True, text=True, timeout=120)
if r.returncode != 0 or temporaries() != [os.path.basename(live)]:
    failures.append(f"stale/live: rc={r.returncode} stderr={r.stderr!r} left={temporaries()}")
os.close(held)  # the live writer is gone now: the next run removes its file too
r = subprocess.run(command, capture_output=True, text=True, timeout=120)
if r.returncode != 0 or temporaries():
    failures.append(f"after the lock's release: rc={r.returncode} left={temporaries()}")

# SIGTERM to `diskgrav sph` while a snapshot is being written (polled for; its default action ends the
# run, the snapshot handler having removed the temporary file first).
run_dir = os.path.join(tmp, "sph")
outputs = "[" + ",".join(f"{0.02 * k:.2f}" for k in range(1, 100)) + "]"
p = subprocess.Popen([exe, "sph", os.path.join(scenes, "hot-disk.toml"), "--set", "particles=20000", "--set",
                      f"run.outputs={outputs}", "--quiet", "--out", run_dir],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
deadline, sent = time.monotonic() + 200, False
while p.poll() is None and time.monotonic() < deadline and not sent:
    try:
        for name in os.listdir(run_dir):
            if ".tmp." in name and os.stat(os.path.join(run_dir, name)).st_size > 0:
                os.kill(p.pid, signal.SIGTERM)
                sent = True
                break
    except FileNotFoundError:
        pass
    time.sleep(0.0002)
if not sent:
    p.kill()
p.wait()
left = [f for f in os.listdir(run_dir) if ".tmp." in f] if os.path.isdir(run_dir) else []
if not sent or p.returncode != -signal.SIGTERM or left:
    failures.append(f"sph SIGTERM mid-snapshot: sent={sent} rc={p.returncode} left={left}")

shutil.rmtree(tmp, ignore_errors=True)
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
