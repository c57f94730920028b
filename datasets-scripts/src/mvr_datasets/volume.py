"""The in-memory multivariate volume and the files mvr reads (src/core/io/VolumeIO.h,
EmbeddingIO.h; README.md "File formats").

Voxel order everywhere is x fastest: v = x + y·W + z·W·H. A numpy array indexed ``[x, y, z, d]``
reshaped with ``order="F"`` to (N, D) gives exactly that order.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .atomic import atomic_path
from .errors import DatasetError

# NIfTI-1 header extension carrying the channel names (a JSON "comment" extension, code 6);
# other NIfTI readers (nifticlib in mvr, FSL, ...) skip extensions they do not interpret.
_EXT_KEY = "mvr_datasets"


@dataclass
class Volume:
    """data: float32 array (X, Y, Z, D)."""

    data: np.ndarray
    spacing: tuple[float, float, float] = (1.0, 1.0, 1.0)
    channel_names: list[str] | None = None
    source: str = "<memory>"
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.data.ndim != 4:
            raise ValueError(f"Volume data must be 4-D (X,Y,Z,D), got shape {self.data.shape}")
        if self.channel_names is not None and len(self.channel_names) != self.data.shape[3]:
            raise ValueError("channel_names must have one name per value dimension")

    @property
    def size(self) -> tuple[int, int, int]:
        return tuple(int(s) for s in self.data.shape[:3])  # type: ignore[return-value]

    @property
    def dims(self) -> int:
        return int(self.data.shape[3])

    @property
    def n_voxels(self) -> int:
        w, h, z = self.size
        return w * h * z

    def features(self) -> np.ndarray:
        """(N, D) float32, row v = voxel x + y·W + z·W·H."""
        return np.ascontiguousarray(self.data.reshape(self.n_voxels, self.dims, order="F"), dtype=np.float32)

    @staticmethod
    def from_features(feat: np.ndarray, size: tuple[int, int, int], **kw) -> "Volume":
        w, h, z = size
        data = np.asarray(feat, dtype=np.float32).reshape(w, h, z, feat.shape[1], order="F")
        return Volume(np.asfortranarray(data), **kw)

    def names(self) -> list[str]:
        return list(self.channel_names) if self.channel_names else [str(i) for i in range(self.dims)]

    def describe(self) -> str:
        w, h, z = self.size
        return f"{w}x{h}x{z} voxels x {self.dims} values"


def check_finite(arr: np.ndarray, file, field_name: str) -> None:
    """Raises DatasetError naming the first non-finite element."""
    if arr.dtype.kind == "f":
        bad = ~np.isfinite(arr)
        if bad.any():
            first = np.unravel_index(int(np.argmax(bad)), arr.shape)
            raise DatasetError(file, field_name, "finite values (no NaN/Inf)",
                               f"{int(bad.sum())} non-finite values, the first at index {tuple(int(i) for i in first)}")


def to_float32(arr: np.ndarray, file, field_name: str) -> np.ndarray:
    """Checks dtype (real numbers), finiteness and float32 range; returns native-endian float32."""
    arr = np.asarray(arr)
    if arr.dtype.kind not in "biuf":
        raise DatasetError(file, field_name, "real numbers (bool, integer or floating point)", f"dtype {arr.dtype}")
    if arr.dtype.kind == "f":
        check_finite(arr, file, field_name)
        if arr.dtype.itemsize > 4 and arr.size:
            m = float(np.max(np.abs(arr)))
            if m > float(np.finfo(np.float32).max):
                raise DatasetError(file, field_name, "values within the float32 range", f"|value| up to {m:g}")
    return np.asarray(arr, dtype=np.float32)  # native byte order


def parse_crop(spec: str | None, shape: tuple[int, ...], file=None,
               option: str = "--crop") -> tuple[slice, slice, slice]:
    """'x0:x1,y0:y1,z0:z1' (half-open, empty parts = full range) → slices, validated against shape."""
    if not spec:
        return (slice(None),) * 3  # type: ignore[return-value]
    parts = spec.split(",")
    if len(parts) != 3:
        raise DatasetError(file, option, "three ranges 'x0:x1,y0:y1,z0:z1'", repr(spec))
    out = []
    for axis, part, n in zip("xyz", parts, shape[:3]):
        part = part.strip()
        if part in ("", ":"):
            out.append(slice(0, n))
            continue
        lo_hi = part.split(":")
        if len(lo_hi) != 2:
            raise DatasetError(file, f"{option} ({axis})", "a range 'start:stop'", repr(part))
        try:
            lo = int(lo_hi[0]) if lo_hi[0].strip() else 0
            hi = int(lo_hi[1]) if lo_hi[1].strip() else n
        except ValueError:
            raise DatasetError(file, f"{option} ({axis})", "integer bounds", repr(part)) from None
        if not (0 <= lo < hi <= n):
            raise DatasetError(file, f"{option} ({axis})", f"0 <= start < stop <= {n}", f"{lo}:{hi}")
        out.append(slice(lo, hi))
    return tuple(out)  # type: ignore[return-value]


def select_channels(names: list[str], spec, file=None) -> list[int]:
    """spec: None (all), a comma-separated string or a list of names / indices → indices."""
    if spec is None or spec == "" or spec == []:
        return list(range(len(names)))
    items = spec.split(",") if isinstance(spec, str) else list(spec)
    out: list[int] = []
    for it in items:
        if isinstance(it, (int, np.integer)):
            idx = int(it)
        else:
            s = str(it).strip()
            if s in names:
                idx = names.index(s)
            elif s.lstrip("-").isdigit():
                idx = int(s)
            else:
                raise DatasetError(file, "channels", f"a channel name or index (names: {', '.join(names)})", repr(s))
        if not (0 <= idx < len(names)):
            raise DatasetError(file, "channels", f"an index in [0, {len(names)})", str(idx))
        if idx in out:
            raise DatasetError(file, "channels", "each channel at most once", f"{names[idx]!r} twice")
        out.append(idx)
    return out


def write_nifti(vol: Volume, path: str | os.PathLike) -> Path:
    """NIfTI-1 float32 little-endian, 4-D X,Y,Z,D (3-D when D = 1), written atomically."""
    import nibabel as nib

    path = Path(path)
    name = path.name.lower()
    if not (name.endswith(".nii") or name.endswith(".nii.gz")):
        raise DatasetError(path, "output", "a .nii or .nii.gz file name", path.name)
    data = np.asarray(vol.data, dtype="<f4")
    if vol.dims == 1:
        data = data[..., 0]
    affine = np.diag([float(s) for s in vol.spacing] + [1.0])
    hdr = nib.Nifti1Header()
    hdr.set_data_dtype(np.float32)
    img = nib.Nifti1Image(data, affine, header=hdr)
    img.header.set_xyzt_units("mm")
    meta = {_EXT_KEY: 1, "channels": vol.names()}
    img.header.extensions.append(nib.nifti1.Nifti1Extension("comment", json.dumps(meta).encode()))
    with atomic_path(path) as tmp:
        nib.save(img, tmp)
    return path


def channel_names_from_nifti(img) -> list[str] | None:
    for ext in getattr(img.header, "extensions", []):
        try:
            if ext.get_code() != 6:
                continue
            content = ext.get_content()
            if isinstance(content, bytes):
                content = content.decode("utf-8", "replace")
            meta = json.loads(str(content).rstrip("\x00 "))
        except Exception:  # not ours
            continue
        if isinstance(meta, dict) and meta.get(_EXT_KEY) == 1 and isinstance(meta.get("channels"), list):
            return [str(c) for c in meta["channels"]]
    return None


def require_npy(path: str | os.PathLike, option: str) -> None:
    """mvr reads an embedding or mask format from its extension: outputs are written as .npy and
    must be named so (checked before any work is done)."""
    if Path(path).suffix.lower() != ".npy":
        raise DatasetError(path, option, "a file name ending in .npy (mvr reads the format from it)",
                           Path(path).suffix or "no extension")


def save_npy(path: str | os.PathLike, arr: np.ndarray) -> None:
    """np.save through an open file: given a name, np.save appends '.npy' where it is missing, so
    a temporary name of an atomic write would not be the file that is renamed."""
    require_npy(path, "file name")
    with open(path, "wb") as f:
        np.save(f, arr, allow_pickle=False)


def write_npy(arr: np.ndarray, path: str | os.PathLike) -> Path:
    with atomic_path(path) as tmp:
        save_npy(tmp, arr)
    return Path(path)


def embedding_array(emb: np.ndarray, n: int | None = None) -> np.ndarray:
    """(N, 2) little-endian float32, C order — what mvr's EmbeddingIO reads."""
    e = np.ascontiguousarray(emb, dtype="<f4")
    if e.ndim != 2 or e.shape[1] != 2:
        raise ValueError(f"embedding must be (N, 2), got {e.shape}")
    if n is not None and e.shape[0] != n:
        raise ValueError(f"embedding has {e.shape[0]} points, expected {n}")
    if not np.isfinite(e).all():
        raise ValueError("embedding has non-finite coordinates")
    return e


