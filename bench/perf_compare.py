#!/usr/bin/python3
"""Performance-regression check (docs/perf-check.md): runs the perf set of bench/perf_set.toml and
compares it with a baseline, both as Google Benchmark JSON (one file per executable).

Times are judged as ratios to a reference benchmark of the same run (BM_FftwPair of the same size), so
a slower or faster machine is not a regression. A timed benchmark fails only when compare.py's U test
(gbench.report.calc_utest, Mann-Whitney over the repetitions) finds the two ratio samples different AND its
median ratio grew by at least the perf set's min_effect; deterministic counters must match exactly.

  perf_compare.py run --build BUILD --out DIR        run the perf set, write DIR/<executable>.json
  perf_compare.py compare --baseline DIR --current DIR
  perf_compare.py install --from DIR --to DIR        check a run is complete, then copy it (the baseline)

Exit status: 0 pass, 1 regression (one line per offending benchmark on stderr), 2 bad input or a run
that failed (one line on stderr).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

GBENCH_DIR = "/usr/share/benchmark"  # Debian's libbenchmark-tools: compare.py and its gbench package
HERE = Path(__file__).resolve().parent
DEFAULT_SET = HERE / "perf_set.toml"
# Suffixes Google Benchmark appends to a benchmark's name for its options (UseRealTime, ...); the perf
# set names benchmarks without them.
NAME_SUFFIXES = ("/real_time", "/manual_time", "/process_time")


class BadInput(Exception):
    """A missing, malformed or incomplete input; reported as one line, exit status 2."""


def load_gbench():
    sys.path.insert(0, GBENCH_DIR)
    try:
        from gbench import report  # noqa: PLC0415 (the path is only known at run time)
    except ImportError as e:
        raise BadInput(f"cannot import gbench from {GBENCH_DIR} ({e}); install libbenchmark-tools "
                       "and python3-scipy (scripts/deps) and run with /usr/bin/python3")
    return report


# ---------------------------------------------------------------------------------------------------
# The perf set


@dataclass
class Benchmark:
    executable: str
    name: str
    reference: str | None = None
    exact: list[str] = field(default_factory=list)


@dataclass
class PerfSet:
    runs: dict[str, dict]  # per executable: repetitions, min_time (None: Google Benchmark's default)
    random_interleaving: bool
    time: str
    env: dict[str, str]
    alpha: float
    min_effect: float
    benchmarks: list[Benchmark]

    def executables(self):
        return list(dict.fromkeys(b.executable for b in self.benchmarks))

    def executable_of(self, name):
        return next(b.executable for b in self.benchmarks if b.name == name)

    def of(self, executable):
        return [b for b in self.benchmarks if b.executable == executable]


def load_perf_set(path):
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as e:
        raise BadInput(f"cannot read perf set {path}: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        raise BadInput(f"perf set {path}: malformed TOML: {e}")
    try:
        run, rule = doc["run"], doc["rule"]
        benchmarks = [Benchmark(b["executable"], b["name"], b.get("reference"), list(b.get("exact", [])))
                      for b in doc["benchmark"]]
        exes = list(dict.fromkeys(b.executable for b in benchmarks))
        runs = {}
        for exe in exes:
            own = {**run, **run.get(exe, {})}  # [run.<executable>] overrides [run]
            runs[exe] = {"repetitions": int(own["repetitions"]),
                         "min_time": float(own["min_time"]) if "min_time" in own else None}
        s = PerfSet(runs, bool(run.get("random_interleaving", True)), str(rule.get("time", "real_time")),
                    {k: str(v) for k, v in run.get("env", {}).items()},
                    float(rule["alpha"]), float(rule["min_effect"]), benchmarks)
    except (KeyError, TypeError, ValueError) as e:
        raise BadInput(f"perf set {path}: missing or invalid entry {e}")
    if s.time not in ("real_time", "cpu_time"):
        raise BadInput(f"perf set {path}: rule.time must be real_time or cpu_time, not {s.time}")
    names = [b.name for b in benchmarks]
    for b in benchmarks:
        if b.reference is not None and b.reference not in names:
            raise BadInput(f"perf set {path}: {b.name} refers to {b.reference}, which is not in the set")
        if b.reference is not None and s.executable_of(b.reference) != b.executable:
            # Another process ran at another time: no repetition of it ran beside this one's.
            raise BadInput(f"perf set {path}: {b.name} and its reference {b.reference} must be in one executable")
    if len(set(names)) != len(names):
        raise BadInput(f"perf set {path}: a benchmark is listed twice")
    return s


# ---------------------------------------------------------------------------------------------------
# Google Benchmark JSON in, repetitions out


def canonical(name):
    for suffix in NAME_SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def read_json(path):
    """A Google Benchmark JSON file. A user counter named like a built-in field ("iterations",
    "threads") is written as a second key of that name; the later one, the counter, wins."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise BadInput(f"missing {path}")
    except OSError as e:
        raise BadInput(f"cannot read {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        raise BadInput(f"{path}: malformed JSON ({e.msg} at line {e.lineno})")
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        raise BadInput(f"{path}: not Google Benchmark JSON (no \"benchmarks\" list)")
    return doc


@dataclass
class Samples:
    """The repetitions of one benchmark: the perf set's time (real or CPU) in seconds, and the entries."""
    seconds: list[float]
    entries: list[dict]


def repetitions(report, docs, perf_set, where):
    """{benchmark name: Samples} for the perf set's benchmarks, from docs = {executable: JSON}."""
    out = {}
    for b in perf_set.benchmarks:
        doc = docs.get(b.executable)
        if doc is None:
            raise BadInput(f"{where}: no results of {b.executable}")
        entries = [e for e in doc["benchmarks"]
                   if isinstance(e, dict) and canonical(str(e.get("run_name", e.get("name", "")))) == b.name
                   and e.get("run_type", "iteration") == "iteration"]
        failed = [e for e in entries if e.get("error_occurred")]
        if failed:
            raise BadInput(f"{where}: {b.name} failed: {failed[0].get('error_message', 'no message')}")
        if not entries:
            raise BadInput(f"{where}: {b.executable} has no benchmark {b.name}")
        if len(entries) < report.UTEST_OPTIMAL_REPETITIONS:
            raise BadInput(f"{where}: {b.name} has {len(entries)} repetitions; the U test needs at least "
                           f"{report.UTEST_OPTIMAL_REPETITIONS}")
        entries.sort(key=lambda e: e.get("repetition_index", 0))
        try:
            seconds = [report.get_timedelta_field_as_seconds(e, perf_set.time) for e in entries]
        except (KeyError, TypeError):
            raise BadInput(f"{where}: {b.name}: a repetition without {perf_set.time} or with an unknown time_unit")
        if not all(s > 0 for s in seconds):
            raise BadInput(f"{where}: {b.name}: a repetition with a non-positive time")
        out[b.name] = Samples(seconds, entries)
    return out


def ratios(samples, perf_set, where):
    """{timed benchmark: [ratio of each repetition to its reference]}.

    Google Benchmark's random interleaving shuffles all repetitions of all benchmarks of a process
    together, so the k-th repetition of every benchmark ran near the same moment (k / repetitions of
    the way through): repetition k of a solver is divided by repetition k of its reference, and a slow
    phase of the shared machine cancels. (Dividing by the reference's median instead let one load
    change in mid-run move a ratio by a third: docs/perf-check.md.)"""
    out = {}
    for b in perf_set.benchmarks:
        if b.reference is None:
            continue
        mine, ref = samples[b.name].seconds, samples[b.reference].seconds
        if len(mine) != len(ref):
            raise BadInput(f"{where}: {b.name} has {len(mine)} repetitions, its reference {b.reference} {len(ref)}")
        out[b.name] = [t / r for t, r in zip(mine, ref)]
    return out


def counter_values(samples, name, counter, where):
    values = []
    for e in samples[name].entries:
        if counter not in e:
            raise BadInput(f"{where}: {name} has no counter {counter}")
        values.append(e[counter])
    return values


# ---------------------------------------------------------------------------------------------------
# The comparison


@dataclass
class Row:
    name: str
    baseline: str
    current: str
    change: str = ""
    pvalue: str = ""
    verdict: str = "ok"


def compare(report, perf_set, base_docs, cur_docs):
    """(rows of the table, one message per regression)."""
    base = repetitions(report, base_docs, perf_set, "baseline")
    cur = repetitions(report, cur_docs, perf_set, "current run")
    base_r, cur_r = ratios(base, perf_set, "baseline"), ratios(cur, perf_set, "current run")
    rows, regressions = [], []
    for b in perf_set.benchmarks:
        if b.reference is None:
            unit = "ms cpu" if perf_set.time == "cpu_time" else "ms"
            is_reference = any(o.reference == b.name for o in perf_set.benchmarks)
            rows.append(Row(b.name + (" (reference)" if is_reference else " (time)"),
                            f"{1e3 * statistics.median(base[b.name].seconds):.3g} {unit}",
                            f"{1e3 * statistics.median(cur[b.name].seconds):.3g} {unit}",
                            verdict="machine speed" if is_reference else "not judged"))
        else:
            m_base, m_cur = statistics.median(base_r[b.name]), statistics.median(cur_r[b.name])
            effect = m_cur / m_base
            # compare.py's U test, on the ratio samples ([baseline, current] as both its time and CPU input)
            samples = [base_r[b.name], cur_r[b.name]]
            _, _, p = report.calc_utest(samples, samples)
            differ = p < perf_set.alpha
            row = Row(b.name, f"{m_base:.3f}x", f"{m_cur:.3f}x", f"{effect - 1:+.1%}", f"{p:.2g}")
            if differ and effect >= perf_set.min_effect:
                row.verdict = "REGRESSION"
                regressions.append(
                    f"regression: {b.name} takes {m_cur:.3f}x {b.reference} now, {m_base:.3f}x in the baseline "
                    f"({effect:.2f}x slower >= {perf_set.min_effect}x, U test p = {p:.2g} < {perf_set.alpha})")
            elif differ and effect <= 1 / perf_set.min_effect:
                row.verdict = "faster (update the baseline?)"
            elif differ:
                row.verdict = f"ok (differs, < {perf_set.min_effect}x)"
            rows.append(row)
        for counter in b.exact:
            want = set(counter_values(base, b.name, counter, "baseline"))
            if len(want) != 1:
                raise BadInput(f"baseline: {b.name} {counter} is not deterministic ({sorted(want)})")
            (want,) = want
            got = counter_values(cur, b.name, counter, "current run")
            wrong = [v for v in got if v != want]
            row = Row(f"{b.name} {counter}", f"{want:.12g}", f"{wrong[0] if wrong else want:.12g}", verdict="ok")
            if wrong:
                row.verdict = "CHANGED"
                regressions.append(f"changed count: {b.name} {counter} = {wrong[0]:.12g} now, {want:.12g} in the baseline "
                                   f"(must match exactly; {len(wrong)} of {len(got)} repetitions differ)")
            rows.append(row)
    return rows, regressions


def print_table(rows, out=sys.stdout):
    head = Row("benchmark", "baseline", "current", "change", "U-test p", "verdict")
    widths = [max(len(getattr(r, f)) for r in [head, *rows]) for f in ("name", "baseline", "current", "change", "pvalue")]
    for r in [head, *rows]:
        cells = [r.name, r.baseline, r.current, r.change, r.pvalue]
        print("  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths)))
              + "  " + r.verdict, file=out)


def load_dir(directory, perf_set):
    return {exe: read_json(Path(directory) / f"{exe}.json") for exe in perf_set.executables()}


def describe(docs):
    """Where a set of results came from, for the table's header line."""
    doc = next(iter(docs.values()))
    c = doc.get("context", {})
    return (f"{c.get('diskgrav_timestamp_utc', c.get('date', '?'))}, commit {str(c.get('diskgrav_git_commit', '?'))[:12]}, "
            f"{c.get('diskgrav_cpu_model', '?')}")


# ---------------------------------------------------------------------------------------------------
# Running the perf set, with provenance


def write_atomically(path, text):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name + ".")
    try:
        os.fchmod(fd, 0o644)  # mkstemp's 0600 is not what a committed results file should have
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def ere_escape(text):
    """text as a literal in a POSIX extended regular expression (--benchmark_filter), where escaping
    an ordinary character such as '-' (Python's re.escape) is undefined."""
    return re.sub(r"([.\[\]()*+?{}|^$\\])", r"\\\1", text)


