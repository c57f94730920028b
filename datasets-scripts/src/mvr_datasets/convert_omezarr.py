"""OME-Zarr (OME-NGFF 0.4 on Zarr v2, 0.5 on Zarr v3) multiscale images: one level, a region of
interest and a channel subset, read lazily (zarr + dask.array; see pyramid.py).

The NGFF metadata is read directly (``multiscales``: axes, datasets and their scale
transformations; ``omero.channels[].label`` for channel names): it is a few JSON fields, and the
arrays themselves are opened by zarr. A bioformats2raw layout (a root group whose images are the
sub-groups 0, 1, ...) is followed to ``series``.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .errors import DatasetError, log
from .pyramid import check_level, level_slices, materialise, spacing_of_level
from .volume import Volume, select_channels, write_nifti

_SPACE = "xyz"


def _open_group(path: Path):
    import zarr

    try:
        node = zarr.open(store=str(path), mode="r")
    except Exception as e:  # no zarr.json / .zgroup / .zarray, unreadable metadata
        raise DatasetError(path, "header", "a Zarr group (zarr.json or .zgroup + .zattrs)",
                           f"{type(e).__name__}: {e}") from None
    if not isinstance(node, zarr.Group):
        raise DatasetError(path, "header", "a Zarr group holding a multiscale image", "a single Zarr array")
    return node


def _ngff(attrs: dict) -> dict:
    """NGFF 0.5 nests its keys under "ome"; 0.4 and older keep them at the top level."""
    ome = attrs.get("ome")
    return dict(ome) if isinstance(ome, dict) else dict(attrs)


def _image_group(path: Path, series: int):
    g = _open_group(path)
    meta = _ngff(dict(g.attrs))
    if "multiscales" not in meta and "bioformats2raw.layout" in meta:
        names = sorted((k for k in g.group_keys() if k.isdigit()), key=int)
        if str(series) not in names:
            raise DatasetError(path, "--series", f"an image of the bioformats2raw layout ({', '.join(names) or 'none'})",
                               str(series))
        g = g[str(series)]
        meta = _ngff(dict(g.attrs))
        path = path / str(series)
    elif series != 0:
        raise DatasetError(path, "--series", "0 (the group is a single image, not a bioformats2raw layout)",
                           str(series))
    ms = meta.get("multiscales")
    if not isinstance(ms, list) or not ms or not isinstance(ms[0], dict):
        keys = ", ".join(sorted(meta)) or "no attributes"
        raise DatasetError(path, "multiscales", "a multiscale image (OME-NGFF 'multiscales' metadata)",
                           f"attributes: {keys}")
    return g, meta, ms[0], path


def _axes(path: Path, ms: dict, ndim: int) -> list[str]:
    axes = ms.get("axes")
    if axes is None:  # NGFF <= 0.2: always 5-D t, c, z, y, x
        names = ["t", "c", "z", "y", "x"] if ndim == 5 else None
    elif isinstance(axes, list):
        names = [str(a.get("name", "") if isinstance(a, dict) else a).lower() for a in axes]
    else:
        names = None
    if not names or len(names) != ndim or len(set(names)) != len(names) or not {"x", "y"} <= set(names):
        raise DatasetError(path, "multiscales.axes", f"{ndim} distinct axis names including x and y",
                           repr(axes))
    return names


def _scale(ms: dict, ds: dict, n: int) -> list[float | None]:
    out: list[float | None] = [None] * n
    for transforms in (ds.get("coordinateTransformations"), ms.get("coordinateTransformations")):
        for t in transforms or []:
            if isinstance(t, dict) and t.get("type") == "scale" and isinstance(t.get("scale"), list) \
                    and len(t["scale"]) == n:
                out = [(o if o is not None else 1.0) * float(s) for o, s in zip(out, t["scale"])]
    return out


def _channel_names(meta: dict, n: int) -> list[str]:
    chans = (meta.get("omero") or {}).get("channels") if isinstance(meta.get("omero"), dict) else None
    if isinstance(chans, list) and len(chans) == n:
        labels = [str(c.get("label", "")) if isinstance(c, dict) else "" for c in chans]
        if all(labels) and len(set(labels)) == n:
            return labels
    return [f"c{i}" for i in range(n)]


def read_ome_zarr(path: str | os.PathLike, *, level: int = 0, roi: str | None = None, roi_level: int | None = None,
                  channels=None, index: dict[str, int] | None = None, series: int = 0,
                  quiet: bool = False) -> Volume:
    """Level ``level``, region ``roi`` ('x0:x1,y0:y1,z0:z1', half-open, in the voxels of
    ``roi_level``, default ``level``), channels by name (omero labels) or index."""
    import dask.array as da

    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing OME-Zarr folder", "no such file or folder")
    g, meta, ms, ipath = _image_group(path, series)
    datasets = ms.get("datasets")
    if not isinstance(datasets, list) or not datasets or not all(isinstance(d, dict) and "path" in d
                                                                  for d in datasets):
        raise DatasetError(ipath, "multiscales.datasets", "a list of levels, each with a 'path'", repr(datasets))
    check_level(ipath, level, len(datasets))
    if roi_level is not None:
        check_level(ipath, roi_level, len(datasets), "--roi-level")

    def array(i: int):
        p = str(datasets[i]["path"])
        try:
            return g[p]
        except KeyError:
            raise DatasetError(ipath, f"multiscales.datasets[{i}].path", "an array of the group", repr(p)) from None

    arr = array(level)
    axes = _axes(ipath, ms, arr.ndim)
    shape = tuple(int(n) for n in arr.shape)
    index = {k.lower(): int(v) for k, v in (index or {}).items()}
    for a, i in index.items():
        if a not in axes:
            raise DatasetError(ipath, f"--index {a}", f"an axis of {''.join(axes)!r}", "no such axis")
        if a in _SPACE or a == "c":
            raise DatasetError(ipath, f"--index {a}", "a non-spatial, non-channel axis (use --roi / --channels)", a)
        n = shape[axes.index(a)]
        if not (0 <= i < n):
            raise DatasetError(ipath, f"--index {a}", f"an index in [0, {n})", str(i))
    for a, n in zip(axes, shape):
        if a not in _SPACE and a != "c" and a not in index and n != 1:
            raise DatasetError(ipath, f"axis {a}", f"length 1, or pick one entry with --index {a}=I "
                               f"(axes {''.join(axes)!r}, shape {shape})", f"length {n}")

    def xyz(shp: tuple[int, ...]) -> tuple[int, int, int]:
        return tuple(shp[axes.index(a)] if a in axes else 1 for a in _SPACE)  # type: ignore[return-value]

    roi_shape = None if roi_level is None else xyz(tuple(int(n) for n in array(roi_level).shape))
    sx, sy, sz = level_slices(roi, xyz(shape), roi_shape, ipath)
    nch = shape[axes.index("c")] if "c" in axes else 1
    names = _channel_names(meta, nch)
    idx = select_channels(names, channels, ipath)

    lazy = da.from_zarr(arr)
    sel: list = []
    kept: list[str] = []
    for a in axes:
        if a in _SPACE:
            sel.append({"x": sx, "y": sy, "z": sz}[a])
            kept.append(a)
        elif a == "c":
            sel.append(idx)
            kept.append(a)
        else:
            sel.append(index.get(a, 0))
    lazy = lazy[tuple(sel)]
    for a in "zc":
        if a not in kept:
            lazy = lazy[..., None]
            kept.append(a)
    lazy = lazy.transpose([kept.index(a) for a in "xyzc"])
    data = materialise(lazy, ipath, f"level {level} ({datasets[level]['path']})")

    # a level's own scale transformation wins; without one, level 0's scaled by the shape ratio
    base_shape, cur = xyz(tuple(int(n) for n in array(0).shape)), xyz(shape)
    base_scale = _scale(ms, datasets[0], len(axes))
    lvl_scale = _scale(ms, datasets[level], len(axes))
    spacing = []
    for k, a in enumerate(_SPACE):
        j = axes.index(a) if a in axes else None
        if j is not None and lvl_scale[j] is not None:
            spacing.append(spacing_of_level(lvl_scale[j], None, None))
        else:
            spacing.append(spacing_of_level(None if j is None else base_scale[j], base_shape[k], cur[k]))
    region = ",".join(f"{s.start}:{s.stop}" for s in (sx, sy, sz))
    vol = Volume(np.asfortranarray(data), tuple(spacing), [names[i] for i in idx], str(path),  # type: ignore[arg-type]
                 meta={"level": level, "roi": region, "levels": len(datasets)})
    log(f"ome-zarr: {path.name} level {level} of {len(datasets)}, axes {''.join(axes)} shape {shape}, "
        f"region {region} -> {vol.describe()}", quiet=quiet)
    return vol


def convert_ome_zarr(src, out, **kw) -> Volume:
    vol = read_ome_zarr(src, **kw)
    write_nifti(vol, out)
    return vol
