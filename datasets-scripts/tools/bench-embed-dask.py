#!/usr/bin/env python3
"""Wall time of the placement step of mvr-embed, serial vs a dask LocalCluster, on synthetic data.

    datasets-scripts/.venv/bin/python datasets-scripts/tools/bench-embed-dask.py \
        --points 1000000 --max-points 5000 --placement transform --workers 2 --runs 1

The t-SNE fit is done once; then each run places the other points serially and on a LocalCluster
(alternating, so both see the same machine load) and checks the two results are equal. Prints the
median placement time of each and the ratio serial / dask (the cluster's start-up included).
"""
from __future__ import annotations

import argparse
import resource
import statistics
import time

import numpy as np


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--points", type=int, default=1_000_000)
    p.add_argument("--dims", type=int, default=8)
    p.add_argument("--max-points", type=int, default=5000)
    p.add_argument("--placement", choices=("transform", "knn"), default="transform")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--chunk", type=int, default=20000)
    p.add_argument("--runs", type=int, default=1)
    a = p.parse_args()

    from mvr_datasets.embed import EmbedOptions, _fit_tsne
    from mvr_datasets.embed_dask import place_dask, place_serial

    rng = np.random.default_rng(0)
    centres = rng.normal(scale=4.0, size=(6, a.dims))
    lab = rng.integers(0, 6, a.points)
    X = (centres[lab] + rng.normal(size=(a.points, a.dims))).astype(np.float32)
    fit = np.sort(rng.choice(a.points, a.max_points, replace=False))
    rest = np.setdiff1d(np.arange(a.points), fit)
    opts = EmbedOptions(seed=0, quiet=True)
    t = time.perf_counter()
    emb, _ = _fit_tsne(X[fit], opts)
    print(f"fit {a.max_points} points: {time.perf_counter() - t:.1f} s", flush=True)
    if a.placement == "knn":
        from sklearn.neighbors import NearestNeighbors

        kind, model = "knn", (NearestNeighbors(n_neighbors=10).fit(X[fit]), np.asarray(emb, dtype=np.float64))
    else:
        kind, model = "tsne", emb
    Xr = X[rest]
    def cpu() -> float:  # this process + its reaped children (the LocalCluster's workers, once closed)
        s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime

    ser, dsk = [], []
    for r in range(a.runs):
        t, c = time.perf_counter(), cpu()
        ys = place_serial(kind, model, Xr, a.chunk, 1, True)
        ser.append(time.perf_counter() - t)
        cs = cpu() - c
        t, c = time.perf_counter(), cpu()
        yd = place_dask(kind, model, Xr, a.chunk, 1, True, workers=a.workers)
        dsk.append(time.perf_counter() - t)
        cd = cpu() - c
        print(f"run {r}: serial {ser[-1]:.1f} s wall ({cs:.1f} s CPU), LocalCluster({a.workers}) {dsk[-1]:.1f} s "
              f"wall ({cd:.1f} s CPU, workers included), equal {np.array_equal(ys, yd)}", flush=True)
    ms, md = statistics.median(ser), statistics.median(dsk)
    print(f"placed {Xr.shape[0]} points ({a.placement}, chunks of {a.chunk}): median serial {ms:.1f} s "
          f"({Xr.shape[0] / ms:.0f} points/s), LocalCluster({a.workers}) {md:.1f} s ({Xr.shape[0] / md:.0f} points/s), "
          f"speed-up {ms / md:.2f}x over {a.runs} run(s)")


if __name__ == "__main__":
    main()
