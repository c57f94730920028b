"""Writer (and strict checker) of mvr's scene JSON, version 1 (docs/scene-format.md).

Only documented keys are ever written; ``validate_scene`` applies the same rules as mvr's strict
reader (unknown keys, wrong types and out-of-range values are errors naming the key path) so a
scene that passes here is accepted there.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path

from .atomic import atomic_open
from .errors import DatasetError

# The render settings and modes come from mvr's own settings schema, exported by
# `mvr settings --json` (a C++ unit test checks that this copy is the generated one).
_SCHEMA = json.loads((Path(__file__).with_name("settings_schema.json")).read_text(encoding="utf-8"))
_SETTINGS = {e["key"]: e for e in _SCHEMA["settings"]}
MODES = tuple(_SCHEMA["modes"])
BACKENDS = tuple(_SETTINGS["full_data.backend"]["choices"])
AGGREGATIONS = tuple(_SETTINGS["full_data.aggregation"]["choices"])
PRESETS = tuple(_SCHEMA["presets"])
MAX_REGIONS = 255


def _check_setting(c, spec: dict, value, path: str) -> None:
    """One setting against its schema entry (type and range), as mvr's reader checks it."""
    t = spec["type"]
    if t == "choice":
        c.string(value, path, tuple(spec["choices"]))
    elif t == "bool":
        c.boolean(value, path)
    elif t == "int":
        c.integer(value, path, 0 if spec.get("zero_means_off") else int(spec["min"]), int(spec["max"]))
        if spec.get("zero_means_off") and value != 0 and value < spec["min"]:
            c.fail(path, f"0 (off) or [{int(spec['min'])}, {int(spec['max'])}]", value)
    elif t == "number":
        c.num(value, path, spec["min"], spec["max"])
    elif t == "[x, y, z]":
        c.vec(value, path, 3, spec["min"], spec["max"])
    elif t == "[r, g, b, a]":
        c.vec(value, path, 4, spec["min"], spec["max"])
    else:
        c.string(value, path)


class SceneError(DatasetError):
    pass


def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


class _Checker:
    def __init__(self, file) -> None:
        self.file = file

    def fail(self, path: str, expected: str, found=None):
        raise SceneError(self.file, path, expected, None if found is None else json.dumps(found)[:80])

    def obj(self, v, path: str, allowed: set[str], required: set[str] = frozenset()):  # type: ignore[assignment]
        if not isinstance(v, dict):
            self.fail(path, "an object", v)
        for k in v:
            if k not in allowed:
                self.fail(f"{path}.{k}" if path else k, "no such key (unknown keys are errors)")
        for k in required:
            if k not in v:
                self.fail(f"{path}.{k}" if path else k, "this required key")
        return v

    def num(self, v, path, lo, hi, lo_open=False):
        if not _is_num(v) or v < lo or v > hi or (lo_open and v <= lo):
            self.fail(path, f"a number in {'(' if lo_open else '['}{lo}, {hi}]", v)

    def integer(self, v, path, lo, hi):
        if not _is_int(v) or not (lo <= v <= hi):
            self.fail(path, f"an integer in [{lo}, {hi}]", v)

    def boolean(self, v, path):
        if not isinstance(v, bool):
            self.fail(path, "true or false", v)

    def string(self, v, path, choices=None):
        if not isinstance(v, str) or (choices is not None and v not in choices):
            self.fail(path, "a string" if choices is None else " | ".join(choices), v)

    def vec(self, v, path, n, lo=-math.inf, hi=math.inf):
        if not isinstance(v, list) or len(v) != n or not all(_is_num(x) and lo <= x <= hi for x in v):
            self.fail(path, f"an array of {n} numbers" + (f" in [{lo}, {hi}]" if math.isfinite(lo) else ""), v)


COORD_LIMIT = 1e6  # SceneJson.cpp kCoordLimit: region coordinates may leave [0, 1], not absurdly
DEFAULT_NEAR, DEFAULT_FAR = 0.1, 20000.0  # core/Camera.h


