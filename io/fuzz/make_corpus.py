#!/usr/bin/python3
"""Writes the density reader's seed corpus (io/fuzz/corpus/density/): small well-formed HDF5 files of
each kind the reader meets (Cartesian, cylindrical; float64, float32, int; contiguous, chunked; fixed
and variable-length strings; sample points), so that libFuzzer's mutations start from real structure.
h5py's default (earliest) file format has no checksums, so mutated shapes, types and values get past
the superblock. Usage: make_corpus.py [FOLDER]"""
import os
import sys

import h5py
import numpy as np

folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "density")
os.makedirs(folder, exist_ok=True)


def write(name, sigma, attrs, chunks=None, extra=None):
    with h5py.File(os.path.join(folder, name), "w") as f:
        f.create_dataset("sigma", data=sigma, chunks=chunks)
        for k, v in attrs.items():
            f.attrs[k] = v
        for k, v in (extra or {}).items():
            f[k] = v


cart = {"grid": "cartesian", "x0": -1.0, "y0": -0.5, "hx": 0.5, "hy": 0.25}
write("cartesian.h5", np.arange(16.0).reshape(4, 4), cart)
write("cartesian_f32_chunked.h5", np.ones((5, 3), dtype=np.float32), cart, chunks=(2, 3))
write("cartesian_int.h5", np.arange(12, dtype=np.int32).reshape(3, 4), cart)
write("cartesian_points.h5", np.ones((3, 3)), cart, extra={"points": np.zeros((2, 2)), "line": np.ones(4)})
write("cylindrical.h5", np.ones((8, 4)), {"grid": "cylindrical", "hr": 0.25, "nr": np.int64(4)})
write("fixed_string.h5", np.ones((3, 3)), dict(cart, grid=np.bytes_(b"cartesian")))
print(f"wrote {len(os.listdir(folder))} seeds into {folder}")
