"""Runs the scaling study and writes results/scaling/ (see scripts/scaling for what and why)."""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile

# The paper's own figures (docs/method.md §2.2), shown beside ours as reference rows, never as measurements.
PAPER_ROWS = [
    {"solver": "paper (Sombrero): Cartesian convolution, 1 processor", "n": 1024, "threads": 1, "ranks": 1,
     "seconds": 1.0, "fftw_pair_seconds": None, "peak_rss_bytes": None, "source": "docs/method.md §2.2 (reported)"},
    {"solver": "paper (Sombrero): Cartesian convolution, 256 processes (NKS-30T)", "n": 16384, "threads": 1,
     "ranks": 256, "seconds": 0.5, "fftw_pair_seconds": None, "peak_rss_bytes": None,
     "source": "docs/method.md §2.2 (reported)"},
]


def bench(build, name, n, planner, repetitions):
    """One benchmark in its own process; returns (median real seconds, counters of the median run, context)."""
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as tmp:
        out = tmp.name
    cmd = [os.path.join(build, "bench", "bench_cartesian"), f"--planner={planner}", f"--max-n={n}",
           f"--benchmark_filter=^{name}/{n}/", f"--benchmark_out={out}", "--benchmark_out_format=json",
           f"--benchmark_repetitions={repetitions}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        doc = json.load(f)
    os.unlink(out)
    runs = [b for b in doc["benchmarks"] if b.get("run_type") == "iteration"]
    if not runs:
        sys.exit(f"scripts/scaling: {name}/{n} produced no runs")
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    runs.sort(key=lambda b: b["real_time"])
    mid = runs[len(runs) // 2]
    return mid["real_time"] * scale[mid["time_unit"]], mid, doc["context"]


def rank_rows(a, out):
    """Strong and weak scaling rows from scripts/mpi-timing (its own JSON kept beside scaling.json)."""
    rows = []
    for scaling, extra in (("strong", []), ("weak", ["--weak"])):
        path = os.path.join(out, f"ranks_{scaling}.json")
        subprocess.run([os.path.join(a.root, "scripts", "mpi-timing"), "--ranks", a.ranks, "--n", a.ranks_n,
                        "--transform", "half", "--planner", a.planner, "--build", a.build, "--json", path, *extra],
                       check=True)
        with open(path) as f:
            for r in json.load(f)["rows"]:
                seconds = r.get("median_solve_seconds") or r.get("solve_seconds")
                kind = ("cartesian serial solver (no MPI)" if r["transform"] == "serial"
                        else f"cartesian MPI ({r['transform']})")
                rows.append({"solver": f"{kind}, {scaling} scaling", "n": r["n"],
                             "threads": 1, "ranks": r["ranks"], "seconds": seconds, "fftw_pair_seconds": None,
                             "peak_rss_bytes": int(max(r["peak_rss_bytes_per_rank"])),
                             "oversubscribed": r["oversubscribed"], "scaling": scaling,
                             "load_average_1min": r.get("load_average_1min")})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--sizes", default="1024,2048,4096,8192,16384")
    ap.add_argument("--planner", default="measure")
    ap.add_argument("--estimate-from", type=int, default=16384,
                    help="sizes from this n on plan with FFTW_ESTIMATE, solver and pair alike (FFTW_MEASURE of "
                         "the 32768^2 pair would take far longer than the study)")
    ap.add_argument("--precisions", default="double,single")
    ap.add_argument("--out", default=None)
    ap.add_argument("--skip-scipy", action="store_true")
    ap.add_argument("--ranks", default="",
                    help="also strong and weak scaling over these rank counts (scripts/mpi-timing, Cartesian "
                         "distributed solver, one thread per rank; rows beyond the core count are marked "
                         "oversubscribed: correctness only)")
    ap.add_argument("--ranks-n", default="1024,2048", help="sizes of the rank study (weak: the one-rank size)")
    a = ap.parse_args()
    out = a.out or os.path.join(a.root, "results", "scaling")
    os.makedirs(out, exist_ok=True)
    sizes = [int(s) for s in a.sizes.split(",")]
    runs, context = [], {}
    for n in sizes:
        reps = 5 if n <= 4096 else 1  # a 16384^2 solve takes tens of seconds: one timed solve
        planner = "estimate" if n >= a.estimate_from else a.planner
        for precision, pair_name, solve_name in (("double", "BM_FftwPair", "BM_CartesianSolve/lattice"),
                                                 ("single", "BM_FftwPairSingle", "BM_CartesianSolve/lattice-single")):
            if precision not in a.precisions.split(","):
                continue
            pair_s, pair, context = bench(a.build, pair_name, n, planner, reps)
            solve_s, solve, _ = bench(a.build, solve_name, n, planner, reps)
            row = {"solver": "cartesian (lattice kernel)", "precision": precision, "n": n,
                   "threads": int(solve["solver_threads"]), "ranks": 1, "seconds": solve_s,
                   "fftw_pair_seconds": pair_s, "peak_rss_bytes": int(solve["peak_rss_bytes"]),
                   "fftw_pair_peak_rss_bytes": int(pair["peak_rss_bytes"]), "planner": planner,
                   "plans_seconds": solve.get("plans_seconds"),
                   "kernel_spectrum_seconds": solve.get("kernel_spectrum_seconds"),
                   "phases": {k[:-8]: v for k, v in solve.items() if k.endswith("_seconds") and
                              k not in ("plans_seconds", "kernel_spectrum_seconds")},
                   "repetitions": reps}
            runs.append(row)
            print(f"n={n} {precision}: solve {solve_s:.4f} s, pair {pair_s:.4f} s, ratio {solve_s / pair_s:.2f}, "
                  f"peak {row['peak_rss_bytes'] / 2**30:.2f} GiB, plans {row['plans_seconds']:.1f} s", file=sys.stderr)
    if not a.skip_scipy and os.path.exists(os.path.join(a.root, "scripts", "scipy_convolve.py")):
        scipy_json = os.path.join(out, "scipy_rows.json")
        subprocess.run(["/usr/bin/python3", os.path.join(a.root, "scripts", "scipy_convolve.py"),
                        "--sizes", "512,1024,2048",  # the range; scipy beyond 2048 takes minutes
                        "--build", a.build, "--json", scipy_json], check=True)
        with open(scipy_json) as f:
            runs += json.load(f)
        os.unlink(scipy_json)
    if a.ranks:
        runs += rank_rows(a, out)
    machine = {k[len("diskgrav_"):]: v for k, v in context.items() if k.startswith("diskgrav_")}
    machine.update({"num_cpus": context.get("num_cpus"), "mhz_per_cpu": context.get("mhz_per_cpu"),
                    "caches": context.get("caches"), "python": platform.python_version()})
    command = f"scripts/scaling --sizes {a.sizes} --precisions {a.precisions} --estimate-from {a.estimate_from}"
    doc = {"machine": machine, "command": command, "runs": runs + PAPER_ROWS}
    tmp = os.path.join(out, ".scaling.json.tmp")
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, os.path.join(out, "scaling.json"))
    subprocess.run(["/usr/bin/python3", os.path.join(a.root, "scripts", "plot_scaling.py"),
                    os.path.join(out, "scaling.json"), out], check=True)


if __name__ == "__main__":
    main()
