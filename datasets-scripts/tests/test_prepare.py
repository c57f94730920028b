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


def _error(fn, *args, **kw) -> DatasetError:
    with pytest.raises(DatasetError) as e:
        fn(*args, **kw)
    return e.value


def test_threshold_errors_name_the_file_the_option_and_the_choices():
    feat, names = np.ones((3, 2)), ["a", "b"]
    e = _error(background_mask, feat, names, threshold=1, statistic="median", source="in.nii")
    assert (e.file, e.field, e.expected, e.found) == ("in.nii", "--threshold-on", "max, mean, sum or channel:NAME",
                                                      "'median'")
    e = _error(background_mask, feat, names, threshold=1, statistic="channel:c", source="in.nii")
    assert (e.file, e.field) == ("in.nii", "channels") and "names: a, b" in e.expected and e.found == "'c'"


def test_sum_and_channel_statistics_and_their_combination_with_zero_voxels():
    feat = np.array([[0, 0, 0], [1, 0.5, 2], [0.1, 0.2, 0.3], [4, 0, 0], [0, 0, 0.9]], float)
    names = ["a", "b", "c"]
    sums = feat.sum(axis=1)  # 0, 3.5, 0.6, 4, 0.9
    assert background_mask(feat, names, threshold=1, statistic="sum").tolist() == (sums < 1).tolist()
    assert background_mask(feat, names, threshold=1, statistic="channel:c").tolist() == (feat[:, 2] < 1).tolist()
    assert background_mask(feat, names, threshold=0.5, statistic="channel:b").tolist() == \
        [True, False, True, True, True]
    # neither option: nothing is background, an all-zero voxel included
    assert not background_mask(feat, names).any()
    assert not background_mask(feat, names, threshold=-1).any()
    # both: the union (the zero voxel is masked although a negative threshold masks nothing)
    assert background_mask(feat, names, mask_zero=True, threshold=-1).tolist() == [True, False, False, False, False]
    assert background_mask(feat, names, mask_zero=True, threshold=1, statistic="mean").tolist() == \
        [True, False, True, False, True]


def test_mean_and_sum_statistics_accumulate_in_double():
    # float32 voxels: 2^25 + 1 + 1 + 1 summed in float32 is 2^25 (the ones are lost), in double
    # exactly 33554435 (mean 8388608.75); a threshold at that value must not mask the voxel
    feat = np.array([[2.0 ** 25, 1, 1, 1]], np.float32)
    names = list("abcd")
    assert background_mask(feat, names, threshold=33554435.0, statistic="sum").tolist() == [False]
    assert background_mask(feat, names, threshold=8388608.75, statistic="mean").tolist() == [False]
    assert background_mask(feat, names, threshold=33554435.5, statistic="sum").tolist() == [True]


def test_zscore_in_double_for_float32_input(rng):
    # large offset: float32 statistics would be off by ~0.1 standard deviations
    v = (1e6 + rng.normal(size=(50, 1))).astype(np.float32)
    out, _ = normalise(v, "zscore")
    a = v.astype(np.float64)
    np.testing.assert_allclose(out, (a - a.mean()) / a.std(), atol=1e-6)


def test_zscore_small_spread_and_constant_tolerance():
    # a channel with std < 1 is scaled by its std too
    x = np.column_stack([np.array([0.0, 0.5, 1.0, 1.5]), np.array([1e6, 1e6 + 1e-7, 1e6, 1e6 + 1e-7]),
                         np.array([-1.5e-12, 1.5e-12, -1.5e-12, 1.5e-12]), np.array([0.0, 2e-12, 0.0, 2e-12])])
    out, const = normalise(x, "zscore")
    np.testing.assert_allclose(out[:, 0], (x[:, 0] - 0.75) / np.std(x[:, 0]), rtol=1e-6)
    # constant up to 1e-12 relative to the mean (channel 1: sd 5e-8 <= 1e-12 * 1e6), or absolute
    # 1e-12 for means below 1 (channel 2: sd 1.5e-12 is a real spread; channel 3: sd exactly 1e-12)
    assert const == [1, 3]
    assert (out[:, [1, 3]] == 0).all()
    np.testing.assert_allclose(out[:, 2], [-1, 1, -1, 1], rtol=1e-6)


def test_zscore_with_every_voxel_background_uses_all_voxels():
    x = np.column_stack([np.arange(4.0), np.full(4, 2.0)])
    out, const = normalise(x, "zscore", background=np.ones(4, bool))
    assert const == [1] and (out == 0).all()


def test_arcsinh_default_cofactor_and_cofactor_errors():
    x = np.array([[0.0, 5.0], [10.0, 50.0]])
    a, _ = normalise(x, "arcsinh")
    np.testing.assert_allclose(a, np.arcsinh(x / 5), rtol=1e-6)
    h, _ = normalise(x, "arcsinh", cofactor=0.5)  # a cofactor below 1 is allowed
    np.testing.assert_allclose(h, np.arcsinh(x / 0.5), rtol=1e-6)
    for bad in (0.0, -1.0, np.inf, np.nan):
        e = _error(normalise, x, "arcsinh", cofactor=bad, source="in.nii")
        assert (e.file, e.field, e.expected, e.found) == ("in.nii", "--cofactor", "a positive number", str(bad))


def test_log1p_and_method_errors_name_the_channel_and_the_first_negative_value():
    x = np.array([[1.0, 2.0], [3.0, -4.0], [-5.0, 6.0]])  # negatives at (1, 1) and (2, 0), in voxel order
    e = _error(normalise, x, "log1p", names=["CD3", "CD8"], source="in.nii")
    assert (e.file, e.field, e.expected, e.found) == ("in.nii", "channel CD8", "non-negative counts for log1p",
                                                      "2 negative values (the first at voxel 1: -4)")
    e = _error(normalise, x, "log1p", source="in.nii")  # no names: the channel's index
    assert e.field == "channel 1"
    e = _error(normalise, x, "minmax", source="in.nii")
    assert (e.file, e.field, e.expected, e.found) == ("in.nii", "--normalise", "none | zscore | arcsinh | log1p",
                                                      "'minmax'")


@pytest.mark.parametrize("method", ["none", "zscore", "arcsinh", "log1p"])
def test_every_normalisation_returns_float32(method):
    out, _ = normalise(np.array([[0.0, 1.0], [2.0, 4.0]]), method)  # float64 in
    assert out.dtype == np.float32
