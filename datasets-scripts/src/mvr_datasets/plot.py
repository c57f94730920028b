"""Benchmark CSV → Pareto plot (run time against error) as a PNG.

Expected CSV (header row, comma separated): ``config,mode,ms_per_frame,error`` — one row per run;
``config`` labels a point, ``mode`` groups points (one colour/marker each), ``ms_per_frame`` is the
x axis (lower is better) and ``error`` the y axis (lower is better). Other columns are ignored.
Every name is an option (``--x``, ``--y``, ``--label``, ``--group``). Points on the Pareto front
(no other point is both faster and more accurate) are joined by a step line and labelled.
"""
from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from .atomic import atomic_path
from .errors import DatasetError


def read_benchmark(path: str | os.PathLike, *, x: str = "ms_per_frame", y: str = "error", label: str = "config",
                   group: str | None = "mode") -> dict:
    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing CSV file", "no such file")
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise DatasetError(path, "header", f"a header row with columns {label},{group},{x},{y}", "an empty file")
    header = [h.strip() for h in rows[0]]
    need = [c for c in (label, group, x, y) if c]
    for c in need:
        if c not in header:
            raise DatasetError(path, f"column {c!r}", "a column of the header (" + ", ".join(header) + ")", "missing")
    if len(rows) < 2:
        raise DatasetError(path, "rows", "at least one data row", "only a header")
    ix, iy, il = header.index(x), header.index(y), header.index(label)
    ig = header.index(group) if group else None
    xs, ys, labels, groups = [], [], [], []
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise DatasetError(path, f"line {n}", f"{len(header)} fields", str(len(r)))
        vals = []
        for col, i in ((x, ix), (y, iy)):
            try:
                v = float(r[i])
            except ValueError:
                raise DatasetError(path, f"line {n}, column {col!r}", "a number", repr(r[i])) from None
            if not math.isfinite(v) or v < 0:
                raise DatasetError(path, f"line {n}, column {col!r}", "a finite number >= 0", repr(r[i]))
            vals.append(v)
        xs.append(vals[0])
        ys.append(vals[1])
        labels.append(r[il].strip())
        groups.append(r[ig].strip() if ig is not None else "")
    return {"x": np.array(xs), "y": np.array(ys), "label": labels, "group": groups, "x_name": x, "y_name": y}


def pareto_front(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated points (minimising both), sorted by x."""
    order = np.lexsort((y, x))
    front, best = [], math.inf
    for i in order:
        if y[i] < best:
            front.append(int(i))
            best = y[i]
    return np.array(front, dtype=np.int64)


def plot_pareto(csv_path, out_png, *, x: str = "ms_per_frame", y: str = "error", label: str = "config",
                group: str | None = "mode", title: str | None = None, log_x: bool = False, log_y: bool = False,
                dpi: int = 120) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_png = Path(out_png)
    if out_png.suffix.lower() != ".png":
        raise DatasetError(out_png, "output", "a .png file name", out_png.name)
    b = read_benchmark(csv_path, x=x, y=y, label=label, group=group)
    front = pareto_front(b["x"], b["y"])
    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=dpi)
    markers = "osD^v<>ph*X"
    uniq = list(dict.fromkeys(b["group"]))
    for k, g in enumerate(uniq):
        sel = [i for i, gg in enumerate(b["group"]) if gg == g]
        ax.scatter(b["x"][sel], b["y"][sel], marker=markers[k % len(markers)], s=36, alpha=0.8,
                   label=g or None, color=f"C{k % 10}")
    if front.size:
        ax.step(b["x"][front], b["y"][front], where="post", color="0.3", lw=1.2, ls="--", label="Pareto front")
        for i in front:
            ax.annotate(b["label"][i], (b["x"][i], b["y"][i]), textcoords="offset points", xytext=(5, 4), fontsize=7)
    if log_x:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("symlog" if (b["y"] <= 0).any() else "log")
    ax.set_xlabel(f"{b['x_name']} (lower is faster)")
    ax.set_ylabel(f"{b['y_name']} (lower is better)")
    ax.set_title(title or f"{Path(csv_path).name}: {len(b['x'])} runs, {front.size} on the Pareto front")
    ax.grid(True, alpha=0.3)
    if any(uniq) or front.size:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    try:
        with atomic_path(out_png) as tmp:
            fig.savefig(tmp, format="png")
    finally:
        plt.close(fig)
    return {"points": len(b["x"]), "front": [b["label"][i] for i in front]}