def run_executable(build, exe, perf_set, out):
    path = Path(build) / "bench" / exe
    if not os.access(path, os.X_OK):
        raise BadInput(f"no benchmark executable {path} (build with -DDISKGRAV_BENCH=ON)")
    names = [b.name for b in perf_set.of(exe)]
    regex = "^(" + "|".join(ere_escape(n) for n in names) + ")(" + "|".join(NAME_SUFFIXES) + ")?$"
    env = {**os.environ, **perf_set.env, "DISKGRAV_WISDOM": str(out / "perf-check.wisdom")}
    listed = subprocess.run([path, f"--benchmark_filter={regex}", "--benchmark_list_tests"],
                            env=env, capture_output=True, text=True)
    have = {canonical(line.strip()) for line in listed.stdout.splitlines()}
    missing = [n for n in names if n not in have]
    if listed.returncode != 0 or missing:
        raise BadInput(f"{exe} has no benchmark {', '.join(missing) or '(listing failed)'}")
    raw = out / f".{exe}.raw.json"
    log = out / f"{exe}.log"
    reps, min_time = perf_set.runs[exe]["repetitions"], perf_set.runs[exe]["min_time"]
    cmd = [str(path), f"--benchmark_filter={regex}", f"--benchmark_repetitions={reps}",
           *([f"--benchmark_min_time={min_time}"] if min_time else []),
           f"--benchmark_enable_random_interleaving={'true' if perf_set.random_interleaving else 'false'}",
           f"--benchmark_out={raw}", "--benchmark_out_format=json"]
    with open(log, "w") as f:
        r = subprocess.run(cmd, env=env, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise BadInput(f"{exe} exited with status {r.returncode} (see {log})")
    doc = read_json(raw)
    threads = {e.get("solver_threads", e.get("threads")) for e in doc["benchmarks"]
               if isinstance(e, dict) and e.get("run_type", "iteration") == "iteration"}
    if threads - {1, 1.0, None}:
        raise BadInput(f"{exe} ran on {sorted(threads)} threads; the perf set must run on one")
    # Provenance (docs/design.md "Files"): the executables write it into the context (bench_support.cpp);
    # a run without it, or of a non-Release build, is no baseline and no fair comparison.
    context = doc.get("context", {})
    if "diskgrav_git_commit" not in context:
        raise BadInput(f"{exe} wrote no diskgrav_* provenance into its JSON context")
    if context.get("diskgrav_build_type") != "Release":
        raise BadInput(f"{exe} is a {context.get('diskgrav_build_type')} build; perf-check times Release builds only")
    context["perf_check"] = {
        "env": perf_set.env,
        "command": " ".join(cmd[:1] + [c for c in cmd[1:] if not c.startswith("--benchmark_out=")]),
    }
    write_atomically(out / f"{exe}.json", json.dumps(doc, indent=1) + "\n")
    raw.unlink()


def cmd_run(args, perf_set):
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for exe in perf_set.executables():
        n = len(perf_set.of(exe))
        print(f"perf-check: {exe}: {n} benchmarks x {perf_set.runs[exe]['repetitions']} interleaved repetitions",
              flush=True)
        run_executable(args.build, exe, perf_set, out)
    return 0


def cmd_compare(args, perf_set):
    report = load_gbench()
    base_docs, cur_docs = load_dir(args.baseline, perf_set), load_dir(args.current, perf_set)
    rows, regressions = compare(report, perf_set, base_docs, cur_docs)
    print(f"perf-check: current run ({describe(cur_docs)}) against the baseline ({describe(base_docs)})")
    print(f"rule: fail when U test p < {perf_set.alpha} and median ratio >= {perf_set.min_effect}x the "
          "baseline's; counters exactly")
    print_table(rows)
    for r in regressions:
        print(f"perf-check: {r}", file=sys.stderr)
    return 1 if regressions else 0


def cmd_install(args, perf_set):
    report = load_gbench()
    docs = load_dir(args.source, perf_set)
    samples = repetitions(report, docs, perf_set, str(args.source))  # complete: every benchmark, 9+ reps
    for b in perf_set.benchmarks:
        for counter in b.exact:
            if len(set(counter_values(samples, b.name, counter, str(args.source)))) != 1:
                raise BadInput(f"{args.source}: {b.name} {counter} differs between repetitions; not a baseline")
    dest = Path(args.dest)
    dest.mkdir(parents=True, exist_ok=True)
    for exe, doc in docs.items():
        write_atomically(dest / f"{exe}.json", json.dumps(doc, indent=1) + "\n")
        print(f"perf-check: baseline {dest / (exe + '.json')} written ({describe({exe: doc})})")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--set", default=DEFAULT_SET, help="the perf set (default bench/perf_set.toml)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run the perf set")
    p.add_argument("--build", required=True)
    p.add_argument("--out", required=True)
    p = sub.add_parser("compare", help="compare a run with the baseline")
    p.add_argument("--baseline", required=True)
    p.add_argument("--current", required=True)
    p = sub.add_parser("install", help="make a run the baseline")
    p.add_argument("--from", dest="source", required=True)
    p.add_argument("--to", dest="dest", required=True)
    args = parser.parse_args(argv)
    try:
        perf_set = load_perf_set(args.set)
        return {"run": cmd_run, "compare": cmd_compare, "install": cmd_install}[args.command](args, perf_set)
    except BadInput as e:
        print(f"perf-check: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