def polygon_has_area(poly) -> bool:
    """Whether the even-odd interior of the outline has area: a port of PolygonMath.cpp's
    polygonHasArea (slabs between vertex heights, split at edge crossings, one midpoint each)."""
    if len(poly) < 3:
        return False
    edges = []
    xs_all = [float(p[0]) for p in poly]
    ys = sorted({float(p[1]) for p in poly})
    n = len(poly)
    for i in range(n):
        a, b = poly[i - 1], poly[i]
        if a[1] < b[1]:
            edges.append(((float(a[0]), float(a[1])), (float(b[0]), float(b[1]))))
        elif b[1] < a[1]:
            edges.append(((float(b[0]), float(b[1])), (float(a[0]), float(a[1]))))
    tol = 1e-12 * (max(xs_all) - min(xs_all))

    def x_at(e, y):
        (lx, ly), (hx, hy) = e
        return lx + (y - ly) * (hx - lx) / (hy - ly)

    for k in range(len(ys) - 1):
        ya, yb = ys[k], ys[k + 1]
        active = [e for e in edges if e[0][1] <= ya and e[1][1] >= yb]
        if len(active) < 2:
            continue
        cuts = [ya, yb]
        for i in range(len(active)):
            for j in range(i + 1, len(active)):
                da = x_at(active[i], ya) - x_at(active[j], ya)
                db = x_at(active[i], yb) - x_at(active[j], yb)
                if (da < 0 < db) or (da > 0 > db):
                    cuts.append(ya + (yb - ya) * da / (da - db))
        cuts.sort()
        for c0, c1 in zip(cuts, cuts[1:]):
            if not c1 > c0:
                continue
            ym = 0.5 * (c0 + c1)
            xs = sorted(x_at(e, ym) for e in active)
            width = sum(xs[i + 1] - xs[i] for i in range(0, len(xs) - 1, 2))
            if width > tol:
                return True
    return False