def mask_array(mask: np.ndarray) -> np.ndarray:
    """(N,) uint8, 1 = background/excluded."""
    return np.ascontiguousarray(np.asarray(mask).reshape(-1) != 0, dtype=np.uint8)


def read_mask(path: str | os.PathLike, size: tuple[int, int, int]) -> np.ndarray:
    """A .npy mask (N,) or (Z, Y, X) of bool/integer/float → bool (N,), nonzero = masked."""
    path = Path(path)
    w, h, z = size
    n = w * h * z
    try:
        with open(path, "rb") as f:
            magic = f.read(6)
    except FileNotFoundError:
        raise DatasetError(path, "file", "an existing .npy mask file", "no such file") from None
    if magic != b"\x93NUMPY":
        raise DatasetError(path, "header", "a .npy file (magic \\x93NUMPY)", repr(magic))
    try:
        m = np.load(path, allow_pickle=False)
    except (ValueError, OSError, EOFError) as e:
        raise DatasetError(path, "header", "a .npy array", str(e)) from None
    if m.dtype.kind not in "biuf":
        raise DatasetError(path, "dtype", "bool, integer or float", str(m.dtype))
    # The scene names this file and mvr reads it as stored: C order only (as MaskIO.cpp).
    if m.ndim > 1 and m.flags.f_contiguous and not m.flags.c_contiguous:
        raise DatasetError(path, "fortran_order", "False (C order, x fastest; save np.ascontiguousarray(mask))", "True")
    if m.shape == (n,):
        flat = m
    elif m.shape == (z, h, w):
        flat = m.reshape(-1)  # C order of (Z, Y, X) is x fastest
    else:
        raise DatasetError(path, "shape", f"({n},) or (Z,Y,X) = ({z}, {h}, {w})", str(m.shape))
    if m.dtype.kind == "f" and not np.isfinite(flat).all():
        raise DatasetError(path, "values", "finite values", "NaN/Inf")
    return np.asarray(flat != 0)
