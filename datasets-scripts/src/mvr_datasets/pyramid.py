"""Cut-outs of resolution pyramids (OME-Zarr, OME-TIFF), read lazily through dask.array.

A level is opened as a dask array over the file's own chunks (zarr chunks, TIFF tiles or pages);
selecting the region of interest, the channels and single entries of extra axes only narrows that
lazy graph, and ``materialise`` computes it once: only the chunks that intersect the cut-out are
read and decoded, and the only full-size array is the cut-out itself (as float32).
"""
from __future__ import annotations

import math

import numpy as np

from .errors import DatasetError
from .volume import parse_crop, to_float32


def level_slices(spec: str | None, level_shape: tuple[int, int, int], roi_shape: tuple[int, int, int] | None,
                 file, option: str = "--roi") -> tuple[slice, slice, slice]:
    """Parses 'x0:x1,y0:y1,z0:z1' (half-open, in the voxels of the level of shape ``roi_shape``; that
    level is the read level when ``roi_shape`` is None) and maps it onto the read level of shape
    ``level_shape`` (X, Y, Z): lower bounds round down, upper bounds up, so the region is covered."""
    src = tuple(level_shape) if roi_shape is None else tuple(roi_shape)
    sl = [slice(*s.indices(n)[:2]) for s, n in zip(parse_crop(spec, src, file, option), src)]
    if roi_shape is None:
        return tuple(sl)  # type: ignore[return-value]
    out = []
    for s, n_src, n_dst in zip(sl, src, level_shape):
        lo = (s.start * n_dst) // n_src
        hi = -((-s.stop * n_dst) // n_src)
        out.append(slice(max(0, min(lo, n_dst - 1)), max(1, min(hi, n_dst))))
    return tuple(out)  # type: ignore[return-value]


def check_level(file, level: int, n_levels: int, option: str = "level") -> None:
    if not (0 <= level < n_levels):
        raise DatasetError(file, option, f"a pyramid level in [0, {n_levels}) (the file has {n_levels} "
                           f"level{'s' if n_levels != 1 else ''})", str(level))


def materialise(arr, file, what: str) -> np.ndarray:
    """Computes a (lazy) cut-out and converts it to native float32; read/decode errors name the file."""
    import dask

    try:
        with dask.config.set(scheduler="threads"):
            out = np.asarray(arr.compute() if hasattr(arr, "compute") else arr)
    except DatasetError:
        raise
    except Exception as e:  # decoding errors, truncated or missing chunks, missing codecs
        raise DatasetError(file, what, "readable, decodable chunks", f"{type(e).__name__}: {e}") from None
    return to_float32(out, file, what)


def spacing_of_level(base: float | None, full: int | None, cur: int | None) -> float:
    """Voxel size of a level whose axis has ``cur`` voxels where level 0 has ``full`` (spacing ``base``)."""
    v = float(base) if base is not None and math.isfinite(float(base)) and float(base) > 0 else 1.0
    if full and cur:
        v *= full / cur
    return v
