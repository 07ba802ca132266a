#!/usr/bin/python3
"""Writes the scene fuzzer's seed corpus (sph/fuzz/corpus/scene/): every scenes/*.toml as it is, and each
with a few --set items after NUL bytes (the target's input format: TOML text, then NUL-separated sets).
Usage: make_corpus.py [REPO_ROOT]"""
import glob
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
out = os.path.join(root, "sph", "fuzz", "corpus", "scene")
os.makedirs(out, exist_ok=True)
sets = [b"particles=800", b"t_end=0.06", b"run.outputs=[0.03, 0.05]", b"gravity.solver=cylindrical",
        b"gravity.mode=tolerance", b"gravity.tolerance=1e-4", b"diagnostics.every=0.5", b"name=x"]
for path in sorted(glob.glob(os.path.join(root, "scenes", "*.toml"))):
    name = os.path.splitext(os.path.basename(path))[0]
    text = open(path, "rb").read()
    open(os.path.join(out, name + ".toml"), "wb").write(text)
    open(os.path.join(out, name + "-sets.bin"), "wb").write(b"\0".join([text] + sets))
open(os.path.join(out, "empty-with-sets.bin"), "wb").write(b"\0".join([b""] + sets[:3]))
