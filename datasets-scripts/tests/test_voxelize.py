import h5py
import nibabel as nib
import numpy as np
import pytest

from conftest import DATA, no_temp_files
from mvr_datasets.errors import DatasetError
from mvr_datasets.voxelize import (PointCloud, convert_points, parse_grid, read_points_csv, read_points_h5ad,
                                   voxelize)


def test_mean_per_voxel_and_empty_report():
    pos = np.array([[0, 0, 0], [0, 0, 0], [1, 1, 1], [0.9, 1, 1]], float)
    val = np.array([[1, 10], [3, 30], [5, 50], [7, 70]], float)
    vol, empty, rep = voxelize(PointCloud(pos, val, ["a", "b"], "mem"), (2, 2, 2))
    assert vol.size == (2, 2, 2) and vol.channel_names == ["a", "b"]
    np.testing.assert_allclose(vol.data[0, 0, 0], [2, 20])
    np.testing.assert_allclose(vol.data[1, 1, 1], [6, 60])
    assert rep.empty_voxels == 6 and empty.sum() == 6 and rep.max_points_per_voxel == 2
    assert not empty[0] and not empty[7]  # v = x + y*W + z*W*H
    assert "6 empty (75.0 %)" in rep.text()


def test_reference_mapping_negative_coordinates():
    # all coordinates negative: the reference's FLT_MIN maxima broke this
    pos = np.array([[-10.0, -5.0, -3.0], [-2.0, -1.0, -1.0], [-6.0, -3.0, -2.0]])
    val = np.arange(3, dtype=float)[:, None]
    vol, empty, rep = voxelize(PointCloud(pos, val, ["v"], "mem"), (5, 5, 3))
    # round((p - min)/(max - min)*(size - 1)) per axis
    assert vol.data[0, 0, 0, 0] == 0 and vol.data[4, 4, 2, 0] == 1 and vol.data[2, 2, 1, 0] == 2
    assert rep.bounds_min == (-10.0, -5.0, -3.0) and rep.bounds_max == (-2.0, -1.0, -1.0)


def test_flat_axis_no_division_by_zero():
    pos = np.array([[0, 0, 7.0], [1, 2, 7.0], [2, 4, 7.0]])
    val = np.ones((3, 1))
    with np.errstate(all="raise"):
        vol, empty, rep = voxelize(PointCloud(pos, val, ["v"], "mem"), (3, 3, 4))
    assert rep.flat_axes == ["z"] and np.isfinite(vol.data).all()
    assert vol.data[:, :, 0].sum() == 3 and vol.data[:, :, 1:].sum() == 0
    # 2-D positions → Z = 1
    vol2, _, rep2 = voxelize(PointCloud(pos[:, :2], val, ["v"], "mem"), (3, 3, 1))
    assert vol2.size == (3, 3, 1) and rep2.flat_axes == []


def test_bounds_drop_outside():
    pos = np.array([[0, 0, 0], [1, 1, 1], [5, 5, 5]], float)
    vol, empty, rep = voxelize(PointCloud(pos, np.ones((3, 1)), ["v"], "m"), (2, 2, 2),
                               bounds=((0, 0, 0), (1, 1, 1)))
    assert rep.outside == 1 and rep.points == 2


def test_grid_parse():
    assert parse_grid("4,5,6") == (4, 5, 6) and parse_grid("4,5") == (4, 5, 1)
    for bad in ("4,5,x", "0,1,1", "1,2,3,4"):
        with pytest.raises(DatasetError, match="--grid"):
            parse_grid(bad)


def test_more_than_three_coordinate_columns_no_stride_bug(tmp_path):
    # the reference flattened a 4-column spatial set and read it with stride 3; here the user
    # names the columns and the fourth is simply not a coordinate
    p = tmp_path / "p.csv"
    p.write_text("x,y,z,t,g1,g2\n0,0,0,99,1,2\n1,1,1,-99,3,4\n")
    c = read_points_csv(p, xyz="x,y,z", values="g1,g2")
    np.testing.assert_array_equal(c.positions, [[0, 0, 0], [1, 1, 1]])
    vol, _, _ = voxelize(c, (2, 2, 2))
    np.testing.assert_array_equal(vol.data[1, 1, 1], [3, 4])


def test_csv_defaults_delimiters(tmp_path):
    (tmp_path / "a.csv").write_text("x,y,z,CD3,CD8\n0,0,0,1,2\n2,1,0,3,4\n")
    c = read_points_csv(tmp_path / "a.csv")
    assert c.value_names == ["CD3", "CD8"] and c.values.shape == (2, 2)
    (tmp_path / "b.csv").write_text("x;y;val\n0;0;1.5\n1;1;2.5\n")
    assert read_points_csv(tmp_path / "b.csv", xyz="x,y").values[1, 0] == 2.5
    (tmp_path / "c.txt").write_text("x y z v\n0 0 0 1\n1 1 1 2\n")
    assert read_points_csv(tmp_path / "c.txt").values[:, 0].tolist() == [1, 2]


@pytest.mark.parametrize("text,field", [
    ("", "header"),
    ("x,y,z,v\n", "rows"),
    ("x,y,v\n0,0,1\n", "column 'z'"),
    ("x,y,z,v\n0,0,0,abc\n", "line 2, column 'v'"),
    ("x,y,z,v\n0,0,0,1\n0,0\n", "line 3"),
    ("x,y,z,v\n0,0,nan,1\n", "positions"),
    ("x,x,z\n0,0,0\n", "header"),
])
def test_csv_malformed(tmp_path, text, field):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    out = tmp_path / "out.nii"
    with pytest.raises(DatasetError) as e:
        convert_points(p, out, (2, 2, 2), quiet=True)
    assert e.value.field == field, str(e.value)
    assert str(p) in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []


