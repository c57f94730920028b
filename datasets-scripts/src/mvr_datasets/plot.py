"""Benchmark CSVs → PNG figures (matplotlib, Agg backend). Three figures:

``plot_pareto`` (``mvr-plot pareto`` or plain ``mvr-plot CSV OUT.png``): any CSV with a run-time and
an error column. Default columns ``config,mode,ms_per_frame,error`` — one row per run; ``config``
labels a point, ``mode`` groups points (one colour/marker each), ``ms_per_frame`` is the x axis
(lower is better) and ``error`` the y axis (lower is better). Other columns are ignored. Every name
is an option (``--x``, ``--y``, ``--label``, ``--group``). Points on the Pareto front (no other
point is both faster and more accurate) are joined by a step line and labelled.

``plot_bench`` (``mvr-plot bench DIR/bench.csv -o DIR/bench.png``): ``mvr bench``'s ``bench.csv``
(``size,mode,ess,median_ms,…,ratio_to_baseline,runs,backend,renderer_string[,…,gl_renderer]``) —
each render mode's median time relative to the plain 1-D TF composite of the same image size, as a
dot plot with stems from 1 (log axis when the ratios span more than 10×), every value written
beside its dot; the panel names the GL renderer that did the timing (``gl_renderer``, else the
first part of ``renderer_string``), and says so when it is a software rasteriser (its "GPU" time is
CPU time). With ``ess_speedup.csv`` (``size,mode,speedup``, found beside ``bench.csv`` or given) a
second panel shows the empty-space-skipping speed-ups of the modes that have it; a mode without
(mip, the full-data and material modes: speed-up n/a) is drawn once, in the first panel, and the
second panel's legend names it.

``plot_full`` (``mvr-plot full DIR/bench_full.csv -o DIR/bench_full.png``): ``mvr bench-full``'s
``bench_full.csv`` — time per frame (``seconds_per_frame``, log axis) against region error
(``region_error``) of every configuration, coloured by ``group``; the Pareto front drawn as a step
line with emphasised points; the ``default`` and ``reference`` configurations always labelled.
Labels are placed greedily (``place_labels``): in priority order, each label takes the first
candidate offset around its point whose box (measured with the renderer's text extents) overlaps
no placed label, no data point and stays inside the axes; a label without such a place is left
out rather than drawn over another. ``label_boxes`` returns the placed labels' boxes after drawing.

Errors are ``DatasetError``s naming the file, the line / column and what was expected.
"""
from __future__ import annotations

import csv
import math
import os
import textwrap
from pathlib import Path

import numpy as np

from .atomic import atomic_path
from .errors import DatasetError

# Artists placed by place_labels carry this gid, so label_boxes can find them again.
LABEL_GID = "mvr-plot-label"
VALUE_GID = "mvr-plot-value"


# ------------------------------------------------------------------------------------ CSV input

