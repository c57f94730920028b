"""Shared fixtures. Every third-party dependency is imported here at collection time, so a missing
package fails the run loudly instead of skipping tests."""
from __future__ import annotations

from pathlib import Path

import h5py  # noqa: F401
import matplotlib  # noqa: F401
import netCDF4  # noqa: F401
import nibabel  # noqa: F401
import numpy as np
import openTSNE  # noqa: F401
import pytest
import scipy  # noqa: F401
import sklearn  # noqa: F401
import tifffile  # noqa: F401
import zarr  # noqa: F401
import dask.array  # noqa: F401
import distributed  # noqa: F401

DATA = Path(__file__).parent / "data"


def no_temp_files(d: Path) -> list[Path]:
    """Leftover temporary files of the atomic writers (must be none)."""
    return [p for p in Path(d).rglob("*") if p.name.startswith(".tmp-")]


@pytest.fixture
def rng():
    return np.random.default_rng(1234)


def blob_features(n_per: int, centres: np.ndarray, rng, noise: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """Points around the given centres (k, D) → (k·n_per, D) float32 and labels."""
    k, d = centres.shape
    labels = np.repeat(np.arange(k), n_per)
    x = centres[labels] + rng.normal(scale=noise, size=(k * n_per, d))
    return x.astype(np.float32), labels


@pytest.fixture
def blob_volume(rng):
    """A 12x10x10 volume, 6 values, three clusters of voxels arranged as slabs along z."""
    from mvr_datasets.volume import Volume

    w, h, z, d = 12, 10, 10, 6
    centres = np.array([[0] * d, [6] * d, [0, 6, 0, 6, 0, 6]], dtype=np.float64)
    labels = np.zeros((w, h, z), dtype=np.int64)
    labels[:, :, 3:6] = 1
    labels[:, :, 6:] = 2
    lab = labels.reshape(-1, order="F")
    feat = (centres[lab] + rng.normal(scale=0.4, size=(lab.size, d))).astype(np.float32)
    vol = Volume.from_features(feat, (w, h, z), spacing=(1.0, 1.0, 2.0), channel_names=[f"m{i}" for i in range(d)])
    return vol, lab


def pytest_sessionfinish(session, exitstatus):
    """No silent skips: a skipped test (e.g. a missing optional dependency) fails the run."""
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter else []
    if skipped and session.exitstatus == 0:
        reporter.write_line(f"error: {len(skipped)} test(s) skipped; every test must run", red=True)
        session.exitstatus = 1
