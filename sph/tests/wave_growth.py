#!/usr/bin/env python3
"""Ring growth against linear theory, capped (the full series is scripts/sph-wave): one axisymmetric wave
of wavelength 0.7 at r = 1.2 on the Cartesian grid h = 0.032 (22 cells per wavelength), 10 000
particles to t = 2.5, and its reference run without the wave. The growth rate s fitted to
A = a cosh(s t) + b over [0.5, 2.5] must lie within 35 % of the WKB rate with the coupling's measured
F(k) and c^2 = gamma* T (at 10 000 particles the support radius is 0.1, a seventh of the wavelength, and
the rate comes out 29 % low; at 40 000 particles and lambda = 0.5 the full series is 17 % low), and must
be clearly below the rate with c^2 = T (the adiabatic sound speed applies). The analysis is
scripts/plot_sph_wave.py's own.  Usage: wave_growth.py DISKGRAV SCENES_DIR SCRIPTS_DIR"""
import json, math, os, subprocess, sys, tempfile

exe, scenes, scripts = sys.argv[1:4]
sys.path.insert(0, scripts)
from plot_sph_wave import analyse  # noqa: E402

common = ["--quiet", "--set", "particles=10000", "--set", "gravity.cell=0.032", "--set", "wave.wavelength=0.7",
          "--set", "t_end=2.5", "--set", "wave.fit_end=2.5"]
with tempfile.TemporaryDirectory() as tmp:
    series = []
    for name, extra in (("wave", []), ("ref", ["--set", "wave.amplitude=0"])):
        out = os.path.join(tmp, name)
        r = subprocess.run([exe, "sph", os.path.join(scenes, "wave.toml"), "--out", out] + common + extra,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL: {name} run: exit {r.returncode}: {r.stderr.strip()}")
        series.append(json.load(open(os.path.join(out, "diagnostics.json"))))
row, t, a, _ = analyse(exe, *series)
s2, wkb = row["s2_measured"], {c: v["F"] for c, v in row["s2_wkb"].items()}
failures = []
if s2 is None:
    failures.append("the amplitude falls, then grows: not a single mode")
else:
    print(f"F = {row['F']:.3f}; s^2 measured {s2:.3f}, WKB {wkb['gamma*T']:.3f} (c^2 = gamma* T), {wkb['T']:.3f} "
          f"(c^2 = T); A(0) = {a[0]:.4f}, A(2.5) = {a[-1]:.4f}")
    if not (s2 > 0 and wkb["gamma*T"] > 0 and abs(math.sqrt(s2 / wkb["gamma*T"]) - 1) <= 0.35):
        failures.append("growth rate not within 35 % of WKB with F(k), c^2 = gamma* T")
    if not (s2 < 0.6 * wkb["T"]):
        failures.append("growth rate not below the c^2 = T rate")
if not (0.005 < a[0] < 0.015):
    failures.append(f"initial amplitude {a[0]} is not the scene's 0.01")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