def _read_table(path, columns) -> tuple[Path, list[str], list[tuple[int, list[str]]]]:
    """Header and (line number, fields) rows of a CSV that has every one of ``columns``."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing CSV file", "no such file")
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = list(enumerate(csv.reader(f), start=1))
    rows = [(n, r) for n, r in rows if any(c.strip() for c in r)]
    if not rows:
        raise DatasetError(path, "header", "a header row with columns " + ",".join(columns), "an empty file")
    header = [h.strip() for h in rows[0][1]]
    for c in columns:
        if c not in header:
            raise DatasetError(path, f"column {c!r}", "a column of the header (" + ", ".join(header) + ")", "missing")
    if len(rows) < 2:
        raise DatasetError(path, "rows", "at least one data row", "only a header")
    for n, r in rows[1:]:
        if len(r) != len(header):
            raise DatasetError(path, f"line {n}", f"{len(header)} fields", str(len(r)))
    return path, header, rows[1:]


def _number(path: Path, line: int, col: str, text: str, *, missing_ok: bool = False, positive: bool = False) -> float:
    """A finite number >= 0 (> 0 with ``positive``); ``nan`` / ``n/a`` / empty give NaN with ``missing_ok``."""
    t = text.strip()
    if missing_ok and t.lower() in ("", "nan", "n/a", "-"):
        return math.nan
    try:
        v = float(t)
    except ValueError:
        raise DatasetError(path, f"line {line}, column {col!r}", "a number", repr(text)) from None
    if not math.isfinite(v) or v < 0 or (positive and v == 0):
        what = "a finite number > 0" if positive else "a finite number >= 0"
        raise DatasetError(path, f"line {line}, column {col!r}", what + (" or n/a" if missing_ok else ""), repr(text))
    return v


def read_benchmark(path: str | os.PathLike, *, x: str = "ms_per_frame", y: str = "error", label: str = "config",
                   group: str | None = "mode", positive_x: bool = False) -> dict:
    """Points (x, y >= 0; x > 0 with ``positive_x``), labels and groups of a run-time / error CSV."""
    path, header, rows = _read_table(path, [c for c in (label, group, x, y) if c])
    ix, iy, il = header.index(x), header.index(y), header.index(label)
    ig = header.index(group) if group else None
    xs, ys, labels, groups = [], [], [], []
    for n, r in rows:
        xs.append(_number(path, n, x, r[ix], positive=positive_x))
        ys.append(_number(path, n, y, r[iy]))
        labels.append(r[il].strip())
        groups.append(r[ig].strip() if ig is not None else "")
    return {"x": np.array(xs), "y": np.array(ys), "label": labels, "group": groups, "x_name": x, "y_name": y}


def read_bench(path: str | os.PathLike) -> dict:
    """``mvr bench``'s bench.csv: the modes' ratios to the baseline per image size and ESS setting."""
    path, header, rows = _read_table(path, ["size", "mode", "ess", "median_ms", "ratio_to_baseline"])
    col = {c: header.index(c) for c in header}
    sizes, modes, baseline_ms, entries, seen = [], [], {}, [], set()
    backend = renderer = runs = gl_renderer = None
    for n, r in rows:
        size, mode, ess = r[col["size"]].strip(), r[col["mode"]].strip(), r[col["ess"]].strip()
        if not size or not mode:
            raise DatasetError(path, f"line {n}", "a size and a mode", repr(",".join(r)))
        if ess not in ("on", "off", "n/a", "-"):
            raise DatasetError(path, f"line {n}, column 'ess'", "on, off, n/a or - (the baseline)", repr(ess))
        if (size, mode, ess) in seen:
            raise DatasetError(path, f"line {n}", f"one row per size, mode and ess ({size}, {mode}, {ess})",
                               "a second one")
        seen.add((size, mode, ess))
        med = _number(path, n, "median_ms", r[col["median_ms"]], missing_ok=True)
        ratio = _number(path, n, "ratio_to_baseline", r[col["ratio_to_baseline"]], missing_ok=True)
        if size not in sizes:
            sizes.append(size)
        if "backend" in col and backend is None:
            backend = r[col["backend"]].strip()
        if "renderer_string" in col and renderer is None:
            renderer = r[col["renderer_string"]].strip()
        if "gl_renderer" in col and gl_renderer is None:
            gl_renderer = r[col["gl_renderer"]].strip() or None
        if "runs" in col and runs is None:
            runs = r[col["runs"]].strip()
        if mode == "baseline":
            baseline_ms[size] = med
            continue
        if mode not in modes:
            modes.append(mode)
        entries.append({"size": size, "mode": mode, "ess": ess, "median_ms": med, "ratio": ratio})
    if not entries:
        raise DatasetError(path, "rows", "at least one render mode row besides the baseline", "only baseline rows")
    if gl_renderer is None and renderer:
        gl_renderer = _first_part(renderer)
    return {"path": path, "sizes": sizes, "modes": modes, "baseline_ms": baseline_ms, "entries": entries,
            "backend": backend, "renderer": renderer, "gl_renderer": gl_renderer, "runs": runs}


def _first_part(text: str) -> str:
    """The text up to the first comma outside parentheses: the GL_RENDERER part of mvr's renderer
    string ("llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa …" → "llvmpipe (LLVM …)")."""
    depth = 0
    for i, c in enumerate(text):
        depth += (c == "(") - (c == ")")
        if c == "," and depth == 0:
            return text[:i].strip()
    return text.strip()


# GL renderers that rasterise on the CPU: their timer-query / glFinish time is CPU time.
_SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "swiftshader", "lavapipe", "software rasterizer")


def timer_label(gl_renderer) -> str:
    """What did the timing, for the ratio panel: the GL renderer, marked when it is software."""
    if not gl_renderer:
        return "an unnamed GL renderer"
    low = gl_renderer.lower()
    return gl_renderer + (" — software rasteriser, CPU time" if any(k in low for k in _SOFTWARE_RENDERERS) else "")


def read_ess_speedup(path: str | os.PathLike) -> list[dict]:
    """``mvr bench --ess both``'s ess_speedup.csv: size, mode, speed-up (NaN for n/a)."""
    path, header, rows = _read_table(path, ["size", "mode", "speedup"])
    i_size, i_mode, i_sp = header.index("size"), header.index("mode"), header.index("speedup")
    out = []
    for n, r in rows:
        out.append({"size": r[i_size].strip(), "mode": r[i_mode].strip(),
                    "speedup": _number(path, n, "speedup", r[i_sp], missing_ok=True)})
    return out


