from pathlib import Path

import numpy as np

from mvr_datasets.layered import write_layered
from mvr_datasets.scene import read_scene

COMMITTED = Path(__file__).resolve().parents[2] / "tests" / "render" / "data" / "layered"


def test_committed_layered_scenes_are_what_the_generator_writes(tmp_path):
    # tests/unit/render/DefaultTfVisibilityTest.cpp renders these: their TF must be default_tf.py's
    # of today (regenerate with `python -m mvr_datasets.layered tests/render/data/layered`).
    for name in ("slab", "onion"):
        write_layered(tmp_path, name)
        for f in sorted(p.name for p in (tmp_path / name).iterdir()):
            assert (tmp_path / name / f).read_bytes() == (COMMITTED / name / f).read_bytes(), f"{name}/{f}"
        s = read_scene(tmp_path / name / "scene.json")
        assert len(s["transfer_function"]["regions"]) == 3  # one region per layer
    onion_mask = np.load(tmp_path / "onion" / "mask.npy")
    assert 0 < onion_mask.sum() < onion_mask.size
