import numpy as np
import pytest

from mvr_datasets.default_tf import TfOptions, default_tf, palette


def _islands(rng, centres, n=150, s=0.4):
    pts = np.concatenate([rng.normal(c, s, size=(n, 2)) for c in centres])
    lab = np.repeat(np.arange(len(centres)), n)
    return pts.astype(np.float32), lab


def _material_at(regions, p):
    m = 0
    for i, r in enumerate(regions, start=1):
        if r.min[0] <= p[0] <= r.max[0] and r.min[1] <= p[1] <= r.max[1]:
            m = i
    return m


def test_one_region_per_island_deterministic(rng):
    from mvr_datasets.embed import normalized

    emb, lab = _islands(rng, [(0, 0), (10, 0), (0, 10), (10, 10)])
    tf = default_tf(emb)
    assert tf.k == 4 and len(tf.regions) == 4
    u = normalized(emb)
    # nearly every point of an island gets the island's material, and islands get different ones
    mats = np.array([_material_at(tf.regions, p) for p in u])
    for c in range(4):
        vals, counts = np.unique(mats[lab == c], return_counts=True)
        assert counts.max() / counts.sum() > 0.9 and vals[counts.argmax()] != 0
    assert len({int(np.bincount(mats[lab == c]).argmax()) for c in range(4)}) == 4
    again = default_tf(emb)
    assert [(r.min, r.max, r.color) for r in again.regions] == [(r.min, r.max, r.color) for r in tf.regions]


def test_rectangles_valid_and_sorted_by_area(rng):
    emb, _ = _islands(rng, [(0, 0), (20, 0), (8, 8)], n=100)
    emb[:100] *= 3  # one big island
    tf = default_tf(emb, opts=TfOptions(max_regions=5))
    areas = [(r.max[0] - r.min[0]) * (r.max[1] - r.min[1]) for r in tf.regions]
    assert areas == sorted(areas, reverse=True)
    for r in tf.regions:
        assert 0 <= r.min[0] < r.max[0] <= 1 and 0 <= r.min[1] < r.max[1] <= 1
        assert all(0 <= c <= 1 for c in r.color)


def test_transition_matrix_alphas(rng):
    emb, _ = _islands(rng, [(0, 0), (10, 0), (5, 9)])
    tf = default_tf(emb)
    m = len(tf.regions)
    T = np.array(tf.transitions)
    assert T.shape == (m + 1, m + 1, 4)
    assert (T[0, 0] == 0).all()
    diag = T[np.arange(1, m + 1), np.arange(1, m + 1), 3]
    assert ((diag >= 0.05) & (diag <= 0.2)).all()           # visible interiors
    assert (T[0, 1:, 3] >= 0.6).all()                         # opaque-ish surfaces from air
    for i, r in enumerate(tf.regions, start=1):
        np.testing.assert_allclose(T[i, i, :3], r.color[:3])
        np.testing.assert_allclose(T[0, i, :3], r.color[:3])
    colours = {tuple(r.color[:3]) for r in tf.regions}
    assert len(colours) == m


def test_mask_excluded_and_degenerate(rng):
    emb, _ = _islands(rng, [(0, 0), (10, 10)], n=80)
    emb = np.concatenate([emb, np.full((40, 2), emb.min(axis=0))])
    mask = np.zeros(len(emb), bool)
    mask[-40:] = True
    tf = default_tf(emb, mask)
    assert sum(r.points for r in tf.regions) == 160
    one = default_tf(np.zeros((10, 2), np.float32))  # a single point position: one valid region
    assert len(one.regions) == 1
    r = one.regions[0]
    assert r.min[0] < r.max[0] and r.min[1] < r.max[1]


@pytest.mark.parametrize("n", [3, 5, 6])
def test_as_many_points_as_clusters_is_not_a_silhouette_error(n, rng):
    # kmax could reach the point count, and sklearn's silhouette refuses n labels for n samples.
    tf = default_tf(rng.normal(size=(n, 2)).astype(np.float32) * 10)
    assert 1 <= len(tf.regions) <= max(1, n - 1)


def test_palette_distinct():
    p = palette(14)
    assert len(set(p)) == 14 and all(0 <= c <= 1 for rgb in p for c in rgb)
