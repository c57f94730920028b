"""NetCDF (classic, 64-bit offset, CDF5, NetCDF-4/HDF5) multi-variable fields: one variable per
value dimension, all on the same 3-D (or 2-D) grid.

The NetCDF (C-order) dimension order is usually (z, y, x) or (time, z, y, x): by default the last
remaining dimension is x, the one before it y, then z. ``dims=("lon", "lat", "lev")`` names them
explicitly; ``index={"time": 0}`` picks one entry of any other dimension.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .errors import DatasetError, log
from .volume import Volume, to_float32, write_nifti


def _kind(v) -> str:
    try:
        return np.dtype(v.dtype).kind
    except TypeError:  # vlen str and compound types
        return "O"


def _coord_spacing(ds, dim: str) -> float:
    v = ds.variables.get(dim)
    if v is None or v.ndim != 1 or _kind(v) not in "iuf":
        return 1.0
    try:
        c = np.asarray(v[:], dtype=np.float64)
    except Exception:
        return 1.0
    if c.size < 2 or not np.isfinite(c).all():
        return 1.0
    d = np.diff(c)
    step = float(np.median(np.abs(d)))
    if step > 0 and np.allclose(np.abs(d), step, rtol=1e-3):
        return step
    return 1.0


def read_netcdf(path: str | os.PathLike, *, variables=None, dims=None, index: dict[str, int] | None = None,
                fill_missing: float | None = None, quiet: bool = False) -> Volume:
    import netCDF4

    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing NetCDF file", "no such file")
    index = dict(index or {})
    try:
        ds = netCDF4.Dataset(path, "r")
    except (OSError, RuntimeError, ValueError) as e:
        raise DatasetError(path, "header", "a NetCDF (classic or NetCDF-4) file", f"{type(e).__name__}: {e}") from None
    with ds:
        ds.set_auto_mask(True)
        ds.set_auto_scale(True)
        for dname, i in index.items():
            if dname not in ds.dimensions:
                raise DatasetError(path, f"--index {dname}", f"a dimension ({', '.join(ds.dimensions)})", "no such dimension")
            n = len(ds.dimensions[dname])
            if not (0 <= int(i) < n):
                raise DatasetError(path, f"--index {dname}", f"an index in [0, {n})", str(i))

        def grid_dims(v) -> tuple[str, ...]:
            # dimensions not fixed by --index; leading length-1 ones (a single time step) dropped
            g = [d for d in v.dimensions if d not in index]
            while len(g) > 3 and len(ds.dimensions[g[0]]) == 1:
                g.pop(0)
            return tuple(g)

        if variables is None or variables == "" or variables == []:
            cands = [v for name, v in ds.variables.items() if name not in ds.dimensions and _kind(v) in "iuf"]
            cands = [v for v in cands if len(grid_dims(v)) in (2, 3)]
            if not cands:
                raise DatasetError(path, "variables", "at least one numeric 2-D/3-D data variable "
                                   "(other dimensions fixed with --index)",
                                   "none (variables: " + ", ".join(ds.variables) + ")")
            sig = {}
            for v in cands:
                sig.setdefault(grid_dims(v), []).append(v.name)
            if len(sig) > 1:
                listing = "; ".join(f"{' x '.join(k)}: {', '.join(vs)}" for k, vs in sig.items())
                raise DatasetError(path, "variables", "variables on one grid (choose them with --variables)",
                                   f"several grids: {listing}")
            names = [v.name for v in cands]
        else:
            names = variables.split(",") if isinstance(variables, str) else list(variables)
            names = [n.strip() for n in names]
            for n in names:
                if n not in ds.variables:
                    raise DatasetError(path, f"variables.{n}", "a variable of the file (" + ", ".join(ds.variables) + ")",
                                       "no such variable")
            if len(set(names)) != len(names):
                raise DatasetError(path, "variables", "each variable at most once", ", ".join(names))

        first_dims = None
        arrays = []
        for n in names:
            v = ds.variables[n]
            if _kind(v) not in "iuf":
                raise DatasetError(path, f"variables.{n}", "numeric values", f"dtype {v.dtype}")
            g = grid_dims(v)
            if len(g) not in (2, 3):
                raise DatasetError(path, f"variables.{n}", "a 2-D or 3-D field (other dimensions fixed with --index)",
                                   f"dimensions {v.dimensions}")
            if first_dims is None:
                first_dims = g
            elif g != first_dims:
                raise DatasetError(path, f"variables.{n}", f"the grid of {names[0]} {first_dims}", f"dimensions {g}")
            sel = []
            for d in v.dimensions:
                if d in index:
                    sel.append(int(index[d]))
                elif d in g:
                    sel.append(slice(None))
                elif len(ds.dimensions[d]) == 1:
                    sel.append(0)
                else:
                    raise DatasetError(path, f"variables.{n}", f"dimension {d} fixed with --index {d}=I",
                                       f"length {len(ds.dimensions[d])}")
            try:
                a = v[tuple(sel)]
            except Exception as e:  # HDF error, truncated file
                raise DatasetError(path, f"variables.{n}", "readable data", f"{type(e).__name__}: {e}") from None
            if np.ma.isMaskedArray(a) and np.ma.count_masked(a):
                cnt = int(np.ma.count_masked(a))
                if fill_missing is None:
                    raise DatasetError(path, f"variables.{n}", "no missing values (_FillValue/missing_value/valid_range); "
                                       "pass --fill-missing VALUE to replace them", f"{cnt} missing")
                a = a.filled(fill_missing)
            a = np.ma.getdata(a)
            arrays.append(to_float32(a, path, f"variables.{n}"))
        g = first_dims or ()
        if dims is not None:
            dn = dims.split(",") if isinstance(dims, str) else list(dims)
            dn = [d.strip() for d in dn]
            if sorted(dn) != sorted(g):
                raise DatasetError(path, "--dims", f"the grid dimensions {', '.join(g)} as x,y[,z]", ",".join(dn))
            order_xyz = dn
        else:
            order_xyz = list(reversed(g))  # C order: last dimension varies fastest = x
        perm = [g.index(d) for d in order_xyz]
        spacing = [_coord_spacing(ds, d) for d in order_xyz] + [1.0] * (3 - len(order_xyz))
    cols = []
    for a in arrays:
        a = np.transpose(a, perm)
        if a.ndim == 2:
            a = a[:, :, None]
        cols.append(a)
    data = np.stack(cols, axis=-1)
    vol = Volume(np.asfortranarray(data, dtype=np.float32), tuple(spacing), list(names), str(path))  # type: ignore[arg-type]
    log(f"netcdf: {path.name} variables {', '.join(names)} on ({', '.join(order_xyz)}) -> {vol.describe()}", quiet=quiet)
    return vol


def convert_netcdf(src, out, **kw) -> Volume:
    vol = read_netcdf(src, **kw)
    write_nifti(vol, out)
    return vol
