"""A default transfer function from the clusters of the 2-D embedding.

Clustering: k-means (scikit-learn, k-means++ with a fixed seed, 10 restarts) on the normalised
embedding of the non-background voxels (fitted on a seeded subsample of at most 20000), for every k in [2, max_regions]; the k with the best
silhouette score (computed on a seeded subsample of at most 2000 points) wins. Deterministic: the
same embedding and seed give the same regions. k-means suits t-SNE/UMAP maps (compact, separated
islands) and, unlike DBSCAN/HDBSCAN, needs no density parameter and labels no point as noise.

Regions: one rectangle per cluster spanning the 2nd–98th percentile of its points (plus a small
margin), drawn largest first so that smaller clusters on top keep their material.
Colours: a perceptual palette: the first colours are Tableau 10's (without its grey), the rest are
chosen greedily from an sRGB grid of saturated mid-light colours so that each is as far as possible
(CIELAB ΔE) from those before it.

Opacities, so that nested or layered clusters stay visible (a large outer cluster must not hide
the ones inside it). Each cluster c has a voxel share f_c and a size s_c = 1 − f_c / f_max (0 for
the largest cluster, near 1 for small ones), and a thickness L_c: the mean length in voxels of its
runs along x, y and z when the volume's size is known (else the cube root of its voxel count).
  * Basic modes (region colour): the per-sample alpha for which crossing L_c voxels of c gives
    the opacity ``crossing_opacity`` interpolated by s_c (0.25 for the largest cluster … 0.7),
    a = 1 − (1 − O)^(1/L_c) (mvr's opacity correction is per voxel of path, docs/decisions.md D1).
Transitions ((M+1)×(M+1), row = from, column = to, 0 = air):
  air → air transparent; air → m (the surface where a ray enters m from outside) semi-transparent,
  ``air_interface_alpha`` interpolated by s_m (0.25 … 0.55); a → b (a ≠ b, both materials: b
  nested in or layered on a) b's colour at ``interface_alpha`` interpolated by s_b (0.3 … 0.65);
  interior m → m half of m's basic per-sample alpha (a haze, the surfaces carry the shape);
  m → air transparent (the back face of a structure is hidden behind its front face anyway).
Given explicitly (TfOptions.region_alpha etc. not None) an alpha is used for every cluster as is.
"""
from __future__ import annotations

import colorsys
from dataclasses import dataclass, field

import numpy as np

TABLEAU10 = [
    (0.122, 0.467, 0.706), (1.000, 0.498, 0.055), (0.173, 0.627, 0.173), (0.839, 0.153, 0.157),
    (0.580, 0.404, 0.741), (0.549, 0.337, 0.294), (0.890, 0.467, 0.761), (0.498, 0.498, 0.498),
    (0.737, 0.741, 0.133), (0.090, 0.745, 0.812),
]
_GREY = (0.498, 0.498, 0.498)  # reads as "nothing" next to the background; left out


def srgb_to_lab(rgb) -> np.ndarray:
    """sRGB in [0, 1] (..., 3) → CIELAB (D65), for colour distances."""
    c = np.asarray(rgb, dtype=np.float64)
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    m = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                  [0.0193339, 0.1191920, 0.9503041]])
    xyz = lin @ m.T / np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]), 200 * (f[..., 1] - f[..., 2])], axis=-1)


def palette(n: int) -> list[tuple[float, float, float]]:
    """n distinct colours: Tableau 10 without grey, then greedy farthest-point picks in CIELAB."""
    out = [c for c in TABLEAU10 if c != _GREY][:n]
    if len(out) >= n:
        return out
    g = np.linspace(0.0, 1.0, 9)
    cand = np.array([(r, gg, b) for r in g for gg in g for b in g])
    lab = srgb_to_lab(cand)
    chroma = np.hypot(lab[:, 1], lab[:, 2])
    keep = (chroma >= 35) & (lab[:, 0] >= 35) & (lab[:, 0] <= 85)
    cand, lab = cand[keep], lab[keep]
    dmin = np.full(len(cand), np.inf)
    for c in out:
        dmin = np.minimum(dmin, np.linalg.norm(lab - srgb_to_lab(c), axis=1))
    while len(out) < n:
        i = int(np.argmax(dmin))  # ties: the first in grid order (deterministic)
        out.append(tuple(round(float(v), 3) for v in cand[i]))  # type: ignore[arg-type]
        dmin = np.minimum(dmin, np.linalg.norm(lab - lab[i], axis=1))
        dmin[i] = -1.0
    return out


