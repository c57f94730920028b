import copy
import json

import pytest

from mvr_datasets.default_tf import DefaultTf, Region
from mvr_datasets.scene import SceneError, build_scene, dumps, read_scene, validate_scene, write_scene

EXAMPLE = {  # the example of docs/scene-format.md (its "..." placeholder dropped)
    "mvr_scene": 1, "name": "phantom",
    "volume": {"file": "volume.nrrd", "mask": "mask.npy"},
    "embedding": {"file": "embedding.npy"},
    "transfer_function": {
        "regions": [
            {"name": "shell", "shape": "rectangle", "min": [0.1, 0.2], "max": [0.3, 0.4],
             "color": [1.0, 0.5, 0.0, 0.8],
             "gradient": {"enabled": False, "type": "band", "x_offset": 0.0, "y_offset": 0.0,
                          "width": 1.0, "height": 1.0, "rotation_deg": 0.0}},
            {"name": "lasso", "shape": "polygon", "points": [[0.5, 0.5], [0.9, 0.5], [0.7, 0.9]],
             "color": [0.2, 0.4, 1.0, 0.5]},
        ],
        "global_alpha": {"enabled": False, "value": 0.392},
        "transitions": [[[0, 0, 0, 0], [1, 1, 1, 1], [0, 0, 0, 0]],
                        [[0, 0, 0, 0], [1, 0.5, 0, 0.05], [0, 0, 0, 0]],
                        [[0, 0, 0, 0], [0, 0, 0, 0], [0.2, 0.4, 1, 0.05]]],
    },
    "camera": {"eye": [32, 32, 160], "target": [32, 32, 32], "up": [0, 1, 0], "fov_y_deg": 45.0,
               "near": 0.1, "far": 20000.0},
    "settings": {"mode": "embedded", "step_size": 0.5, "full_data": {"preset": "reference", "k": 8}},
}


def test_documented_example_is_valid():
    validate_scene(EXAMPLE)


@pytest.mark.parametrize("mutate,path", [
    (lambda s: s.update(extra=1), "extra"),
    (lambda s: s.update(mvr_scene=2), "mvr_scene"),
    (lambda s: s["volume"].update(path="x"), "volume.path"),
    (lambda s: s.pop("embedding"), "embedding"),
    (lambda s: s["transfer_function"]["regions"][0].update(max=[0.05, 0.4]), "transfer_function.regions[0].max"),
    (lambda s: s["transfer_function"]["regions"][0].update(color=[1, 1, 1]), "transfer_function.regions[0].color"),
    (lambda s: s["transfer_function"]["regions"][1].update(points=[[0, 0], [1, 1]]),
     "transfer_function.regions[1].points"),
    (lambda s: s["transfer_function"]["regions"][0]["gradient"].update(width=9), None),
    (lambda s: s["transfer_function"]["transitions"].pop(), "transfer_function.transitions"),
    (lambda s: s["transfer_function"]["transitions"][1][1].__setitem__(3, 1.5), "transfer_function.transitions[1][1]"),
    (lambda s: s["settings"].update(step_size=10), "settings.step_size"),
    (lambda s: s["settings"].update(mode="fancy"), "settings.mode"),
    (lambda s: s["settings"]["full_data"].update(field_factor=1), "settings.full_data.field_factor"),
    (lambda s: s["settings"]["full_data"].update(bogus=1), "settings.full_data.bogus"),
    (lambda s: s["settings"].update(shading=1), "settings.shading"),
    # What the C++ loader (SceneJson.cpp, Camera::validate, polygonHasArea) rejects too.
    (lambda s: s["transfer_function"]["regions"][1].update(points=[[0, 0], [0.5, 0.5], [1, 1]]),
     "transfer_function.regions[1].points"),
    (lambda s: s["transfer_function"]["regions"][1].update(points=[[0, 0], [1, 0], [1, 1], [0, 1], [1, 1], [1, 0]]),
     "transfer_function.regions[1].points"),
    (lambda s: s["transfer_function"]["regions"][0].update(max=[0.3, 2e6]), "transfer_function.regions[0].max"),
    (lambda s: s["camera"].pop("eye"), "camera.eye"),
    (lambda s: s["camera"].pop("target"), "camera.target"),
    (lambda s: s["camera"].update(target=[32, 32, 160]), "camera.target"),
    (lambda s: s["camera"].update(up=[0, 0, 1]), "camera.up"),
    (lambda s: s["camera"].update(up=[0, 0, 0]), "camera.up"),
    (lambda s: s["camera"].update(near=10.0, far=5.0), "camera.far"),
    (lambda s: s["camera"].update(fov_y_deg=179.5), "camera.fov_y_deg"),
    (lambda s: s["camera"].update(near=1e-7), "camera.near"),
    (lambda s: s["camera"].update(eye=[2e9, 0, 0]), "camera.eye"),
    (lambda s: s["settings"].update(mip_dimension=1 << 21), "settings.mip_dimension"),
    (lambda s: s["settings"].update(ert_threshold=0.005), "settings.ert_threshold"),
])
def test_strict_rejections_name_the_key(mutate, path):
    s = copy.deepcopy(EXAMPLE)
    mutate(s)
    with pytest.raises(SceneError) as e:
        validate_scene(s, "scene.json")
    if path:
        assert e.value.field == path, str(e.value)
    assert str(e.value).startswith("scene.json: ")