def validate_scene(scene: dict, file=None) -> None:
    c = _Checker(file)
    c.obj(scene, "", {"mvr_scene", "name", "volume", "embedding", "transfer_function", "camera", "settings"},
          {"mvr_scene", "volume", "embedding"})
    if scene["mvr_scene"] != 1 or not _is_int(scene["mvr_scene"]):
        c.fail("mvr_scene", "1", scene["mvr_scene"])
    if "name" in scene:
        c.string(scene["name"], "name")
    vol = c.obj(scene["volume"], "volume", {"file", "mask"}, {"file"})
    c.string(vol["file"], "volume.file")
    if "mask" in vol:
        c.string(vol["mask"], "volume.mask")
    emb = c.obj(scene["embedding"], "embedding", {"file"}, {"file"})
    c.string(emb["file"], "embedding.file")
    n_regions = 0
    if "transfer_function" in scene:
        tf = c.obj(scene["transfer_function"], "transfer_function", {"regions", "global_alpha", "transitions"})
        regions = tf.get("regions", [])
        if not isinstance(regions, list) or len(regions) > MAX_REGIONS:
            c.fail("transfer_function.regions", f"a list of at most {MAX_REGIONS} regions", None)
        for i, r in enumerate(regions):
            p = f"transfer_function.regions[{i}]"
            c.obj(r, p, {"name", "shape", "min", "max", "points", "color", "gradient"}, {"shape"})
            if "name" in r:
                c.string(r["name"], p + ".name")
            c.string(r["shape"], p + ".shape", ("rectangle", "polygon"))
            if r["shape"] == "rectangle":
                if "points" in r:
                    c.fail(p + ".points", "no points for a rectangle")
                for k in ("min", "max"):
                    if k not in r:
                        c.fail(f"{p}.{k}", "this required key")
                    c.vec(r[k], f"{p}.{k}", 2, -COORD_LIMIT, COORD_LIMIT)
                if not (r["min"][0] < r["max"][0] and r["min"][1] < r["max"][1]):
                    c.fail(p + ".max", "max > min on both axes (a non-degenerate rectangle)", r["max"])
            else:
                if "min" in r or "max" in r:
                    c.fail(p + ".min", "no min/max for a polygon")
                pts = r.get("points")
                if not isinstance(pts, list) or len(pts) < 3:
                    c.fail(p + ".points", "at least 3 points", pts)
                for j, q in enumerate(pts):
                    c.vec(q, f"{p}.points[{j}]", 2, -COORD_LIMIT, COORD_LIMIT)
                if not polygon_has_area(pts):
                    c.fail(p + ".points", "a polygon that encloses an area (not collinear or self-cancelling)", pts)
            if "color" in r:
                c.vec(r["color"], p + ".color", 4, 0.0, 1.0)
            if "gradient" in r:
                g = c.obj(r["gradient"], p + ".gradient",
                          {"enabled", "type", "x_offset", "y_offset", "width", "height", "rotation_deg"})
                gp = p + ".gradient"
                if "enabled" in g:
                    c.boolean(g["enabled"], gp + ".enabled")
                if "type" in g:
                    c.string(g["type"], gp + ".type", ("band", "radial"))
                for k, lo, hi in (("x_offset", -1, 1), ("y_offset", -1, 1), ("width", 0.1, 5), ("height", 0.1, 5),
                                  ("rotation_deg", 0, 90)):
                    if k in g:
                        c.num(g[k], f"{gp}.{k}", lo, hi)
        n_regions = len(regions)
        if "global_alpha" in tf:
            ga = c.obj(tf["global_alpha"], "transfer_function.global_alpha", {"enabled", "value"})
            if "enabled" in ga:
                c.boolean(ga["enabled"], "transfer_function.global_alpha.enabled")
            if "value" in ga:
                c.num(ga["value"], "transfer_function.global_alpha.value", 0.0, 1.0)
        if "transitions" in tf:
            t = tf["transitions"]
            m = n_regions + 1
            if not isinstance(t, list) or len(t) != m:
                c.fail("transfer_function.transitions", f"{m} rows ((regions + 1) x (regions + 1))",
                       len(t) if isinstance(t, list) else t)
            for i, row in enumerate(t):
                if not isinstance(row, list) or len(row) != m:
                    c.fail(f"transfer_function.transitions[{i}]", f"{m} cells", row)
                for j, cell in enumerate(row):
                    c.vec(cell, f"transfer_function.transitions[{i}][{j}]", 4, 0.0, 1.0)
    if "camera" in scene:
        # As SceneJson.cpp's cameraFromJson and Camera::validate.
        cam = c.obj(scene["camera"], "camera", {"eye", "target", "up", "fov_y_deg", "near", "far"}, {"eye", "target"})
        lim = 1e9
        for k in ("eye", "target", "up"):
            if k in cam:
                c.vec(cam[k], f"camera.{k}", 3, -lim, lim)
        if "fov_y_deg" in cam:
            c.num(cam["fov_y_deg"], "camera.fov_y_deg", 1e-3, 179.0)
        for k in ("near", "far"):
            if k in cam:
                c.num(cam[k], f"camera.{k}", 1e-6, lim)
        eye, target, up = cam["eye"], cam["target"], cam.get("up", [0.0, 1.0, 0.0])
        f = [t - e for t, e in zip(target, eye)]
        if sum(x * x for x in f) < 1e-18:
            c.fail("camera.target", "a target different from the eye", target)
        fn = math.sqrt(sum(x * x for x in f))
        un2 = sum(x * x for x in up)
        if un2 < 1e-18:
            c.fail("camera.up", "an up vector not parallel to the view direction", up)
        un = math.sqrt(un2)
        a = [x / fn for x in f]
        b = [x / un for x in up]
        cross = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
        if sum(x * x for x in cross) < 1e-12:
            c.fail("camera.up", "an up vector not parallel to the view direction", up)
        near, far = cam.get("near", DEFAULT_NEAR), cam.get("far", DEFAULT_FAR)
        if not far > near:
            c.fail("camera.far", "a far distance greater than near", far)
    if "settings" in scene:
        top = {k for k in _SETTINGS if not k.startswith("full_data.")}
        s = c.obj(scene["settings"], "settings", top | {"full_data"})
        for k in sorted(top & set(s)):
            _check_setting(c, _SETTINGS[k], s[k], f"settings.{k}")
        if "clip_min" in s and "clip_max" in s and any(a > b for a, b in zip(s["clip_min"], s["clip_max"])):
            c.fail("settings.clip_min", "clip_min <= clip_max on every axis", s["clip_min"])
        if "full_data" in s:
            inner = {k[len("full_data."):] for k in _SETTINGS if k.startswith("full_data.")}
            fd = c.obj(s["full_data"], "settings.full_data", inner | {"preset"})
            for k, v in fd.items():
                p = f"settings.full_data.{k}"
                if k == "preset":
                    c.string(v, p, PRESETS)
                else:
                    _check_setting(c, _SETTINGS["full_data." + k], v, p)


