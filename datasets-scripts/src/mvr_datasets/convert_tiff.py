"""Multichannel TIFF / OME-TIFF / ImageJ-hyperstack z-stacks (tifffile).

Axes come from the file's metadata (tifffile's series axes: X, Y, Z, C, S samples, T, I/Q pages,
...). A plain multi-page TIFF has pages along I or Q; they are taken as Z. ``axes=`` relabels the
series axes (same length) when the metadata is missing or wrong, ``index={"T": 3}`` picks one entry
of an extra axis. Every remaining axis other than X, Y, Z, C/S must have length 1.
"""
from __future__ import annotations

import logging
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .errors import DatasetError, log
from .pyramid import check_level, level_slices, materialise, spacing_of_level
from .volume import Volume, select_channels, write_nifti

_PAGE_AXES = "IQ"  # generic page sequence / unknown → treated as Z when no Z axis exists


def _ome_info(ome_xml: str | None, series: int) -> tuple[list[str] | None, list[float | None]]:
    if not ome_xml:
        return None, [None, None, None]
    try:
        root = ET.fromstring(ome_xml)
    except ET.ParseError:
        return None, [None, None, None]
    images = [el for el in root.iter() if el.tag.split("}")[-1] == "Image"]
    if series >= len(images):
        return None, [None, None, None]
    pixels = next((el for el in images[series] if el.tag.split("}")[-1] == "Pixels"), None)
    if pixels is None:
        return None, [None, None, None]
    names = []
    for ch in pixels:
        if ch.tag.split("}")[-1] == "Channel":
            names.append(ch.get("Name") or ch.get("ID") or "")
    spacing: list[float | None] = []
    for a in "XYZ":
        v = pixels.get(f"PhysicalSize{a}")
        try:
            spacing.append(float(v) if v is not None else None)
        except ValueError:
            spacing.append(None)
    return (names if names and all(names) else None), spacing


def _imagej_spacing(tf) -> list[float | None]:
    out: list[float | None] = [None, None, None]
    try:
        page = tf.pages.first
        for i, tag in enumerate(("XResolution", "YResolution")):
            t = page.tags.get(tag)
            if t is not None:
                num, den = t.value
                if num > 0 and den > 0 and num != den:
                    out[i] = den / num
        ij = tf.imagej_metadata or {}
        if "spacing" in ij:
            out[2] = float(ij["spacing"])
    except Exception:  # metadata is optional
        pass
    return out


def read_tiff(path: str | os.PathLike, *, series: int = 0, level: int = 0, channels=None,
              crop: str | None = None, axes: str | None = None, index: dict[str, int] | None = None,
              lenient: bool = False, quiet: bool = False, roi_level: int | None = None,
              require_ome: bool = False, roi_option: str = "--crop") -> Volume:
    """One level of one series as a Volume; only the tiles / pages that meet ``crop`` (the region,
    'x0:x1,y0:y1,z0:z1' in the voxels of ``roi_level``, default ``level``) are read."""
    import tifffile

    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing TIFF file", "no such file")
    index = {k.upper(): int(v) for k, v in (index or {}).items()}
    # tifffile reads damaged files forgivingly (a truncated stack silently becomes one page) and
    # only logs what it skipped: capture those messages and fail unless lenient.
    tlog = logging.getLogger("tifffile")
    catcher = _Catcher()
    old_level, old_propagate = tlog.level, tlog.propagate
    tlog.addHandler(catcher)
    tlog.setLevel(logging.WARNING)
    tlog.propagate = False
    try:
        return _read_tiff(path, tifffile, catcher, series, level, channels, crop, axes, index, lenient, quiet,
                          roi_level, require_ome, roi_option)
    finally:
        tlog.removeHandler(catcher)
        tlog.setLevel(old_level)
        tlog.propagate = old_propagate


