"""Command-line entry points: mvr-convert, mvr-prepare, mvr-embed, mvr-plot, mvr-datasets.

Every command exits 0 on success, 2 on a DatasetError (a message naming the file, the field and
what was expected, on stderr) and writes its outputs atomically (nothing half-written on error).
"""
from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path

from . import __version__
from .errors import DatasetError, log


def _cli(prog: str):
    def deco(fn):
        @functools.wraps(fn)
        def wrapper(argv=None) -> int:
            try:
                return int(fn(argv) or 0)
            except DatasetError as e:
                print(f"{prog}: error: {e}", file=sys.stderr)
                return 2
            except KeyboardInterrupt:
                print(f"{prog}: interrupted", file=sys.stderr)
                return 130
        return wrapper
    return deco


def _index_arg(items: list[str] | None, opt: str) -> dict[str, int]:
    out: dict[str, int] = {}
    for it in items or []:
        k, sep, v = it.partition("=")
        if not sep or not k.strip():
            raise DatasetError(None, opt, "NAME=INDEX", repr(it))
        try:
            out[k.strip()] = int(v)
        except ValueError:
            raise DatasetError(None, opt, "an integer index in NAME=INDEX", repr(it)) from None
    return out


def _floats(spec: str, n: int, opt: str) -> list[float]:
    try:
        vals = [float(v) for v in spec.split(",")]
    except ValueError:
        raise DatasetError(None, opt, f"{n} comma-separated numbers", repr(spec)) from None
    if len(vals) != n:
        raise DatasetError(None, opt, f"{n} comma-separated numbers", repr(spec))
    return vals


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")


def _add_sub(sub, name: str, **kw) -> argparse.ArgumentParser:
    """A subcommand that takes -q after its name too (SUPPRESS: absent, it keeps the top level's)."""
    sp = sub.add_parser(name, **kw)
    sp.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS, help="no progress output")
    return sp


# ------------------------------------------------------------------------------------- convert

class _RoiOption(argparse.Action):
    """--roi / --crop (one value); remembers which spelling was used, for the error messages."""

    def __call__(self, parser, namespace, values, option_string=None):
        namespace.crop = values
        namespace.roi_option = option_string


def _pyramid_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--level", type=int, default=0, help="pyramid level, 0 = full resolution")
    p.add_argument("--channels", help="channel names (OME) or indices, comma-separated")
    p.add_argument("--roi", "--crop", dest="crop", action=_RoiOption, metavar="X0:X1,Y0:Y1,Z0:Z1",
                   help="region in the voxels of --roi-level (half-open; an empty range = all); only the "
                        "chunks / tiles it meets are read")
    p.add_argument("--roi-level", type=int, help="the level whose voxels --roi counts (default: --level), e.g. "
                   "a box drawn on a coarse level, read at full resolution")
    p.set_defaults(roi_option="--roi")


