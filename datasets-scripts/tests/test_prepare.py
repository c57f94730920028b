import numpy as np
import pytest

from mvr_datasets.errors import DatasetError
from mvr_datasets.prepare import background_mask, normalise, prepare
from mvr_datasets.volume import Volume, read_mask, to_float32


def _vol(feat, size, names=None):
    return Volume.from_features(np.asarray(feat, np.float32), size, channel_names=names, source="mem.nii")


def test_zscore_uses_foreground_and_zeroes_background(rng):
    feat = rng.normal(5, 2, size=(24, 3)).astype(np.float32)
    feat[:4] = 0  # background
    vol = _vol(feat, (2, 3, 4), ["a", "b", "c"])
    out, bg, rep = prepare(vol, normalisation="zscore", mask_zero=True)
    f = out.features()
    assert bg[:4].all() and not bg[4:].any() and rep.masked == 4
    np.testing.assert_allclose(f[4:].mean(axis=0), 0, atol=1e-5)
    np.testing.assert_allclose(f[4:].std(axis=0), 1, atol=1e-4)
    assert (f[:4] == 0).all() and out.data.dtype == np.float32


def test_constant_channel_becomes_zero(rng):
    feat = np.column_stack([rng.normal(size=8), np.full(8, 3.0)])
    out, const = normalise(feat, "zscore")
    assert const == [1] and (out[:, 1] == 0).all() and np.isfinite(out).all()


def test_arcsinh_and_log1p():
    x = np.array([[0.0, 5.0], [10.0, 50.0]])
    a, _ = normalise(x, "arcsinh", cofactor=5)
    np.testing.assert_allclose(a, np.arcsinh(x / 5), rtol=1e-6)
    l, _ = normalise(x, "log1p")
    np.testing.assert_allclose(l, np.log1p(x), rtol=1e-6)
    with pytest.raises(DatasetError, match="non-negative counts"):
        normalise(-x, "log1p", names=["p", "q"])
    with pytest.raises(DatasetError, match="--cofactor"):
        normalise(x, "arcsinh", cofactor=0)
    with pytest.raises(DatasetError, match="--normalise"):
        normalise(x, "minmax")


def test_threshold_statistics():
    feat = np.array([[0, 0], [1, 5], [2, 2], [0.5, 0.2]], float)
    names = ["a", "b"]
    assert background_mask(feat, names, mask_zero=True).tolist() == [True, False, False, False]
    assert background_mask(feat, names, threshold=1.5).tolist() == [True, False, False, True]
    assert background_mask(feat, names, threshold=3, statistic="mean").tolist() == [True, False, True, True]
    assert background_mask(feat, names, threshold=1, statistic="channel:a").tolist() == [True, False, False, True]
    with pytest.raises(DatasetError, match="--threshold-on"):
        background_mask(feat, names, threshold=1, statistic="median")


def test_channel_selection_and_errors(rng):
    vol = _vol(rng.normal(size=(8, 3)), (2, 2, 2), ["CD3", "CD8", "DAPI"])
    out, _, rep = prepare(vol, channels="DAPI,0")
    assert out.channel_names == ["DAPI", "CD3"] and rep.channels == ["DAPI", "CD3"]
    np.testing.assert_array_equal(out.features()[:, 0], vol.features()[:, 2])
    with pytest.raises(DatasetError, match="channel name or index"):
        prepare(vol, channels="CD4")
    with pytest.raises(DatasetError, match=r"index in \[0, 3\)"):
        prepare(vol, channels="5")
    with pytest.raises(DatasetError, match="at most once"):
        prepare(vol, channels="CD3,0")
    with pytest.raises(DatasetError, match="at least one non-background voxel"):
        prepare(_vol(np.zeros((8, 1)), (2, 2, 2)), mask_zero=True)


def test_mask_in_combined(rng):
    vol = _vol(rng.normal(size=(8, 2)) + 10, (2, 2, 2))
    m = np.zeros(8, bool)
    m[3] = True
    _, bg, _ = prepare(vol, mask_in=m)
    assert bg.tolist() == m.tolist()


def test_dtype_checks():
    with pytest.raises(DatasetError, match="real numbers"):
        to_float32(np.ones(3, np.complex64), "f", "data")
    with pytest.raises(DatasetError, match="float32 range"):
        to_float32(np.array([1e300]), "f", "data")
    with pytest.raises(DatasetError, match="NaN/Inf"):
        to_float32(np.array([1.0, np.inf]), "f", "data")
    be = np.arange(4, dtype=">f8")
    out = to_float32(be, "f", "data")
    assert out.dtype == np.float32 and out.dtype.isnative and out.tolist() == [0, 1, 2, 3]


def test_read_mask_shapes(tmp_path):
    m = np.zeros((4, 3, 2), np.uint8)  # (Z, Y, X)
    m[3, 2, 1] = 1
    np.save(tmp_path / "zyx.npy", m)
    flat = read_mask(tmp_path / "zyx.npy", (2, 3, 4))
    assert flat.sum() == 1 and flat[1 + 2 * 2 + 3 * 6]
    np.save(tmp_path / "bad.npy", np.zeros(5))
    with pytest.raises(DatasetError, match=r"shape: expected \(24,\)"):
        read_mask(tmp_path / "bad.npy", (2, 3, 4))
    (tmp_path / "junk.npy").write_bytes(b"nope")
    with pytest.raises(DatasetError, match="junk.npy: header"):
        read_mask(tmp_path / "junk.npy", (2, 3, 4))
    # Fortran order: numpy reads it, mvr (MaskIO.cpp) refuses the file the scene would name.
    np.save(tmp_path / "f.npy", np.asfortranarray(m))
    with pytest.raises(DatasetError, match="f.npy: fortran_order"):
        read_mask(tmp_path / "f.npy", (2, 3, 4))
