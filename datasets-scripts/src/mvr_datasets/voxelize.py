"""Point clouds → voxel grid by per-voxel mean (the reference loader's mapping, with its bugs
fixed: docs/decisions.md D24).

Reference behaviour: bounds = per-axis min/max of the positions, voxel = round((p − min) /
(max − min) · (size − 1)) per axis, values summed per voxel and divided by the count, empty voxels 0.
Fixed here: the maxima start from the data (not FLT_MIN, which broke all-negative
coordinates); a flat axis (max == min) maps every point to voxel 0 instead of dividing by zero;
positions are an explicit (P, 2|3) array chosen by column name, never a flattened array read with
stride 3. Empty voxels are counted and reported (and can be written as a mask).

Readers: CSV (header row; x/y/z and value columns by name) and AnnData ``.h5ad`` read directly with
h5py following the AnnData on-disk specification (dense or CSR/CSC ``X``/layers, dataframe ``obs``
columns, ``obsm`` arrays), so no pandas/anndata install is needed.
"""
from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import DatasetError, log
from .volume import Volume


@dataclass
class PointCloud:
    positions: np.ndarray  # (P, 3) float64
    values: np.ndarray     # (P, D) float64
    value_names: list[str]
    source: str


@dataclass
class VoxelizeReport:
    points: int
    voxels: int
    empty_voxels: int
    max_points_per_voxel: int
    bounds_min: tuple[float, float, float]
    bounds_max: tuple[float, float, float]
    flat_axes: list[str]
    outside: int

    @property
    def empty_fraction(self) -> float:
        return self.empty_voxels / self.voxels if self.voxels else 0.0

    def text(self) -> str:
        s = (f"{self.points} points -> {self.voxels} voxels; {self.empty_voxels} empty "
             f"({100 * self.empty_fraction:.1f} %), at most {self.max_points_per_voxel} points per voxel")
        if self.flat_axes:
            s += f"; flat axes {', '.join(self.flat_axes)} (all points at index 0)"
        if self.outside:
            s += f"; {self.outside} points outside the given bounds dropped"
        return s


def parse_grid(spec, file=None) -> tuple[int, int, int]:
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    try:
        g = [int(str(i).strip()) for i in items]
    except ValueError:
        raise DatasetError(file, "--grid", "three positive integers W,H,Z", repr(spec)) from None
    if len(g) == 2:
        g.append(1)
    if len(g) != 3 or min(g) < 1:
        raise DatasetError(file, "--grid", "three positive integers W,H,Z", repr(spec))
    return g[0], g[1], g[2]