@_cli("mvr-convert")
def convert_main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="mvr-convert", description="Convert a multivariate volume or point cloud "
                                "to NIfTI-1 float32 (X,Y,Z,D), the volume format mvr reads.")
    _common(p)
    sub = p.add_subparsers(dest="fmt", required=True, metavar="FORMAT")

    n = _add_sub(sub, "nifti", help="NIfTI 3-D/4-D/5-D → float32 NIfTI (dtype/endianness normalised)")
    n.add_argument("input")
    n.add_argument("output", help=".nii or .nii.gz")
    n.add_argument("--channels", help="comma-separated channel names or indices (default: all)")

    t = _add_sub(sub, "tiff", aliases=["ome-tiff"],
                 help="multichannel TIFF / OME-TIFF (pyramid) / ImageJ z-stack; ome-tiff: OME-TIFF only")
    t.add_argument("input")
    t.add_argument("output")
    t.add_argument("--series", type=int, default=0, help="image series (default 0)")
    _pyramid_args(t)
    t.add_argument("--axes", help="relabel the series axes, e.g. ZCYX for a plain page stack")
    t.add_argument("--index", action="append", metavar="AXIS=I", help="pick one entry of an extra axis (T=0)")
    t.add_argument("--lenient", action="store_true", help="accept damaged files (read what tifffile can)")

    z = _add_sub(sub, "ome-zarr", help="OME-Zarr (NGFF 0.4 / 0.5) multiscale image: a level, a region, channels")
    z.add_argument("input", help="the image's folder (or a bioformats2raw root: see --series)")
    z.add_argument("output")
    z.add_argument("--series", type=int, default=0, help="image of a bioformats2raw layout (default 0)")
    _pyramid_args(z)
    z.add_argument("--index", action="append", metavar="AXIS=I", help="pick one entry of an extra axis (t=0)")

    c = _add_sub(sub, "netcdf", help="NetCDF variables on one 3-D grid, one variable per value dimension")
    c.add_argument("input")
    c.add_argument("output")
    c.add_argument("--variables", help="comma-separated variable names (default: all data variables on one grid)")
    c.add_argument("--dims", help="the NetCDF dimensions that are x,y[,z] (default: last = x)")
    c.add_argument("--index", action="append", metavar="DIM=I", help="pick one entry of another dimension (time=0)")
    c.add_argument("--fill-missing", type=float, help="replace missing (_FillValue) values by this number")

    q = _add_sub(sub, "points", help="point cloud (CSV or AnnData .h5ad) voxelised by per-voxel mean")
    q.add_argument("input")
    q.add_argument("output")
    q.add_argument("--grid", required=True, help="W,H,Z voxels (W,H for a 2-D grid)")
    q.add_argument("--xyz", help="position columns (CSV default x,y,z; .h5ad: obs columns instead of --obsm)")
    q.add_argument("--values", help="value columns / var names (default: all other CSV columns, all of X)")
    q.add_argument("--obsm", help=".h5ad: obsm key with the coordinates (default spatial)")
    q.add_argument("--layer", help=".h5ad: take values from layers/LAYER instead of X")
    q.add_argument("--bounds", help="xmin,ymin,zmin,xmax,ymax,zmax (default: the points' min/max)")
    q.add_argument("--delimiter", help="CSV delimiter (default: detected , ; tab or whitespace)")
    q.add_argument("--empty-mask", help="also write the empty voxels as a .npy uint8 mask (1 = empty)")
    a = p.parse_args(argv)
    if a.fmt == "nifti":
        from .convert_nifti import convert_nifti

        vol = convert_nifti(a.input, a.output, channels=a.channels)
    elif a.fmt in ("tiff", "ome-tiff"):
        from .convert_tiff import convert_tiff

        vol = convert_tiff(a.input, a.output, series=a.series, level=a.level, channels=a.channels, crop=a.crop,
                           axes=a.axes, index=_index_arg(a.index, "--index"), lenient=a.lenient,
                           quiet=a.quiet, roi_level=a.roi_level, require_ome=a.fmt == "ome-tiff",
                           roi_option=a.roi_option)
    elif a.fmt == "ome-zarr":
        from .convert_omezarr import convert_ome_zarr

        vol = convert_ome_zarr(a.input, a.output, level=a.level, roi=a.crop, roi_level=a.roi_level,
                               channels=a.channels, index=_index_arg(a.index, "--index"), series=a.series,
                               quiet=a.quiet)
    elif a.fmt == "netcdf":
        from .convert_netcdf import convert_netcdf

        vol = convert_netcdf(a.input, a.output, variables=a.variables, dims=a.dims,
                             index=_index_arg(a.index, "--index"), fill_missing=a.fill_missing, quiet=a.quiet)
    else:
        from .voxelize import convert_points, parse_grid

        bounds = None
        if a.bounds:
            b = _floats(a.bounds, 6, "--bounds")
            bounds = (b[:3], b[3:])
        kw = {"values": a.values, "delimiter": a.delimiter, "obsm": a.obsm, "layer": a.layer}
        if a.xyz is not None:
            kw["xyz"] = a.xyz
        vol, _, _ = convert_points(a.input, a.output, parse_grid(a.grid, a.input), bounds=bounds,
                                   empty_mask=a.empty_mask, quiet=a.quiet, **kw)
    log(f"mvr-convert: wrote {a.output}: {vol.describe()}, channels {', '.join(vol.names())}", quiet=a.quiet)
    return 0


# ------------------------------------------------------------------------------------- prepare

