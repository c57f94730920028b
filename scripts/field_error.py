"""How fine a position field would have to be on the real scenes (src/pipeline/README.md, "Field").

The field stores the exact full-data position (2 exact nearest neighbours, the default's weighted
mean) at grid points (j + 1/2)/s of the volume and interpolates it trilinearly. For 4 000 seeded
random sample positions of each real scene this prints the share whose TF region (the scene's
rectangles, the last containing one) differs from the exact position's, at s = 4, 8, 16, 32.

    datasets-scripts/.venv/bin/python scripts/field_error.py
"""
import json
from pathlib import Path

import nibabel as nib
import numpy as np

ROOT = Path(__file__).resolve().parent.parent / "tests/render/data/realdata"


def trilinear(vol: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """GL_LINEAR + CLAMP_TO_EDGE with texel centres at i + 1/2 (vol is W x H x Z x D)."""
    size = np.array(vol.shape[:3])
    q = pts - 0.5
    i0 = np.floor(q).astype(int)
    f = q - i0
    out = np.zeros((len(pts), vol.shape[3]))
    for corner in range(8):
        bits = np.array([(corner >> a) & 1 for a in range(3)])
        idx = np.clip(i0 + bits, 0, size - 1)
        w = np.prod(np.where(bits, f, 1 - f), axis=1)
        out += w[:, None] * vol[idx[:, 0], idx[:, 1], idx[:, 2]]
    return out


def positions(x: np.ndarray, points: np.ndarray, emb: np.ndarray, k: int = 2) -> np.ndarray:
    d = (x ** 2).sum(1)[:, None] - 2 * x @ points.T + (points ** 2).sum(1)[None, :]
    idx = np.argsort(d, 1, kind="stable")[:, :k]
    dist = np.sqrt(np.maximum(np.take_along_axis(d, idx, 1), 0))
    w = 1 / (dist + 1e-3 * dist.max(1, keepdims=True))
    return (w[..., None] * emb[idx]).sum(1) / w.sum(1, keepdims=True)


def regions(pos: np.ndarray, rects: list) -> np.ndarray:
    r = np.full(len(pos), -1)
    for i, g in enumerate(rects):
        r[np.all((pos >= np.array(g["min"])) & (pos <= np.array(g["max"])), 1)] = i
    return r


def main() -> None:
    for name in ("fmri1", "small_64D", "small_101D"):
        vol = np.asarray(nib.load(ROOT / name / "volume.nii").dataobj, dtype=np.float64)
        if vol.ndim == 5:
            vol = vol[:, :, :, 0, :]
        size = np.array(vol.shape[:3])
        points = vol.transpose(2, 1, 0, 3).reshape(-1, vol.shape[3])  # voxel x + W (y + H z)
        emb = np.load(ROOT / name / "embedding.npy").astype(np.float64)
        emb = (emb - emb.min(0)) / (emb.max(0) - emb.min(0))
        rects = json.loads((ROOT / name / "scene.json").read_text())["transfer_function"]["regions"]
        rng = np.random.default_rng(1)
        samples = 0.5 + rng.random((4000, 3)) * (size - 1)
        exact = regions(positions(trilinear(vol, samples), points, emb), rects)
        out = []
        for s in (4, 8, 16, 32):
            g = samples * s - 0.5
            j0 = np.floor(g).astype(int)
            f = g - j0
            acc = np.zeros((len(samples), 2))
            for corner in range(8):
                bits = np.array([(corner >> a) & 1 for a in range(3)])
                j = np.clip(j0 + bits, 0, size * s - 1)
                w = np.prod(np.where(bits, f, 1 - f), axis=1)
                acc += w[:, None] * positions(trilinear(vol, (j + 0.5) / s), points, emb)
            out.append(f"s {s}: {100 * np.mean(regions(acc, rects) != exact):.2f} %")
        print(f"{name}: region error of the field, {', '.join(out)}")


if __name__ == "__main__":
    main()
