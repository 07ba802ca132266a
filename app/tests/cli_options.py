#!/usr/bin/python3
"""Options of `diskgrav potential` and `accuracy` that are refused as the docs say (docs/cli.md): each with
one line on stderr, exit 2, no output file and the inputs untouched. A tolerance outside (0, 1), --omega 0,
a sweep count above the stated maximum; an --output that is the input or the --sample file by any path;
an option of the other grid; CLI11 usage errors; cells too far from square (the lattice kernel's Bessel
sum); an empty --sample file; a grid too large for memory in `accuracy`.  Usage: cli_options.py DISKGRAV"""
import hashlib
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

exe = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="diskgrav_options_")
failures = []


def fail(what):
    failures.append(what)
    print("FAIL:", what)


def cartesian(path, hx=0.1, hy=0.05):
    with h5py.File(path, "w") as f:
        f["sigma"] = np.ones((20, 16))
        for k, v in {"grid": "cartesian", "x0": -1.0, "y0": -0.5, "hx": hx, "hy": hy}.items():
            f.attrs[k] = v
    return path


def cylinder(path):
    nr, nphi, hr = 24, 32, 0.05
    r = (np.arange(nr) + 0.5) * hr
    with h5py.File(path, "w") as f:
        f["sigma"] = np.tile(np.sqrt(np.clip(1 - (r / 0.8) ** 2, 0, None)), (nphi, 1))
        f.attrs["grid"] = "cylindrical"
        f.attrs["hr"] = hr
    return path


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def run(args, cwd=None):
    try:
        return subprocess.run([exe, *args], capture_output=True, text=True, timeout=60, cwd=cwd)
    except subprocess.TimeoutExpired:  # a budget taken as given runs for ever
        return subprocess.CompletedProcess(args, -9, "", "timed out after 60 s")


def expect_refused(name, args, fragment, output=None, cwd=None, untouched=()):
    """exit 2, one line holding `fragment`, no output (nor its temporary), the files `untouched` unchanged."""
    out = output or os.path.join(tmp, name + ".out.h5")
    before = {p: digest(p) for p in untouched}
    r = run(["potential", *args, "--output", out, "--planner", "estimate"] if args and args[0] == "--input" else args,
            cwd=cwd)
    lines = r.stderr.strip().splitlines()
    if r.returncode != 2 or len(lines) != 1 or fragment not in r.stderr:
        fail(f"{name}: rc={r.returncode} stderr={r.stderr!r} (expected exit 2, one line with {fragment!r})")
    if output is None and os.path.exists(out):
        fail(f"{name}: output written")
    left = [f for f in os.listdir(tmp) if ".tmp." in f]
    if left:
        fail(f"{name}: temporaries left {left}")
    for p, d in before.items():
        if digest(p) != d:
            fail(f"{name}: {p} was changed")


cart = cartesian(os.path.join(tmp, "cart.h5"))
cyl = cylinder(os.path.join(tmp, "cyl.h5"))

# 1. The solve control: tolerance in (0, 1), omega given in (0, 2) (no sentinel), sweeps at most 1e6.
expect_refused("tol_ten", ["--input", cyl, "--tol", "10"], "tolerance 10 must lie in (0, 1)")
expect_refused("tol_one", ["--input", cyl, "--tol", "1"], "tolerance 1 must lie in (0, 1)")
expect_refused("tol_nan", ["--input", cyl, "--tol", "nan"], "tolerance")
expect_refused("omega_zero", ["--input", cyl, "--omega", "0"], "omega = 0 is outside (0, 2)")
expect_refused("budget_huge", ["--input", cyl, "--budget", "1000000000000"], "at most 1000000 sweeps")
expect_refused("max_iter_huge", ["--input", cyl, "--max-iter", "1000001"], "at most 1000000 sweeps")
r = run(["potential", "--help"])
if "1 .. 1000000" not in r.stdout or "(0, 1)" not in r.stdout:
    fail("--help states neither the sweep maximum nor the tolerance range")
