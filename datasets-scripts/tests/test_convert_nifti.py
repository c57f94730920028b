import gzip

import nibabel as nib
import numpy as np
import pytest

from conftest import no_temp_files
from mvr_datasets.convert_nifti import convert_nifti, read_nifti
from mvr_datasets.errors import DatasetError


def _save(path, arr, zooms=None, dtype=None):
    img = nib.Nifti1Image(arr, np.diag(list(zooms or (1, 1, 1)) + [1]))
    if dtype is not None:
        img.set_data_dtype(dtype)
    nib.save(img, path)


def test_4d_roundtrip_order_and_spacing(tmp_path, rng):
    a = rng.normal(size=(4, 3, 2, 5)).astype(np.float32)
    _save(tmp_path / "in.nii.gz", a, (0.5, 1.0, 2.0))
    out = tmp_path / "out.nii"
    vol = convert_nifti(tmp_path / "in.nii.gz", out)
    assert vol.size == (4, 3, 2) and vol.dims == 5 and vol.spacing == (0.5, 1.0, 2.0)
    back = nib.load(out)
    assert back.get_data_dtype() == np.dtype("<f4") and back.shape == (4, 3, 2, 5)
    np.testing.assert_array_equal(np.asarray(back.dataobj), a)
    # x-fastest voxel order: feature row v = x + y*W + z*W*H
    feat = vol.features()
    x, y, z = 3, 1, 1
    np.testing.assert_array_equal(feat[x + y * 4 + z * 12], a[x, y, z])
    assert no_temp_files(tmp_path) == []


def test_channel_names_survive_and_select(tmp_path, rng):
    from mvr_datasets.volume import Volume, write_nifti

    v = Volume(np.asfortranarray(rng.normal(size=(2, 2, 2, 3)).astype(np.float32)), channel_names=["a", "b", "c"])
    write_nifti(v, tmp_path / "v.nii.gz")
    assert read_nifti(tmp_path / "v.nii.gz").channel_names == ["a", "b", "c"]
    sub = convert_nifti(tmp_path / "v.nii.gz", tmp_path / "s.nii", channels="c,0")
    assert sub.channel_names == ["c", "a"]
    np.testing.assert_array_equal(read_nifti(tmp_path / "s.nii").data[..., 0], v.data[..., 2])


def test_3d_5d_int_and_big_endian(tmp_path, rng):
    a3 = rng.integers(0, 100, size=(3, 4, 5)).astype(np.int16)
    _save(tmp_path / "a3.nii", a3)
    v = read_nifti(tmp_path / "a3.nii")
    assert v.dims == 1 and v.data.dtype == np.float32 and v.meta["input_dtype"] == "<i2"
    a5 = rng.normal(size=(2, 3, 4, 1, 6)).astype(np.float32)
    _save(tmp_path / "a5.nii", a5)
    v5 = read_nifti(tmp_path / "a5.nii")
    assert v5.size == (2, 3, 4) and v5.dims == 6
    np.testing.assert_array_equal(v5.data[1, 2, 3], a5[1, 2, 3, 0])
    # big-endian file: header and data swapped; values must come back identical, native float32
    hdr = nib.Nifti1Header(endianness=">")
    hdr.set_data_dtype(">i2")
    nib.save(nib.Nifti1Image(a3, np.eye(4), header=hdr), tmp_path / "be.nii")
    assert (tmp_path / "be.nii").read_bytes()[:4] == (348).to_bytes(4, "big")
    vb = read_nifti(tmp_path / "be.nii")
    assert vb.meta["input_dtype"] == ">i2" and any("byte order" in n for n in vb.meta["notes"])
    assert vb.data.dtype.isnative
    np.testing.assert_array_equal(vb.data[..., 0], a3.astype(np.float32))


def test_scaling_applied(tmp_path):
    a = np.arange(24, dtype=np.int16).reshape(2, 3, 4)
    img = nib.Nifti1Image(a, np.eye(4))
    img.header.set_slope_inter(0.5, 10)
    nib.save(img, tmp_path / "s.nii")
    v = read_nifti(tmp_path / "s.nii")
    np.testing.assert_allclose(v.data[..., 0], a * 0.5 + 10)


@pytest.mark.parametrize("case", ["missing", "not_nifti", "truncated", "truncated_gz", "2d", "6d", "nan", "complex"])
def test_malformed(tmp_path, case):
    p = tmp_path / "bad.nii"
    if case == "not_nifti":
        p.write_bytes(b"this is not a nifti file" * 20)
    elif case in ("truncated", "truncated_gz"):
        _save(p, np.random.default_rng(0).normal(size=(8, 8, 8, 4)).astype(np.float32))
        raw = p.read_bytes()
        if case == "truncated":
            p.write_bytes(raw[: len(raw) // 2])
        else:
            p = tmp_path / "bad.nii.gz"
            p.write_bytes(gzip.compress(raw)[:400])
    elif case == "2d":
        _save(p, np.ones((4, 4), np.float32))
    elif case == "6d":
        _save(p, np.ones((2, 2, 2, 2, 2, 2), np.float32))
    elif case == "nan":
        a = np.ones((2, 2, 2, 2), np.float32)
        a[1, 0, 1, 1] = np.nan
        _save(p, a)
    elif case == "complex":
        _save(p, np.ones((2, 2, 2), np.complex64))
    out = tmp_path / "out.nii"
    with pytest.raises(DatasetError) as e:
        convert_nifti(p, out)
    msg = str(e.value)
    assert str(p) in msg and "expected" in msg
    field = {"missing": "file", "not_nifti": "header", "truncated": "data", "truncated_gz": None, "2d": "dim",
             "6d": "dim", "nan": "data", "complex": "datatype"}[case]
    if field:
        assert e.value.field == field, msg
    if case == "nan":
        assert "NaN" in msg and "(1, 0, 1, 1)" in msg
    assert not out.exists() and no_temp_files(tmp_path) == []


def test_bad_output_name(tmp_path, rng):
    _save(tmp_path / "in.nii", rng.normal(size=(2, 2, 2)).astype(np.float32))
    with pytest.raises(DatasetError, match="nii"):
        convert_nifti(tmp_path / "in.nii", tmp_path / "out.nrrd")
