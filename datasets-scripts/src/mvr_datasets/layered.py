"""Two small synthetic scenes whose clusters are layered or nested, with default_tf.py's
transfer function — the case the default TF must keep visible (an outer cluster hiding the rest):

  slab   30x30x9 voxels: three horizontal layers along z (z < 3, 3 <= z < 6, z >= 6), like a
         weather field whose lowest levels form their own cluster
  onion  20x20x20 voxels: a core, a middle shell and an outer shell (radius 0.35 / 0.65 / 0.9
         of the half-width), the corners masked as background

Each voxel's 3 values are its layer's one-hot vector plus N(0, 0.05) noise; the embedding places
each layer's voxels as an island (N(0, 0.5) around a fixed centre, background at the lower-left
corner), as t-SNE would, so no embedding has to be fitted. Seeded: the same files every run.
``python -m mvr_datasets.layered OUT_DIR`` writes OUT_DIR/{slab,onion}/ (volume.nii,
embedding.npy, [mask.npy], scene.json); tests/render/data/layered holds them, and the pytest
test_layered.py checks that they are what this module writes now.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .atomic import AtomicGroup
from .default_tf import TfOptions, default_tf
from .scene import build_scene, dumps
from .volume import Volume, embedding_array, mask_array, save_npy, write_nifti

CENTRES = np.array([(0.0, 0.0), (12.0, 0.0), (6.0, 10.0)])


def _labels(name: str) -> tuple[np.ndarray, tuple[int, int, int]]:
    """(N,) layer per voxel in voxel order (x fastest), −1 = background; and (W, H, Z)."""
    if name == "slab":
        w, h, z = 30, 30, 9
        zz = np.indices((z, h, w))[0].reshape(-1)
        return np.where(zz < 3, 0, np.where(zz < 6, 1, 2)), (w, h, z)
    n = 20
    zyx = np.indices((n, n, n)).reshape(3, -1).T[:, ::-1]  # (x, y, z) per voxel, x fastest
    r = np.linalg.norm((zyx + 0.5 - n / 2) / (n / 2), axis=1)
    return np.where(r < 0.35, 0, np.where(r < 0.65, 1, np.where(r < 0.9, 2, -1))), (n, n, n)


def write_layered(out_dir: str | Path, name: str, seed: int = 0) -> Path:
    lab, size = _labels(name)
    rng = np.random.default_rng(seed)
    n = lab.size
    feat = np.where(lab[:, None] == np.arange(3)[None, :], 1.0, 0.0) + rng.normal(0, 0.05, size=(n, 3))
    feat[lab < 0] = 0.0
    emb = CENTRES[np.maximum(lab, 0)] + rng.normal(0, 0.5, size=(n, 2))
    bg = lab < 0
    if bg.any():
        emb[bg] = emb[~bg].min(axis=0)
    vol = Volume.from_features(feat.astype(np.float32), size, channel_names=["layer0", "layer1", "layer2"])
    tf = default_tf(emb, bg, TfOptions(seed=seed), size=size)
    d = Path(out_dir) / name
    vol_p, emb_p, mask_p, scene_p = d / "volume.nii", d / "embedding.npy", d / "mask.npy", d / "scene.json"
    with AtomicGroup() as g:
        write_nifti(vol, g.path(vol_p))
        save_npy(g.path(emb_p), embedding_array(emb.astype(np.float32), n))
        if bg.any():
            save_npy(g.path(mask_p), mask_array(bg))
        scene = build_scene(scene_p, volume=vol_p, embedding=emb_p, mask=mask_p if bg.any() else None,
                            name=f"layered {name}", tf=tf, mode="embedded")
        with open(g.path(scene_p), "w", encoding="utf-8") as f:
            f.write(dumps(scene))
        g.commit()
    return scene_p


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m mvr_datasets.layered OUT_DIR", file=sys.stderr)
        return 2
    for name in ("slab", "onion"):
        print(write_layered(argv[0], name))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