@_cli("mvr-prepare")
def prepare_main(argv=None) -> int:
    from .prepare import NORMALISATIONS

    p = argparse.ArgumentParser(prog="mvr-prepare", description="Select channels, normalise them and compute "
                                "a background mask.")
    _common(p)
    p.add_argument("input", help="volume (.nii/.nii.gz, e.g. from mvr-convert)")
    p.add_argument("output", help="prepared volume (.nii/.nii.gz, float32)")
    p.add_argument("--channels", help="comma-separated channel names or indices (default: all)")
    p.add_argument("--normalise", "--normalize", dest="normalise", choices=NORMALISATIONS, default="zscore",
                   help="per-channel normalisation (default zscore)")
    p.add_argument("--cofactor", type=float, default=5.0, help="arcsinh cofactor (default 5)")
    p.add_argument("--mask-zero", action="store_true", help="mask voxels whose selected values are all 0")
    p.add_argument("--threshold", type=float, help="mask voxels whose statistic is below this value")
    p.add_argument("--threshold-on", default="max", help="max | mean | sum | channel:NAME (default max)")
    p.add_argument("--mask-in", help="existing .npy mask to add (e.g. --empty-mask of mvr-convert points)")
    p.add_argument("--mask-out", help="write the background mask here (.npy uint8, 1 = background)")
    a = p.parse_args(argv)
    from .atomic import AtomicGroup
    from .convert_nifti import read_nifti
    from .prepare import prepare
    from .volume import mask_array, read_mask, require_npy, save_npy, write_nifti

    if a.mask_out:
        require_npy(a.mask_out, "--mask-out")
    vol = read_nifti(a.input)
    for note in vol.meta.get("notes", []):
        log(f"mvr-prepare: {a.input}: {note}", quiet=a.quiet)
    mask_in = read_mask(a.mask_in, vol.size) if a.mask_in else None
    out, bg, rep = prepare(vol, channels=a.channels, normalisation=a.normalise, cofactor=a.cofactor,
                           mask_zero=a.mask_zero, threshold=a.threshold, statistic=a.threshold_on, mask_in=mask_in)
    if bg.any() and not a.mask_out:
        log("mvr-prepare: note: voxels are masked but --mask-out is not given; the mask is not saved", quiet=a.quiet)
    with AtomicGroup() as g:
        write_nifti(out, g.path(a.output))
        if a.mask_out:
            save_npy(g.path(a.mask_out), mask_array(bg))
        g.commit()
    log(f"mvr-prepare: wrote {a.output}: {out.describe()}; {rep.text()}", quiet=a.quiet)
    return 0


# --------------------------------------------------------------------------------------- embed

