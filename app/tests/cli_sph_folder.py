#!/usr/bin/env python3
"""`diskgrav sph` and its output folder (docs/cli.md "sph"): a folder that holds a run is refused naming
--replace, which removes only that run's files; a restart continues into its own folder; a second writer
of one folder is refused by the folder's lock; mpirun with more than one rank is refused; a scene path
that is a folder, a scene name that is no folder name, --out that is a file and a particle count beyond
memory are refused; a restart refuses a non-finite snapshot and --set keys outside run.* and
diagnostics.*. Every refusal: exit 2, one line on stderr, nothing written.
Usage: cli_sph_folder.py DISKGRAV SCENES_DIR"""
import os, resource, shutil, signal, subprocess, sys, tempfile, time
import h5py
import numpy as np

exe, scenes = sys.argv[1], sys.argv[2]
hot = os.path.join(scenes, "hot-disk.toml")
small = ["--set", "particles=800", "--set", "t_end=0.06", "--set", "run.outputs=[0.03]", "--quiet"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(args, cwd=None, env=None, limit=None, prefix=()):
    def cap():
        if limit:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        return subprocess.run([*prefix, exe, "sph", *args], capture_output=True, text=True, timeout=120, cwd=cwd,
                              env=env, preexec_fn=cap)
    except subprocess.TimeoutExpired:
        return subprocess.CompletedProcess(args, -9, "", "timed out")


def refused(name, r, needle, code=2):
    lines = r.stderr.strip().splitlines()
    check(r.returncode == code, f"{name}: exit {r.returncode}, expected {code}: {r.stderr!r}")
    check(len(lines) == 1 and needle in lines[0], f"{name}: stderr {r.stderr!r} lacks one line with {needle!r}")


def snapshots(folder):
    return sorted(n for n in os.listdir(folder) if n.startswith("snapshot_"))


with tempfile.TemporaryDirectory() as tmp:
    # A run, then the same command again: refused naming --replace, the first run untouched.
    out = os.path.join(tmp, "run")
    r = run([hot, "--out", out] + small)
    check(r.returncode == 0, f"first run: exit {r.returncode}: {r.stderr}")
    check(snapshots(out) == ["snapshot_0000.h5", "snapshot_0001.h5", "snapshot_0002.h5"], f"snapshots {snapshots(out)}")
    stamp = {n: os.stat(os.path.join(out, n)).st_mtime_ns for n in os.listdir(out)}
    r = run([hot, "--out", out] + small)
    refused("rerun into a run's folder", r, "--replace")
    check({n: os.stat(os.path.join(out, n)).st_mtime_ns for n in os.listdir(out)} == stamp, "refused rerun touched the run")

    # --replace with a shorter run: the old run's files go (no snapshot_0002 left), other files stay.
    open(os.path.join(out, "notes.txt"), "w").write("mine\n")
    r = run([hot, "--out", out, "--replace", "--set", "particles=800", "--set", "t_end=0.03", "--set", "run.outputs=[]",
             "--quiet"])
    check(r.returncode == 0, f"--replace: exit {r.returncode}: {r.stderr}")
    check(snapshots(out) == ["snapshot_0000.h5", "snapshot_0001.h5"], f"after --replace: {snapshots(out)}")
    check(os.path.exists(os.path.join(out, "notes.txt")), "--replace removed a file that is not the run's")

    # A restart continues into its own folder (no --out, or --out naming it by another path).
    again = os.path.join(tmp, "again")
    shutil.copytree(out, again)
    r = run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--set", "t_end=0.05", "--quiet"])
    check(r.returncode == 0, f"restart into its own folder: exit {r.returncode}: {r.stderr}")
    check(snapshots(again) == ["snapshot_0000.h5", "snapshot_0001.h5", "snapshot_0002.h5"], f"restart {snapshots(again)}")
    r = run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--out", again + "/.", "--set", "t_end=0.05", "--quiet"])
    check(r.returncode == 0, f"restart with --out its own folder: exit {r.returncode}: {r.stderr}")
    # ... but not into another run's folder, nor with --replace into its own.
    refused("restart into another run", run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--out", out, "--quiet"]),
            "--replace")
    refused("restart --replace into its own folder",
            run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--replace", "--quiet"]), "would remove the run")

    # A restart may change only run.* and diagnostics.* keys.
    refused("restart --set particles", run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--set", "particles=50"]),
            "only run.* and diagnostics.*")
    refused("restart --set disk.mass", run(["--restart", os.path.join(again, "snapshot_0001.h5"), "--set", "disk.mass=0.2"]),
            "disk.mass")

    # A restart refuses a non-finite particle value or time, naming it.
    for name, spoil, needle in (("x", lambda f: f["x"].__setitem__(3, np.nan), "dataset 'x' holds nan at index 3"),
                                ("time", lambda f: f.attrs.__setitem__("time", np.nan), "attribute 'time' is nan"),
                                ("lost_energy", lambda f: f.attrs.__setitem__("lost_energy", np.inf),
                                 "attribute 'lost_energy' is inf")):
        bad = os.path.join(tmp, "nan-" + name)
        os.makedirs(bad)
        shutil.copy(os.path.join(out, "snapshot_0001.h5"), bad)
        with h5py.File(os.path.join(bad, "snapshot_0001.h5"), "r+") as f:
            spoil(f)
        refused(f"restart with non-finite {name}", run(["--restart", os.path.join(bad, "snapshot_0001.h5"), "--quiet"]),
                needle)
        check(snapshots(bad) == ["snapshot_0001.h5"], f"non-finite {name}: wrote {snapshots(bad)}")

    # Two writers of one folder: the second is refused by the lock and removes nothing of the first's.
    busy = os.path.join(tmp, "busy")
    p = subprocess.Popen([exe, "sph", hot, "--out", busy, "--quiet", "--set", "particles=2000", "--set", "t_end=100",
                          "--set", "run.outputs=[0.01, 0.02, 0.03]"], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.exists(os.path.join(busy, "snapshot_0000.h5")):
        time.sleep(0.05)
    r = run([hot, "--out", busy, "--replace"] + small)
    refused("second writer", r, "holds the folder's lock")
    check(os.path.exists(os.path.join(busy, "snapshot_0000.h5")), "second writer removed the first's snapshot")
    p.send_signal(signal.SIGINT)
    err = p.communicate(timeout=60)[1]
    check(p.returncode == 130, f"first writer: exit {p.returncode}: {err}")

    # Refusals before anything is written: a folder as the scene, --out a file, a scene name that is no
    # folder name (without --out), more particles than memory allows.
    folder_scene = os.path.join(tmp, "scene-folder")
    os.makedirs(folder_scene)
    refused("scene is a folder", run([folder_scene + "/", "--out", os.path.join(tmp, "f1")] + small), "not a scene file")
    check(not os.path.exists(os.path.join(tmp, "f1")), "scene folder: output folder created")
    a_file = os.path.join(tmp, "a-file")
    open(a_file, "w").write("x\n")
    refused("--out a file", run([hot, "--out", a_file] + small), "is a file, not a folder")
    cwd = os.path.join(tmp, "cwd", "inner")
    os.makedirs(cwd)
    for name in ("/../../escaped", "../up", "a/b", ".."):
        refused(f"scene name {name}", run([hot, "--set", f"name={name}"] + small, cwd=cwd), "give --out")
    check(os.listdir(os.path.join(tmp, "cwd")) == ["inner"] and os.listdir(cwd) == [], "a bad scene name wrote a folder")
    r = run([hot, "--out", os.path.join(tmp, "huge"), "--set", "particles=100000000", "--quiet"], limit=4 << 30)
    refused("particles.count = 1e8 under a 4 GiB limit", r, "needs")
    check(not os.path.exists(os.path.join(tmp, "huge")), "too many particles: output folder created")

    # mpirun -np 2 diskgrav sph: refused (SPH is serial), nothing written.
    mpirun = shutil.which("mpirun")
    built_with_mpi = "not built" not in subprocess.run([exe, "--version"], capture_output=True, text=True).stdout
    if mpirun and built_with_mpi:
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
        mpi_out = os.path.join(tmp, "mpi")
        r = run([hot, "--out", mpi_out] + small, env=env, prefix=(mpirun, "-np", "2", "--oversubscribe"))
        check(r.returncode != 0 and "sph is serial" in r.stderr, f"mpirun -np 2: exit {r.returncode}: {r.stderr!r}")
        check(r.stderr.count("sph is serial") == 1, "mpirun -np 2: the refusal printed more than once")
        check(not os.path.exists(mpi_out), "mpirun -np 2: output folder created")
    else:
        print("mpirun -np 2 case skipped: no mpirun or a build without MPI")

print(f"{'FAILED' if failures else 'passed'}: {len(failures)} failures")
sys.exit(1 if failures else 0)
