#!/usr/bin/env python3
"""`diskgrav accuracy --json --markdown` and `diskgrav stability --out` write their files, and nothing
else: each command checks its outputs before the run and writes into what it checked (two atomic
outputs of one name in one process could not both take the temporary file's lock)."""
import json
import os
import subprocess
import sys
import tempfile

exe = sys.argv[1]
failures = 0


def check(ok, what):
    global failures
    if not ok:
        failures += 1
        print("FAIL:", what)


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)


with tempfile.TemporaryDirectory() as tmp:
    js, md = os.path.join(tmp, "acc.json"), os.path.join(tmp, "acc.md")
    p = run("accuracy", "--solver", "cartesian", "--disk", "maclaurin", "--kernel", "paper,lattice",
            "--n", "16,32", "--planner", "estimate", "--json", js, "--markdown", md)
    check(p.returncode == 0, f"accuracy exit {p.returncode}: {p.stderr.strip()[-300:]}")
    rows = json.load(open(js))["rows"] if os.path.exists(js) else []
    check(len(rows) == 4, f"accuracy.json holds {len(rows)} rows, expected 2 kernels x 2 sizes = 4")
    text = open(md).read() if os.path.exists(md) else ""
    check(text.count("| cartesian | maclaurin |") == 4, "accuracy.md lacks its 4 rows")
    check(sorted(os.listdir(tmp)) == ["acc.json", "acc.md"], f"accuracy left {sorted(os.listdir(tmp))}")

    out = os.path.join(tmp, "stab")
    p = run("stability", "omega", "--out", out, "--nr", "16", "--planner", "estimate")
    check(p.returncode == 0, f"stability exit {p.returncode}: {p.stderr.strip()[-300:]}")
    files = sorted(os.listdir(out)) if os.path.isdir(out) else []
    check(files == ["omega.json"], f"stability wrote {files}, expected ['omega.json']")

print(f"{7 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
