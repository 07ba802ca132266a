#!/usr/bin/env python3
"""Enters a finished `diskgrav sph` run in a study: RUN_DIR/diagnostics.json becomes the compact
STUDY_DIR/runs/ID/series.h5 (dgplot.series: HDF5, shuffle + gzip 9, float32 profiles, Fourier tables
at the snapshot records) and STUDY_DIR/manifest.json gains ID -> name, scene, overrides, particles, grid,
seed, commit, dirty, sha256 (dgplot.manifest). The run folder itself is left as it is.

Usage: /usr/bin/python3 scripts/import_series.py RUN_DIR STUDY_DIR ID [--name NAME] [--set key=value ...]
  ID        a short id (e.g. cart-h016-n160k-s1-unbal), or PREFIX# (e.g. r#): the id a run of the same
            name already has in the manifest, else PREFIX and the next free two-digit number
  --name    the descriptive name the tables show (default: RUN_DIR's folder name)
  --set     the run's overrides of its scene file, as given to `diskgrav sph` (recorded, repeatable)
Prints the id used."""
import argparse
import json
import os

from dgplot.manifest import enter


def main():
    p = argparse.ArgumentParser(usage=__doc__.split("Usage: ")[1].split("\n")[0])
    p.add_argument("run_dir")
    p.add_argument("study_dir")
    p.add_argument("id")
    p.add_argument("--name")
    p.add_argument("--set", dest="sets", action="append", default=[])
    a = p.parse_args()
    with open(os.path.join(a.run_dir, "diagnostics.json")) as f:
        doc = json.load(f)
    name = a.name or os.path.basename(os.path.normpath(a.run_dir))
    print(enter(a.study_dir, a.id, doc, name, a.sets))


if __name__ == "__main__":
    main()
