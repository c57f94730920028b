"""2-D embeddings of the voxels' value vectors: openTSNE or UMAP, seeded and reproducible.

Steps:
 1. Drop background voxels (mask) and collapse identical value vectors (only unique rows are
    embedded; duplicates get their twin's position — t-SNE/UMAP behave badly on exact duplicates).
 2. If more unique rows than ``max_points``: fit on a seeded uniform subsample and place the rest
    in chunks, serially or over a dask.distributed cluster (embed_dask.py), either with the model's
    ``transform()`` (openTSNE's: the reference embedding is restored after each chunk because
    transform() shifts it in place; UMAP's) or by the median embedding position of the k nearest
    fitted neighbours in data space (``knn``; works for both methods, faster).
 3. Background voxels are put at the lower-left corner (min x, min y) of the fitted embedding, so
    they do not change the embedding's bounds (mvr normalises by the true min/max of all N points)
    and lie outside the clusters; the scene's mask excludes them from rendering anyway.

Reproducibility: the same input, options, seed and ``threads`` give a bitwise identical result
(openTSNE's approximate neighbour search and Barnes–Hut split work by thread, so a different
thread count gives a different, equally valid embedding; UMAP with a seed is single-threaded).
The t-SNE start is a PCA computed here without BLAS (``pca_init``): openTSNE's own (scikit-learn's
PCA) differs by ~1e-6 relative between BLAS kernels, and t-SNE turns that into a different map
(measured on the real scenes: up to 35 units of a ~95-unit map between OPENBLAS_CORETYPE=Katmai
and SkylakeX); with ``pca_init`` the three BLAS kernels give byte-identical embeddings.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import progress
from .errors import DatasetError, log

METHODS = ("tsne", "umap")
PLACEMENTS = ("auto", "transform", "knn")


@dataclass
class EmbedOptions:
    method: str = "tsne"
    seed: int = 0
    max_points: int = 20000
    placement: str = "auto"          # auto = transform for t-SNE, knn for UMAP
    knn_k: int = 10
    threads: int = 1
    # t-SNE
    tsne_gradient: str = "auto"      # auto (openTSNE: BH below 10k points, else FFT) | bh | fft
    perplexity: float = 30.0
    n_iter: int = 500
    early_exaggeration_iter: int = 250
    neighbors: str = "auto"          # auto | exact | annoy | pynndescent
    # UMAP
    umap_neighbors: int = 15
    umap_min_dist: float = 0.1
    umap_epochs: int | None = None
    quiet: bool = False
    progress_every: int = 50
    # placement of the points that were not fitted (embed_dask.py)
    place_chunk: int | None = None   # points per chunk (default 20000 transform, 50000 knn)
    dask: str | None = None          # None: serial; "local": a LocalCluster; else a scheduler address
    dask_workers: int | None = None  # LocalCluster worker processes (default: the usable cores)


@dataclass
class EmbedResult:
    embedding: np.ndarray            # (N, 2) float32
    n_voxels: int
    n_background: int
    n_unique: int
    n_fitted: int
    n_placed: int
    method: str
    seconds: float
    cpu_seconds: float = 0.0
    timings: dict = field(default_factory=dict)

    def text(self) -> str:
        return (f"{self.method}: {self.n_voxels} voxels, {self.n_background} background, {self.n_unique} unique, "
                f"{self.n_fitted} fitted, {self.n_placed} placed, {self.seconds:.1f} s ({self.cpu_seconds:.1f} s CPU)")


def _seconds(t: float) -> str:
    return f"{t:.0f} s" if t < 90 else f"{t / 60:.1f} min"


class TsneProgress:
    """openTSNE callback for the fit: lines a person can read, e.g.
    ``t-SNE fit: 40 % (early exaggeration: clusters forming), 6 s so far, about 9 s left``, and at
    the end the fit's KL divergence with what it means. openTSNE calls ``optimization_about_to_start``
    before each of its phases; the transform() placements inherit the callback, so it is switched
    off (``active = False``) before them (they are reported per chunk by the placement)."""

    PHASES = ("early exaggeration: clusters forming", "refinement: clusters settling")

    def __init__(self, phase_len: list[int], quiet: bool = False):
        self.phase_len = phase_len
        self.total = max(1, sum(phase_len))
        self.phase = -1
        self.quiet = quiet
        self.active = True
        self.t0 = time.perf_counter()
        self.error = float("nan")

    def optimization_about_to_start(self):
        if self.active:
            self.phase = min(self.phase + 1, len(self.phase_len) - 1)

    def __call__(self, iteration, error, embedding):
        if not self.active:
            return False
        ph = max(self.phase, 0)
        done = sum(self.phase_len[:ph]) + min(int(iteration), self.phase_len[ph])
        self.error = float(error)
        f = done / self.total
        progress.span(progress.FIT, f, f"t-SNE fit ({self.PHASES[min(ph, 1)]})")
        el = time.perf_counter() - self.t0
        left = f", about {_seconds(el * (1 - f) / f)} left" if 0 < f < 1 else ""
        log(f"  t-SNE fit: {100 * f:.0f} % ({self.PHASES[min(ph, 1)]}), {_seconds(el)} so far{left}",
            quiet=self.quiet)
        return False

    def finished(self, kl: float) -> None:
        log(f"  t-SNE fit: done in {_seconds(time.perf_counter() - self.t0)}; KL divergence {kl:.2f} (how much "
            "of the points' neighbourhoods the map loses; lower is better, typically 0.5-3)", quiet=self.quiet)


def pca_init(X: np.ndarray, seed: int, iterations: int = 100) -> np.ndarray:
    """openTSNE's PCA initialisation (top two principal components, first one's std rescaled to
    1e-4, 1 % jitter from ``seed``) computed without BLAS, so its bits do not depend on the BLAS
    kernel: float64 subspace iteration from a fixed start with ``np.einsum`` (its own loops), a
    fixed number of rounds, Gram–Schmidt, signs fixed by the largest loading."""
    Xc = np.asarray(X, dtype=np.float64)
    n, d = Xc.shape
    Xc = Xc - np.einsum("ij->j", Xc) / n
    k = min(2, d)
    V = np.zeros((d, 2))
    V[np.arange(k), np.arange(k)] = 1.0
    V += np.linspace(0.5, 1.0, d)[:, None] * np.array([1.0, -1.0])[None, :] / np.sqrt(d)

    def orthonormal(W):
        for c in range(W.shape[1]):
            for p in range(c):
                W[:, c] -= np.einsum("i,i->", W[:, c], W[:, p]) * W[:, p]
            norm = np.sqrt(np.einsum("i,i->", W[:, c], W[:, c]))
            W[:, c] = W[:, c] / norm if norm > 0 else 0.0
        return W

    V = orthonormal(V)
    for _ in range(iterations):
        V = orthonormal(np.einsum("ij,jk->ik", Xc.T, np.einsum("ij,jk->ik", Xc, V)))
    for c in range(2):
        if V[int(np.argmax(np.abs(V[:, c]))), c] < 0:
            V[:, c] = -V[:, c]
    Y = np.einsum("ij,jk->ik", Xc, V)
    sd = float(np.sqrt(np.einsum("i,i->", Y[:, 0] - Y[:, 0].mean(), Y[:, 0] - Y[:, 0].mean()) / n))
    Y = Y / (sd / 1e-4) if sd > 0 else Y
    jitter_sd = 1e-4 * 0.01
    Y += np.random.RandomState(seed).normal(0, jitter_sd, Y.shape)
    return np.ascontiguousarray(Y)


def _fit_tsne(X: np.ndarray, opts: EmbedOptions):
    import openTSNE

    n = X.shape[0]
    perplexity = float(min(opts.perplexity, max(1.0, (n - 1) / 3.0)))
    grad = opts.tsne_gradient
    if grad not in ("auto", "bh", "fft"):
        raise DatasetError(None, "--tsne-gradient", "auto | bh | fft", repr(grad))
    chosen = grad if grad != "auto" else ("bh" if n < 10_000 else "fft")  # openTSNE's own rule
    log(f"  t-SNE on {n} points: perplexity {perplexity:g}, gradient {chosen}"
        f"{' (auto)' if grad == 'auto' else ''}, neighbours {opts.neighbors}, {opts.threads} thread(s), "
        f"seed {opts.seed}", quiet=opts.quiet)
    cb = None if opts.quiet and not progress.enabled() else TsneProgress([opts.early_exaggeration_iter, opts.n_iter],
                                                                           quiet=opts.quiet)
    tsne = openTSNE.TSNE(
        n_components=2, perplexity=perplexity, n_iter=opts.n_iter,
        early_exaggeration_iter=opts.early_exaggeration_iter, initialization=pca_init(X, opts.seed),
        negative_gradient_method=grad, neighbors=opts.neighbors, n_jobs=opts.threads,
        random_state=opts.seed, callbacks=cb, callbacks_every_iters=opts.progress_every, verbose=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=FutureWarning)
        emb = tsne.fit(X)
    if cb is not None:
        cb.finished(float(emb.kl_divergence))
        cb.active = False  # transform() placements reuse the callbacks
    return emb, f"t-SNE ({chosen})"


def _fit_umap(X: np.ndarray, opts: EmbedOptions):
    import numba
    import umap

    numba.set_num_threads(max(1, min(opts.threads, numba.config.NUMBA_NUM_THREADS)))
    n = X.shape[0]
    k = int(min(opts.umap_neighbors, max(2, n - 1)))
    log(f"  UMAP on {n} points: n_neighbors {k}, min_dist {opts.umap_min_dist:g}, init pca, seed {opts.seed} "
        "(first use in a process pays numba's JIT compile)", quiet=opts.quiet)
    model = umap.UMAP(n_components=2, n_neighbors=k, min_dist=opts.umap_min_dist, init="pca",
                      random_state=opts.seed, n_epochs=opts.umap_epochs, compatibility_layout=True,
                      n_jobs=1, verbose=False)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*n_jobs.*overridden.*")
        warnings.filterwarnings("ignore", category=FutureWarning)
        warnings.filterwarnings("ignore", message=".*compatibility_layout.*")
        model.fit(X)
    return model, "UMAP"


def _place(kind: str, model, Xrest: np.ndarray, chunk: int, opts: EmbedOptions) -> np.ndarray:
    from .embed_dask import place_dask, place_serial

    chunk = int(opts.place_chunk or chunk)
    if opts.dask is None:
        return place_serial(kind, model, Xrest, chunk, opts.threads, opts.quiet)
    return place_dask(kind, model, Xrest, chunk, opts.threads, opts.quiet,
                      address=None if opts.dask == "local" else opts.dask, workers=opts.dask_workers)


def embed_features(feat: np.ndarray, mask: np.ndarray | None = None, opts: EmbedOptions | None = None,
                   source=None) -> EmbedResult:
    """feat: (N, D) float32 value vectors (voxel order); mask: (N,) bool, True = background."""
    from threadpoolctl import threadpool_limits

    opts = opts or EmbedOptions()
    if opts.threads < 1:
        raise DatasetError(source, "--threads", "at least 1", str(opts.threads))
    # BLAS/OpenMP pools follow --threads too (oversubscribed OpenMP pools spin on busy machines)
    with threadpool_limits(limits=opts.threads):
        return _embed(feat, mask, opts, source)


def _embed(feat, mask, opts: EmbedOptions, source) -> EmbedResult:
    t0 = time.perf_counter()
    c0 = time.process_time()
    timings: dict[str, float] = {}
    if opts.method not in METHODS:
        raise DatasetError(source, "--method", " | ".join(METHODS), repr(opts.method))
    if opts.placement not in PLACEMENTS:
        raise DatasetError(source, "--placement", " | ".join(PLACEMENTS), repr(opts.placement))
    placement = opts.placement if opts.placement != "auto" else ("transform" if opts.method == "tsne" else "knn")
    if opts.max_points < 10:
        raise DatasetError(source, "--max-points", "at least 10", str(opts.max_points))
    feat = np.asarray(feat, dtype=np.float32)
    n = feat.shape[0]
    mask = np.zeros(n, bool) if mask is None else np.asarray(mask, dtype=bool).reshape(-1)
    if mask.shape != (n,):
        raise DatasetError(source, "mask", f"({n},) voxels", str(mask.shape))
    if not np.isfinite(feat).all():
        raise DatasetError(source, "data", "finite values", "NaN/Inf")
    fg = np.flatnonzero(~mask)
    X = feat[fg]
    uniq, inverse = np.unique(X, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    nu = uniq.shape[0]
    if nu < 5:
        raise DatasetError(source, "data", "at least 5 distinct non-background value vectors to embed", str(nu))
    timings["unique"] = time.perf_counter() - t0
    rng = np.random.default_rng(opts.seed)
    if nu > opts.max_points:
        fit_idx = np.sort(rng.choice(nu, size=opts.max_points, replace=False))
        rest = np.ones(nu, bool)
        rest[fit_idx] = False
        rest_idx = np.flatnonzero(rest)
    else:
        fit_idx, rest_idx = np.arange(nu), np.arange(0)
    log(f"embed: {n} voxels, {int(mask.sum())} background, {nu} unique; fitting {fit_idx.size}"
        + (f", placing {rest_idx.size} by {placement}" if rest_idx.size else ""), quiet=opts.quiet)
    Xfit = uniq[fit_idx]
    progress.report(progress.FIT[0], f"fitting {'t-SNE' if opts.method == 'tsne' else 'UMAP'} on {fit_idx.size} points")
    t1 = time.perf_counter()
    if opts.method == "tsne":
        model, label = _fit_tsne(Xfit, opts)
        Yfit = np.array(model, dtype=np.float64, copy=True)
    else:
        model, label = _fit_umap(Xfit, opts)
        Yfit = np.asarray(model.embedding_, dtype=np.float64).copy()
    timings["fit"] = time.perf_counter() - t1
    progress.report(progress.FIT[1], "fit done" + (f", placing {rest_idx.size} points" if rest_idx.size else ""))
    Yu = np.empty((nu, 2), dtype=np.float64)
    Yu[fit_idx] = Yfit
    if rest_idx.size:
        t2 = time.perf_counter()
        Xrest = uniq[rest_idx]
        if placement == "knn":
            from sklearn.neighbors import NearestNeighbors

            nn = NearestNeighbors(n_neighbors=int(min(opts.knn_k, Xfit.shape[0])), n_jobs=opts.threads).fit(Xfit)
            Yu[rest_idx] = _place("knn", (nn, Yfit), Xrest, 50_000, opts)
        else:  # transform: t-SNE's restores the reference embedding after every chunk (embed_dask.py)
            Yu[rest_idx] = _place(opts.method, model, Xrest, 20_000, opts)
        timings["place"] = time.perf_counter() - t2
        label += f" + {placement} placement" + (" on dask" if opts.dask else "")
    if not np.isfinite(Yu).all():
        raise DatasetError(source, "embedding", "finite coordinates", "NaN/Inf from the optimiser")
    out = np.empty((n, 2), dtype=np.float32)
    out[fg] = Yu[inverse]
    if mask.any():
        out[mask] = Yu.min(axis=0)
    secs = time.perf_counter() - t0
    res = EmbedResult(out, n, int(mask.sum()), nu, int(fit_idx.size), int(rest_idx.size), label, secs,
                      time.process_time() - c0, timings)
    log(f"embed: done, {res.text()}", quiet=opts.quiet)
    return res


def normalized(emb: np.ndarray) -> np.ndarray:
    """mvr's normalisation: u = (x − min)/(max − min) per axis over all N points; constant axis → 0.5."""
    e = np.asarray(emb, dtype=np.float64)
    lo, hi = e.min(axis=0), e.max(axis=0)
    ext = hi - lo
    return np.where(ext > 0, (e - lo) / np.where(ext > 0, ext, 1.0), 0.5)