def pareto_front(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated points (minimising both), sorted by x."""
    order = np.lexsort((y, x))
    front, best = [], math.inf
    for i in order:
        if y[i] < best:
            front.append(int(i))
            best = y[i]
    return np.array(front, dtype=np.int64)


# -------------------------------------------------------------------------------- shared helpers

def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _check_png(out_png) -> Path:
    out_png = Path(out_png)
    if out_png.suffix.lower() != ".png":
        raise DatasetError(out_png, "output", "a .png file name", out_png.name)
    return out_png


def _save(fig, out_png: Path) -> None:
    plt = _pyplot()
    try:
        with atomic_path(out_png) as tmp:
            # The figure's own dpi and no bbox cropping: the label placement was computed in these pixels.
            fig.savefig(tmp, format="png", dpi=fig.dpi)
    finally:
        plt.close(fig)


def _overlap(a, b) -> bool:
    """Boxes (x0, y0, x1, y1) that share more than a touching edge."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _box_tuple(bb) -> tuple[float, float, float, float]:
    return (float(bb.x0), float(bb.y0), float(bb.x1), float(bb.y1))


def label_boxes(fig, gid: str = LABEL_GID) -> list[tuple[str, tuple[float, float, float, float]]]:
    """(text, (x0, y0, x1, y1) in display pixels) of every label placed by ``place_labels`` (or of
    the value labels, ``gid=VALUE_GID``), measured on the drawn figure: its background box where it
    has one, else the text's extent (a leader line is not part of the box)."""
    from matplotlib.text import Text

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        for t in ax.texts:
            if t.get_gid() != gid or not t.get_visible():
                continue
            patch = t.get_bbox_patch()
            bb = patch.get_window_extent(renderer) if patch is not None else Text.get_window_extent(t, renderer)
            out.append((t.get_text(), _box_tuple(bb)))
    return out


# 8 directions (unit vector, ha, va), preferred first: right of the point, then above / below it.
_DIRECTIONS = [((1, 0), "left", "center"), ((0.7, 0.7), "left", "bottom"), ((0.7, -0.7), "left", "top"),
               ((0, 1), "center", "bottom"), ((0, -1), "center", "top"), ((-1, 0), "right", "center"),
               ((-0.7, 0.7), "right", "bottom"), ((-0.7, -0.7), "right", "top")]


def place_labels(ax, xs, ys, texts, *, order, fontsize: float = 7.0, weights=None, colors=None,
                 radii=None, point_radius_px: float = 5.0, segments=()) -> dict:
    """Labels the points (xs[i], ys[i]) with texts[i], visiting the indices of ``order`` in turn.

    ``radii``: per index, the candidate distances (points) from the point to the label, nearest
    first; beyond the first a thin leader line joins label and point. Each label takes the first
    candidate whose box (the renderer's text extent plus the background padding) lies inside the
    axes and overlaps neither a label placed before nor any of the points (a square of half-side
    ``point_radius_px``, one value or one per point, around each of xs, ys); with no such candidate
    the point stays unlabelled.
    ``segments``: horizontal or vertical lines ((x0, y0), (x1, y1)) in data coordinates (e.g. a step
    line) that labels must not cover either. Deterministic. The axes' limits and the figure layout
    must be final (they fix the pixels).
    Returns {"placed": [indices], "skipped": [indices], "boxes": {index: (x0, y0, x1, y1)}}.
    """
    from matplotlib.text import Text

    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    px_per_pt = fig.dpi / 72.0
    pts = ax.transData.transform(np.column_stack([np.asarray(xs, float), np.asarray(ys, float)]))
    axbox = ax.get_window_extent(renderer)
    inner = (axbox.x0 + 2, axbox.y0 + 2, axbox.x1 - 2, axbox.y1 - 2)
    rs = np.broadcast_to(np.asarray(point_radius_px, float), (len(pts),))
    point_boxes = [(p[0] - r, p[1] - r, p[0] + r, p[1] + r) for p, r in zip(pts, rs)]
    for a, b in segments:  # an axis-aligned line is a box 1 px thick
        (ax0, ay0), (ax1, ay1) = ax.transData.transform(np.array([a, b], float))
        point_boxes.append((min(ax0, ax1) - 0.5, min(ay0, ay1) - 0.5, max(ax0, ax1) + 0.5, max(ay0, ay1) + 0.5))
    pad_pt = 0.15 * fontsize  # boxstyle "square,pad=0.15" is in units of the font size
    placed, skipped, boxes = [], [], {}
    taken: list[tuple[float, float, float, float]] = []
    for i in order:
        weight = weights[i] if weights else "normal"
        # The renderer's extent of the text as a Text lays it out (line height, descent), plus the
        # background box's padding on every side: the box the drawn label will have.
        probe = ax.text(0, 0, texts[i], fontsize=fontsize, fontweight=weight, transform=None)
        ext = Text.get_window_extent(probe, renderer)
        probe.remove()
        pad = pad_pt * px_per_pt
        w, h = ext.width + 2 * pad, ext.height + 2 * pad
        choice = None
        for k, rad in enumerate(radii[i] if radii else (6.0,)):
            for (ux, uy), ha, va in _DIRECTIONS:
                ox, oy = ux * rad * px_per_pt, uy * rad * px_per_pt
                ax_ = pts[i][0] + ox
                ay_ = pts[i][1] + oy
                # ha / va align the text's extent at the anchor; the padding grows it on every side
                x0 = ax_ - pad if ha == "left" else ax_ - w + pad if ha == "right" else ax_ - w / 2
                y0 = ay_ - pad if va == "bottom" else ay_ - h + pad if va == "top" else ay_ - h / 2
                box = (x0, y0, x0 + w, y0 + h)
                if box[0] < inner[0] or box[1] < inner[1] or box[2] > inner[2] or box[3] > inner[3]:
                    continue
                # 1 px of air around each box, so rounding in the drawn text cannot make them touch
                grown = (box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1)
                if any(_overlap(grown, t) for t in taken) or any(_overlap(grown, p) for p in point_boxes):
                    continue
                choice = (ux * rad, uy * rad, ha, va, k > 0, box)
                break
            if choice:
                break
        if choice is None:
            skipped.append(i)
            continue
        dx, dy, ha, va, leader, box = choice
        ax.annotate(texts[i], (xs[i], ys[i]), xytext=(dx, dy), textcoords="offset points", ha=ha, va=va,
                    fontsize=fontsize, fontweight=weight, color=colors[i] if colors else "black", gid=LABEL_GID,
                    bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.75),
                    arrowprops=dict(arrowstyle="-", lw=0.6, color="0.45", shrinkA=0, shrinkB=3) if leader else None,
                    annotation_clip=False, zorder=5)
        taken.append(box)
        placed.append(i)
        boxes[i] = box
    return {"placed": placed, "skipped": skipped, "boxes": boxes}


