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


def _run_lengths_brute_force(lab, size, k):
    """Mean run length per label, walking every line along x, y and z voxel by voxel."""
    w, h, z = size
    at = lambda x, y, zz: int(lab[x + w * (y + h * zz)])  # noqa: E731 (x fastest)
    total, runs = [0] * k, [0] * k
    lines = ([[(x, y, zz) for x in range(w)] for y in range(h) for zz in range(z)]
             + [[(x, y, zz) for y in range(h)] for x in range(w) for zz in range(z)]
             + [[(x, y, zz) for zz in range(z)] for x in range(w) for y in range(h)])
    for line in lines:
        prev = None
        for p in line:
            c = at(*p)
            if 0 <= c < k:
                total[c] += 1
                if c != prev:
                    runs[c] += 1
            prev = c
    return [t / r if r else 0.0 for t, r in zip(total, runs)]


def test_run_lengths_equal_a_voxel_by_voxel_walk():
    from mvr_datasets.default_tf import run_lengths

    rng = np.random.default_rng(11)
    for size in [(5, 4, 3), (7, 1, 2), (1, 6, 5), (4, 4, 4)]:
        n = int(np.prod(size))
        for k in (1, 3):
            # blocky labels (runs longer than one voxel) with background (-1) and an absent label
            lab = np.repeat(rng.integers(-1, k, size=(n + 2) // 2), 2)[:n]
            np.testing.assert_allclose(run_lengths(lab, size, k + 1), _run_lengths_brute_force(lab, size, k + 1))
    # a run that ends and starts again on one line: x line 0 1 1 0 0 0 -> label 0: 4 voxels in 2
    # runs along x, 4 runs of one voxel along y and along z each: 12 / 10
    np.testing.assert_allclose(run_lengths(np.array([0, 1, 1, 0, 0, 0]), (6, 1, 1), 2), [12 / 10, 6 / 5])


def _greedy_palette(n):
    """palette() worked out the slow way: Tableau 10 without its grey, then, one colour at a time,
    the colour of the 9-level sRGB grid (r outermost, b innermost) with chroma >= 35 and
    35 <= L* <= 85 that is farthest (CIELAB ΔE76) from every colour chosen so far; ties: the first."""
    import itertools

    from mvr_datasets.default_tf import TABLEAU10, srgb_to_lab

    out = [c for c in TABLEAU10 if c != (0.498, 0.498, 0.498)][:n]
    cands = []
    for rgb in itertools.product([i / 8 for i in range(9)], repeat=3):
        L, a, b = (float(v) for v in srgb_to_lab(rgb))
        if (a * a + b * b) ** 0.5 >= 35 and 35 <= L <= 85:
            cands.append((rgb, (L, a, b)))
    chosen_lab = [tuple(float(v) for v in srgb_to_lab(c)) for c in out]
    used = set()
    while len(out) < n:
        best, best_d = None, -1.0
        for i, (rgb, lab) in enumerate(cands):
            if i in used:
                continue
            d = min(sum((p - q) ** 2 for p, q in zip(lab, c)) ** 0.5 for c in chosen_lab)
            if d > best_d:
                best, best_d = i, d
        used.add(best)
        out.append(tuple(round(v, 3) for v in cands[best][0]))
        chosen_lab.append(cands[best][1])
    return out


def test_palette_is_the_greedy_farthest_point_choice_on_the_grid():
    from mvr_datasets.default_tf import srgb_to_lab

    want = _greedy_palette(24)
    for n in (1, 8, 9, 10, 13, 24):
        assert palette(n) == want[:n], n
    extra = np.array(want[9:])
    assert np.allclose(extra * 8, np.round(extra * 8), atol=0.005)  # on the 1/8 grid
    lab = srgb_to_lab(extra)
    assert (np.hypot(lab[:, 1], lab[:, 2]) >= 35).all() and (lab[:, 0] >= 35).all() and (lab[:, 0] <= 85).all()


def test_opacities_interpolate_by_cluster_size():
    # three islands of 300, 150 and 60 points: sizes s = 1 - n / n_max = 0, 0.5, 0.8
    rng = np.random.default_rng(5)
    emb = np.concatenate([rng.normal(c, 0.3, size=(n, 2)) for c, n in
                          (((0, 0), 300), ((10, 0), 150), ((0, 10), 60))]).astype(np.float32)
    opts = TfOptions(max_regions=3, min_regions=3)
    tf = default_tf(emb, opts=opts)
    T = np.array(tf.transitions)
    counts = np.array([r.points for r in tf.regions], float)
    assert sorted(counts.tolist()) == [60, 150, 300]
    s = 1 - counts / counts.max()
    lerp = lambda lo_hi, t: lo_hi[0] + (lo_hi[1] - lo_hi[0]) * t  # noqa: E731
    for i, r in enumerate(tf.regions, start=1):
        assert T[0, i, 3] == pytest.approx(lerp(opts.air_interface_range, s[i - 1]), abs=1e-4)
        for j in range(1, 4):
            if j != i:
                assert T[j, i, 3] == pytest.approx(lerp(opts.interface_range, s[i - 1]), abs=1e-4)
        # basic alpha: crossing the cluster's thickness (no volume size: cube root of its count)
        o = lerp(opts.crossing_opacity, s[i - 1])
        L = max(float(np.cbrt(counts[i - 1])), 1.0)
        assert r.color[3] == pytest.approx(1 - (1 - o) ** (1 / L), abs=1e-4)
