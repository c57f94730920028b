"""Real multivariate volumes shipped inside Python packages, converted, embedded and written as
mvr scenes by one call (``mvr-datasets realdata --out DIR``).

  small_64D   dipy   dipy/data/files/small_64D.nii      diffusion MRI, 10x10x10 voxels, 65 values (b0 + 64 directions)
  small_101D  dipy   dipy/data/files/small_101D.nii.gz  diffusion MRI, 6x10x10 voxels, 102 values
  fmri1       nitime nitime/data/fmri1.nii.gz           BOLD fMRI, 10x10x18 voxels, 40 time points (TR 1.35 s)

(nitime also ships fmri2.nii.gz, a second run of the same size.) The files are found through the
packages' installed-file metadata, so neither package is imported. Every dataset: NIfTI → float32,
all-zero voxels masked (none in these three), per-channel z-score, seeded t-SNE (openTSNE, exact
neighbours below 1000 points / Annoy above, Barnes–Hut, 1 thread), default TF from k-means
clusters. Output per dataset in DIR/NAME/: volume.nii, embedding.npy, [mask.npy], scene.json —
written as one atomic group. Deterministic: the same seed gives byte-identical files, also across
BLAS kernels (embed.py: the t-SNE start is computed without BLAS; measured: byte-identical with
OPENBLAS_CORETYPE=Katmai, Haswell and SkylakeX). tests/render/data/realdata holds the output of the
pinned environment (datasets-scripts/requirements.lock) at seed 0; the CTest test
datasets_realdata_matches_committed checks, with ``--compare``, that it is reproduced exactly.
"""
from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from .atomic import AtomicGroup, atomic_open
from .convert_nifti import read_nifti
from .default_tf import TfOptions, default_tf
from .embed import EmbedOptions, embed_features
from .errors import DatasetError, log
from .prepare import prepare
from .scene import build_scene, dumps
from .volume import embedding_array, mask_array, save_npy, write_nifti


@dataclass(frozen=True)
class RealDataset:
    name: str
    package: str
    relpath: str
    description: str
    size: tuple[int, int, int]
    dims: int


DATASETS = (
    RealDataset("small_64D", "dipy", "dipy/data/files/small_64D.nii",
                "dipy diffusion MRI (b0 + 64 gradient directions)", (10, 10, 10), 65),
    RealDataset("small_101D", "dipy", "dipy/data/files/small_101D.nii.gz",
                "dipy diffusion MRI (102 volumes)", (6, 10, 10), 102),
    RealDataset("fmri1", "nitime", "nitime/data/fmri1.nii.gz",
                "nitime BOLD fMRI run 1 (40 time points, TR 1.35 s)", (10, 10, 18), 40),
)


def locate(ds: RealDataset) -> Path:
    """Path of a data file inside an installed distribution (without importing it)."""
    try:
        dist = metadata.distribution(ds.package)
    except metadata.PackageNotFoundError:
        raise DatasetError(None, f"package {ds.package}", f"{ds.package} installed (it ships {ds.relpath}); "
                           "run cmake/setup-venv.sh", "not installed") from None
    p = Path(str(dist.locate_file(ds.relpath)))
    if not p.is_file():
        raise DatasetError(p, "file", f"{ds.relpath} inside {ds.package} {dist.version}", "missing")
    return p


def build_dataset(ds: RealDataset, out_dir: Path, *, method: str = "tsne", seed: int = 0, threads: int = 1,
                  mode: str = "embedded", quiet: bool = False) -> dict:
    src = locate(ds)
    t0 = time.perf_counter()
    vol = read_nifti(src)
    if vol.size != ds.size or vol.dims != ds.dims:
        raise DatasetError(src, "dim", f"{ds.size} x {ds.dims}", f"{vol.size} x {vol.dims}")
    prep, bg, prep_rep = prepare(vol, normalisation="zscore", mask_zero=True)
    t_load = time.perf_counter() - t0
    log(f"realdata {ds.name}: {vol.describe()} from {src} ({vol.meta.get('input_dtype')}); {prep_rep.text()}",
        quiet=quiet)
    opts = EmbedOptions(method=method, seed=seed, threads=threads, quiet=quiet, progress_every=250)
    res = embed_features(prep.features(), bg, opts, source=src)
    tf = default_tf(res.embedding, bg, TfOptions(seed=seed), size=vol.size)
    d = out_dir / ds.name
    vol_p, emb_p, mask_p, scene_p = d / "volume.nii", d / "embedding.npy", d / "mask.npy", d / "scene.json"
    with AtomicGroup() as g:
        write_nifti(prep, g.path(vol_p))
        save_npy(g.path(emb_p), embedding_array(res.embedding, prep.n_voxels))
        have_mask = bool(bg.any())
        if have_mask:
            save_npy(g.path(mask_p), mask_array(bg))
        scene = build_scene(scene_p, volume=vol_p, embedding=emb_p, mask=mask_p if have_mask else None,
                            name=f"{ds.name}: {ds.description}", tf=tf, mode=mode)
        with open(g.path(scene_p), "w", encoding="utf-8") as f:
            f.write(dumps(scene))
        g.commit()
    # A mask of an earlier run goes only once the new scene (which no longer names it) is in place.
    if not have_mask and mask_p.exists():
        mask_p.unlink()
    w, h, z = vol.size
    info = {
        "name": ds.name, "source": f"{ds.package} {metadata.version(ds.package)}: {ds.relpath}",
        "size": [w, h, z], "values": vol.dims, "voxels": vol.n_voxels, "background": int(bg.sum()),
        "unique": res.n_unique, "method": res.method, "seed": seed, "regions": len(tf.regions),
        "silhouette": round(tf.silhouette, 4), "load_s": round(t_load, 3),
        "embed_s": round(res.seconds, 3), "embed_cpu_s": round(res.cpu_seconds, 3), "scene": str(scene_p),
    }
    log(f"realdata {ds.name}: {len(tf.regions)} regions (silhouette {tf.silhouette:.3f}); "
        f"embedding {res.seconds:.1f} s -> {scene_p}", quiet=quiet)
    return info