def _nice_symlog_threshold(v: float) -> float:
    return 10.0 ** math.floor(math.log10(v))


# ---------------------------------------------------------------------------------- Pareto (generic)

def plot_pareto(csv_path, out_png, *, x: str = "ms_per_frame", y: str = "error", label: str = "config",
                group: str | None = "mode", title: str | None = None, log_x: bool = False, log_y: bool = False,
                dpi: int = 120) -> dict:
    plt = _pyplot()
    out_png = _check_png(out_png)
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
    _save(fig, out_png)
    return {"points": len(b["x"]), "front": [b["label"][i] for i in front]}


# ------------------------------------------------------------------------------------ mvr bench

_ESS_STYLE = {"on": ("o", "ESS on"), "off": ("o", "ESS off"), "n/a": ("s", "no ESS in this mode")}


def _fmt_ratio(v: float) -> str:
    return f"{v:.3g}×" if v < 10 else f"{v:.0f}×"


def _lollipops(ax, rows, *, xlabel: str, log: bool) -> list:
    """One horizontal row per entry of ``rows`` (dicts: y, value, colour, marker, filled, text): a
    stem from 1 to the value, the dot, the value written on the far side of the dot."""
    texts = []
    ax.axvline(1.0, color="0.25", lw=1.0, ls="--", zorder=1)
    for r in rows:
        v = r["value"]
        if not math.isfinite(v):
            texts.append(ax.text(1.0, r["y"], "  " + r.get("missing", "n/a"), ha="left", va="center", fontsize=8,
                                 color="0.35", style="italic", gid=VALUE_GID))
            continue
        ax.plot([1.0, v], [r["y"], r["y"]], color=r["colour"], lw=1.6, alpha=0.7, zorder=2)
        ax.plot([v], [r["y"]], marker=r["marker"], ms=7, color=r["colour"], zorder=3,
                mfc=r["colour"] if r["filled"] else "white", mew=1.5)
        right = v >= 1.0
        texts.append(ax.annotate(_fmt_ratio(v), (v, r["y"]), xytext=(6 if right else -6, 0),
                                 textcoords="offset points", ha="left" if right else "right", va="center",
                                 fontsize=8, gid=VALUE_GID))
    if log:
        from matplotlib.ticker import NullFormatter

        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())  # labelled minor ticks collide ("3×10⁻¹4×10⁻¹")
    ax.set_xlabel(xlabel)
    ax.grid(True, axis="x", alpha=0.3)
    return texts


