"""A study's manifest.json: its runs by short id (STUDY_DIR/runs/ID/series.h5), each with its
descriptive name, scene, overrides, particles, grid, seed, provenance commit, `dirty` (the commit ends in
-dirty: the run was made from a tree with uncommitted changes) and the sha256 of series.h5, checked
whenever the series is read (load_run)."""
import hashlib
import json
import os

from . import series
from .files import replace_atomically, write_atomically
from .scene import grid_label, scene_value

FORMAT = "diskgrav-manifest/1"
NAME = "manifest.json"


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read(study_dir):
    path = os.path.join(study_dir, NAME)
    if not os.path.exists(path):
        return {"format": FORMAT, "runs": {}}
    with open(path) as f:
        return json.load(f)


def entry(doc, name, overrides):
    """The manifest entry of a run's diagnostics dict (sha256 filled in by enter)."""
    commit = doc["provenance"].get("git_commit", "unknown")
    return {"name": name, "scene": doc["scene"], "overrides": list(overrides),
            "particles": doc["records"][0]["particles"], "grid": grid_label(doc),
            "seed": scene_value(doc, "particles.seed", None), "commit": commit,
            "dirty": commit.endswith("-dirty"), "records": len(doc["records"])}


def free_id(manifest, name, want):
    """`want`, or for a `want` ending in '#' (e.g. "r#"): the id a run of this name already has, else
    the prefix and the next free two-digit number."""
    if not want.endswith("#"):
        return want
    prefix = want[:-1]
    for k, v in manifest["runs"].items():
        if v["name"] == name and k.startswith(prefix):
            return k
    used = {k for k in manifest["runs"]}
    return next(f"{prefix}{i:02d}" for i in range(1, 1000) if f"{prefix}{i:02d}" not in used)


def enter(study_dir, run_id, doc, name, overrides=()):
    """Writes doc as STUDY_DIR/runs/RUN_ID/series.h5 (atomically) and enters it in the manifest
    (replacing an entry of the same id). Returns the id used."""
    manifest = read(study_dir)
    run_id = free_id(manifest, name, run_id)
    folder = os.path.join(study_dir, "runs", run_id)
    os.makedirs(folder, exist_ok=True)
    target = os.path.join(folder, "series.h5")
    replace_atomically(target, lambda tmp: series.write(doc, tmp))
    e = entry(doc, name, overrides)
    e["series"] = os.path.relpath(target, study_dir)
    e["sha256"] = sha256(target)
    manifest["runs"][run_id] = e
    write_atomically(os.path.join(study_dir, NAME), json.dumps(manifest, indent=1) + "\n")
    return run_id


class ChecksumError(RuntimeError):
    pass


def load_series(run_dir):
    """(diagnostics dict, descriptive name) of a run folder: a fresh run's diagnostics.json (name: the
    folder's), or a study's compact STUDY/runs/ID/series.h5, checked against the manifest's sha256."""
    run_dir = os.path.normpath(run_dir)
    raw = os.path.join(run_dir, "diagnostics.json")
    if os.path.exists(raw):
        with open(raw) as f:
            return json.load(f), os.path.basename(run_dir)
    study = os.path.dirname(os.path.dirname(run_dir))
    run_id = os.path.basename(run_dir)
    e = read(study)["runs"].get(run_id)
    if e is None:
        raise FileNotFoundError(f"{run_dir}: no diagnostics.json, and {run_id} is not in {study}/{NAME}")
    path = os.path.join(study, e["series"])
    if sha256(path) != e["sha256"]:
        raise ChecksumError(f"{path}: sha256 differs from {study}/{NAME}")
    return series.read(path), e["name"]