def build_all(out_dir: str | os.PathLike, *, names=None, method: str = "tsne", seed: int = 0, threads: int = 1,
              mode: str = "embedded", quiet: bool = False) -> list[dict]:
    out_dir = Path(out_dir)
    chosen = list(DATASETS)
    if names:
        known = {d.name: d for d in DATASETS}
        for n in names:
            if n not in known:
                raise DatasetError(None, "--only", "one of " + ", ".join(known), repr(n))
        chosen = [known[n] for n in names]
    infos = [build_dataset(ds, out_dir, method=method, seed=seed, threads=threads, mode=mode, quiet=quiet)
             for ds in chosen]
    # timings differ from run to run, so they go to a separate report, not into the scenes
    with atomic_open(out_dir / "realdata-report.json", "w", encoding="utf-8") as f:
        json.dump({"datasets": infos}, f, indent=2)
        f.write("\n")
    return infos


def compare_with(out_dir: str | os.PathLike, ref_dir: str | os.PathLike, names: list[str]) -> list[str]:
    """The files of the data sets `names` that differ between two realdata folders (byte for byte;
    an embedding that differs is reported with its largest coordinate difference)."""
    diffs = []
    for name in names:
        a, b = Path(out_dir) / name, Path(ref_dir) / name
        files = sorted({p.name for p in a.iterdir()} | ({p.name for p in b.iterdir()} if b.is_dir() else set()))
        for f in files:
            pa, pb = a / f, b / f
            if not pa.is_file() or not pb.is_file():
                diffs.append(f"{name}/{f}: only in {a if pa.is_file() else b}")
            elif pa.read_bytes() != pb.read_bytes():
                what = ""
                if f == "embedding.npy":
                    ea, eb = np.load(pa), np.load(pb)
                    if ea.shape == eb.shape:
                        what = f" (largest coordinate difference {float(np.abs(ea - eb).max()):.4g})"
                diffs.append(f"{name}/{f}: {pa} differs from {pb}{what}")
    return diffs


def report_table(infos: list[dict]) -> str:
    rows = [("dataset", "size", "values", "voxels", "regions", "embed s", "embed CPU s")]
    for i in infos:
        rows.append((i["name"], "x".join(str(s) for s in i["size"]), str(i["values"]), str(i["voxels"]),
                     str(i["regions"]), f"{i['embed_s']:.2f}", f"{i['embed_cpu_s']:.2f}"))
    wid = [max(len(r[c]) for r in rows) for c in range(len(rows[0]))]
    return "\n".join("  ".join(v.ljust(wid[c]) for c, v in enumerate(r)) for r in rows)


def _compare_main(argv: list[str]) -> int:
    """python -m mvr_datasets.realdata --compare OUT_DIR REF_DIR NAME...: the CTest check."""
    if len(argv) < 4 or argv[0] != "--compare":
        print("usage: python -m mvr_datasets.realdata --compare OUT_DIR REF_DIR NAME...", file=sys.stderr)
        return 2
    diffs = compare_with(argv[1], argv[2], argv[3:])
    print("\n".join(diffs) if diffs else f"identical: {', '.join(argv[3:])} in {argv[1]} and {argv[2]}")
    return 1 if diffs else 0


if __name__ == "__main__":
    raise SystemExit(_compare_main(sys.argv[1:]))