class _Catcher(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


def _damaged(path, catcher: _Catcher, lenient: bool, quiet: bool) -> None:
    if not catcher.messages:
        return
    if lenient:
        for m in catcher.messages:
            log(f"tiff: {path.name}: warning: {m}", quiet=quiet)
        catcher.messages.clear()
        return
    raise DatasetError(path, "structure", "an undamaged TIFF (pass --lenient to accept what tifffile can read)",
                       "; ".join(dict.fromkeys(catcher.messages))[:300])


def _read_tiff(path, tifffile, catcher, series, level, channels, crop, axes, index, lenient, quiet,
               roi_level, require_ome, roi_option) -> Volume:
    try:
        tf = tifffile.TiffFile(path)
    except (tifffile.TiffFileError, ValueError, OSError, EOFError, IndexError) as e:
        raise DatasetError(path, "header", "a TIFF / OME-TIFF file", f"{type(e).__name__}: {e}") from None
    with tf:
        _damaged(path, catcher, lenient, quiet)
        if not tf.series:
            raise DatasetError(path, "series", "at least one image series", "none")
        if not (0 <= series < len(tf.series)):
            raise DatasetError(path, "series", f"a series index in [0, {len(tf.series)})", str(series))
        s = tf.series[series]
        levels = s.levels
        check_level(path, level, len(levels))
        lv = levels[level]
        file_axes = str(lv.axes).upper()
        shape = tuple(int(n) for n in lv.shape)
        if axes is not None:
            ax = axes.upper()
            if len(ax) != len(shape) or len(set(ax)) != len(ax):
                raise DatasetError(path, "--axes", f"{len(shape)} distinct axis letters for shape {shape} "
                                   f"(file says {file_axes!r})", repr(axes))
        else:
            ax = file_axes
        for need in "XY":
            if need not in ax:
                raise DatasetError(path, "axes", "an X and a Y axis", repr(ax))
        if "Z" not in ax:
            pages = [a for a in _PAGE_AXES if a in ax and shape[ax.index(a)] > 1]
            if len(pages) == 1:
                ax = ax.replace(pages[0], "Z")
        chan_axes = [a for a in "CS" if a in ax]
        for a, n in zip(ax, shape):
            if a in "XYZCS" or n == 1 or a in index:
                continue
            raise DatasetError(path, f"axis {a}", f"length 1, or pick one entry with --index {a}=I "
                               f"(or relabel with --axes; file axes {file_axes!r}, shape {shape})", f"length {n}")
        for a, i in index.items():
            if a not in ax:
                raise DatasetError(path, f"--index {a}", f"an axis of {ax!r}", "no such axis")
            n = shape[ax.index(a)]
            if not (0 <= i < n):
                raise DatasetError(path, f"--index {a}", f"an index in [0, {n})", str(i))
        if require_ome and not tf.is_ome:
            raise DatasetError(path, "OME-XML", "an OME-TIFF (OME-XML in the first page's ImageDescription)",
                               "a plain TIFF (use `mvr-convert tiff`)")
        ome_names, ome_spacing = _ome_info(tf.ome_metadata, series) if tf.is_ome else (None, [None] * 3)
        ij_spacing = _imagej_spacing(tf) if not tf.is_ome else [None] * 3
        base_shape = tuple(int(n) for n in levels[0].shape)
        roi_shape = None
        if roi_level is not None:
            check_level(path, roi_level, len(levels), "--roi-level")
            roi_shape = tuple(int(n) for n in levels[roi_level].shape)
        lazy = _lazy_xyzc(path, s, ax, shape, chan_axes, index, series, level)
        nch = lazy.shape[3]
        names = ome_names if ome_names and len(ome_names) == nch else [f"c{i}" for i in range(nch)]
        idx = select_channels(names, channels, path)
        roi_xyz = None if roi_shape is None else _xyz_of(roi_shape, ax)
        sx, sy, sz = level_slices(crop, tuple(lazy.shape[:3]), roi_xyz, path, roi_option)
        data = materialise(lazy[sx, sy, sz][..., idx], path, "image data")
        _damaged(path, catcher, lenient, quiet)

    spacing = []
    for k, (o, j) in enumerate(zip(ome_spacing, ij_spacing)):
        v = o if o is not None else j
        axis = "XYZ"[k]
        full = cur = None
        if axis in ax and level > 0 and len(base_shape) == len(ax):  # levels are downsampled in X/Y (sometimes Z)
            full, cur = base_shape[ax.index(axis)], shape[ax.index(axis)]
        spacing.append(spacing_of_level(v, full, cur))
    region = ",".join(f"{s.start}:{s.stop}" for s in (sx, sy, sz))
    vol = Volume(np.asfortranarray(data), tuple(spacing), [names[i] for i in idx], str(path),  # type: ignore[arg-type]
                 meta={"level": level, "roi": region, "levels": len(levels)})
    log(f"tiff: {path.name} series {series} level {level} of {len(levels)}, axes {file_axes}->{ax}, "
        f"region {region} -> {vol.describe()}", quiet=quiet)
    return vol


def _xyz_of(shape: tuple[int, ...], ax: str) -> tuple[int, int, int]:
    """X, Y, Z lengths of a level of the same series (another level's shape, same axes)."""
    return tuple(shape[ax.index(a)] if a in ax else 1 for a in "XYZ")  # type: ignore[return-value]


def _lazy_xyzc(path, s, ax: str, shape, chan_axes, index, series, level):
    """The level as a lazy dask array X, Y, Z, C over the file's tiles / pages (nothing is read)."""
    import dask.array as da
    import zarr

    try:
        z = zarr.open(s.aszarr(level=level), mode="r")
        arr = da.from_zarr(z)
    except Exception as e:  # unsupported layout, missing codecs
        raise DatasetError(path, "image data", f"a chunked view of series {series} level {level}",
                           f"{type(e).__name__}: {e}") from None
    if tuple(arr.shape) != tuple(shape):
        raise DatasetError(path, "image data", f"shape {shape}", str(tuple(arr.shape)))
    # pick single entries of extra axes, drop length-1 axes
    sel, kept = [], []
    for a in ax:
        if a in index:
            sel.append(index[a])
        elif a in "XYZCS":
            sel.append(slice(None))
            kept.append(a)
        else:
            sel.append(0)
    arr = arr[tuple(sel)]
    # merge channel axes C and S into one C axis
    if len(chan_axes) == 2:
        ci, si = kept.index("C"), kept.index("S")
        arr = da.moveaxis(arr, [ci, si], [-2, -1])
        kept = [a for a in kept if a not in "CS"] + ["C", "S"]
        arr = arr.reshape(arr.shape[:-2] + (arr.shape[-2] * arr.shape[-1],))
        kept = kept[:-2] + ["C"]
    elif chan_axes == ["S"]:
        kept = ["C" if a == "S" else a for a in kept]
    for a in "ZC":
        if a not in kept:
            arr = arr[..., None]
            kept.append(a)
    return arr.transpose([kept.index(a) for a in "XYZC"])


def convert_tiff(src, out, **kw) -> Volume:
    vol = read_tiff(src, **kw)
    write_nifti(vol, out)
    return vol