def voxelize(cloud: PointCloud, grid: tuple[int, int, int], bounds=None) -> tuple[Volume, np.ndarray, VoxelizeReport]:
    """Returns the volume, the empty-voxel mask (N,) bool and a report.

    bounds: None (the data's min/max per axis) or ((xmin, ymin, zmin), (xmax, ymax, zmax)); points
    outside given bounds are dropped (and counted).
    """
    pos = np.asarray(cloud.positions, dtype=np.float64)
    val = np.asarray(cloud.values, dtype=np.float64)
    src = cloud.source
    if pos.ndim != 2 or pos.shape[1] not in (2, 3):
        raise DatasetError(src, "positions", "an array of shape (P, 2) or (P, 3)", str(pos.shape))
    if pos.shape[1] == 2:
        pos = np.column_stack([pos, np.zeros(len(pos))])
    if val.ndim != 2 or val.shape[0] != pos.shape[0]:
        raise DatasetError(src, "values", f"one row per point ({pos.shape[0]}, D)", str(val.shape))
    if pos.shape[0] == 0:
        raise DatasetError(src, "points", "at least one point", "none")
    if val.shape[1] == 0:
        raise DatasetError(src, "values", "at least one value column", "none")
    for name, a in (("positions", pos), ("values", val)):
        bad = ~np.isfinite(a)
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise DatasetError(src, name, "finite numbers", f"{int(bad.sum())} NaN/Inf, the first in point {r} column {c}")
    size = np.array(grid, dtype=np.int64)
    if bounds is None:
        lo, hi = pos.min(axis=0), pos.max(axis=0)
        keep = np.ones(len(pos), bool)
    else:
        lo, hi = (np.asarray(b, dtype=np.float64) for b in bounds)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(hi < lo):
            raise DatasetError(src, "--bounds", "xmin,ymin,zmin,xmax,ymax,zmax with max >= min", f"{lo}, {hi}")
        keep = np.all((pos >= lo) & (pos <= hi), axis=1)
    outside = int((~keep).sum())
    pos, val = pos[keep], val[keep]
    if len(pos) == 0:
        raise DatasetError(src, "--bounds", "bounds that contain at least one point", "none inside")
    extent = hi - lo
    flat = extent <= 0
    scale = np.where(flat, 0.0, (size - 1) / np.where(flat, 1.0, extent))
    idx = np.rint((pos - lo) * scale).astype(np.int64)
    idx = np.clip(idx, 0, size - 1)
    w, h, z = (int(s) for s in size)
    lin = idx[:, 0] + idx[:, 1] * w + idx[:, 2] * (w * h)
    n = w * h * z
    counts = np.bincount(lin, minlength=n)
    sums = np.empty((n, val.shape[1]), dtype=np.float64)
    for d in range(val.shape[1]):
        sums[:, d] = np.bincount(lin, weights=val[:, d], minlength=n)
    empty = counts == 0
    feat = np.zeros_like(sums)
    feat[~empty] = sums[~empty] / counts[~empty, None]
    if float(np.abs(feat).max(initial=0)) > float(np.finfo(np.float32).max):
        raise DatasetError(src, "values", "means within the float32 range", "overflow")
    vol = Volume.from_features(feat.astype(np.float32), (w, h, z), spacing=tuple(
        float(e / (s - 1)) if s > 1 and e > 0 else 1.0 for e, s in zip(extent, size)),
        channel_names=list(cloud.value_names), source=src)
    rep = VoxelizeReport(points=int(len(pos)), voxels=n, empty_voxels=int(empty.sum()),
                         max_points_per_voxel=int(counts.max()),
                         bounds_min=tuple(float(v) for v in lo), bounds_max=tuple(float(v) for v in hi),  # type: ignore[arg-type]
                         flat_axes=[a for a, f in zip("xyz", flat) if f and size["xyz".index(a)] > 1],
                         outside=outside)
    return vol, empty, rep


# ----------------------------------------------------------------------------------------- CSV

def _split_names(spec) -> list[str] | None:
    if spec is None:
        return None
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    items = [str(i).strip() for i in items if str(i).strip()]
    return items or None


