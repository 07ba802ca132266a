#!/usr/bin/python3
"""The performance-regression comparison (bench/perf_compare.py) can fail, and fails only for the
right reasons. No timing happens here: the inputs are Google Benchmark JSON recorded on the
development machine (recorded/a and recorded/b: two runs of the same build, same distribution) and
copies of them doctored in memory.

Usage: test_perf_compare.py CASE   (one of the functions below whose name starts with case_; or all)
"""
import copy
import json
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
COMPARE = HERE.parent / "perf_compare.py"
PERF_SET = HERE / "perf_set.toml"  # the recordings' own perf set, so editing the live one cannot break them
RECORDED = HERE / "recorded"
EXECUTABLES = sorted(p.stem for p in (RECORDED / "a").glob("*.json"))
SET = tomllib.loads(PERF_SET.read_text())["benchmark"]
TIMED = [b["name"] for b in SET if "reference" in b]  # judged by their ratio to a reference
REFERENCES = ("BM_FftwPair/",)  # what doctoring a solver's times leaves alone
COUNTED = {b["name"]: c for b in SET for c in b.get("exact", [])}


def recorded(run):
    return {exe: json.loads((RECORDED / run / f"{exe}.json").read_text()) for exe in EXECUTABLES}


def scaled(docs, factor, only_timed=True):
    """docs with every repetition's times multiplied by factor (of the solvers alone, or of all)."""
    out = copy.deepcopy(docs)
    for doc in out.values():
        for e in doc["benchmarks"]:
            if not only_timed or not e["name"].startswith(REFERENCES):
                e["real_time"] *= factor
                e["cpu_time"] *= factor
    return out


def write(docs, tmp, label, raw=None):
    d = Path(tmp) / label
    d.mkdir()
    for exe, doc in docs.items():
        (d / f"{exe}.json").write_text(json.dumps(doc) if raw is None or exe not in raw else raw[exe])
    return d


def compare(baseline, current):
    return subprocess.run(["/usr/bin/python3", str(COMPARE), "--set", str(PERF_SET), "compare",
                           "--baseline", str(baseline), "--current", str(current)],
                          capture_output=True, text=True, timeout=60)


def check(ok, what, r):
    if not ok:
        raise AssertionError(f"{what}\n--- rc {r.returncode}, stdout:\n{r.stdout}--- stderr:\n{r.stderr}")


def case_doctored_twice_as_fast_fails(tmp):
    """A baseline whose solvers are twice as fast (references untouched): every solver regressed."""
    a, b = recorded("a"), recorded("b")
    r = compare(write(scaled(a, 0.5), tmp, "base"), write(b, tmp, "cur"))
    lines = r.stderr.strip().splitlines()
    check(r.returncode == 1, "exit status 1 (regression)", r)
    check(len(lines) == len(TIMED), f"one line per regressed benchmark ({len(TIMED)})", r)
    for name in TIMED:
        line = next((x for x in lines if f" {name} " in x), "")
        check("regression" in line and line.count("x ") >= 2 and "baseline" in line,
              f"{name} named on a line with its current and baseline ratios", r)


def case_same_distribution_passes(tmp):
    """Two honest recordings of the same build, either as the baseline: no regression."""
    a, b = recorded("a"), recorded("b")
    for i, (base, cur) in enumerate(((a, b), (b, a))):
        r = compare(write(base, tmp, f"base{i}"), write(cur, tmp, f"cur{i}"))
        check(r.returncode == 0 and r.stderr == "", "exit 0, nothing on stderr", r)
        for name in TIMED + list(COUNTED):
            check(name in r.stdout, f"{name} in the table", r)


def case_faster_machine_passes(tmp):
    """A baseline from a machine twice as fast everywhere (references too): the ratios are the same,
    so nothing regressed. This is why a baseline from another machine is acceptable."""
    a = recorded("a")
    r = compare(write(scaled(a, 0.5, only_timed=False), tmp, "base"), write(a, tmp, "cur"))
    check(r.returncode == 0, "exit 0", r)


def case_below_effect_threshold_passes(tmp):
    """Solvers 1.25x slower than the baseline on every repetition: the U test calls that different,
    but it is under the 1.3x effect threshold, so it passes; 1.35x fails."""
    a = recorded("a")
    r = compare(write(scaled(a, 1 / 1.25), tmp, "base"), write(a, tmp, "cur"))
    check(r.returncode == 0 and "differs" in r.stdout, "exit 0, the table saying the samples differ", r)
    r = compare(write(scaled(a, 1 / 1.35), tmp, "base2"), write(a, tmp, "cur2"))
    check(r.returncode == 1, "1.35x slower: exit 1", r)


def case_changed_count_fails(tmp):
    """A deterministic counter (SOR iterations) one off from the baseline: a failure naming both."""
    a = recorded("a")
    base = copy.deepcopy(a)
    hit = 0
    for doc in base.values():
        for e in doc["benchmarks"]:
            name = e["run_name"].removesuffix("/real_time")
            if name in COUNTED and e.get("run_type") == "iteration":
                e[COUNTED[name]] += 1
                want, got = e[COUNTED[name]], e[COUNTED[name]] - 1
                hit += 1
    if not hit:
        raise AssertionError("the recordings hold no counted benchmark")
    r = compare(write(base, tmp, "base"), write(a, tmp, "cur"))
    line = r.stderr.strip()
    check(r.returncode == 1 and len(line.splitlines()) == 1, "exit 1 with one line", r)
    check(f"{got:g}" in line and f"{want:g}" in line and "iterations" in line, "both counts in the line", r)


def case_bad_input_refused(tmp):
    """Missing baseline file, malformed JSON, a benchmark missing from either side, too few
    repetitions: each a one-line error and exit status 2."""
    a = recorded("a")
    exe = EXECUTABLES[0]
    victim = next(b["name"] for b in SET if b["executable"] == exe and "reference" in b)

    def without(docs, name):
        out = copy.deepcopy(docs)
        out[exe]["benchmarks"] = [e for e in out[exe]["benchmarks"] if not e["name"].startswith(name + "/")
                                  and e["name"] != name]
        return out

    def few(docs):
        out = copy.deepcopy(docs)
        out[exe]["benchmarks"] = [e for e in out[exe]["benchmarks"] if e.get("repetition_index", 0) < 5]
        return out

    good = write(a, tmp, "good")
    empty = Path(tmp) / "empty"
    empty.mkdir()
    cases = [
        ("missing baseline file", empty, good, f"missing {empty / exe}.json"),
        ("malformed JSON", write(a, tmp, "broken", raw={exe: '{"benchmarks": [ {"name": '}), good, "malformed JSON"),
        ("not benchmark JSON", write(a, tmp, "list", raw={exe: "[1, 2]"}), good, "not Google Benchmark JSON"),
        ("benchmark missing from the current run", good, write(without(a, victim), tmp, "cur_missing"),
         f"current run: {exe} has no benchmark {victim}"),
        ("benchmark missing from the baseline", write(without(a, victim), tmp, "base_missing"), good,
         f"baseline: {exe} has no benchmark {victim}"),
        ("too few repetitions", good, write(few(a), tmp, "few"), "the U test needs at least 9"),
    ]
    for what, base, cur, fragment in cases:
        r = compare(base, cur)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2 and len(lines) == 1 and fragment in lines[0] and lines[0].startswith("perf-check: error:"),
              f"{what}: exit 2 and one line containing {fragment!r}", r)


def main():
    cases = {n.removeprefix("case_"): f for n, f in globals().items() if n.startswith("case_")}
    chosen = sys.argv[1:] or ["all"]
    if chosen == ["all"]:
        chosen = list(cases)
    for name in chosen:
        if name not in cases:
            print(f"unknown case {name}; cases: {', '.join(cases)}", file=sys.stderr)
            return 2
        with tempfile.TemporaryDirectory(prefix="perf_compare_") as tmp:
            cases[name](tmp)
        print(f"{name}: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
