"""The compact run series, series.h5: a `diskgrav sph` run's diagnostics.json (docs/sph.md,
Diagnostics) as HDF5, one dataset per record key (records x values), shuffle + gzip level 9.

Layout: root attributes `format` (FORMAT), `records` (their number), `thinning` (what was left out:
THINNING, or "none"); dataset `header`, the UTF-8 JSON of everything but the records (axes, initial,
provenance, scene TOML, timing; exact). Group `records/`: the scalar numbers every record carries in
two tables, `.float64` and `.int64` (keys x records, attribute `keys`), and one dataset per other key
path (e.g. records/sigma_r: records x bins), with attributes `precision` ("float64", "float32", "int64",
"bool", "str", "json") and `null` (1 where NaN / "" stands for JSON null); a key only some records carry
has a dataset PATH.rows of their indices (and PATH.inner, PATH.inner.rows: the rows kept only for
the inner bins). The group's attribute `order` lists the key paths in the
JSON's order; a dataset cropped to its inner radial bins (CROPPED) has attribute `bins`, the full
count. Float64 is exact; float32 (PROFILES_FLOAT32) rounds each value to 24 significant bits (relative
error <= 2^-24). read() gives back the dict json.load gave: float32 values widened to Python floats,
thinned keys absent from the records they were left out of, cropped bins NaN."""
import json

import h5py
import numpy as np

FORMAT = "diskgrav-series/1"
# Stored in float32: the Fourier tables and v_r(r), which no committed table reads (fig1's panels and
# the failure study read the Fourier tables of fresh runs). Every other number is float64, exact: the
# tables' JSON carry full-precision numbers derived from sigma(r), v_phi(r), T(r) and the FlowProfile
# keys, and float32 changed them.
PROFILES_FLOAT32 = {"fourier", "vr_r"}
# Profiles the scripts read only at output times (t = 0 for kappa, Q and the orbital periods; the
# snapshot times for fig1 and the failure study) are kept only in the records that wrote a snapshot,
# the first and the last; but a run with no snapshot between its first and last record (the hot-disk
# studies' run.outputs = []) keeps its Fourier tables in every record, its only record of the modes
# (results/sph/hot-disk/README.md quotes their amplitudes at t = 1.5 and 2). In a run with the
# FlowProfile keys (torque_r), T(r) and the mass-weighted sigma(r) are kept in the other records too,
# for the bins inside FLOW_RADIUS (dataset PATH.inner; NaN beyond): its transport table averages them
# over time at r = 0.3, 0.5, 1.0.
THINNED = {"fourier", "vphi_r", "vr_r", "temperature_r", "sigma_r_mass"}
KEPT_WITH_FLOW = {"temperature_r", "sigma_r_mass"}
FULL_WITHOUT_OUTPUTS = {"fourier"}
# The FlowProfile keys are read only inside r = 1.05 (the transport radii 0.3, 0.5, 1.0 +- 0.05; the
# torque on the bins inside them): kept for the radial bins with centre r < FLOW_RADIUS, read back as
# NaN beyond.
CROPPED = {"torque_r", "reynolds_r", "dispersion_r"}
FLOW_RADIUS = 1.1
THINNING = ("fourier, vphi_r, vr_r, temperature_r, sigma_r_mass only in the records with a snapshot, "
            "the first and the last (fourier in every record where no snapshot lies between the first and "
            "the last; temperature_r and sigma_r_mass in the other records too where torque_r is, for the "
            f"bins with r < {FLOW_RADIUS}, NaN beyond); "
            f"torque_r, reynolds_r, dispersion_r only for the bins with r < {FLOW_RADIUS} (NaN beyond)")
COMPRESSION = dict(compression="gzip", compression_opts=9, shuffle=True)


def _leaves(record, prefix=""):
    for k, v in record.items():
        if isinstance(v, dict):
            yield from _leaves(v, prefix + k + "/")
        else:
            yield prefix + k, v


def _columns(records):
    """{key path: [(record index, value), ...]} in the records' key order."""
    cols = {}
    for i, rec in enumerate(records):
        for path, v in _leaves(rec):
            cols.setdefault(path, []).append((i, v))
    return cols


def _kind(values):
    flat = []
    for v in values:
        flat.extend(np.ravel(np.array(v, dtype=object)).tolist() if isinstance(v, list) else [v])
    kinds = {type(x) for x in flat}
    if kinds <= {str, type(None)} and str in kinds:
        return "str"
    if kinds == {bool}:
        return "bool"
    if kinds == {int}:
        return "int64"
    if kinds <= {float, int, type(None)}:
        return "float"
    return "json"


def _write_column(group, path, rows, n, float32, keep_bins=None):
    idx = [i for i, _ in rows]
    values = [v for _, v in rows]
    kind = _kind(values)
    null = False
    if kind == "str":
        null = any(v is None for v in values)
        data = np.array(["" if v is None else v for v in values], dtype=h5py.string_dtype())
    elif kind == "json":
        data = np.array([json.dumps(v) for v in values], dtype=h5py.string_dtype())
    elif kind == "float":
        try:
            arr = np.array(values, dtype=float)  # None -> NaN
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.dtype != float:
            kind, data = "json", np.array([json.dumps(v) for v in values], dtype=h5py.string_dtype())
        else:
            null = bool(np.isnan(arr).any())
            kind = "float32" if float32 and arr.ndim > 1 else "float64"
            data = arr.astype(np.float32 if kind == "float32" else np.float64)
    else:
        data = np.array(values, dtype=np.bool_ if kind == "bool" else np.int64)
    if keep_bins is not None and data.ndim == 2 and data.shape[1] > keep_bins:
        bins, data = data.shape[1], data[:, :keep_bins]
    else:
        bins = None
    ds = group.create_dataset(path, data=data, **(COMPRESSION if data.size > 1 else {}))
    if bins is not None:
        ds.attrs["bins"] = bins  # the bins beyond data's columns were left out (read back as NaN)
    ds.attrs["precision"] = kind
    ds.attrs["null"] = int(null)
    if len(idx) != n:
        group.create_dataset(path + ".rows", data=np.array(idx, dtype=np.int64), **COMPRESSION)


