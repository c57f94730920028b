import json

import nibabel as nib
import numpy as np

from mvr_datasets.realdata import DATASETS, build_all, locate
from mvr_datasets.scene import read_scene


def test_all_real_files_shipped_with_the_expected_shapes():
    for ds in DATASETS:
        p = locate(ds)
        img = nib.load(p)
        assert img.shape == ds.size + (ds.dims,), ds.name


def test_build_is_deterministic_and_valid(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    ia = build_all(a, names=["small_101D"], quiet=True)
    build_all(b, names=["small_101D"], quiet=True)
    for f in ("volume.nii", "embedding.npy", "scene.json"):
        assert (a / "small_101D" / f).read_bytes() == (b / "small_101D" / f).read_bytes(), f
    scene_p = a / "small_101D" / "scene.json"
    s = read_scene(scene_p)
    assert s["volume"] == {"file": "volume.nii"} and s["embedding"] == {"file": "embedding.npy"}
    emb = np.load(a / "small_101D" / s["embedding"]["file"])
    assert emb.dtype == np.dtype("<f4") and emb.shape == (600, 2) and emb.flags.c_contiguous
    vol = nib.load(a / "small_101D" / "volume.nii")
    assert vol.shape == (6, 10, 10, 102) and vol.get_data_dtype() == np.dtype("<f4")
    n = len(s["transfer_function"]["regions"])
    assert 2 <= n <= 8 and len(s["transfer_function"]["transitions"]) == n + 1
    rep = json.loads((a / "realdata-report.json").read_text())
    assert rep["datasets"][0]["voxels"] == 600 and ia[0]["values"] == 102
