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
    assert (T[0, 0] == 0).all() and (T[1:, 0, 3] == 0).all()   # air → air and m → air transparent
    basic = np.array([r.color[3] for r in tf.regions])
    diag = T[np.arange(1, m + 1), np.arange(1, m + 1), 3]
    np.testing.assert_allclose(diag, 0.5 * basic, atol=1e-4)  # interiors: a haze
    assert ((T[0, 1:, 3] >= 0.25 - 1e-9) & (T[0, 1:, 3] <= 0.55 + 1e-9)).all()  # semi-transparent from air
    for i, r in enumerate(tf.regions, start=1):
        np.testing.assert_allclose(T[i, i, :3], r.color[:3])
        np.testing.assert_allclose(T[0, i, :3], r.color[:3])
    colours = {tuple(r.color[:3]) for r in tf.regions}
    assert len(colours) == m


def _onion(n=24):
    """A cube of n³ voxels: a large outer cluster (shell), a middle layer and a small core, with
    the embedding three islands of matching sizes (voxel order x fastest)."""
    g = (np.indices((n, n, n)).transpose(1, 2, 3, 0)[..., ::-1] + 0.5 - n / 2) / (n / 2)  # (z, y, x) → (x, y, z)
    r = np.linalg.norm(g, axis=-1).reshape(-1)
    lab = np.where(r < 0.3, 2, np.where(r < 0.6, 1, 0))
    rng = np.random.default_rng(3)
    centres = np.array([(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)])
    emb = (centres[lab] + rng.normal(0, 0.5, size=(lab.size, 2))).astype(np.float32)
    return emb, lab, (n, n, n)


def test_large_outer_clusters_translucent_small_inner_ones_denser():
    emb, lab, size = _onion()
    tf = default_tf(emb, size=size, opts=TfOptions(max_regions=3, min_regions=3))
    assert len(tf.regions) == 3
    counts = np.array([r.points for r in tf.regions])
    big, small = int(counts.argmax()), int(counts.argmin())
    T = np.array(tf.transitions)
    # the largest (outer) cluster: the faintest surface from air and the faintest interfaces into it
    assert T[0, 1 + big, 3] == T[0, 1:, 3].min() and abs(T[0, 1 + big, 3] - 0.25) < 1e-9
    assert T[0, 1 + small, 3] > T[0, 1 + big, 3]
    into = [T[j, 1 + big, 3] for j in range(1, 4) if j != 1 + big]
    assert max(into) <= 0.3 + 1e-9
    # the basic alpha of the outer cluster: crossing it once (its mean run length) is 25 % opaque
    from mvr_datasets.default_tf import run_lengths
    L = run_lengths(np.where(lab == 0, 0, -1), size, 1)[0]
    a = tf.regions[big].color[3]
    assert abs((1 - (1 - a) ** L) - 0.25) < 2e-3, (a, L)


def test_run_lengths_by_hand():
    # 3×2×1 (x fastest): labels [0 0 1 / 1 1 1]; runs along x: 0:{2}, 1:{1, 3}; along y (pairs
    # (0,1), (0,1), (1,1)): 0:{1, 1}, 1:{1, 1, 2}; along z each voxel is a run of 1.
    lab = np.array([0, 0, 1, 1, 1, 1])
    from mvr_datasets.default_tf import run_lengths
    L = run_lengths(lab, (3, 2, 1), 2)
    # label 0: 2 voxels per axis (6 counted), runs 1 + 2 + 2 = 5; label 1: 12 counted, runs 2 + 3 + 4 = 9
    np.testing.assert_allclose(L, [6 / 5, 12 / 9])


def test_explicit_alphas_are_used_as_given(rng):
    emb, _ = _islands(rng, [(0, 0), (10, 0)])
    tf = default_tf(emb, opts=TfOptions(region_alpha=0.2, interior_alpha=0.1, air_interface_alpha=0.8,
                                        interface_alpha=0.5))
    T = np.array(tf.transitions)
    assert all(r.color[3] == 0.2 for r in tf.regions)
    assert (T[0, 1:, 3] == 0.8).all() and (T[1, 1, 3] == 0.1) and (T[1, 2, 3] == 0.5)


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
    from mvr_datasets.default_tf import srgb_to_lab

    p = palette(14)
    assert len(set(p)) == 14 and all(0 <= c <= 1 for rgb in p for c in rgb)
    assert (0.498, 0.498, 0.498) not in p  # no grey
    lab = srgb_to_lab(p)
    d = np.linalg.norm(lab[:, None] - lab[None], axis=-1)[np.triu_indices(14, 1)]
    assert d.min() > 15, d.min()  # every pair clearly apart (CIELAB ΔE76)
    np.testing.assert_allclose(srgb_to_lab([1.0, 1.0, 1.0]), [100, 0, 0], atol=0.05)
    np.testing.assert_allclose(srgb_to_lab([1.0, 0.0, 0.0]), [53.24, 80.09, 67.20], atol=0.05)