ok = os.path.join(tmp, "omega_given.out.h5")
r = run(["potential", "--input", cyl, "--output", ok, "--planner", "estimate", "--omega", "1.5", "--budget", "2"])
if r.returncode != 0:
    fail(f"--omega 1.5: {r.stderr}")
else:
    with h5py.File(ok) as f:
        if not np.all(f["sor_omega_per_harmonic"][...] == 1.5) or f.attrs["sor_omega"] != 1.5:
            fail("--omega 1.5 not used for every harmonic")

# 2. --output that is the input or the --sample file, by any path.
pts = os.path.join(tmp, "pts.h5")
with h5py.File(pts, "w") as f:
    f["points"] = np.array([[0.0, 0.0]])
os.link(cart, os.path.join(tmp, "hard.h5"))
os.symlink(cart, os.path.join(tmp, "soft.h5"))
same = "the result would replace it"
expect_refused("output_is_input", ["potential", "--input", cart, "--output", cart], same, output=cart, untouched=[cart])
expect_refused("output_is_input_dot", ["potential", "--input", "cart.h5", "--output", "./cart.h5"], same, output=cart,
               cwd=tmp, untouched=[cart])
expect_refused("output_is_hard_link", ["potential", "--input", cart, "--output", os.path.join(tmp, "hard.h5")], same,
               output=cart, untouched=[cart])
expect_refused("output_is_symlink", ["potential", "--input", cart, "--output", os.path.join(tmp, "soft.h5")], same,
               output=cart, untouched=[cart])
expect_refused("output_is_sample", ["potential", "--input", cart, "--sample", pts, "--output", pts], "--sample", output=pts,
               untouched=[pts, cart])

# 10. Options of the other grid refused by name; a non-finite softening; usage errors one line, exit 2.
expect_refused("method_on_cartesian", ["--input", cart, "--method", "jacobi"], "--method apply only to cylindrical grids")
expect_refused("tol_cold_on_cartesian", ["--input", cart, "--tol", "1e-6", "--cold"], "--tol, --cold apply only")
expect_refused("kernel_on_cylinder", ["--input", cyl, "--kernel", "bogus"], "--kernel apply only to Cartesian grids")
expect_refused("softening_nan", ["--input", cart, "--softening", "nan"], "--softening nan")
expect_refused("threads_abc", ["potential", "--input", cart, "--output", os.path.join(tmp, "u.h5"), "--threads", "abc"],
               "--threads")
expect_refused("unknown_flag", ["potential", "--input", cart, "--output", os.path.join(tmp, "u.h5"), "--bogus"], "--bogus")
expect_refused("missing_required", ["potential", "--input", cart], "--output")
expect_refused("no_subcommand", [], "subcommand")
r = run(["potential", "--help"])
if r.returncode != 0:
    fail(f"--help exits {r.returncode}")

# 10. Cells far from square (hx = 2e6 by hy = 0.05: the lattice kernel's Bessel sum overflowed), an
# empty --sample file, and accuracy's grid too large for memory, refused before allocating.
expect_refused("lattice_huge_hx", ["--input", cartesian(os.path.join(tmp, "wide.h5"), hx=2e6), "--kernel", "lattice"],
               "aspect ratio")
empty = os.path.join(tmp, "empty_pts.h5")
with h5py.File(empty, "w") as f:
    f.create_dataset("points", shape=(0, 2), dtype="f8")
expect_refused("empty_sample", ["--input", cart, "--sample", empty], "n >= 1")
expect_refused("accuracy_huge_n", ["accuracy", "--n", "1000000", "--disk", "uniform", "--kernel", "lattice",
                                   "--json", os.path.join(tmp, "acc.json"), "--markdown", os.path.join(tmp, "acc.md")],
               "needs")
if os.path.exists(os.path.join(tmp, "acc.json")):
    fail("accuracy wrote its table")

print(f"{'FAILED' if failures else 'passed'}: {len(failures)} failures")
sys.exit(1 if failures else 0)