def _rel(path: str | os.PathLike, scene_dir: Path) -> str:
    p = Path(path).resolve()
    try:
        return os.path.relpath(p, scene_dir.resolve()).replace(os.sep, "/")
    except ValueError:  # another drive on Windows
        return p.as_posix()


def _r(x: float) -> float:
    return round(float(x), 6)


def build_scene(scene_path: str | os.PathLike, *, volume: str | os.PathLike, embedding: str | os.PathLike,
                mask: str | os.PathLike | None = None, name: str | None = None, tf=None,
                mode: str = "embedded", dims: int | None = None) -> dict:
    """tf: a default_tf.DefaultTf (or None: no transfer function)."""
    d = Path(scene_path).parent
    scene: dict = {"mvr_scene": 1}
    if name:
        scene["name"] = name
    scene["volume"] = {"file": _rel(volume, d)}
    if mask is not None:
        scene["volume"]["mask"] = _rel(mask, d)
    scene["embedding"] = {"file": _rel(embedding, d)}
    if tf is not None:
        scene["transfer_function"] = {
            "regions": [{"name": r.name, "shape": "rectangle", "min": [_r(v) for v in r.min],
                         "max": [_r(v) for v in r.max], "color": [_r(v) for v in r.color]} for r in tf.regions],
            "transitions": [[[_r(v) for v in cell] for cell in row] for row in tf.transitions],
        }
    scene["settings"] = {"mode": mode}
    validate_scene(scene, scene_path)
    return scene


def dumps(scene: dict) -> str:
    """JSON with one transition-matrix row or region per line (readable, diff-friendly)."""
    def enc(v, indent: int, key: str | None = None) -> str:
        pad = "  " * indent
        if isinstance(v, dict):
            if not v:
                return "{}"
            inner = [f'{pad}  {json.dumps(k)}: {enc(x, indent + 1, k)}' for k, x in v.items()]
            if key in ("volume", "embedding", "color", "gradient", "global_alpha") or indent >= 3:
                return "{" + ", ".join(f"{json.dumps(k)}: {enc(x, 99, k)}" for k, x in v.items()) + "}"
            return "{\n" + ",\n".join(inner) + "\n" + pad + "}"
        if isinstance(v, list):
            if key in ("regions", "transitions") and v:
                return "[\n" + ",\n".join(f"{pad}  {enc(x, 99)}" for x in v) + "\n" + pad + "]"
            return "[" + ", ".join(enc(x, 99) for x in v) + "]"
        return json.dumps(v)

    return enc(scene, 0) + "\n"


def write_scene(scene: dict, path: str | os.PathLike) -> Path:
    validate_scene(scene, path)
    text = dumps(scene)
    assert json.loads(text) == scene
    with atomic_open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return Path(path)


def read_scene(path: str | os.PathLike) -> dict:
    path = Path(path)
    try:
        scene = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SceneError(path, "file", "an existing scene file", "no such file") from None
    except json.JSONDecodeError as e:
        raise SceneError(path, f"line {e.lineno}", "valid JSON", e.msg) from None
    validate_scene(scene, path)
    return scene
