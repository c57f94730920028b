"""How much an exact per-cell pruning of the shared searches would keep (src/pipeline/README.md).

For a cell with corner voxels a_c and trilinear weights w(u, v, t), the points rank by
g_p(w) = sum_c w_c |a_c - p|^2 exactly like by their distance to the sample sum_c w_c a_c, and
g_p is multilinear in (u, v, t). So over a sub-box of the cell only points whose smallest value at
the sub-box's 8 vertices is at most the k-th smallest largest value can be among the k nearest of
any of its samples. Prints the mean share of points kept for k = 2 at 1, 2, 4, 8 sub-boxes per
axis over 60 seeded random cells of each real scene.

    datasets-scripts/.venv/bin/python scripts/cell_pruning.py
"""
from pathlib import Path

import nibabel as nib
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CORNERS = [(dx, dy, dz) for dz in (0, 1) for dy in (0, 1) for dx in (0, 1)]


def kept(points: np.ndarray, corners: list[int], s: int, k: int) -> list[int]:
    a = points[corners]
    dist = ((points[None, :, :] - a[:, None, :]) ** 2).sum(-1)  # 8 x n
    t = np.linspace(0.0, 1.0, s + 1)
    g = np.zeros((s + 1, s + 1, s + 1, points.shape[0]))
    for i, u in enumerate(t):
        for j, v in enumerate(t):
            for m, w in enumerate(t):
                wc = np.array([(u if dx else 1 - u) * (v if dy else 1 - v) * (w if dz else 1 - w) for dx, dy, dz in CORNERS])
                g[i, j, m] = wc @ dist
    out = []
    for i in range(s):
        for j in range(s):
            for m in range(s):
                box = g[i:i + 2, j:j + 2, m:m + 2].reshape(8, -1)
                bound = np.partition(box.max(0), k - 1)[k - 1]
                out.append(int((box.min(0) <= bound).sum()))
    return out


def main() -> None:
    for name in ("fmri1", "small_64D", "small_101D"):
        vol = np.asarray(nib.load(ROOT / "tests/render/data/realdata" / name / "volume.nii").dataobj, dtype=np.float32)
        if vol.ndim == 5:
            vol = vol[:, :, :, 0, :]
        w, h, z, d = vol.shape
        points = vol.transpose(2, 1, 0, 3).reshape(-1, d)  # voxel x + W (y + H z)
        n = points.shape[0]
        cells = [(x, y, c) for x in range(w - 1) for y in range(h - 1) for c in range(z - 1)]
        shares = {}
        for s in (1, 2, 4, 8):
            rng = np.random.default_rng(0)
            chosen = [cells[i] for i in rng.choice(len(cells), min(60, len(cells)), replace=False)]
            counts = []
            for x, y, c in chosen:
                corners = [((c + dz) * h + y + dy) * w + x + dx for dx, dy, dz in CORNERS]
                counts += kept(points, corners, s, 2)
            shares[s] = f"{100 * np.mean(counts) / n:.1f} %"
        print(f"{name}: n {n}, D {d}, points kept at 1/2/4/8 sub-boxes per axis:", ", ".join(shares.values()))


if __name__ == "__main__":
    main()