@_cli("mvr-embed")
def embed_main(argv=None) -> int:
    from .embed import EmbedOptions
    from .scene import MODES

    d = EmbedOptions()
    p = argparse.ArgumentParser(prog="mvr-embed", description="Embed the voxels in 2-D (t-SNE or UMAP) and write "
                                "the embedding .npy and an mvr scene with a default transfer function.")
    _common(p)
    p.add_argument("volume", help="volume (.nii/.nii.gz), e.g. from mvr-prepare")
    p.add_argument("--mask", help=".npy background mask (1 = excluded from the embedding)")
    p.add_argument("--out-dir", help="write OUT_DIR/embedding.npy and OUT_DIR/scene.json")
    p.add_argument("--embedding", help="embedding output path (.npy; overrides --out-dir)")
    p.add_argument("--scene", help="scene output path (.json; overrides --out-dir)")
    p.add_argument("--no-scene", action="store_true", help="only write the embedding")
    p.add_argument("--name", help="scene name (default: the volume's file name)")
    p.add_argument("--mode", choices=MODES, default="embedded", help="render mode stored in the scene")
    p.add_argument("--progress-lines", action="store_true",
                   help="also print 'progress <done>/<total> <stage>' lines on stdout (for mvr-studio; progress.py)")
    g = p.add_argument_group("embedding")
    g.add_argument("--method", choices=("tsne", "umap"), default=d.method)
    g.add_argument("--seed", type=int, default=d.seed)
    g.add_argument("--threads", type=int, default=d.threads,
                   help="threads (default 1; the result depends on it, fix it for reproducibility)")
    g.add_argument("--max-points", type=int, default=d.max_points,
                   help=f"fit at most this many unique voxels, place the rest (default {d.max_points})")
    g.add_argument("--placement", choices=("auto", "transform", "knn"), default=d.placement,
                   help="how the rest are placed: transform (t-SNE default), knn median (UMAP default)")
    g.add_argument("--knn-k", type=int, default=d.knn_k)
    g.add_argument("--dask", nargs="?", const="local", metavar="ADDRESS",
                   help="place the points that are not fitted over a dask.distributed cluster: a LocalCluster "
                        "without ADDRESS, else the scheduler at ADDRESS (tcp://host:8786); same result as "
                        "without --dask. Put it after VOLUME (or write --dask=ADDRESS)")
    g.add_argument("--dask-workers", type=int, help="LocalCluster worker processes (default: the usable cores)")
    g.add_argument("--place-chunk", type=int, help="points per placement chunk / dask task "
                   "(default 20000 transform, 50000 knn; the result depends on it)")
    g.add_argument("--tsne-gradient", choices=("auto", "bh", "fft"), default=d.tsne_gradient,
                   help="auto: Barnes-Hut below 10k points, FFT above (openTSNE's rule)")
    g.add_argument("--perplexity", type=float, default=d.perplexity)
    g.add_argument("--iterations", type=int, default=d.n_iter, help="t-SNE iterations after early exaggeration")
    g.add_argument("--neighbors", choices=("auto", "exact", "annoy", "pynndescent"), default=d.neighbors)
    g.add_argument("--umap-neighbors", type=int, default=d.umap_neighbors)
    g.add_argument("--umap-min-dist", type=float, default=d.umap_min_dist)
    t = p.add_argument_group("default transfer function")
    t.add_argument("--max-regions", type=int, default=8, help="at most this many clusters/regions (default 8)")
    t.add_argument("--region-alpha", type=float, default=None,
                   help="basic modes' alpha of every region (default: per cluster, large ones translucent)")
    t.add_argument("--interior-alpha", type=float, default=None,
                   help="diagonal of the transition matrix (default: half the region's basic alpha)")
    t.add_argument("--air-interface-alpha", type=float, default=None,
                   help="air -> material interfaces (default: 0.25 for the largest cluster ... 0.55)")
    t.add_argument("--interface-alpha", type=float, default=None,
                   help="material -> material interfaces (default: 0.3 into the largest cluster ... 0.65)")
    a = p.parse_args(argv)

    import numpy as np

    from .atomic import AtomicGroup
    from .convert_nifti import read_nifti
    from .default_tf import TfOptions, default_tf
    from .embed import embed_features
    from .scene import build_scene, dumps
    from .volume import embedding_array, read_mask, require_npy, save_npy

    import math

    # Options are checked here, with a message, not deep inside openTSNE / UMAP / sklearn.
    if not (math.isfinite(a.perplexity) and a.perplexity > 0):
        raise DatasetError(None, "--perplexity", "a finite number > 0", str(a.perplexity))
    for name, v, lo in (("--knn-k", a.knn_k, 1), ("--seed", a.seed, 0), ("--iterations", a.iterations, 1),
                        ("--umap-neighbors", a.umap_neighbors, 2), ("--threads", a.threads, 1),
                        ("--dask-workers", a.dask_workers, 1), ("--place-chunk", a.place_chunk, 1)):
        if v is not None and v < lo:
            raise DatasetError(None, name, f"an integer >= {lo}", str(v))
    if a.dask_workers is not None and a.dask not in (None, "local"):
        raise DatasetError(None, "--dask-workers", "no value with a scheduler ADDRESS (the cluster has its workers)",
                           str(a.dask_workers))
    if not (math.isfinite(a.umap_min_dist) and a.umap_min_dist >= 0):
        raise DatasetError(None, "--umap-min-dist", "a finite number >= 0", str(a.umap_min_dist))
    for name, v in (("--region-alpha", a.region_alpha), ("--interior-alpha", a.interior_alpha),
                    ("--air-interface-alpha", a.air_interface_alpha), ("--interface-alpha", a.interface_alpha)):
        if v is not None and not 0.0 <= v <= 1.0:
            raise DatasetError(None, name, "a value in [0, 1]", str(v))
    if not 1 <= a.max_regions <= 255:
        raise DatasetError(None, "--max-regions", "1..255", str(a.max_regions))
    out_dir = Path(a.out_dir) if a.out_dir else None
    emb_p = Path(a.embedding) if a.embedding else (out_dir / "embedding.npy" if out_dir else None)
    scene_p = None if a.no_scene else (Path(a.scene) if a.scene else (out_dir / "scene.json" if out_dir else None))
    if emb_p is None or (scene_p is None and not a.no_scene):
        raise DatasetError(None, "--out-dir", "an output folder (or --embedding and --scene)", "none")
    require_npy(emb_p, "--embedding")
    from . import progress

    progress.enable(a.progress_lines)
    progress.report(0, "reading the volume")
    vol = read_nifti(a.volume)
    mask = read_mask(a.mask, vol.size) if a.mask else None
    opts = EmbedOptions(method=a.method, seed=a.seed, threads=a.threads, max_points=a.max_points,
                        placement=a.placement, knn_k=a.knn_k, tsne_gradient=a.tsne_gradient, perplexity=a.perplexity,
                        n_iter=a.iterations, neighbors=a.neighbors, umap_neighbors=a.umap_neighbors,
                        umap_min_dist=a.umap_min_dist, quiet=a.quiet, dask=a.dask, dask_workers=a.dask_workers,
                        place_chunk=a.place_chunk)
    progress.report(5, "finding the unique value vectors")
    res = embed_features(vol.features(), mask, opts, source=a.volume)
    progress.report(90, "default transfer function" if scene_p is not None else "writing")
    with AtomicGroup() as grp:
        save_npy(grp.path(emb_p), embedding_array(res.embedding, vol.n_voxels))
        if scene_p is not None:
            tf = default_tf(res.embedding, mask, TfOptions(max_regions=a.max_regions, seed=a.seed,
                                                           region_alpha=a.region_alpha,
                                                           interior_alpha=a.interior_alpha,
                                                           air_interface_alpha=a.air_interface_alpha,
                                                           interface_alpha=a.interface_alpha),
                            size=vol.size)
            scene = build_scene(scene_p, volume=a.volume, embedding=emb_p, mask=a.mask,
                                name=a.name or Path(a.volume).name, tf=tf, mode=a.mode)
            with open(grp.path(scene_p), "w", encoding="utf-8") as f:
                f.write(dumps(scene))
            progress.report(95, "writing")
            log(f"mvr-embed: {len(tf.regions)} regions (k-means, silhouette {tf.silhouette:.3f})", quiet=a.quiet)
        grp.commit()
    progress.report(100, "done")
    log(f"mvr-embed: wrote {emb_p}" + (f" and {scene_p}" if scene_p else ""), quiet=a.quiet)
    return 0


# ---------------------------------------------------------------------------------------- plot

_PLOT_USAGE = """mvr-plot bench BENCH.csv [-o OUT.png] [--ess-csv FILE | --no-ess] [--title T]
       mvr-plot full BENCH_FULL.csv [-o OUT.png] [--x COL] [--y COL] [--title T]
       mvr-plot [pareto] CSV OUT.png [--x COL] [--y COL] [--label COL] [--group COL] [--log-x] [--log-y]"""


def _plot_output(a) -> str:
    return a.output or str(Path(a.csv).with_suffix(".png"))


@_cli("mvr-plot")
def plot_main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    sub = argv[0] if argv and argv[0] in ("bench", "full", "pareto") else None
    if sub == "bench":
        p = argparse.ArgumentParser(prog="mvr-plot bench", description="`mvr bench`'s bench.csv -> PNG: each "
                                    "render mode's time relative to the plain 1-D TF composite per image size, and "
                                    "the ESS speed-ups of ess_speedup.csv (beside bench.csv) when present.")
        _common(p)
        p.add_argument("csv", help="bench.csv (size,mode,ess,median_ms,...,ratio_to_baseline,...)")
        p.add_argument("-o", "--output", help=".png (default: the CSV's name with .png)")
        g = p.add_mutually_exclusive_group()
        g.add_argument("--ess-csv", help="ess_speedup.csv (default: the one beside the CSV, if any)")
        g.add_argument("--no-ess", action="store_true", help="no ESS speed-up panel")
        p.add_argument("--title")
        a = p.parse_args(argv[1:])
        from .plot import plot_bench

        out = _plot_output(a)
        info = plot_bench(a.csv, out, ess_csv=False if a.no_ess else a.ess_csv, title=a.title)
        log(f"mvr-plot: wrote {out}: {len(info['modes'])} modes, {len(info['sizes'])} sizes"
            + (", ESS speed-ups" if info["ess_panel"] else ""), quiet=a.quiet)
        return 0
    if sub == "full":
        p = argparse.ArgumentParser(prog="mvr-plot full", description="`mvr bench-full`'s bench_full.csv -> PNG: "
                                    "time per frame (log) against region error, the Pareto front highlighted, "
                                    "default and reference labelled.")
        _common(p)
        p.add_argument("csv", help="bench_full.csv (config,group,...,seconds_per_frame,...,region_error,...)")
        p.add_argument("-o", "--output", help=".png (default: the CSV's name with .png)")
        p.add_argument("--x", default="seconds_per_frame", help="time column (default seconds_per_frame)")
        p.add_argument("--y", default="region_error", help="error column (default region_error)")
        p.add_argument("--title")
        a = p.parse_args(argv[1:])
        from .plot import plot_full

        out = _plot_output(a)
        info = plot_full(a.csv, out, x=a.x, y=a.y, title=a.title)
        log(f"mvr-plot: wrote {out}: {info['points']} points, {len(info['front'])} on the Pareto front, "
            f"{len(info['unlabelled'])} unlabelled", quiet=a.quiet)
        return 0
    p = argparse.ArgumentParser(prog="mvr-plot" if sub is None else "mvr-plot pareto", usage=_PLOT_USAGE,
                                description="Benchmark CSV -> PNG. `bench` and `full` draw the figures of "
                                "`mvr bench` and `mvr bench-full` (see `mvr-plot bench --help`); the default "
                                "(`pareto`) is a Pareto plot (run time against error) of any CSV with the columns "
                                "config,mode,ms_per_frame,error (names are options).")
    _common(p)
    p.add_argument("csv")
    p.add_argument("output", help=".png")
    p.add_argument("--x", default="ms_per_frame", help="run-time column (default ms_per_frame)")
    p.add_argument("--y", default="error", help="error column (default error)")
    p.add_argument("--label", default="config", help="point label column (default config)")
    p.add_argument("--group", default="mode", help="grouping column, '' for none (default mode)")
    p.add_argument("--title")
    p.add_argument("--log-x", action="store_true")
    p.add_argument("--log-y", action="store_true")
    a = p.parse_args(argv if sub is None else argv[1:])
    from .plot import plot_pareto

    info = plot_pareto(a.csv, a.output, x=a.x, y=a.y, label=a.label, group=a.group or None, title=a.title,
                       log_x=a.log_x, log_y=a.log_y)
    log(f"mvr-plot: wrote {a.output}: {info['points']} points, Pareto front: {', '.join(info['front'])}",
        quiet=a.quiet)
    return 0


# ------------------------------------------------------------------------------------ datasets

@_cli("mvr-datasets")
def datasets_main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="mvr-datasets", description="Bundled real data sets as mvr scenes.")
    _common(p)
    sub = p.add_subparsers(dest="cmd", required=True, metavar="COMMAND")
    _add_sub(sub, "list", help="list the real data sets and where they come from")
    r = _add_sub(sub, "realdata", help="convert + embed + write scenes for all real data sets")
    r.add_argument("--out", required=True, help="output folder (one sub-folder per data set)")
    r.add_argument("--only", help="comma-separated data set names")
    r.add_argument("--method", choices=("tsne", "umap"), default="tsne")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--mode", default="embedded", help="render mode stored in the scenes")
    r.add_argument("--compare", metavar="DIR",
                   help="then check that the scenes written equal those in DIR byte for byte (e.g. the committed "
                        "tests/render/data/realdata); exit 1 naming each file that differs")
    a = p.parse_args(argv)
    from .realdata import DATASETS, build_all, compare_with, locate, report_table

    if a.cmd == "list":
        for ds in DATASETS:
            w, h, z = ds.size
            print(f"{ds.name:12s} {w}x{h}x{z} x {ds.dims:3d}  {ds.description}  [{locate(ds)}]")
        return 0
    from .scene import MODES

    if a.mode not in MODES:
        raise DatasetError(None, "--mode", " | ".join(MODES), repr(a.mode))
    names = [n.strip() for n in a.only.split(",")] if a.only else None
    infos = build_all(a.out, names=names, method=a.method, seed=a.seed, threads=a.threads, mode=a.mode,
                      quiet=a.quiet)
    print(report_table(infos))
    if a.compare:
        diffs = compare_with(a.out, a.compare, [i["name"] for i in infos])
        for d in diffs:
            print(f"differs: {d}", file=sys.stderr)
        if diffs:
            return 1
        print(f"identical to {a.compare}: " + ", ".join(i["name"] for i in infos))
    return 0


def main(argv=None) -> int:
    """python -m mvr_datasets COMMAND ... (convert | prepare | embed | plot | datasets)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    table = {"convert": convert_main, "prepare": prepare_main, "embed": embed_main, "plot": plot_main,
             "datasets": datasets_main}
    if not argv or argv[0] not in table:
        print("usage: python -m mvr_datasets {convert|prepare|embed|plot|datasets} ...", file=sys.stderr)
        return 2
    return table[argv[0]](argv[1:])
