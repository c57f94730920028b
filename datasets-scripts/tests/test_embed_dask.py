"""mvr-embed --dask: the placement over a dask.distributed cluster equals the serial one (same seed,
same chunks), bitwise, for openTSNE's transform and the k-NN median; bad addresses are errors."""
from __future__ import annotations

import logging

import numpy as np
import pytest

from conftest import blob_features
from mvr_datasets.embed import EmbedOptions, embed_features

FAST = dict(n_iter=150, early_exaggeration_iter=75, quiet=True, max_points=300, place_chunk=250, seed=5)


@pytest.fixture(scope="module")
def scheduler():
    """A real two-process cluster, reached by its address (the path of `--dask ADDRESS`)."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def points():
    centres = np.array([[0] * 6, [5] * 6, [0, 5] * 3], dtype=float)
    x, _ = blob_features(500, centres, np.random.default_rng(7))
    return x  # 1500 points: 300 fitted, 1200 placed in 5 chunks


@pytest.mark.parametrize("placement", ["transform", "knn"])
def test_dask_placement_equals_serial(points, scheduler, placement):
    serial = embed_features(points, None, EmbedOptions(placement=placement, **FAST))
    dist = embed_features(points, None, EmbedOptions(placement=placement, dask=scheduler, **FAST))
    assert serial.n_placed == dist.n_placed == 1200 and "on dask" in dist.method
    assert np.array_equal(serial.embedding, dist.embedding)
    # most placed points are new positions, not copies of the 300 fitted ones (k-NN medians of the
    # same neighbours coincide, so not all)
    assert np.unique(dist.embedding, axis=0).shape[0] > 1300


def test_cli_dask_local_cluster_matches_serial(tmp_path, blob_volume, capsys):
    from mvr_datasets.cli import embed_main
    from mvr_datasets.volume import write_nifti

    vol, _ = blob_volume
    write_nifti(vol, tmp_path / "v.nii")
    common = [str(tmp_path / "v.nii"), "--no-scene", "--iterations", "100", "--max-points", "300",
              "--place-chunk", "300"]
    assert embed_main(common + ["-q", "--embedding", str(tmp_path / "serial.npy")]) == 0
    assert embed_main(common + ["--embedding", str(tmp_path / "dask.npy"), "--dask", "--dask-workers", "1"]) == 0
    err = capsys.readouterr().err
    assert "LocalCluster with 1 worker" in err and "placing the points not fitted (t-SNE transform on dask): 100 % (900 of 900 voxel values, 3 of 3 chunks)" in err
    assert np.array_equal(np.load(tmp_path / "serial.npy"), np.load(tmp_path / "dask.npy"))


def test_bad_scheduler_address_and_options(tmp_path, blob_volume, capsys, monkeypatch):
    from mvr_datasets import embed_dask
    from mvr_datasets.cli import embed_main
    from mvr_datasets.volume import write_nifti

    monkeypatch.setattr(embed_dask, "CONNECT_TIMEOUT_S", 1)
    vol, _ = blob_volume
    write_nifti(vol, tmp_path / "v.nii")
    base = [str(tmp_path / "v.nii"), "-q", "--embedding", str(tmp_path / "e.npy"), "--no-scene",
            "--iterations", "50", "--max-points", "300"]
    assert embed_main(base + ["--dask", "tcp://127.0.0.1:9"]) == 2
    assert "--dask: expected the address of a running dask scheduler" in capsys.readouterr().err
    assert embed_main(base + ["--dask", "tcp://127.0.0.1:9", "--dask-workers", "2"]) == 2
    assert "--dask-workers: expected no value with a scheduler ADDRESS" in capsys.readouterr().err
    assert embed_main(base + ["--dask", "--place-chunk", "0"]) == 2
    assert "--place-chunk: expected an integer >= 1" in capsys.readouterr().err
    assert not (tmp_path / "e.npy").exists()
