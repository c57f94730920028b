"""A default transfer function from the clusters of the 2-D embedding.

Clustering: k-means (scikit-learn, k-means++ with a fixed seed, 10 restarts) on the normalised
embedding of the non-background voxels (fitted on a seeded subsample of at most 20000), for every k in [2, max_regions]; the k with the best
silhouette score (computed on a seeded subsample of at most 2000 points) wins. Deterministic: the
same embedding and seed give the same regions. k-means suits t-SNE/UMAP maps (compact, separated
islands) and, unlike DBSCAN/HDBSCAN, needs no density parameter and labels no point as noise.

Regions: one rectangle per cluster spanning the 2nd–98th percentile of its points (plus a small
margin), drawn largest first so that smaller clusters on top keep their material.
Colours: a qualitative palette (Tableau 10, then golden-angle hues).
Transitions ((M+1)×(M+1), row = from, column = to, 0 = air):
  air → air transparent; material m interior (diagonal) = its colour at alpha ``interior_alpha``
  (0.1: interiors stay see-through); air → m = its colour at ``air_interface_alpha`` (0.8: an
  opaque-ish surface where a ray enters m); a → b (a ≠ b, both materials) = b's colour at
  ``interface_alpha`` (0.5); m → air transparent (the back face of a structure is hidden behind
  its front face anyway).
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


def palette(n: int) -> list[tuple[float, float, float]]:
    out = list(TABLEAU10[:n])
    h = 0.0
    while len(out) < n:
        h = (h + 0.618033988749895) % 1.0
        out.append(tuple(round(c, 3) for c in colorsys.hsv_to_rgb(h, 0.65, 0.9)))  # type: ignore[misc]
    return out


@dataclass
class TfOptions:
    max_regions: int = 8
    min_regions: int = 2
    seed: int = 0
    region_alpha: float = 0.2
    interior_alpha: float = 0.1
    air_interface_alpha: float = 0.8
    interface_alpha: float = 0.5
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


def default_tf(emb: np.ndarray, mask: np.ndarray | None = None, opts: TfOptions | None = None) -> DefaultTf:
    """emb: (N, 2) raw embedding of all voxels; mask: (N,) True = background (not clustered)."""
    from .embed import normalized

    opts = opts or TfOptions()
    u_all = normalized(emb)
    u = u_all if mask is None or not np.any(mask) else u_all[~np.asarray(mask, bool)]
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
        boxes.append((area, float(centre[0]), float(centre[1]), lo, hi, int(pts.shape[0])))
    boxes.sort(key=lambda b: (-b[0], b[1], b[2]))  # largest first; ties by position: deterministic
    cols = palette(len(boxes))
    regions = []
    for i, (area, _, _, lo, hi, npts) in enumerate(boxes):
        regions.append(Region(f"cluster {i + 1}", (round(float(lo[0]), 6), round(float(lo[1]), 6)),
                              (round(float(hi[0]), 6), round(float(hi[1]), 6)),
                              (*cols[i], opts.region_alpha), npts))  # type: ignore[arg-type]
    m = len(regions)
    clear = [0.0, 0.0, 0.0, 0.0]
    T = [[list(clear) for _ in range(m + 1)] for _ in range(m + 1)]
    for i, r in enumerate(regions, start=1):
        rgb = list(r.color[:3])
        T[i][i] = rgb + [opts.interior_alpha]
        T[0][i] = rgb + [opts.air_interface_alpha]
        for j, rj in enumerate(regions, start=1):
            if j != i:
                T[i][j] = list(rj.color[:3]) + [opts.interface_alpha]
    return DefaultTf(regions, T, k, sil, scores)