def read_points_csv(path: str | os.PathLike, *, xyz="x,y,z", values=None, delimiter: str | None = None) -> PointCloud:
    """CSV with a header row. xyz: 2 or 3 column names; values: names (default: every other column)."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing CSV file", "no such file")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as e:
        raise DatasetError(path, "encoding", "UTF-8 text", str(e)) from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise DatasetError(path, "header", "a header row naming the columns", "an empty file")
    if delimiter is None:
        head = lines[0]
        delimiter = next((d for d in (",", ";", "\t") if d in head), None)
    if delimiter is None or delimiter == " ":
        rows = [ln.split() for ln in lines if ln.strip()]
    else:
        rows = [r for r in csv.reader(lines, delimiter=delimiter) if any(c.strip() for c in r)]
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        raise DatasetError(path, "header", "unique column names", ", ".join(header))
    xyz_names = _split_names(xyz) or []
    if len(xyz_names) not in (2, 3):
        raise DatasetError(path, "--xyz", "2 or 3 column names", repr(xyz))
    for c in xyz_names:
        if c not in header:
            raise DatasetError(path, f"column {c!r}", "a position column of the header (" + ", ".join(header) + ")",
                               "missing")
    vnames = _split_names(values) or [h for h in header if h not in xyz_names]
    for c in vnames:
        if c not in header:
            raise DatasetError(path, f"column {c!r}", "a value column of the header (" + ", ".join(header) + ")",
                               "missing")
    if not vnames:
        raise DatasetError(path, "header", "at least one value column besides " + ", ".join(xyz_names), "none")
    body = rows[1:]
    if not body:
        raise DatasetError(path, "rows", "at least one data row", "only a header")
    want = [header.index(c) for c in xyz_names + vnames]
    out = np.empty((len(body), len(want)), dtype=np.float64)
    for r, row in enumerate(body):
        if len(row) != len(header):
            raise DatasetError(path, f"line {r + 2}", f"{len(header)} fields", f"{len(row)}")
        for j, c in enumerate(want):
            cell = row[c].strip()
            try:
                out[r, j] = float(cell)
            except ValueError:
                raise DatasetError(path, f"line {r + 2}, column {header[c]!r}", "a number", repr(cell)) from None
    k = len(xyz_names)
    return PointCloud(out[:, :k], out[:, k:], vnames, str(path))


# ---------------------------------------------------------------------------------------- h5ad

def _attr_str(obj, key, default=None):
    v = obj.attrs.get(key, default)
    if isinstance(v, bytes):
        v = v.decode()
    return v


def _strings(a) -> list[str]:
    return [x.decode() if isinstance(x, bytes) else str(x) for x in np.asarray(a).reshape(-1)]


def _read_matrix(path, node, field: str) -> np.ndarray:
    """Dense dataset or sparse (csr/csc) group → dense float64 (P, K)."""
    import h5py

    if isinstance(node, h5py.Dataset):
        a = node[()]
        if a.dtype.names is not None:  # old-style compound dataframe
            a = np.column_stack([a[n] for n in a.dtype.names])
        if a.ndim == 1:
            a = a[:, None]
        if a.ndim != 2 or a.dtype.kind not in "biuf":
            raise DatasetError(path, field, "a numeric 2-D array", f"shape {a.shape}, dtype {a.dtype}")
        return a.astype(np.float64)
    enc = _attr_str(node, "encoding-type") or _attr_str(node, "h5sparse_format")
    if enc in ("csr", "csc"):
        enc += "_matrix"
    if enc not in ("csr_matrix", "csc_matrix"):
        raise DatasetError(path, field, "a dense array or a csr/csc sparse matrix", f"encoding {enc!r}")
    shape = node.attrs.get("shape", node.attrs.get("h5sparse_shape"))
    try:
        import scipy.sparse as sp

        data, indices, indptr = node["data"][()], node["indices"][()], node["indptr"][()]
        m = (sp.csr_matrix if enc == "csr_matrix" else sp.csc_matrix)((data, indices, indptr), shape=tuple(int(s) for s in shape))
    except (KeyError, ValueError, TypeError) as e:
        raise DatasetError(path, field, "a valid sparse matrix (data, indices, indptr, shape)", f"{type(e).__name__}: {e}") from None
    return np.asarray(m.toarray(), dtype=np.float64)


def _dataframe(path, node, field: str) -> tuple[list[str], dict[str, object]]:
    """AnnData dataframe group (or old compound dataset) → (index, {column: node or array})."""
    import h5py

    if isinstance(node, h5py.Dataset):
        a = node[()]
        if a.dtype.names is None:
            raise DatasetError(path, field, "a dataframe", f"an array of dtype {a.dtype}")
        names = list(a.dtype.names)
        idx_name = "index" if "index" in names else names[0]
        return _strings(a[idx_name]), {n: a[n] for n in names if n != idx_name}
    idx_key = _attr_str(node, "_index", "_index")
    index = _strings(node[idx_key][()]) if idx_key in node else []
    cols = {k: node[k] for k in node.keys() if k != idx_key}
    return index, cols


def _column(path, node, field: str) -> np.ndarray:
    import h5py

    if isinstance(node, np.ndarray):
        a = node
    elif isinstance(node, h5py.Dataset):
        a = node[()]
    else:
        enc = _attr_str(node, "encoding-type")
        if enc in ("nullable-integer", "nullable-float", "nullable-boolean"):
            a = node["values"][()].astype(np.float64)
            if "mask" in node:
                a[node["mask"][()].astype(bool)] = np.nan
        else:
            raise DatasetError(path, field, "a numeric column", f"encoding {enc!r} (categorical/string?)")
    if a.dtype.kind not in "biuf":
        raise DatasetError(path, field, "a numeric column", f"dtype {a.dtype}")
    return np.asarray(a, dtype=np.float64).reshape(-1)


def read_points_h5ad(path: str | os.PathLike, *, obsm: str | None = None, xyz=None, values=None,
                     layer: str | None = None) -> PointCloud:
    """Positions: obsm[KEY] (first 2-3 columns; default 'spatial' if present) or obs columns --xyz.
    Values: variables (X or layers[LAYER] columns, by var name) and/or numeric obs columns;
    default: all of X."""
    import h5py

    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing .h5ad file", "no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise DatasetError(path, "header", "an HDF5-based AnnData .h5ad file", str(e)) from None
    with f:
        for need in ("obs", "X") if layer is None else ("obs", "layers"):
            if need not in f:
                raise DatasetError(path, need, "an AnnData group/dataset " + repr(need), "missing")
        n_obs_index, obs_cols = _dataframe(path, f["obs"], "obs")
        var_names: list[str] = []
        if "var" in f:
            var_names, _ = _dataframe(path, f["var"], "var")
        xyz_names = _split_names(xyz)
        if xyz_names is None:
            key = obsm or "spatial"
            if "obsm" not in f or key not in f["obsm"]:
                have = list(f["obsm"].keys()) if "obsm" in f else []
                raise DatasetError(path, f"obsm/{key}", "spatial coordinates in obsm (choose with --obsm KEY) "
                                   "or obs columns (--xyz)", f"missing (obsm keys: {', '.join(have) or 'none'})")
            node = f["obsm"][key]
            if isinstance(node, h5py.Group) and _attr_str(node, "encoding-type") == "dataframe":
                _, cols = _dataframe(path, node, f"obsm/{key}")
                pos = np.column_stack([_column(path, c, f"obsm/{key}/{n}") for n, c in cols.items()])
            else:
                pos = _read_matrix(path, node, f"obsm/{key}")
            if pos.shape[1] < 2:
                raise DatasetError(path, f"obsm/{key}", "at least 2 coordinate columns", str(pos.shape))
            pos = pos[:, :3]
        else:
            if len(xyz_names) not in (2, 3):
                raise DatasetError(path, "--xyz", "2 or 3 obs column names", repr(xyz))
            for c in xyz_names:
                if c not in obs_cols:
                    raise DatasetError(path, f"obs/{c}", "a numeric obs column (" + ", ".join(obs_cols) + ")", "missing")
            pos = np.column_stack([_column(path, obs_cols[c], f"obs/{c}") for c in xyz_names])
        n = pos.shape[0]
        mat_node = f["X"] if layer is None else f["layers"].get(layer)
        mat_field = "X" if layer is None else f"layers/{layer}"
        if mat_node is None:
            raise DatasetError(path, mat_field, "an existing layer (" + ", ".join(f["layers"].keys()) + ")", "missing")
        vnames = _split_names(values)
        cols_out: list[np.ndarray] = []
        names_out: list[str] = []
        if vnames is None:
            X = _read_matrix(path, mat_node, mat_field)
            cols_out = [X]
            names_out = var_names if len(var_names) == X.shape[1] else [f"var{i}" for i in range(X.shape[1])]
        else:
            X = None
            for v in vnames:
                if v in var_names:
                    if X is None:
                        X = _read_matrix(path, mat_node, mat_field)
                    cols_out.append(X[:, var_names.index(v)][:, None])
                elif v in obs_cols:
                    cols_out.append(_column(path, obs_cols[v], f"obs/{v}")[:, None])
                else:
                    raise DatasetError(path, f"value {v!r}", "a var name of X or a numeric obs column", "missing")
                names_out.append(v)
        vals = np.column_stack(cols_out) if cols_out else np.zeros((n, 0))
    if vals.shape[0] != n:
        raise DatasetError(path, mat_field, f"{n} rows (one per observation, like the positions)", f"{vals.shape[0]}")
    if n_obs_index and len(n_obs_index) != n:
        raise DatasetError(path, "obs", f"{n} observations like the positions", f"{len(n_obs_index)}")
    return PointCloud(pos, vals, names_out, str(path))


def read_points(path, **kw) -> PointCloud:
    p = str(path).lower()
    if p.endswith(".h5ad"):
        return read_points_h5ad(path, **{k: v for k, v in kw.items() if k in ("obsm", "xyz", "values", "layer")})
    return read_points_csv(path, **{k: v for k, v in kw.items() if k in ("xyz", "values", "delimiter")})


def convert_points(src, out, grid, *, bounds=None, empty_mask=None, quiet=False, **kw):
    from .atomic import AtomicGroup
    from .volume import mask_array, require_npy, save_npy, write_nifti

    if empty_mask is not None:
        require_npy(empty_mask, "--empty-mask")
    cloud = read_points(src, **kw)
    vol, empty, rep = voxelize(cloud, grid, bounds)
    log(f"voxelize: {Path(src).name}: {rep.text()}", quiet=quiet)
    # volume and mask appear together or not at all
    with AtomicGroup() as g:
        tmp = g.path(out)
        write_nifti(vol, tmp)
        if empty_mask is not None:
            save_npy(g.path(empty_mask), mask_array(empty))
        g.commit()
    return vol, empty, rep