def test_csv_missing_value_column(tmp_path):
    p = tmp_path / "a.csv"
    p.write_text("x,y,z,a\n0,0,0,1\n")
    with pytest.raises(DatasetError, match="column 'b'.*missing"):
        read_points_csv(p, values="a,b")


def test_convert_points_writes_volume_and_mask_together(tmp_path):
    p = tmp_path / "a.csv"
    p.write_text("x,y,z,a\n0,0,0,1\n3,3,0,5\n")
    out, m = tmp_path / "v.nii.gz", tmp_path / "empty.npy"
    vol, empty, rep = convert_points(p, out, (4, 4, 1), empty_mask=m, quiet=True)
    mask = np.load(m)
    assert mask.dtype == np.uint8 and mask.shape == (16,) and mask.sum() == 14 and mask[0] == 0 and mask[15] == 0
    assert nib.load(out).shape == (4, 4, 1)  # D = 1 → 3-D NIfTI


# ------------------------------------------------------------------------------------ h5ad

def test_h5ad_written_by_anndata():
    """A file written by anndata 0.12 itself (dense X, CSR layer, categorical obs column)."""
    p = DATA / "anndata_0_12_points.h5ad"
    c = read_points_h5ad(p)
    assert c.positions.shape == (60, 3) and c.value_names == ["CD3", "CD8", "CD20"]
    c2 = read_points_h5ad(p, xyz="x,y,z", values="CD8,area", layer="counts_csr")
    np.testing.assert_array_equal(c2.positions, c.positions)
    np.testing.assert_array_equal(c2.values[:, 0], c.values[:, 1])
    assert c2.value_names == ["CD8", "area"]
    with pytest.raises(DatasetError, match="obs/cell_type.*numeric"):
        read_points_h5ad(p, values="cell_type")
    vol, empty, rep = voxelize(c, (4, 3, 2))
    assert vol.size == (4, 3, 2) and rep.points == 60


def _write_h5ad(path, *, X, pos=None, obs=None, var=None, sparse=False, obsm_key="spatial"):
    import scipy.sparse as sp

    with h5py.File(path, "w") as f:
        f.attrs["encoding-type"] = "anndata"
        f.attrs["encoding-version"] = "0.1.0"
        if sparse:
            m = sp.csr_matrix(X)
            g = f.create_group("X")
            g.attrs["encoding-type"] = "csr_matrix"
            g.attrs["encoding-version"] = "0.1.0"
            g.attrs["shape"] = m.shape
            g["data"], g["indices"], g["indptr"] = m.data, m.indices, m.indptr
        else:
            f["X"] = X
        o = f.create_group("obs")
        o.attrs["encoding-type"] = "dataframe"
        o.attrs["_index"] = "_index"
        o["_index"] = np.array([f"c{i}".encode() for i in range(X.shape[0])])
        for k, v in (obs or {}).items():
            o[k] = v
        o.attrs["column-order"] = list(obs or {})
        vg = f.create_group("var")
        vg.attrs["encoding-type"] = "dataframe"
        vg.attrs["_index"] = "_index"
        vg["_index"] = np.array([n.encode() for n in (var or [f"g{i}" for i in range(X.shape[1])])])
        if pos is not None:
            f.create_group("obsm")[obsm_key] = pos


def test_h5ad_sparse_and_2d_positions(tmp_path, rng):
    X = rng.poisson(1.0, size=(30, 4)).astype(np.float32)
    pos = rng.uniform(0, 10, size=(30, 2))
    _write_h5ad(tmp_path / "s.h5ad", X=X, pos=pos, sparse=True, var=["a", "b", "c", "d"])
    c = read_points_h5ad(tmp_path / "s.h5ad")
    np.testing.assert_array_equal(c.values, X)
    vol, _, _ = voxelize(c, (5, 5, 1))
    assert vol.size == (5, 5, 1) and vol.dims == 4


@pytest.mark.parametrize("case,field", [
    ("not_hdf5", "header"), ("no_obsm", "obsm/spatial"), ("no_X", "X"), ("bad_xyz", "obs/x"),
    ("rows", "X"), ("bad_value", "value 'zz'"), ("bad_layer", "layers"),
])
def test_h5ad_malformed(tmp_path, rng, case, field):
    p = tmp_path / "bad.h5ad"
    X = rng.normal(size=(10, 2))
    kw = {}
    if case == "not_hdf5":
        p.write_bytes(b"\x89HDF not really" * 10)
    elif case == "no_obsm":
        _write_h5ad(p, X=X)
    elif case == "no_X":
        _write_h5ad(p, X=X, pos=rng.normal(size=(10, 3)))
        with h5py.File(p, "a") as f:
            del f["X"]
    elif case == "bad_xyz":
        _write_h5ad(p, X=X, obs={"y": np.zeros(10)})
        kw["xyz"] = "x,y"
    elif case == "rows":
        _write_h5ad(p, X=X, pos=rng.normal(size=(12, 3)))
    elif case == "bad_value":
        _write_h5ad(p, X=X, pos=rng.normal(size=(10, 3)))
        kw["values"] = "zz"
    elif case == "bad_layer":
        _write_h5ad(p, X=X, pos=rng.normal(size=(10, 3)))
        kw["layer"] = "counts"
    out = tmp_path / "out.nii"
    with pytest.raises(DatasetError) as e:
        convert_points(p, out, (2, 2, 2), quiet=True, **kw)
    assert e.value.field == field, str(e.value)
    assert str(p) in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []
