"""Channel selection, per-channel normalisation and a background mask.

Order: select channels → background mask (computed on the selected raw values) → normalise (the
statistics of z-score use only the non-background voxels). Normalisations:
  none     values unchanged
  zscore   (v − mean) / std per channel (a constant channel becomes 0)
  arcsinh  asinh(v / cofactor) per channel — the usual transform for imaging counts (cytometry,
           imaging mass cytometry: cofactor 5; flow cytometry: 150)
  log1p    log(1 + v) for counts (negative values are an error)
Background mask: voxels whose selected values are all zero (``mask_zero``), and/or voxels whose
statistic (max, mean or sum over the selected channels, or one channel) is below ``threshold``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import DatasetError
from .volume import Volume, select_channels

NORMALISATIONS = ("none", "zscore", "arcsinh", "log1p")
STATISTICS = ("max", "mean", "sum")


@dataclass
class PrepareReport:
    channels: list[str]
    normalisation: str
    masked: int
    voxels: int
    constant_channels: list[str]

    def text(self) -> str:
        s = (f"{len(self.channels)} channels, normalisation {self.normalisation}, "
             f"{self.masked}/{self.voxels} voxels masked as background")
        if self.constant_channels:
            s += f"; constant channels (set to 0): {', '.join(self.constant_channels)}"
        return s


def background_mask(feat: np.ndarray, names: list[str], *, mask_zero: bool = False, threshold: float | None = None,
                    statistic: str = "max", source=None) -> np.ndarray:
    """(N, D) raw values → (N,) bool, True = background."""
    m = np.zeros(feat.shape[0], dtype=bool)
    if mask_zero:
        m |= ~np.any(feat != 0, axis=1)
    if threshold is not None:
        if statistic == "max":
            s = feat.max(axis=1)
        elif statistic == "mean":
            s = feat.mean(axis=1, dtype=np.float64)
        elif statistic == "sum":
            s = feat.sum(axis=1, dtype=np.float64)
        else:
            ch = statistic[len("channel:"):] if statistic.startswith("channel:") else None
            if ch is None:
                raise DatasetError(source, "--threshold-on", "max, mean, sum or channel:NAME", repr(statistic))
            s = feat[:, select_channels(names, [ch], source)[0]]
        m |= s < threshold
    return m


def normalise(feat: np.ndarray, method: str, *, cofactor: float = 5.0, background: np.ndarray | None = None,
              names: list[str] | None = None, source=None) -> tuple[np.ndarray, list[int]]:
    """Returns float32 (N, D) and the indices of constant channels (z-score only)."""
    x = np.asarray(feat, dtype=np.float64)
    constant: list[int] = []
    if method == "none":
        out = x
    elif method == "zscore":
        fg = x if background is None or not (~background).any() else x[~background]
        mu = fg.mean(axis=0)
        sd = fg.std(axis=0)
        constant = [int(i) for i in np.flatnonzero(sd <= 1e-12 * np.maximum(1.0, np.abs(mu)))]
        sd_safe = np.where(sd > 0, sd, 1.0)
        out = (x - mu) / sd_safe
        out[:, constant] = 0.0
    elif method == "arcsinh":
        if not (cofactor > 0 and np.isfinite(cofactor)):
            raise DatasetError(source, "--cofactor", "a positive number", str(cofactor))
        out = np.arcsinh(x / cofactor)
    elif method == "log1p":
        neg = x < 0
        if neg.any():
            r, c = np.argwhere(neg)[0]
            ch = names[c] if names else str(c)
            raise DatasetError(source, f"channel {ch}", "non-negative counts for log1p",
                               f"{int(neg.sum())} negative values (the first at voxel {r}: {x[r, c]:g})")
        out = np.log1p(x)
    else:
        raise DatasetError(source, "--normalise", " | ".join(NORMALISATIONS), repr(method))
    if background is not None and background.any():
        out[background] = 0.0  # keep background voxels neutral (they are masked in mvr anyway)
    return out.astype(np.float32), constant


def prepare(vol: Volume, *, channels=None, normalisation: str = "none", cofactor: float = 5.0,
            mask_zero: bool = False, threshold: float | None = None, statistic: str = "max",
            mask_in: np.ndarray | None = None) -> tuple[Volume, np.ndarray, PrepareReport]:
    src = vol.source
    if vol.data.dtype != np.float32 or not vol.data.dtype.isnative:
        raise DatasetError(src, "dtype", "native float32 voxel data", str(vol.data.dtype))
    names = vol.names()
    idx = select_channels(names, channels, src)
    feat = vol.features()[:, idx]
    sel_names = [names[i] for i in idx]
    bg = background_mask(feat, sel_names, mask_zero=mask_zero, threshold=threshold, statistic=statistic, source=src)
    if mask_in is not None:
        if mask_in.shape != (vol.n_voxels,):
            raise DatasetError(src, "mask", f"({vol.n_voxels},) voxels", str(mask_in.shape))
        bg |= mask_in.astype(bool)
    if bg.all():
        raise DatasetError(src, "mask", "at least one non-background voxel", f"all {bg.size} voxels masked")
    out, const = normalise(feat, normalisation, cofactor=cofactor, background=bg, names=sel_names, source=src)
    res = Volume.from_features(out, vol.size, spacing=vol.spacing, channel_names=sel_names, source=src)
    rep = PrepareReport(sel_names, normalisation if normalisation != "arcsinh" else f"arcsinh (cofactor {cofactor:g})",
                        int(bg.sum()), vol.n_voxels, [sel_names[i] for i in const])
    return res, bg, rep


def check_input_dtype(arr: np.ndarray, source, field: str = "data") -> list[str]:
    """Notes about dtype / byte order (for the report); raises for unusable dtypes."""
    notes = []
    dt = np.asarray(arr).dtype
    if dt.kind not in "biuf":
        raise DatasetError(source, field, "real numbers", f"dtype {dt}")
    if not dt.isnative:
        notes.append(f"{dt.str} is not native byte order: converted")
    if dt != np.float32:
        notes.append(f"{dt} converted to float32")
    return notes