@dataclass
class TfOptions:
    max_regions: int = 8
    min_regions: int = 2
    seed: int = 0
    # None = chosen per cluster (module docstring); a number = that alpha for every cluster
    region_alpha: float | None = None
    interior_alpha: float | None = None
    air_interface_alpha: float | None = None
    interface_alpha: float | None = None
    crossing_opacity: tuple[float, float] = (0.25, 0.7)     # largest cluster … smallest
    air_interface_range: tuple[float, float] = (0.25, 0.55)
    interface_range: tuple[float, float] = (0.3, 0.65)
    margin: float = 0.01
    silhouette_sample: int = 2000
    fit_sample: int = 20000


@dataclass
class Region:
    name: str
    min: tuple[float, float]
    max: tuple[float, float]
    color: tuple[float, float, float, float]
    points: int


@dataclass
class DefaultTf:
    regions: list[Region]
    transitions: list[list[list[float]]]
    k: int
    silhouette: float
    scores: dict[int, float] = field(default_factory=dict)


def cluster_embedding(u: np.ndarray, opts: TfOptions) -> tuple[np.ndarray, int, float, dict[int, float]]:
    """u: (M, 2) normalised positions → labels (M,), k, silhouette, {k: score}."""
    from threadpoolctl import threadpool_limits

    # k-means on a few thousand 2-D points is fastest single-threaded; OpenMP threads only spin
    # (100x slower on a busy 2-core machine)
    with threadpool_limits(limits=1):
        return _cluster(u, opts)


def _cluster(u: np.ndarray, opts: TfOptions) -> tuple[np.ndarray, int, float, dict[int, float]]:
    from sklearn.cluster import KMeans
    from sklearn.metrics import silhouette_score

    m = u.shape[0]
    uniq = np.unique(u, axis=0).shape[0]
    kmax = int(min(opts.max_regions, uniq))
    kmin = int(min(max(1, opts.min_regions), kmax))
    if kmax <= 1:
        return np.zeros(m, dtype=np.int64), 1, 0.0, {}
    rng = np.random.default_rng(opts.seed)
    fit = u if m <= opts.fit_sample else u[np.sort(rng.choice(m, size=opts.fit_sample, replace=False))]
    sub = np.sort(rng.choice(m, size=min(m, opts.silhouette_sample), replace=False))
    best = None
    scores: dict[int, float] = {}
    for k in range(max(2, kmin), kmax + 1):
        km = KMeans(n_clusters=k, n_init=10, random_state=opts.seed).fit(fit)
        labels = km.predict(u) if fit is not u else km.labels_
        # The silhouette needs 2 ≤ labels ≤ samples − 1 (a few points: as many clusters as points).
        if not 2 <= np.unique(labels[sub]).size <= sub.size - 1:
            continue
        s = float(silhouette_score(u[sub], labels[sub]))
        scores[k] = s
        if best is None or s > best[2] + 1e-9:
            best = (labels, k, s)
    if best is None:
        return np.zeros(m, dtype=np.int64), 1, 0.0, scores
    return np.asarray(best[0]), best[1], best[2], scores


def run_lengths(labels: np.ndarray, size: tuple[int, int, int], k: int) -> np.ndarray:
    """Mean length (voxels) of the runs of each label along x, y and z; labels: (W·H·Z,) in voxel
    order (x fastest), −1 = not a cluster (background). Returns (k,) (0 for an absent label)."""
    w, h, z = size
    g = np.asarray(labels).reshape(z, h, w)
    total = np.zeros(k)
    runs = np.zeros(k)
    for axis in range(3):
        a = np.moveaxis(g, axis, -1).reshape(-1, g.shape[axis])
        # a run starts where the label differs from the previous voxel of the line
        start = np.ones_like(a, dtype=bool)
        start[:, 1:] = a[:, 1:] != a[:, :-1]
        for c in range(k):
            total[c] += np.count_nonzero(a == c)
            runs[c] += np.count_nonzero(start & (a == c))
    return np.where(runs > 0, total / np.maximum(runs, 1), 0.0)