def _fit_xlim(fig, ax, texts, values, log: bool) -> None:
    """x limits that hold every dot, the reference line at 1 and every value text."""
    vals = [v for v in values if math.isfinite(v) and v > 0] + [1.0]
    lo, hi = min(vals), max(vals)
    if log:
        lo, hi = lo / 1.15, hi * 1.15
    else:
        lo, hi = 0.0, hi * 1.05  # ratios: a linear axis starts at 0
    ax.set_xlim(lo, hi)
    # Widen until the texts fit: each pass measures them in pixels and converts back to data.
    for _ in range(4):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        axbox = ax.get_window_extent(renderer)
        need_l = max([axbox.x0 - t.get_window_extent(renderer).x0 for t in texts] + [0]) + 4
        need_r = max([t.get_window_extent(renderer).x1 - axbox.x1 for t in texts] + [0]) + 4
        if need_l <= 4 and need_r <= 4:
            return
        frac_l, frac_r = need_l / axbox.width, need_r / axbox.width
        a, b = ax.get_xlim()
        if log:
            la, lb = math.log10(a), math.log10(b)
            span = lb - la
            ax.set_xlim(10 ** (la - frac_l * span * 1.1), 10 ** (lb + frac_r * span * 1.1))
        else:
            span = b - a
            ax.set_xlim(max(0.0, a - frac_l * span * 1.1) if a >= 0 else a - frac_l * span * 1.1,
                        b + frac_r * span * 1.1)


def _wants_log(values) -> bool:
    """A log axis when the finite positive values (and 1, the baseline) span more than 10x."""
    fin = [v for v in values if math.isfinite(v) and v > 0] + [1.0]
    return max(fin) / min(fin) > 10


