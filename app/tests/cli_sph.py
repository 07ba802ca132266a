#!/usr/bin/env python3
"""`diskgrav sph` end to end: bad input gives one line on stderr, exit 2 and no output folder; a small
run writes readable snapshots and a diagnostics series; a restart continues it; Ctrl-C leaves every
snapshot complete.  Usage: cli_sph.py DISKGRAV SCENES_DIR"""
import json, os, shutil, signal, subprocess, sys, tempfile, time
import h5py

exe, scenes = sys.argv[1], sys.argv[2]
hot = os.path.join(scenes, "hot-disk.toml")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args, **kw):
    return subprocess.run([exe, "sph"] + args, capture_output=True, text=True, **kw)


with tempfile.TemporaryDirectory() as tmp:
    bad = [
        ([hot, "--set", "nonsense=1"], "unknown scene key"),
        ([hot, "--set", "particles=lots"], "wrong type"),
        ([hot, "--set", "particles=0"], "particles.count"),
        ([hot, "--set", "disk.mass=-0.5"], "disk.mass"),
        ([hot, "--set", "temperature=-1"], "disk.temperature"),
        ([hot, "--set", "disk.radius=3.99"], "larger than the gravity grid"),
        ([os.path.join(tmp, "missing.toml")], "cannot open"),
        (["--restart", os.path.join(tmp, "missing.h5")], "cannot open"),
    ]
    for i, (args, needle) in enumerate(bad):
        out = os.path.join(tmp, f"bad{i}")
        r = run(args + ["--out", out])
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2, f"{args}: exit {r.returncode}, expected 2")
        check(len(lines) == 1 and needle in lines[0], f"{args}: stderr {r.stderr!r} lacks one line with {needle!r}")
        check(not os.path.exists(out), f"{args}: output folder was created")

    out = os.path.join(tmp, "run")
    small = ["--set", "particles=800", "--set", "t_end=0.06", "--set", "run.outputs=[0.03]"]
    r = run([hot, "--out", out, "--quiet"] + small)
    check(r.returncode == 0, f"small run: exit {r.returncode}: {r.stderr}")
    names = sorted(n for n in os.listdir(out) if n.endswith(".h5"))
    check(names == ["snapshot_0000.h5", "snapshot_0001.h5", "snapshot_0002.h5"], f"snapshots {names}")
    with h5py.File(os.path.join(out, "snapshot_0002.h5")) as f:
        for d in ("x", "y", "vx", "vy", "m", "h", "sigma", "entropy"):
            check(d in f and f[d].shape == (f.attrs["particles"],), f"dataset {d}")
        check(abs(f.attrs["time"] - 0.06) < 1e-15, "final time")
        check(f.attrs["solver"] == "cartesian" and f.attrs["scene"] == "hot-disk", "solver/scene attributes")
        check("git_commit" in f.attrs, "provenance")
    series = json.load(open(os.path.join(out, "diagnostics.json")))
    check([r["time"] for r in series["records"]] == [0, 0.03, 0.06], "record times")
    check(len(series["records"][-1]["fourier"][0]) == 16, "16 Fourier modes")
    check(not [n for n in os.listdir(out) if ".tmp." in n], "temporary files left")

    # Restart from t = 0.03 into a new folder, on to t = 0.06: the same final particles.
    out2 = os.path.join(tmp, "restart")
    os.makedirs(out2)
    r = run(["--restart", os.path.join(out, "snapshot_0001.h5"), "--out", out2, "--quiet"])
    check(r.returncode == 0, f"restart: exit {r.returncode}: {r.stderr}")
    with h5py.File(os.path.join(out, "snapshot_0002.h5")) as a, h5py.File(os.path.join(out2, "snapshot_0002.h5")) as b:
        check((a["x"][:] == b["x"][:]).all() and (a["vy"][:] == b["vy"][:]).all(), "restart is bit-exact")

    # Restart in place (a copy of the run, no --out): the series keeps its records and its t = 0 block.
    out5 = os.path.join(tmp, "in-place")
    shutil.copytree(out, out5)
    r = run(["--restart", os.path.join(out5, "snapshot_0001.h5"), "--quiet"])
    check(r.returncode == 0, f"restart in place: exit {r.returncode}: {r.stderr}")
    again = json.load(open(os.path.join(out5, "diagnostics.json")))
    check([r["time"] for r in again["records"]] == [0, 0.03, 0.06], "record times after a restart in place")
    check(again["initial"].get("restarted_from_time") == 0.03, "restart time in the t = 0 block")
    for k in ("particles", "rings", "rim_clamped_fraction", "mass_on_particles"):
        check(again["initial"].get(k) == series["initial"][k], f"t = 0 block kept across a restart: {k}")
    # The phase timers: one piece per call, the first run's kept; each piece's steps and particle
    # updates are those of its records (no particle leaves in this run), and its phases, timed apart,
    # add up to no more than its wall time (a phase counted twice would break that).
    steps = {r["time"]: r["step"] for r in series["records"]}
    pieces = again.get("timing", [])
    check([(p["first_step"], p["last_step"]) for p in pieces] == [(0, steps[0.06]), (steps[0.03], steps[0.06])],
          f"timing pieces {[(p['first_step'], p['last_step']) for p in pieces]}")
    check(len({r["particles"] for r in series["records"]}) == 1, "no particle left the small run")
    for p in pieces:
        n = series["records"][0]["particles"]
        check(p["particle_updates"] == n * (p["last_step"] - p["first_step"]), f"particle updates {p['particle_updates']}")
        phases = p["phases"]
        check({"density", "hydro-forces", "gravity-solve", "integrate", "output"} <= phases.keys(), f"phases {phases}")
        check(all(s >= 0 for s in phases.values()) and p["other_seconds"] >= 0, f"phase times {phases}")
        check(sum(phases.values()) <= p["wall_seconds"], "phases within the wall time")
        check(set(p["solver_phases"]) >= {"forward-rows", "inverse-rows"}, f"solver phases {p['solver_phases']}")
        check(p["particle_updates_per_second"] > 0, "particle updates per second")

    # Restart in place with other output times, one of them before the restart time: the run goes on
    # to the next one after it and numbers its snapshots on from the restart's.
    out6 = os.path.join(tmp, "new-outputs")
    shutil.copytree(out, out6)
    r = run(["--restart", os.path.join(out6, "snapshot_0001.h5"), "--quiet",
             "--set", "run.outputs=[0.01, 0.02, 0.045]"])
    check(r.returncode == 0, f"restart with new outputs: exit {r.returncode}: {r.stderr}")
    moved = json.load(open(os.path.join(out6, "diagnostics.json")))
    check([r["time"] for r in moved["records"]] == [0, 0.03, 0.045, 0.06], "record times after new outputs")
    for n, t in (("snapshot_0001.h5", 0.03), ("snapshot_0002.h5", 0.045), ("snapshot_0003.h5", 0.06)):
        with h5py.File(os.path.join(out6, n)) as f:
            check(abs(f.attrs["time"] - t) < 1e-15, f"{n} at t = {t} after new outputs")

    # A drift past its bound stops the run with exit 4 and a message naming the drift.
    out4 = os.path.join(tmp, "drift")
    r = run([hot, "--out", out4, "--quiet", "--set", "particles=800", "--set", "t_end=0.06",
             "--set", "run.max_energy_drift=1e-15"])
    check(r.returncode == 4, f"drift: exit {r.returncode}")
    check("total energy drifted" in r.stderr and "ignore_drift" in r.stderr, f"drift message: {r.stderr!r}")
    r = run([hot, "--out", out4 + "b", "--quiet", "--set", "particles=800", "--set", "t_end=0.06",
             "--set", "run.max_energy_drift=1e-15", "--set", "ignore_drift=true"])
    check(r.returncode == 0, f"ignore_drift: exit {r.returncode}")

    # Ctrl-C during a long run: exit 130, every snapshot complete and readable, no temporary files.
    out3 = os.path.join(tmp, "interrupted")
    p = subprocess.Popen([exe, "sph", hot, "--out", out3, "--quiet", "--set", "particles=2000", "--set", "t_end=100",
                          "--set", "run.outputs=[0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08]"],
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.exists(os.path.join(out3, "snapshot_0002.h5")):
        time.sleep(0.1)
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=60)[1]
    check(p.returncode == 130, f"interrupted run: exit {p.returncode}: {err}")
    check("interrupted" in err, "interrupt message")
    for n in sorted(os.listdir(out3)):
        check(".tmp." not in n, f"temporary file {n} left")
        if n.endswith(".h5"):
            with h5py.File(os.path.join(out3, n)) as f:
                check(f["x"].shape[0] == f.attrs["particles"], f"{n} readable")

print(f"{'FAILED' if failures else 'passed'}: {len(failures)} failures")
sys.exit(1 if failures else 0)
