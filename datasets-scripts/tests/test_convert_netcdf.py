import netCDF4
import numpy as np
import pytest

from conftest import no_temp_files
from mvr_datasets.convert_netcdf import convert_netcdf, read_netcdf
from mvr_datasets.errors import DatasetError


def _make(path, fmt="NETCDF4", *, time=1, with_fill=False, extra=None):
    ds = netCDF4.Dataset(path, "w", format=fmt)
    ds.createDimension("time", time)
    for n, k in (("z", 3), ("y", 4), ("x", 5)):
        ds.createDimension(n, k)
    ds.createVariable("x", "f8", ("x",))[:] = np.arange(5) * 0.5
    ds.createVariable("z", "f8", ("z",))[:] = [0.0, 10.0, 30.0]  # not uniform → spacing 1
    t = ds.createVariable("temp", "f4", ("time", "z", "y", "x"))
    t[:] = np.arange(time * 60, dtype=np.float32).reshape(time, 3, 4, 5)
    q = ds.createVariable("q", "i2", ("time", "z", "y", "x"), fill_value=-999)
    q.scale_factor = 0.5
    vals = (np.arange(time * 60).reshape(time, 3, 4, 5) * 2.0)
    q[:] = vals
    if with_fill:
        q[0, 1, 2, 3] = np.ma.masked
    if extra == "other_grid":
        ds.createDimension("w", 2)
        ds.createVariable("flat", "f4", ("y", "w"))[:] = 1.0
    if extra == "string":
        ds.createVariable("label", str, ("x",))
    ds.close()


@pytest.mark.parametrize("fmt", ["NETCDF4", "NETCDF3_CLASSIC", "NETCDF3_64BIT_OFFSET"])
def test_variables_to_value_dims(tmp_path, fmt):
    p = tmp_path / "a.nc"
    _make(p, fmt)
    out = tmp_path / "a.nii.gz"
    v = convert_netcdf(p, out, quiet=True)
    assert v.channel_names == ["temp", "q"] and v.size == (5, 4, 3) and v.dims == 2
    assert v.spacing == (0.5, 1.0, 1.0)
    x, y, z = 4, 2, 1
    lin = z * 20 + y * 5 + x
    np.testing.assert_allclose(v.data[x, y, z], [lin, lin * 2.0])  # q scale_factor applied
    assert out.exists() and no_temp_files(tmp_path) == []


def test_dims_variables_and_time_index(tmp_path):
    p = tmp_path / "t.nc"
    _make(p, time=3)
    with pytest.raises(DatasetError, match="--index"):
        read_netcdf(p, variables="temp", quiet=True)
    v = read_netcdf(p, variables="temp", index={"time": 2}, dims="y,x,z", quiet=True)
    assert v.size == (4, 5, 3) and v.channel_names == ["temp"]
    assert v.data[2, 4, 1, 0] == 2 * 60 + 1 * 20 + 2 * 5 + 4


def test_fill_missing(tmp_path):
    p = tmp_path / "f.nc"
    _make(p, with_fill=True)
    with pytest.raises(DatasetError) as e:
        read_netcdf(p, quiet=True)
    assert e.value.field == "variables.q" and "1 missing" in str(e.value) and "--fill-missing" in str(e.value)
    v = read_netcdf(p, fill_missing=-1.0, quiet=True)
    assert v.data[3, 2, 1, 1] == -1.0


@pytest.mark.parametrize("case,field", [
    ("missing", "file"), ("junk", "header"), ("truncated", None), ("no_var", "variables.nope"),
    ("two_grids", "variables"), ("mismatch", "variables.flat"), ("bad_dims", "--dims"),
    ("bad_index", "--index time"), ("bad_index_dim", "--index depth"), ("string_var", "variables.label"),
])
def test_malformed(tmp_path, case, field):
    p = tmp_path / "in.nc"
    kw = {}
    if case != "missing":
        _make(p, extra={"two_grids": "other_grid", "mismatch": "other_grid", "string_var": "string"}.get(case))
    if case == "junk":
        p.write_bytes(b"CDF? no" * 50)
    elif case == "truncated":
        raw = p.read_bytes()
        p.write_bytes(raw[: len(raw) // 2])
    elif case == "no_var":
        kw["variables"] = "temp,nope"
    elif case == "mismatch":
        kw["variables"] = "temp,flat"
    elif case == "bad_dims":
        kw["dims"] = "x,y,time"
    elif case == "bad_index":
        kw["index"] = {"time": 5}
    elif case == "bad_index_dim":
        kw["index"] = {"depth": 0}
    elif case == "string_var":
        kw["variables"] = "temp,label"
    if case == "two_grids":
        # 2-D "flat" on (y, w) and 3-D fields: ambiguous without --variables
        pass
    out = tmp_path / "out.nii"
    with pytest.raises(DatasetError) as e:
        convert_netcdf(p, out, quiet=True, **kw)
    if field:
        assert e.value.field == field, str(e.value)
    assert str(p) in str(e.value) and "expected" in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []
