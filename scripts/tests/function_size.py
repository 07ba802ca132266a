#!/usr/bin/python3
"""The size rule of docs/design.md "Code conventions" for one folder of the repository: no function body
over 60 lines (clang-tidy's readability-function-size, configured in .clang-tidy, over the folder's
sources in build/compile_commands.json and the folder's own headers) and no source file over 600 lines.
Fails listing each violation that scripts/tests/size_exceptions.txt does not accept, and each accepted
exception of this folder that no longer violates (stale: remove it from the list).

Usage: function_size.py FOLDER --source-dir ROOT --build-dir BUILD --exceptions FILE [--jobs 2]
       [--clang-tidy clang-tidy-14]"""
import argparse
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import time

MAX_FILE_LINES = 600
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc", ".cxx")
WARNING = re.compile(r"^(?P<path>/[^:]+):(?P<line>\d+):\d+: warning: function '(?P<name>[^']+)' "
                     r"exceeds recommended size/complexity thresholds \[readability-function-size\]")
ERROR = re.compile(r"^[^:]+:\d+:\d+: error: (?P<message>.*)$")
# Errors clang 14 gives on valid C++20 that GCC compiles: a lambda naming a structured binding of its
# enclosing function (P1091R3/P1381R1, in clang from 16). The rest of the AST is whole, so the sizes of
# that file's functions are still measured; any other error fails the file.
CLANG14_GAPS = [re.compile(r"reference to local binding '\w+' declared in enclosing function")]
NOTE = re.compile(r"^[^:]+:\d+:\d+: note: (?P<what>\d+ (lines including whitespace and comments|statements)) "
                  r"\(threshold \d+\)")


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder", help="a top-level folder of the repository, e.g. solvers")
    p.add_argument("--source-dir", required=True)
    p.add_argument("--build-dir", required=True, help="holds compile_commands.json")
    p.add_argument("--exceptions", required=True)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--clang-tidy", default=shutil.which("clang-tidy-14") or shutil.which("clang-tidy"))
    return p.parse_args()


def read_exceptions(path):
    """{key: reason} from lines `KEY  # reason` (KEY is `path:function` or `path`); a key without a
    reason is itself an error."""
    accepted, errors = {}, []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            key, _, reason = line.partition("#")
            if not reason.strip():
                errors.append(f"{path}:{number}: exception without a reason: {line!r}")
            accepted[key.strip()] = reason.strip()
    return accepted, errors


def folder_sources(build_dir, folder_dir):
    """The translation units of compile_commands.json that lie under folder_dir."""
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        entries = json.load(f)
    files = {os.path.realpath(os.path.join(e["directory"], e["file"])) for e in entries}
    return sorted(p for p in files if p.startswith(folder_dir + os.sep))


def tidy(clang_tidy, build_dir, folder_dir, source):
    """(violations, error): violations as (path, name, what) from one clang-tidy run."""
    header_filter = "^" + re.escape(folder_dir + os.sep)
    r = subprocess.run([clang_tidy, "-p", build_dir, "--quiet", f"--header-filter={header_filter}", source],
                       capture_output=True, text=True)
    found, pending = [], None
    for line in r.stdout.splitlines():
        if m := WARNING.match(line):
            pending = (m["path"], m["name"])
        elif (m := NOTE.match(line)) and pending:
            found.append((*pending, m["what"]))
            pending = None
    errors = [m["message"] for line in r.stdout.splitlines() if (m := ERROR.match(line))]
    real = [e for e in errors if not any(gap.search(e) for gap in CLANG14_GAPS)]
    error = None
    if real or (r.returncode != 0 and not errors):  # a file that does not parse is not checked
        error = f"clang-tidy failed on {source} (rc {r.returncode}):\n{r.stdout[-2000:]}{r.stderr[-2000:]}"
    return found, error


def long_files(folder_dir):
    """(path, 'N lines') for each source file under folder_dir longer than MAX_FILE_LINES."""
    found = []
    for root, _, names in os.walk(folder_dir):
        for name in sorted(names):
            if name.endswith(SOURCE_SUFFIXES):
                path = os.path.join(root, name)
                with open(path, errors="replace") as f:
                    lines = sum(1 for _ in f)
                if lines > MAX_FILE_LINES:
                    found.append((path, f"{lines} lines (limit {MAX_FILE_LINES})"))
    return found


def violations(args, root, folder_dir):
    """{key: description} of every violation in the folder, and the clang-tidy errors."""
    sources = folder_sources(args.build_dir, folder_dir)
    if not sources:
        return {}, [f"no translation unit under {folder_dir} in {args.build_dir}/compile_commands.json"]
    found, errors, start = {}, [], time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        runs = pool.map(lambda s: tidy(args.clang_tidy, args.build_dir, folder_dir, s), sources)
        for functions, error in runs:
            if error:
                errors.append(error)
            for path, name, what in functions:
                found[f"{os.path.relpath(path, root)}:{name}"] = f"function body of {what}"
    for path, what in long_files(folder_dir):
        found[os.path.relpath(path, root)] = f"file of {what}"
    print(f"{args.folder}: {len(sources)} translation units checked with {args.clang_tidy}, {args.jobs} jobs, "
          f"in {time.monotonic() - start:.1f} s")
    return found, errors


def main():
    args = parse_args()
    if not args.clang_tidy:
        sys.exit("function_size.py: no clang-tidy-14 or clang-tidy on PATH (scripts/deps installs it)")
    root = os.path.realpath(args.source_dir)
    folder_dir = os.path.join(root, args.folder)
    accepted, failures = read_exceptions(args.exceptions)
    found, errors = violations(args, root, folder_dir)
    failures += errors
    for key, what in sorted(found.items()):
        if key in accepted:
            print(f"accepted: {key}: {what} ({accepted[key]})")
        else:
            failures.append(f"{key}: {what}; split it, or list it in {args.exceptions} with a reason")
    mine = [k for k in accepted if k.startswith(args.folder + "/")]
    for key in sorted(set(mine) - set(found)):
        failures.append(f"{key}: listed in {args.exceptions} but no longer too long; remove the line")
    for f in failures:
        print("FAIL:", f)
    print(f"{args.folder}: {len(found)} over the limits, {sum(k in accepted for k in found)} of them "
          f"accepted; {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
