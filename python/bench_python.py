#!/usr/bin/python3
"""The cost of calling the solver from Python: medians of `CartesianSolver.solve(sigma, out=phi)` beside
the C++ benchmark that does the same work (bench/bench_python_equivalent.cpp: load, solve, copy Phi
out), in one run, on the same density (the clumps workload disk sampled at the cell centres), the same
kernel (lattice), thread count and FFTW planner and wisdom.

Both sides time each repetition as the mean over the same number of calls; the C++ side reports
Google Benchmark's median over --repeats repetitions, the Python side the median over as many.
--rounds alternates the two sides so that a drift of the machine's speed reaches both (on a shared
machine run it under `nice -n -10`: the command it records says so). Writes the
table (Markdown) and the raw numbers (JSON) into --out; exit status 1 when the Python median exceeds
the C++ median by more than --limit (default 5 %).

Usage: python/bench_python.py [--build build] [--n 1024] [--threads 1] [--repeats 3] [--rounds 9]
                              [--planner measure] [--out results/python] [--limit 0.05]
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def cpp_round(exe, n, threads, repeats, planner):
    """Per repetition (wall, CPU) seconds per call, the iterations of a repetition, and the build's
    provenance from the benchmark's JSON context (the diskgrav_* keys, prefix dropped)."""
    out = subprocess.run([str(exe), f"--benchmark_filter=^BM_LoadSolveCopy/{n}/{threads}/",
                          f"--benchmark_repetitions={repeats}", "--benchmark_format=json",
                          f"--planner={planner}", f"--max-n={n}"],
                         check=True, capture_output=True, text=True).stdout
    report = json.loads(out)
    rows = report["benchmarks"]
    provenance = {k[len("diskgrav_"):]: v for k, v in report["context"].items() if k.startswith("diskgrav_")}
    runs = [r for r in rows if r.get("run_type") == "iteration"]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[runs[0]["time_unit"]]
    return [(r["real_time"] * scale, r["cpu_time"] * scale) for r in runs], runs[0]["iterations"], provenance


def python_round(solver, sigma, phi, repeats, iterations):
    """(wall, CPU) seconds per solve(sigma, out=phi), each repetition the mean over `iterations` calls;
    CPU time of the calling thread, as Google Benchmark's cpu_time."""
    samples = []
    for _ in range(repeats):
        t, c = time.perf_counter(), time.thread_time()
        for _ in range(iterations):
            solver.solve(sigma, out=phi)
        samples.append(((time.perf_counter() - t) / iterations, (time.thread_time() - c) / iterations))
    return samples


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=str(ROOT / "build"))
    p.add_argument("--n", type=int, default=1024)
    p.add_argument("--threads", type=int, default=1, choices=[1, 2, 4, 8, 16])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--rounds", type=int, default=9)
    p.add_argument("--planner", default="measure")
    p.add_argument("--out", default=str(ROOT / "results" / "python"))
    p.add_argument("--limit", type=float, default=0.05)
    args = p.parse_args()
    build = Path(args.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import diskgrav

    exe = build / "bench" / "bench_python_equivalent"
    # First the C++ side, so that its plans are in the wisdom file the Python solver then reads.
    cpp_round(exe, args.n, args.threads, 1, args.planner)
    disk = diskgrav.disks.make("clumps")
    h = 2 * disk.extent / args.n
    c = -disk.extent + (np.arange(args.n) + 0.5) * h
    sigma = np.ascontiguousarray(disk.sigma(c[None, :], c[:, None]))
    solver = diskgrav.CartesianSolver(args.n, args.n, h, h, -disk.extent, -disk.extent, threads=args.threads,
                                      planner=args.planner)
    phi = np.empty_like(sigma)
    solver.solve(sigma, out=phi)  # warm-up
    cpp, py = [], []
    for _ in range(args.rounds):
        samples, iterations, provenance = cpp_round(exe, args.n, args.threads, args.repeats, args.planner)
        cpp += samples
        py += python_round(solver, sigma, phi, args.repeats, iterations)
    median = {(side, k): statistics.median(x[k] for x in samples)
              for side, samples in (("cpp", cpp), ("py", py)) for k in (0, 1)}
    ratio = median["py", 0] / median["cpp", 0]
    cpu_ratio = median["py", 1] / median["cpp", 1]
    niceness = os.nice(0)
    command = (f"nice -n {niceness} " if niceness else "") + (f"python/bench_python.py --n {args.n} --threads {args.threads} --repeats {args.repeats} "
               f"--rounds {args.rounds} --planner {args.planner}")
    machine = (f"{platform.node()}, {os.cpu_count()} logical CPUs, niceness {niceness}, load average "
               f"{os.getloadavg()[0]:.1f} at the end")

    def row(name, side, samples):
        wall = [x[0] for x in samples]
        return (f"| {name} | {median[side, 0]:.5f} | {min(wall):.5f} | {max(wall):.5f} | "
                f"{median[side, 1]:.5f} |")

    table = "\n".join([
        f"# Python solve(sigma, out=phi) against the same work in C++, {args.n}^2, {args.threads} thread(s)",
        "",
        f"Regenerate: `{command}` (after `cmake --build build --target diskgrav_python bench_python_equivalent`).",
        f"Commit {provenance.get('git_commit')}, {provenance.get('build_type')} {provenance.get('cxx_flags')}, "
        f"{provenance.get('compiler')}, {provenance.get('fftw_version')}, {provenance.get('cpu_model')}, "
        f"NumPy {np.__version__}, Python {platform.python_version()}.",
        f"Machine: {machine}. Each side: median over {len(cpp)} repetitions of the mean over {iterations}",
        f"calls, in {args.rounds} alternating rounds; kernel lattice, planner {args.planner}, one FFTW wisdom file.",
        "",
        "| side | median wall s per call | min wall | max wall | median CPU s per call |",
        "|------|-----------------------:|---------:|---------:|----------------------:|",
        row(f"C++ BM_LoadSolveCopy/{args.n}/{args.threads}", "cpp", cpp),
        row("Python CartesianSolver.solve(sigma, out=phi)", "py", py),
        "",
        f"Python / C++: wall {ratio:.3f}, CPU {cpu_ratio:.3f} (limit {1 + args.limit:.2f} on the wall-clock ratio).",
        "",
    ])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "bench_python.md").write_text(table)
    (out / "bench_python.json").write_text(json.dumps({
        "command": command, "machine": machine, "n": args.n, "threads": args.threads, "planner": args.planner,
        "iterations_per_repetition": iterations,
        "cpp_wall_cpu_seconds": cpp, "python_wall_cpu_seconds": py,
        "wall_ratio": ratio, "cpu_ratio": cpu_ratio,
        "provenance": provenance | {"numpy": np.__version__, "python": platform.python_version()}}, indent=1) + "\n")
    print(table)
    return 0 if ratio <= 1 + args.limit else 1


if __name__ == "__main__":
    sys.exit(main())
