#!/usr/bin/python3
"""scripts/import_series.py and dgplot on a small hand-made diagnostics.json: the compact series.h5
reads back every float64 field exactly, the float32 profiles within 2^-24 relative, the thinned keys
only in the records that keep them, the cropped flow profiles as NaN beyond the radius kept; the
manifest entry names the run, its overrides and `dirty`; a tampered series.h5 fails its sha256 check.
Usage: series_round_trip_test.py SCRIPTS_DIR (dgplot importable: PYTHONPATH=SCRIPTS_DIR)."""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

from dgplot import manifest, series

scripts = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_series_")
rng = random.Random(7)
bins = 40
r = [0.0125 + 0.05 * k for k in range(bins)]   # 0 .. 2: the flow profiles are kept inside FLOW_RADIUS


def profile():
    return [rng.uniform(-1, 1) * 10 ** rng.uniform(-12, 3) for _ in range(bins)]


def record(i, n):
    return {"step": 10 * i, "time": 0.25 * i + rng.random() * 1e-9, "particles": 4000 - i,
            "snapshot": "snapshot_0001.h5" if i == 2 else None, "clumps": i,
            "energy": {"total": -0.2 + rng.random() * 1e-7, "kinetic": rng.random()},
            "drift": {"energy": rng.random() * 1e-5, "angular_momentum": 0.0 if i == 0 else rng.random() * 1e-9},
            "jeans_cells": {"min": None if i == 1 else rng.random(), "fraction_below_4": 0.0},
            "ring_amplitude": [rng.random() for _ in range(3)],
            "ring_growth_rate": [None, rng.random(), None] if i else [None] * 3,
            "sigma_r": profile(), "sigma_r_mass": profile(), "temperature_r": profile(), "vphi_r": profile(),
            "vr_r": profile(), "torque_r": profile(), "reynolds_r": profile(), "dispersion_r": profile(),
            "fourier": [[rng.random() for _ in range(16)] for _ in range(5)],
            **({"inner_boundary": {"held": 12, "lz": rng.random()}} if i >= 3 else {})}


n = 6
doc = {"scene": "test-disk", "solver": "cartesian",
       "scene_toml": "name = 'test-disk'\n[gravity]\ncell = 0.05\n[particles]\nseed = 3\n",
       "axes": {"r": r, "fourier_r": [0.1, 0.3, 0.5, 0.7, 0.9]},
       "initial": {"particles": 4000}, "provenance": {"git_commit": "0123abc-dirty"},
       "records": [record(i, n) for i in range(n)]}
run = os.path.join(tmp, "a-very-long-run-folder-name-with-sets-disk.mass=0.05")
os.makedirs(run)
with open(os.path.join(run, "diagnostics.json"), "w") as f:
    json.dump(doc, f, indent=1)
study = os.path.join(tmp, "study")
cmd = ["/usr/bin/python3", os.path.join(scripts, "import_series.py"), run, study, "r#", "--set", "disk.mass=0.05"]
rid = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()
assert rid == "r01", rid
assert subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip() == "r01"  # same name: same id
with open(os.path.join(run, "diagnostics.json")) as f:
    ref = json.load(f)
back, name = manifest.load_series(os.path.join(study, "runs", rid))
assert name == os.path.basename(run), name
e = manifest.read(study)["runs"][rid]
assert e["dirty"] is True and e["overrides"] == ["disk.mass=0.05"] and e["particles"] == 4000 and e["seed"] == 3, e
assert e["grid"] == "cartesian h=0.05" and e["records"] == n, e
assert {k: v for k, v in back.items() if k != "records"} == {k: v for k, v in ref.items() if k != "records"}

keep = {0, 2, n - 1}                       # the first, the snapshot's and the last record
crop = sum(1 for x in ref["axes"]["r"] if x < series.FLOW_RADIUS)
assert 0 < crop < bins, crop
checked32 = 0
for i, (a, b) in enumerate(zip(ref["records"], back["records"])):
    for key in ("step", "time", "particles", "snapshot", "clumps", "energy", "drift", "jeans_cells",
                "ring_amplitude", "ring_growth_rate", "sigma_r", "inner_boundary"):
        assert a.get(key) == b.get(key), (i, key, a.get(key), b.get(key))   # float64: exact
    assert list(a) == list(b) or i not in keep, (i, list(a), list(b))
    for key in ("sigma_r_mass", "temperature_r"):    # the flow run: whole at the kept records, float64
        assert a[key] == b[key] if i in keep else len(b[key]) == bins, (i, key)
    inner = ("torque_r", "reynolds_r", "dispersion_r") + (() if i in keep else ("sigma_r_mass", "temperature_r"))
    for key in inner:                                 # the bins inside FLOW_RADIUS exact, NaN beyond
        assert b[key][:crop] == a[key][:crop], (i, key)
        assert all(math.isnan(x) for x in b[key][crop:]) and len(b[key]) == bins, (i, key)
    for key in ("vphi_r", "vr_r", "fourier"):
        if i not in keep:
            assert key not in b, (i, key)
            continue
        if key == "vphi_r":
            assert a[key] == b[key], (i, key)
            continue
        flat_a = a[key] if key == "vr_r" else sum(a[key], [])
        flat_b = b[key] if key == "vr_r" else sum(b[key], [])
        for x, y in zip(flat_a, flat_b):     # float32: the nearest value, within 2^-24 relative
            assert abs(x - y) <= abs(x) * 2 ** -24, (i, key, x, y)
            checked32 += 1
        assert any(x != y for x, y in zip(flat_a, flat_b)), (i, key, "not stored as float32?")
assert checked32 == 3 * (bins + 5 * 16), checked32

# A run with no snapshot between its first and last record keeps its Fourier tables in every record.
quiet = dict(doc, records=[dict(rec, snapshot=None) for rec in doc["records"]])
series.write(quiet, os.path.join(tmp, "quiet.h5"))
back = series.read(os.path.join(tmp, "quiet.h5"))
assert all("fourier" in rec for rec in back["records"]), "fourier thinned in a run without outputs"
assert all(("vphi_r" in rec) == (i in (0, n - 1)) for i, rec in enumerate(back["records"]))

path = os.path.join(study, e["series"])
with open(path, "r+b") as f:               # one byte changed: the manifest's sha256 no longer matches
    f.seek(os.path.getsize(path) // 2)
    byte = f.read(1)
    f.seek(-1, 1)
    f.write(bytes([byte[0] ^ 0xFF]))
try:
    manifest.load_series(os.path.join(study, "runs", rid))
except manifest.ChecksumError:
    pass
else:
    raise AssertionError("a tampered series.h5 passed the sha256 check")
print(f"series.h5 round trip: {n} records, {checked32} float32 values within 2^-24, tampered file refused")
