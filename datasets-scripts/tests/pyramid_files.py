"""Writers of small synthetic pyramids for the tests: OME-Zarr (NGFF 0.4 on Zarr v2, 0.5 on Zarr v3)
and tiled OME-TIFF, level k = level 0 subsampled by 2**k in x and y (z is kept), plus helpers that
overwrite chunks or tiles outside a region with garbage (to prove a reader never touches them)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import tifffile
import zarr

CHANNELS = ["DAPI", "CD3", "CD8"]


def level_of(full: np.ndarray, k: int) -> np.ndarray:
    """The level-k array (C, Z, Y, X) of a pyramid made from ``full`` (C, Z, Y, X)."""
    return full[..., :: 2 ** k, :: 2 ** k]


def write_ome_zarr(path: Path, full: np.ndarray, *, version: str = "0.4", levels: int = 3,
                   chunks=(1, 4, 8, 8), axes: str = "czyx", names=CHANNELS, attrs: dict | None = None) -> Path:
    fmt = 2 if version == "0.4" else 3
    g = zarr.open_group(str(path), mode="w", zarr_format=fmt)
    datasets = []
    for k in range(levels):
        a = level_of(full, k)
        g.create_array(str(k), data=a, chunks=chunks[-a.ndim:])
        sc = {"c": 1.0, "t": 1.0, "z": 1.5, "y": 0.25 * 2 ** k, "x": 0.25 * 2 ** k}
        datasets.append({"path": str(k), "coordinateTransformations": [
            {"type": "scale", "scale": [sc[a] for a in axes]}]})
    types = {"c": "channel", "t": "time"}
    ms = {"version": version, "name": "synthetic", "datasets": datasets,
          "axes": [{"name": a, "type": types.get(a, "space")} for a in axes]}
    meta = {"multiscales": [ms], "omero": {"channels": [{"label": n} for n in names]}}
    if attrs is not None:
        meta = attrs
    g.attrs.update({"ome": {"version": version, **meta}} if fmt == 3 and attrs is None else meta)
    return path


def _chunk_files(array_dir: Path, fmt: int):
    """(chunk grid index, file) of every chunk file of a Zarr array folder."""
    for f in array_dir.rglob("*"):
        if not f.is_file() or f.name in (".zarray", ".zattrs", "zarr.json"):
            continue
        rel = f.relative_to(array_dir).as_posix()
        parts = rel.split("/")[1:] if fmt == 3 else rel.replace("/", ".").split(".")
        yield tuple(int(p) for p in parts), f


def corrupt_zarr_outside(path: Path, level: int, keep: tuple[slice, ...], chunks, fmt: int) -> int:
    """Overwrites every chunk file of ``level`` that does not meet ``keep`` (slices in C, Z, Y, X)
    with garbage; returns how many were overwritten."""
    n = 0
    for idx, f in _chunk_files(path / str(level), fmt):
        meets = all(i * c < s.stop and (i + 1) * c > s.start for i, c, s in zip(idx, chunks, keep))
        if not meets:
            f.write_bytes(b"\xde\xad\xbe\xef" * 16)
            n += 1
    return n


def write_ome_tiff(path: Path, full: np.ndarray, *, levels: int = 3, tile=(16, 16)) -> Path:
    meta = {"axes": "CZYX", "Channel": {"Name": CHANNELS[: full.shape[0]]},
            "PhysicalSizeX": 0.25, "PhysicalSizeY": 0.25, "PhysicalSizeZ": 1.5}
    with tifffile.TiffWriter(path, ome=True) as tw:
        tw.write(full, subifds=levels - 1, metadata=meta, tile=tile, compression="zlib")
        for k in range(1, levels):
            tw.write(level_of(full, k), subfiletype=1, tile=tile, compression="zlib")
    return path


def corrupt_tiff_outside(path: Path, level: int, keep: tuple[slice, ...], tile=(16, 16)) -> int:
    """Overwrites the compressed bytes of every tile of ``level`` that does not meet ``keep``
    (slices in C, Z, Y, X); returns how many tiles were overwritten."""
    spans = []
    with tifffile.TiffFile(path) as tf:
        lv = tf.series[0].levels[level]
        nc, nz, h, w = lv.shape
        pages = list(lv.pages)
        per_row = math.ceil(w / tile[1])
        for p_i, page in enumerate(pages):
            c, z = divmod(p_i, nz)
            for t_i, (off, cnt) in enumerate(zip(page.dataoffsets, page.databytecounts)):
                ty, tx = divmod(t_i, per_row)
                box = (slice(c, c + 1), slice(z, z + 1), slice(ty * tile[0], (ty + 1) * tile[0]),
                       slice(tx * tile[1], (tx + 1) * tile[1]))
                meets = all(b.start < k.stop and b.stop > k.start for b, k in zip(box, keep))
                if not meets:
                    spans.append((off, cnt))
    with open(path, "r+b") as f:
        for off, cnt in spans:
            f.seek(off)
            f.write(bytes([0xA5]) * cnt)
    return len(spans)