def plot_bench(csv_path, out_png, *, ess_csv=None, title: str | None = None, dpi: int = 120) -> dict:
    """The figure of ``mvr bench`` (see the module docstring). ``ess_csv``: None = ess_speedup.csv
    beside ``csv_path`` when it exists, False = no ESS panel, else the file (which must exist)."""
    plt = _pyplot()
    from matplotlib.lines import Line2D

    out_png = _check_png(out_png)
    b = read_bench(csv_path)
    if ess_csv is None:
        sibling = Path(csv_path).with_name("ess_speedup.csv")
        ess_csv = sibling if sibling.exists() else False
    speedups = read_ess_speedup(ess_csv) if ess_csv is not False else None

    size_colour = {s: f"C{k % 10}" for k, s in enumerate(b["sizes"])}
    ess_order = {"on": 0, "off": 1, "n/a": 2, "-": 3}
    # Ratio panel rows: per mode (top to bottom in the order of the CSV), its sizes × ESS settings.
    ratio_rows, ticks, y = [], [], 0.0
    for mode in b["modes"]:
        es = sorted((e for e in b["entries"] if e["mode"] == mode),
                    key=lambda e: (b["sizes"].index(e["size"]), ess_order[e["ess"]]))
        first = y
        for e in es:
            marker, _ = _ESS_STYLE.get(e["ess"], ("o", ""))
            ratio_rows.append({"y": y, "value": e["ratio"], "colour": size_colour[e["size"]], "marker": marker,
                               "filled": e["ess"] != "off"})
            y += 1
        ticks.append(((first + y - 1) / 2, mode))
        y += 0.8
    ratio_values = [r["value"] for r in ratio_rows]
    log_ratio = _wants_log(ratio_values)

    ess_rows, ess_ticks, ey, no_ess = [], [], 0.0, []
    if speedups is not None:
        modes = list(dict.fromkeys([s["mode"] for s in speedups]))
        # A mode without empty-space skipping (every speed-up n/a) is drawn once, in the ratio panel.
        no_ess = [m for m in modes if not any(math.isfinite(s["speedup"]) for s in speedups if s["mode"] == m)]
        modes = [m for m in modes if m not in no_ess]
        sizes = list(dict.fromkeys([s["size"] for s in speedups]))
        for s in sizes:
            size_colour.setdefault(s, f"C{len(size_colour) % 10}")
        for mode in modes:
            first = ey
            for s in sorted((s for s in speedups if s["mode"] == mode), key=lambda s: sizes.index(s["size"])):
                ess_rows.append({"y": ey, "value": s["speedup"], "colour": size_colour[s["size"]], "marker": "D",
                                 "filled": True, "missing": "n/a (no empty-space skipping)"})
                ey += 1
            ess_ticks.append(((first + ey - 1) / 2, mode))
            ey += 0.8
    ess_values = [r["value"] for r in ess_rows]
    log_ess = _wants_log(ess_values)

    # Explicit layout in inches: title, ratio panel, gap (x label + next title), ESS panel, x label.
    row_in = 0.24  # per dot row: room for one line of 8 pt text with air between rows
    # The title: "mvr bench (backend)", then the renderer string wrapped (it can be 150 characters).
    head = [title] if title else ["mvr bench" + (f" ({b['backend']})" if b["backend"] else "")]
    if not title and b["renderer"]:
        head += textwrap.wrap(b["renderer"], 105)
    # The ratio panel's x label has 2 lines (the second names the GL renderer).
    top_in, gap_in, bottom_in = 0.6 + 0.19 * len(head), 1.35, 0.6 if ess_rows else 0.8
    a_r = max(1.6, y * row_in)
    a_e = max(1.2, ey * row_in) if ess_rows else 0.0
    fig_h = top_in + a_r + (gap_in + a_e if ess_rows else 0.0) + bottom_in
    fig = plt.figure(figsize=(10.0, fig_h), dpi=dpi)
    left, width = 0.12, 0.62
    ax = fig.add_axes((left, 1 - (top_in + a_r) / fig_h, width, a_r / fig_h))
    runs = f"median of {b['runs']} runs" if b["runs"] else "median"
    timer = timer_label(b["gl_renderer"])
    texts = _lollipops(ax, ratio_rows,
                       xlabel=f"time / plain 1-D TF composite of the same size ({runs}"
                              + (", log scale)" if log_ratio else ")") + f"\ntimed on {timer}", log=log_ratio)
    ax.set_yticks([t for t, _ in ticks], [m for _, m in ticks])
    ax.set_ylim(y - 1.1, -0.7)  # y is past the last group gap (0.8)
    ax.set_title("Render modes' time relative to the baseline (lower is faster)", fontsize=10, loc="left")
    axes = [(ax, texts, ratio_values, log_ratio)]
    handles = [Line2D([], [], ls="", marker="o", ms=7, color=size_colour[s],
                      label=s + (f" (baseline {b['baseline_ms'][s]:.3g} ms)"
                                 if math.isfinite(b["baseline_ms"].get(s, math.nan)) else ""))
               for s in b["sizes"]]
    handles.append(Line2D([], [], ls="--", lw=1.0, color="0.25", label="baseline (= 1)"))
    used_ess = {e["ess"] for e in b["entries"]}
    for key in ("on", "off", "n/a"):
        if key in used_ess and (len(used_ess) > 1 or key != "on"):
            marker, text = _ESS_STYLE[key]
            handles.append(Line2D([], [], ls="", marker=marker, ms=7, color="0.3",
                                  mfc="0.3" if key != "off" else "white", mew=1.5, label=text))
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if ess_rows:
        ax2 = fig.add_axes((left, bottom_in / fig_h, width, a_e / fig_h))
        texts2 = _lollipops(ax2, ess_rows, log=log_ess,
                            xlabel="ESS speed-up: median ESS off / median ESS on (higher is better"
                                   + (", log scale)" if log_ess else ")"))
        ax2.set_yticks([t for t, _ in ess_ticks], [m for _, m in ess_ticks])
        ax2.set_ylim(ey - 1.1, -0.7)
        ax2.set_title("Empty-space skipping speed-up per image size", fontsize=10, loc="left")
        ax2.legend(handles=[Line2D([], [], ls="", marker="D", ms=7, color=size_colour[s], label=s)
                            for s in dict.fromkeys(s["size"] for s in speedups)]
                   + [Line2D([], [], ls="--", lw=1.0, color="0.25", label="no change (= 1)")]
                   + ([Line2D([], [], ls="", label="no ESS (not drawn): " + ", ".join(no_ess))] if no_ess else []),
                   fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
        axes.append((ax2, texts2, ess_values, log_ess))
    fig.text(0.5, 1 - 0.12 / fig_h, head[0], ha="center", va="top", fontsize=11)
    for k, line in enumerate(head[1:]):
        fig.text(0.5, 1 - (0.36 + 0.19 * k) / fig_h, line, ha="center", va="top", fontsize=8.5, color="0.3")
    for a, t, v, lg in axes:
        _fit_xlim(fig, a, t, v, lg)
    info = {"modes": b["modes"], "sizes": b["sizes"], "log": log_ratio, "ess_panel": bool(ess_rows),
            "ess_modes": [m for _, m in ess_ticks], "no_ess": no_ess, "timer": timer,
            "ytick_labels": [t.get_text() for a in fig.axes for t in a.get_yticklabels()],
            "texts": [t.get_text() for t in fig.findobj(lambda o: hasattr(o, "get_text") and o.get_text())],
            "ess_log": log_ess, "value_boxes": [bx for _, bx in label_boxes(fig, VALUE_GID)]}
    _save(fig, out_png)
    return info


# ------------------------------------------------------------------------------- mvr bench-full

# Always labelled (the plugin's preset and the reference plugin's), in this order, on the front or not.
FULL_NAMED = ("default", "reference")


def full_figure(csv_path, *, x: str = "seconds_per_frame", y: str = "region_error", label: str = "config",
                group: str | None = "group", title: str | None = None, dpi: int = 120):
    """The figure of ``mvr bench-full`` (see the module docstring) and a dict: points, front (labels
    of the Pareto front, fastest first), front_points ((x, y) of those), labelled / unlabelled
    (labels), named (the FULL_NAMED configurations found), y_scale."""
    plt = _pyplot()
    b = read_benchmark(csv_path, x=x, y=y, label=label, group=group, positive_x=True)
    xs, ys, labels, groups = b["x"], b["y"], b["label"], b["group"]
    n = len(xs)
    front = pareto_front(xs, ys)
    on_front = set(front.tolist())
    named = [i for name in FULL_NAMED for i in range(n) if labels[i] == name]

    fig = plt.figure(figsize=(12.0, 7.5), dpi=dpi)
    ax = fig.add_axes((0.075, 0.09, 0.70, 0.83))
    ax.set_xscale("log")
    pos = ys[ys > 0]
    y_scale = "linear"
    if pos.size > 1 and pos.max() / pos.min() > 10:
        if (ys == 0).any():
            y_scale = "symlog"
            ax.set_yscale("symlog", linthresh=_nice_symlog_threshold(pos.min()), linscale=0.5)
        else:
            y_scale = "log"
            ax.set_yscale("log")
    markers = "osD^v<>ph*XP"
    uniq = list(dict.fromkeys(groups))
    colour = {g: f"C{k % 10}" for k, g in enumerate(uniq)}
    marker = {g: markers[k % len(markers)] for k, g in enumerate(uniq)}  # colour × marker: 110 distinct
    for g in uniq:
        sel = [i for i in range(n) if groups[i] == g and i not in on_front]
        if sel:
            ax.scatter(xs[sel], ys[sel], marker=marker[g], s=22, alpha=0.55, color=colour[g], lw=0, zorder=3)
        ax.scatter([], [], marker=marker[g], s=30, color=colour[g], label=g or "(no group)")
    if front.size:
        fx, fy = xs[front], ys[front]
        ax.step(fx, fy, where="post", color="black", lw=1.8, alpha=0.8, zorder=2, label="Pareto front")
        ax.scatter(fx, fy, marker="o", s=70, facecolor="none", edgecolor="black", lw=1.4, zorder=4,
                   label="on the front")
        for i in front:
            ax.scatter([xs[i]], [ys[i]], marker=marker[groups[i]], s=34, color=colour[groups[i]], zorder=5)
    for i in named:
        ax.scatter([xs[i]], [ys[i]], marker="*", s=140, facecolor="gold", edgecolor="black", lw=0.8, zorder=6)
    if named:
        ax.scatter([], [], marker="*", s=110, facecolor="gold", edgecolor="black", lw=0.8,
                   label=" / ".join(dict.fromkeys(labels[i] for i in named)))
    # Limits with room for labels inside the axes (log x: a factor; y: a fraction of the range).
    x_lo, x_hi = xs.min(), xs.max()
    if x_hi / x_lo < 1.5:
        x_lo, x_hi = x_lo / 1.25, x_hi * 1.25
    lx0, lx1 = math.log10(x_lo), math.log10(x_hi)
    ax.set_xlim(10 ** (lx0 - 0.06 * (lx1 - lx0)), 10 ** (lx1 + 0.22 * (lx1 - lx0)))
    if y_scale == "log":
        ly0, ly1 = math.log10(pos.min()), math.log10(pos.max())
        ax.set_ylim(10 ** (ly0 - 0.08 * (ly1 - ly0)), 10 ** (ly1 + 0.1 * (ly1 - ly0)))
    else:
        top = ys.max() if ys.max() > 0 else 1.0
        lo = -0.04 * top if y_scale == "linear" else -0.3 * _nice_symlog_threshold(pos.min())
        ax.set_ylim(lo, top * (1.12 if y_scale == "linear" else 1.6))
    ax.set_xlabel(f"{b['x_name']} (log scale; lower is faster)")
    ax.set_ylabel(f"{b['y_name']} ({y_scale + ' scale; ' if y_scale != 'linear' else ''}lower is better)")
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", axis="x", alpha=0.1)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, title=group or None,
              title_fontsize=8)
    # Labels: the named ones first (with leader lines as far as needed), then the front, fastest
    # first (leader lines allowed), then every other point, most accurate first, only close by.
    near, far = (5.0, 9.0), (8.0, 12.0, 18.0, 26.0, 40.0, 58.0, 80.0, 110.0)
    rest = sorted((i for i in range(n) if i not in on_front and i not in named), key=lambda i: (ys[i], xs[i]))
    order = named + [i for i in front.tolist() if i not in named] + rest
    radii = {i: far if (i in named or i in on_front) else near for i in range(n)}
    weights = ["bold" if i in named else "normal" for i in range(n)]
    # Marker sizes are areas in pt²: half the diameter in pixels, plus 1 px, is what a label must avoid.
    size_pt2 = [140 if i in named else 70 if i in on_front else 22 for i in range(n)]
    radius_px = [math.sqrt(a) / 2 * dpi / 72 + 1 for a in size_pt2]
    steps = []  # the front's step line: across from each point, then down to the next
    for a, b2 in zip(front[:-1].tolist(), front[1:].tolist()):
        steps += [((xs[a], ys[a]), (xs[b2], ys[a])), ((xs[b2], ys[a]), (xs[b2], ys[b2]))]
    res = place_labels(ax, xs, ys, labels, order=order, fontsize=7.5, weights=weights, radii=radii,
                       point_radius_px=radius_px, segments=steps)
    skipped = res["skipped"]
    fig.suptitle(title or f"{Path(csv_path).name}: {n} configurations, {front.size} on the Pareto front",
                 fontsize=11)
    if skipped:
        fig.text(0.075, 0.012, f"{len(skipped)} of {n} points unlabelled (no free room beside them): "
                               f"see {Path(csv_path).name}", fontsize=7.5, color="0.35")
    info = {"points": n, "front": [labels[i] for i in front], "front_points": [(float(xs[i]), float(ys[i]))
                                                                            for i in front],
            "labelled": [labels[i] for i in res["placed"]], "unlabelled": [labels[i] for i in skipped],
            "named": [labels[i] for i in named], "y_scale": y_scale}
    return fig, info


def plot_full(csv_path, out_png, **kw) -> dict:
    """Draws ``full_figure`` into ``out_png``; its info plus label_boxes ((text, box) after drawing)."""
    out_png = _check_png(out_png)
    fig, info = full_figure(csv_path, **kw)
    try:
        info["label_boxes"] = label_boxes(fig)
    except BaseException:
        _pyplot().close(fig)
        raise
    _save(fig, out_png)
    return info
