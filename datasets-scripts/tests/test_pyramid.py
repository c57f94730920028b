"""The pyramid helpers (pyramid.py) and the region parser (volume.parse_crop) on their own, against
answers worked out independently: the covering range by brute force over the voxels of the read
level (exact fractions), spacings and messages by hand."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from mvr_datasets.errors import DatasetError
from mvr_datasets.pyramid import check_level, level_slices, spacing_of_level
from mvr_datasets.volume import parse_crop


def covering(start: int, stop: int, n_src: int, n_dst: int) -> tuple[int, int]:
    """The voxels j of an axis of n_dst voxels whose extent [j, j+1) · n_src/n_dst meets the region
    [start, stop) of the same axis sampled with n_src voxels (brute force, exact arithmetic)."""
    w = Fraction(n_src, n_dst)
    hit = [j for j in range(n_dst) if j * w < stop and (j + 1) * w > start]
    return hit[0], hit[-1] + 1


def test_level_slices_cover_the_region_on_a_finer_and_a_coarser_level():
    rng = np.random.default_rng(7)
    for _ in range(300):
        src = tuple(int(n) for n in rng.integers(1, 40, size=3))
        dst = tuple(max(1, int(n * f)) for n, f in zip(src, rng.choice([0.25, 0.5, 1, 2, 3, 4.5], size=3)))
        lo = [int(rng.integers(0, n)) for n in src]
        hi = [int(rng.integers(a + 1, n + 1)) for a, n in zip(lo, src)]
        spec = ",".join(f"{a}:{b}" for a, b in zip(lo, hi))
        got = level_slices(spec, dst, src, "img.zarr")
        want = [covering(a, b, ns, nd) for a, b, ns, nd in zip(lo, hi, src, dst)]
        assert [(s.start, s.stop) for s in got] == want, (spec, src, dst)
        assert all(s.step is None for s in got)


def test_level_slices_by_hand():
    # level 0: 40 x 32 x 6; level 2: 10 x 8 x 6 (x, y quartered, z kept)
    got = level_slices("3:13,5:11,:", (10, 8, 6), (40, 32, 6), "f")
    assert got == (slice(0, 4), slice(1, 3), slice(0, 6))  # 0.75:3.25 -> 0:4, 1.25:2.75 -> 1:3
    got = level_slices("2:5,1:3,2:4", (40, 32, 6), (10, 8, 6), "f")
    assert got == (slice(8, 20), slice(4, 12), slice(2, 4))
    # the last voxel of a coarse level that only a sliver of the region meets
    assert level_slices("39:40,0:1,5:6", (10, 8, 6), (40, 32, 6), "f") == (slice(9, 10), slice(0, 1), slice(5, 6))
    # odd sizes: 7 -> 3 voxels (width 7/3): region 2:5 meets 0 (0..2.33), 1 (2.33..4.67) and 2
    assert level_slices("2:5,0:1,0:1", (3, 1, 1), (7, 1, 1), "f")[0] == slice(0, 3)
    assert level_slices("3:4,0:1,0:1", (3, 1, 1), (7, 1, 1), "f")[0] == slice(1, 2)


def test_level_slices_without_roi_level_are_the_parsed_region():
    assert level_slices("1:3,2:,:4", (5, 6, 7), None, "f") == (slice(1, 3), slice(2, 6), slice(0, 4))
    assert level_slices(None, (5, 6, 7), None, "f") == (slice(0, 5), slice(0, 6), slice(0, 7))
    assert level_slices(None, (10, 8, 6), (40, 32, 6), "f") == (slice(0, 10), slice(0, 8), slice(0, 6))


def test_level_slices_errors_name_the_option_and_the_roi_level_bounds():
    with pytest.raises(DatasetError) as e:  # bounds are those of the roi level (40), not the read level
        level_slices("0:41,:,:", (10, 8, 6), (40, 32, 6), "img.zarr")
    assert e.value.field == "--roi (x)" and "<= 40" in e.value.expected
    assert level_slices("0:40,:,:", (10, 8, 6), (40, 32, 6), "f")[0] == slice(0, 10)
    with pytest.raises(DatasetError) as e:
        level_slices("0:2,0:9,:", (4, 4, 4), None, "img.tif", "--crop")
    assert e.value.field == "--crop (y)" and "<= 4" in e.value.expected and "img.tif" in str(e.value)


@pytest.mark.parametrize("level,n", [(-1, 3), (3, 3), (1, 1), (7, 2)])
def test_check_level_refuses_levels_outside_the_file(level, n):
    with pytest.raises(DatasetError) as e:
        check_level("p.ome.tif", level, n)
    plural = "level" if n == 1 else "levels"
    assert e.value.field == "level" and e.value.expected == \
        f"a pyramid level in [0, {n}) (the file has {n} {plural})"
    assert str(level) in str(e.value) and "p.ome.tif" in str(e.value)
    with pytest.raises(DatasetError) as e:
        check_level("p.ome.tif", level, n, "--roi-level")
    assert e.value.field == "--roi-level"


def test_check_level_accepts_every_level_of_the_file():
    for n in (1, 2, 5):
        for level in range(n):
            assert check_level("p", level, n) is None


@pytest.mark.parametrize("base,full,cur,want", [
    (0.5, 40, 10, 2.0),        # a level with a quarter of the voxels: 4x the spacing
    (0.25, 10, 40, 0.0625),    # finer than level 0
    (1.5, 6, 6, 1.5),
    (None, 40, 10, 4.0),       # no spacing in the file: 1 per level-0 voxel
    (0.0, 8, 4, 2.0), (-2.0, 8, 4, 2.0), (math.nan, 8, 4, 2.0), (math.inf, 8, 4, 2.0),  # unusable: 1
    (0.5, None, 10, 0.5), (0.5, 40, None, 0.5), (0.5, 0, 10, 0.5), (0.5, 40, 0, 0.5),  # no ratio
    ("0.75", 3, 1, 2.25),      # numbers from JSON / TIFF tags may be strings or numpy scalars
    (np.float32(0.5), np.int64(8), np.int64(2), 2.0),
])
def test_spacing_of_level(base, full, cur, want):
    got = spacing_of_level(base, full, cur)
    assert isinstance(got, float) and got == pytest.approx(want, rel=1e-12)


def test_parse_crop_ranges():
    assert parse_crop(None, (4, 5, 6)) == (slice(None),) * 3
    assert parse_crop("", (4, 5, 6)) == (slice(None),) * 3
    assert parse_crop("1:3, :,", (4, 5, 6)) == (slice(1, 3), slice(0, 5), slice(0, 6))
    assert parse_crop(":2,3:,0:6", (4, 5, 6)) == (slice(0, 2), slice(3, 5), slice(0, 6))
    assert parse_crop(" 0 : 4 ,4:5,5:6", (4, 5, 6)) == (slice(0, 4), slice(4, 5), slice(5, 6))
    # a 4-D shape (X, Y, Z, D): the region is spatial only
    assert parse_crop("0:1,0:1,0:1", (2, 2, 2, 9)) == (slice(0, 1),) * 3


@pytest.mark.parametrize("spec,field,expected", [
    ("0:2,0:2", "--crop", "three ranges 'x0:x1,y0:y1,z0:z1'"),
    ("0:2,0:2,0:2,0:2", "--crop", "three ranges 'x0:x1,y0:y1,z0:z1'"),
    ("0:2,1,0:2", "--crop (y)", "a range 'start:stop'"),
    ("0:2,0:2,0:1:2", "--crop (z)", "a range 'start:stop'"),
    ("a:2,0:2,0:2", "--crop (x)", "integer bounds"),
    ("0:2,0:b,0:2", "--crop (y)", "integer bounds"),
    ("2:2,0:2,0:2", "--crop (x)", "0 <= start < stop <= 4"),
    ("3:2,0:2,0:2", "--crop (x)", "0 <= start < stop <= 4"),
    ("-1:2,0:2,0:2", "--crop (x)", "0 <= start < stop <= 4"),
    ("0:2,0:6,0:2", "--crop (y)", "0 <= start < stop <= 5"),
    ("0:2,0:2,6:", "--crop (z)", "0 <= start < stop <= 6"),
])
def test_parse_crop_errors_name_axis_and_expectation(spec, field, expected):
    with pytest.raises(DatasetError) as e:
        parse_crop(spec, (4, 5, 6), "v.nii")
    assert e.value.field == field and e.value.expected == expected and "v.nii" in str(e.value)
    with pytest.raises(DatasetError) as e:
        parse_crop(spec, (4, 5, 6), "v.nii", "--roi")
    assert e.value.field == field.replace("--crop", "--roi")


def test_parse_crop_error_shows_what_was_given():
    e = pytest.raises(DatasetError, parse_crop, "0:2,0:2", (4, 5, 6), "v.nii").value
    assert e.found == "'0:2,0:2'"
    e = pytest.raises(DatasetError, parse_crop, "0:2,x:1,0:2", (4, 5, 6), "v.nii").value
    assert e.found == "'x:1'"
    e = pytest.raises(DatasetError, parse_crop, "0:2,0:2, 1 ", (4, 5, 6), "v.nii").value
    assert e.found == "'1'"  # the part, stripped
    with pytest.raises(DatasetError) as e:
        parse_crop("0:2,0:9,0:2", (4, 5, 6), "v.nii")
    assert "0:9" in str(e.value)
    with pytest.raises(DatasetError) as e:
        parse_crop("0:2,:7,0:2", (4, 5, 6), "v.nii")  # an empty lower bound is 0
    assert "0:7" in str(e.value)