def _kept(records, i):
    """Whether record i keeps the THINNED keys."""
    return i in (0, len(records) - 1) or bool(records[i].get("snapshot"))


def _table(group, name, keys, cols, dtype):
    if keys:
        data = np.array([[v for _, v in cols[k]] for k in keys], dtype=dtype)
        group.create_dataset(name, data=data, **COMPRESSION).attrs["keys"] = json.dumps(keys)


def write(doc, path):
    """Writes the diagnostics dict `doc` to series.h5 at `path` (not atomic: see manifest.enter)."""
    records = doc["records"]
    n = len(records)
    cols = _columns(records)
    thinned = False
    flow = "torque_r" in cols
    outputs = any(rec.get("snapshot") for rec in records[1:-1])
    keep = int(np.sum(np.array(doc["axes"]["r"]) < FLOW_RADIUS))
    inner = {}   # the rows of a key that keep only the bins inside FLOW_RADIUS
    for key in cols:
        leaf = key.split("/")[-1]
        if flow and leaf in KEPT_WITH_FLOW:
            inner[key] = [(i, v) for i, v in cols[key] if not _kept(records, i)]
        if leaf in THINNED and not (not outputs and leaf in FULL_WITHOUT_OUTPUTS):
            kept = [(i, v) for i, v in cols[key] if _kept(records, i)]
            thinned |= len(kept) != len(cols[key])
            cols[key] = kept
    scalar = {k: _kind(v for _, v in rows) for k, rows in cols.items()
              if len(rows) == n and not any(isinstance(v, list) for _, v in rows)}
    f64 = [k for k, kind in scalar.items() if kind == "float" and all(v is not None for _, v in cols[k])]
    i64 = [k for k, kind in scalar.items() if kind == "int64"]
    with h5py.File(path, "w", libver="latest") as f:
        f.attrs["format"] = FORMAT
        f.attrs["records"] = n
        f.attrs["thinning"] = THINNING if thinned or flow else "none"
        header = json.dumps({k: v for k, v in doc.items() if k != "records"}).encode()
        f.create_dataset("header", data=np.frombuffer(header, dtype=np.uint8), **COMPRESSION)
        g = f.create_group("records")
        g.attrs["order"] = json.dumps(list(cols))
        _table(g, ".float64", f64, cols, np.float64)
        _table(g, ".int64", i64, cols, np.int64)
        for key, rows in cols.items():
            if key not in f64 and key not in i64:
                leaf = key.split("/")[-1]
                _write_column(g, key, rows, n, leaf in PROFILES_FLOAT32, keep if leaf in CROPPED else None)
                if inner.get(key):
                    _write_column(g, key + ".inner", inner[key], n, leaf in PROFILES_FLOAT32, keep)


def _values(ds):
    kind = ds.attrs["precision"]
    if isinstance(kind, bytes):
        kind = kind.decode()
    data = ds[()]
    if kind == "str":
        out = [x.decode() if isinstance(x, bytes) else x for x in data]
        return [None if ds.attrs["null"] and x == "" else x for x in out]
    if kind == "json":
        return [json.loads(x) for x in data]
    out = data.astype(float).tolist() if kind.startswith("float") else data.tolist()
    if ds.attrs["null"]:
        def nulls(x):
            return [nulls(y) for y in x] if isinstance(x, list) else (None if x != x else x)
        out = nulls(out)
    if "bins" in ds.attrs:  # cropped (CROPPED): NaN in the bins left out
        out = [row + [float("nan")] * (int(ds.attrs["bins"]) - len(row)) for row in out]
    return out


def read(path):
    """The diagnostics dict of a series.h5 (json.load's structure and key order)."""
    with h5py.File(path, "r") as f:
        if f.attrs["format"] != FORMAT:
            raise ValueError(f"{path}: not a {FORMAT} file")
        doc = json.loads(f["header"][()].tobytes().decode())
        n = int(f.attrs["records"])
        g = f["records"]
        tables = {}
        for name in (".float64", ".int64"):
            if name in g:
                tables.update(zip(json.loads(g[name].attrs["keys"]), g[name][()].tolist()))
        records = [{} for _ in range(n)]
        for key in json.loads(g.attrs["order"]):
            if key in tables:
                rows, values = range(n), tables[key]
            else:
                rows, values = [], []
                for name in (key, key + ".inner"):
                    if name in g:
                        rows += g[name + ".rows"][()].tolist() if name + ".rows" in g else range(n)
                        values += _values(g[name])
            *parents, leaf = key.split("/")
            for i, v in zip(rows, values):
                node = records[i]
                for p in parents:
                    node = node.setdefault(p, {})
                node[leaf] = v
    return {**doc, "records": records}
