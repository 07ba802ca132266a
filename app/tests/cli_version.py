#!/usr/bin/python3
"""`diskgrav --version` exits 0 and prints each provenance field a result file carries, each in its
form: the project's version, the commit (40 hex digits, -dirty for uncommitted changes), the build type
with compiler and flags, the FFTW, HDF5 and MPI versions.
Usage: cli_version.py DISKGRAV VERSION BUILD_TYPE COMPILER_ID WITH_MPI(ON/OFF)"""
import re
import subprocess
import sys

exe, version, build_type, compiler_id, with_mpi = sys.argv[1:6]
r = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
lines = r.stdout.splitlines()
mpi = r".+ \(MPI \d+\.\d+\)" if with_mpi == "ON" \
    else re.escape("not built (DISKGRAV_MPI=OFF)")
expected = [
    ("version", re.escape(f"diskgrav {version}")),
    ("commit", r"commit:   ([0-9a-f]{40}(-dirty)?|unknown)"),
    ("build", re.escape(f"build:    {build_type}, {compiler_id} ") + r"\d+\.\d+\S*, flags: .*"),
    ("FFTW", r"FFTW:     fftw-3\.\d+\.\d+\S*"),
    ("HDF5", r"HDF5:     \d+\.\d+\.\d+"),
    ("MPI", r"MPI:      (" + mpi + ")"),
]
failures = []
if r.returncode != 0 or r.stderr:
    failures.append(f"rc={r.returncode} stderr={r.stderr!r}")
if len(lines) != len(expected):
    failures.append(f"{len(lines)} lines, expected {len(expected)}: {r.stdout!r}")
for (field, pattern), line in zip(expected, lines):
    if not re.fullmatch(pattern, line):
        failures.append(f"{field}: {line!r} does not match {pattern!r}")
for f in failures:
    print("FAIL:", f)
print(f"{len(expected) - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