def test_accepts_what_the_cpp_loader_accepts():
    # Region coordinates may leave [0, 1] (mvr's phantom writes a rectangle up to 1.05); a
    # self-intersecting lasso with area, an up vector not normalised, far at its limit.
    s = copy.deepcopy(EXAMPLE)
    s["transfer_function"]["regions"][0].update(min=[-0.5, 0.2], max=[0.3, 1.05])
    s["transfer_function"]["regions"][1].update(points=[[0, 0], [1, 1], [1, 0], [0, 1]])
    s["camera"].update(up=[0, 5, 0.1], far=1e9)
    validate_scene(s)
    del s["camera"]["up"], s["camera"]["near"], s["camera"]["far"], s["camera"]["fov_y_deg"]
    validate_scene(s)


def _tf():
    regions = [Region("cluster 1", (0.0, 0.1), (0.5, 0.6), (0.1, 0.2, 0.3, 0.2), 10),
               Region("cluster 2", (0.4, 0.4), (1.0, 1.0), (0.9, 0.5, 0.1, 0.2), 5)]
    T = [[[0.0] * 4 for _ in range(3)] for _ in range(3)]
    T[1][1] = [0.1, 0.2, 0.3, 0.1]
    return DefaultTf(regions, T, 2, 0.5)


def test_build_relative_paths_and_roundtrip(tmp_path):
    d = tmp_path / "scenes"
    scene_p = d / "a.json"
    s = build_scene(scene_p, volume=tmp_path / "data" / "v.nii", embedding=d / "e.npy", mask=d / "m.npy",
                    name="a", tf=_tf(), mode="material-nn")
    assert s["volume"] == {"file": "../data/v.nii", "mask": "m.npy"} and s["embedding"] == {"file": "e.npy"}
    assert set(s) == {"mvr_scene", "name", "volume", "embedding", "transfer_function", "settings"}
    assert len(s["transfer_function"]["transitions"]) == 3
    write_scene(s, scene_p)
    assert read_scene(scene_p) == s
    text = scene_p.read_text()
    assert json.loads(text) == s and text == dumps(s)
    assert list(d.iterdir()) == [scene_p]


def test_read_scene_errors(tmp_path):
    (tmp_path / "bad.json").write_text("{\n  \"mvr_scene\": 1,\n")
    with pytest.raises(SceneError, match="line 3.*valid JSON"):
        read_scene(tmp_path / "bad.json")
    with pytest.raises(SceneError, match="no such file"):
        read_scene(tmp_path / "none.json")
