"""Placing the voxels that were not fitted, chunk by chunk, serially or over a dask.distributed
cluster (``mvr-embed --dask [ADDRESS]``).

A placement is a pure function of (model, chunk of value vectors): ``place_chunk`` restores the
model after each chunk (openTSNE's ``transform()`` moves the reference embedding in place), so the
chunks can run in any order, in any process, and the result is the serial one: the same chunk
boundaries, the same model (pickled to the workers once), the same ``threads`` inside each task.

The cluster is a ``LocalCluster`` (``workers`` processes, one thread each) unless a scheduler
address is given; the workers of a remote cluster need mvr_datasets and its dependencies (the same
requirements.lock) installed. Threads of one worker process take the tasks one at a time (a lock:
the t-SNE model is modified while a chunk runs), so start remote workers with ``--nthreads 1``
and as many processes as cores.
"""
from __future__ import annotations

import math
import threading
import time
import warnings

import numpy as np

from .errors import DatasetError, log

CONNECT_TIMEOUT_S = 10  # how long to try to reach a given scheduler address
_MODEL_LOCK = threading.Lock()  # one chunk at a time per process: place_chunk modifies the t-SNE model


class Payload:
    """The model as it travels to the workers: dask serialises a bare ndarray subclass (openTSNE's
    TSNEEmbedding) as a plain array, losing its affinities; inside an object it is pickled whole."""

    def __init__(self, model) -> None:
        self.model = model


def _place_task(kind: str, payload: Payload, X: np.ndarray, threads: int) -> np.ndarray:
    return place_chunk(kind, payload.model, X, threads)


def place_chunk(kind: str, model, X: np.ndarray, threads: int) -> np.ndarray:
    """(n, 2) float64 positions of the value vectors X. kind: tsne (model: openTSNE's
    TSNEEmbedding), umap (a fitted umap.UMAP), knn (model: (fitted NearestNeighbors, Yfit))."""
    from threadpoolctl import threadpool_limits

    with _MODEL_LOCK, threadpool_limits(limits=threads), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if kind == "tsne":
            ref = np.array(model, dtype=np.float64, copy=True)
            try:
                part = np.asarray(model.transform(X), dtype=np.float64)
                # transform() translates the reference embedding in place: undo it so that every
                # chunk and the fitted points share one frame
                shift = (np.asarray(model, dtype=np.float64) - ref).mean(axis=0)
            finally:
                model[...] = ref
            return part - shift
        if kind == "umap":
            import numba

            numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
            return np.asarray(model.transform(X), dtype=np.float64)
        if kind == "knn":
            nn, yfit = model
            _, idx = nn.kneighbors(X)
            return np.median(yfit[idx], axis=1)
    raise ValueError(f"unknown placement {kind!r}")


_LABELS = {"tsne": "t-SNE transform", "umap": "UMAP transform", "knn": "k-NN median"}


def _progress(label: str, done_chunks: int, n_chunks: int, done: int, n: int, t0: float, quiet: bool) -> None:
    # The same words as the fit's progress (embed.py): a share, counts a person reads, time left.
    from .embed import _seconds

    from . import progress

    el = time.perf_counter() - t0
    f = done / max(n, 1)
    progress.span(progress.PLACE, f, f"placing the points not fitted ({label}, {done_chunks} of {n_chunks} chunks)")
    left = f", about {_seconds(el * (1 - f) / f)} left" if 0 < f < 1 else ""
    log(f"  placing the points not fitted ({label}): {100 * f:.0f} % ({done:,} of {n:,} voxel values, "
        f"{done_chunks} of {n_chunks} chunks), {_seconds(el)} so far{left}", quiet=quiet)


def place_serial(kind: str, model, X: np.ndarray, chunk: int, threads: int, quiet: bool) -> np.ndarray:
    out = np.empty((X.shape[0], 2), dtype=np.float64)
    starts = range(0, X.shape[0], chunk)
    t0 = time.perf_counter()
    for i, s in enumerate(starts):
        out[s:s + chunk] = place_chunk(kind, model, X[s:s + chunk], threads)
        _progress(_LABELS[kind], i + 1, len(starts), min(s + chunk, X.shape[0]), X.shape[0], t0, quiet)
    return out


def _client(address: str | None, workers: int | None, quiet: bool):
    import logging

    from distributed import Client, LocalCluster

    if address:
        try:
            return Client(address, timeout=CONNECT_TIMEOUT_S), None
        except (OSError, TimeoutError, ValueError) as e:
            raise DatasetError(None, "--dask", "the address of a running dask scheduler (e.g. tcp://host:8786)",
                               f"{address}: {type(e).__name__}: {e}") from None
    import os

    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    n = int(workers or max(1, usable))
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0",
                           silence_logs=logging.ERROR)
    log(f"  dask: LocalCluster with {n} worker process(es), 1 thread each", quiet=quiet)
    return Client(cluster), cluster


def place_dask(kind: str, model, X: np.ndarray, chunk: int, threads: int, quiet: bool,
               address: str | None = None, workers: int | None = None) -> np.ndarray:
    """place_serial's result, computed over a dask.distributed cluster."""
    from distributed import as_completed

    client, cluster = _client(address, workers, quiet)
    try:
        nw = len(client.scheduler_info().get("workers", {}))
        log(f"  dask: scheduler {client.scheduler.address}, {nw} worker(s); "
            f"{X.shape[0]} points in chunks of {chunk}", quiet=quiet)
        t0 = time.perf_counter()
        fmodel = client.scatter(Payload(model), broadcast=True)
        starts = list(range(0, X.shape[0], chunk))
        futs = {client.submit(_place_task, kind, fmodel, X[s:s + chunk], threads, pure=False): s for s in starts}
        out = np.empty((X.shape[0], 2), dtype=np.float64)
        done = 0
        for i, f in enumerate(as_completed(futs)):
            s = futs[f]
            part = f.result()
            out[s:s + part.shape[0]] = part
            done += part.shape[0]
            _progress(_LABELS[kind] + " on dask", i + 1, len(starts), done, X.shape[0], t0, quiet)
        return out
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