def _lerp(rng: tuple[float, float], t: float) -> float:
    return float(rng[0] + (rng[1] - rng[0]) * t)


def default_tf(emb: np.ndarray, mask: np.ndarray | None = None, opts: TfOptions | None = None,
               size: tuple[int, int, int] | None = None) -> DefaultTf:
    """emb: (N, 2) raw embedding of all voxels; mask: (N,) True = background (not clustered);
    size: the volume's (W, H, Z) with N = W·H·Z, for the clusters' thickness (optional)."""
    from .embed import normalized

    opts = opts or TfOptions()
    u_all = normalized(emb)
    fg = np.ones(len(u_all), bool) if mask is None else ~np.asarray(mask, bool).reshape(-1)
    u = u_all[fg]
    labels, k, sil, scores = cluster_embedding(u, opts)
    boxes = []
    for c in range(k):
        pts = u[labels == c]
        lo = np.percentile(pts, 2, axis=0) - opts.margin
        hi = np.percentile(pts, 98, axis=0) + opts.margin
        lo, hi = np.clip(lo, 0.0, 1.0), np.clip(hi, 0.0, 1.0)
        for a in range(2):  # never degenerate: at least 0.02 wide
            if hi[a] - lo[a] < 0.02:
                mid = min(max((hi[a] + lo[a]) / 2, 0.01), 0.99)
                lo[a], hi[a] = mid - 0.01, mid + 0.01
        area = float((hi[0] - lo[0]) * (hi[1] - lo[1]))
        centre = pts.mean(axis=0)
        boxes.append((area, float(centre[0]), float(centre[1]), lo, hi, int(pts.shape[0]), c))
    boxes.sort(key=lambda b: (-b[0], b[1], b[2]))  # largest first; ties by position: deterministic
    counts = np.array([b[5] for b in boxes], dtype=np.float64)
    if size is not None and int(np.prod(size)) == len(u_all):
        full = np.full(len(u_all), -1, dtype=np.int64)
        order = {b[6]: i for i, b in enumerate(boxes)}
        full[fg] = np.array([order[int(c)] for c in labels]) if len(labels) else []
        thick = run_lengths(full, size, len(boxes))
    else:
        thick = np.cbrt(counts)
    thick = np.maximum(thick, 1.0)
    small = 1.0 - counts / max(counts.max(), 1.0)  # 0 = the largest cluster
    cols = palette(len(boxes))
    regions, basic = [], []
    for i, (area, _, _, lo, hi, npts, _) in enumerate(boxes):
        o = _lerp(opts.crossing_opacity, small[i])
        a = opts.region_alpha if opts.region_alpha is not None else \
            float(np.clip(1.0 - (1.0 - o) ** (1.0 / thick[i]), 0.01, 0.9))
        basic.append(a)
        regions.append(Region(f"cluster {i + 1}", (round(float(lo[0]), 6), round(float(lo[1]), 6)),
                              (round(float(hi[0]), 6), round(float(hi[1]), 6)),
                              (*cols[i], round(a, 4)), npts))  # type: ignore[arg-type]
    m = len(regions)
    clear = [0.0, 0.0, 0.0, 0.0]
    T = [[list(clear) for _ in range(m + 1)] for _ in range(m + 1)]
    for i, r in enumerate(regions, start=1):
        rgb = list(r.color[:3])
        interior = opts.interior_alpha if opts.interior_alpha is not None else 0.5 * basic[i - 1]
        air = opts.air_interface_alpha if opts.air_interface_alpha is not None else \
            _lerp(opts.air_interface_range, small[i - 1])
        T[i][i] = rgb + [round(float(interior), 4)]
        T[0][i] = rgb + [round(float(air), 4)]
        for j, rj in enumerate(regions, start=1):
            if j != i:
                into = opts.interface_alpha if opts.interface_alpha is not None else \
                    _lerp(opts.interface_range, small[j - 1])
                T[i][j] = list(rj.color[:3]) + [round(float(into), 4)]
    return DefaultTf(regions, T, k, sil, scores)
