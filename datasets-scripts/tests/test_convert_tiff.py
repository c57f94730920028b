import nibabel as nib
import numpy as np
import pytest
import tifffile

from conftest import no_temp_files
from mvr_datasets.convert_tiff import convert_tiff, read_tiff
from mvr_datasets.errors import DatasetError


@pytest.fixture
def zcyx(rng):
    return rng.integers(0, 4000, size=(5, 3, 8, 6), dtype=np.uint16)  # Z C Y X


def test_imagej_hyperstack(tmp_path, zcyx):
    p = tmp_path / "ij.tif"
    tifffile.imwrite(p, zcyx, imagej=True, metadata={"axes": "ZCYX", "spacing": 2.5}, resolution=(2.0, 2.0))
    out = tmp_path / "ij.nii.gz"
    vol = convert_tiff(p, out, quiet=True)
    assert vol.size == (6, 8, 5) and vol.dims == 3
    assert vol.spacing == (0.5, 0.5, 2.5)
    x, y, z, c = 4, 7, 3, 2
    assert vol.data[x, y, z, c] == zcyx[z, c, y, x]
    np.testing.assert_array_equal(np.asarray(nib.load(out).dataobj)[x, y, z], zcyx[z, :, y, x])
    assert no_temp_files(tmp_path) == []


def _ome_pyramid(path, czyx):
    meta = {"axes": "CZYX", "Channel": {"Name": ["DAPI", "CD3", "CD8"]},
            "PhysicalSizeX": 0.25, "PhysicalSizeY": 0.25, "PhysicalSizeZ": 1.5}
    with tifffile.TiffWriter(path, ome=True) as tw:
        tw.write(czyx, subifds=1, metadata=meta)
        tw.write(czyx[:, :, ::2, ::2], subfiletype=1)


def test_ome_channels_level_crop(tmp_path, rng):
    czyx = rng.integers(0, 255, size=(3, 4, 16, 12), dtype=np.uint8)
    p = tmp_path / "img.ome.tif"
    _ome_pyramid(p, czyx)
    full = read_tiff(p, quiet=True)
    assert full.channel_names == ["DAPI", "CD3", "CD8"] and full.size == (12, 16, 4)
    assert full.spacing == (0.25, 0.25, 1.5)
    v = read_tiff(p, level=1, channels="CD8,DAPI", crop="1:5,:,0:2", quiet=True)
    assert v.size == (4, 8, 2) and v.channel_names == ["CD8", "DAPI"]
    assert v.spacing == (0.5, 0.5, 1.5)
    lv1 = czyx[:, :, ::2, ::2]
    assert v.data[0, 3, 1, 0] == lv1[2, 1, 3, 1] and v.data[0, 3, 1, 1] == lv1[0, 1, 3, 1]
    by_index = read_tiff(p, channels="2", quiet=True)
    assert by_index.channel_names == ["CD8"]


def test_plain_page_stack_is_z_and_axes_override(tmp_path, rng):
    a = rng.integers(0, 9, size=(7, 5, 6), dtype=np.uint8)
    p = tmp_path / "pages.tif"
    with tifffile.TiffWriter(p) as tw:
        for page in a:
            tw.write(page, contiguous=False, metadata=None)  # no shape metadata, like most software
    v = read_tiff(p, quiet=True)
    assert v.size == (6, 5, 7) and v.dims == 1
    assert v.data[2, 3, 4, 0] == a[4, 3, 2]
    as_channels = read_tiff(p, axes="CYX", quiet=True)
    assert as_channels.size == (6, 5, 1) and as_channels.dims == 7


def test_rgb_samples_are_channels_and_extra_axis_index(tmp_path, rng):
    rgb = rng.integers(0, 255, size=(5, 6, 3), dtype=np.uint8)
    tifffile.imwrite(tmp_path / "rgb.tif", rgb, photometric="rgb")
    v = read_tiff(tmp_path / "rgb.tif", quiet=True)
    assert v.size == (6, 5, 1) and v.dims == 3 and v.data[1, 2, 0, 2] == rgb[2, 1, 2]
    t = rng.integers(0, 9, size=(2, 4, 3, 5, 6), dtype=np.uint8)
    tifffile.imwrite(tmp_path / "t.tif", t, imagej=True, metadata={"axes": "TZCYX"})
    with pytest.raises(DatasetError, match="axis T.*--index T=I.*length 2"):
        read_tiff(tmp_path / "t.tif", quiet=True)
    v = read_tiff(tmp_path / "t.tif", index={"T": 1}, quiet=True)
    assert v.size == (6, 5, 4) and v.data[0, 0, 3, 2] == t[1, 3, 2, 0, 0]


@pytest.mark.parametrize("compression", ["zlib", "lzw", "zstd", "packbits"])
def test_compressed(tmp_path, zcyx, compression):
    tifffile.imwrite(tmp_path / "z.tif", zcyx, imagej=True, metadata={"axes": "ZCYX"}, compression=compression)
    v = read_tiff(tmp_path / "z.tif", quiet=True)
    np.testing.assert_array_equal(v.data, np.transpose(zcyx, (3, 2, 0, 1)))


@pytest.mark.parametrize("case,field", [
    ("missing", "file"), ("junk", "header"), ("truncated", "structure"), ("cut_data", "image data"), ("series", "series"),
    ("level", "level"), ("crop", "--crop (x)"), ("crop_syntax", "--crop"), ("channel", "channels"),
    ("axes", "--axes"), ("index", "--index Q"), ("complex", "image data"),
])
def test_malformed(tmp_path, zcyx, case, field):
    p = tmp_path / "in.tif"
    kw = {}
    if case != "missing":
        tifffile.imwrite(p, zcyx, imagej=True, metadata={"axes": "ZCYX"})
    if case == "junk":
        p.write_bytes(b"not a tiff at all" * 10)
    elif case == "truncated":  # page list cut: tifffile alone would return one page
        raw = p.read_bytes()
        p.write_bytes(raw[: len(raw) // 3])
    elif case == "cut_data":  # a single page whose strip is cut
        tifffile.imwrite(p, zcyx[0, 0])
        raw = p.read_bytes()
        p.write_bytes(raw[:-40])
    elif case == "series":
        kw["series"] = 3
    elif case == "level":
        kw["level"] = 1
    elif case == "crop":
        kw["crop"] = "0:99,:,:"
    elif case == "crop_syntax":
        kw["crop"] = "0:2,3"
    elif case == "channel":
        kw["channels"] = "CD99"
    elif case == "axes":
        kw["axes"] = "ZYX"
    elif case == "index":
        kw["index"] = {"Q": 0}
    elif case == "complex":
        tifffile.imwrite(p, np.ones((4, 5), np.complex64))
    out = tmp_path / "out.nii.gz"
    with pytest.raises(DatasetError) as e:
        convert_tiff(p, out, quiet=True, **kw)
    assert e.value.field == field, str(e.value)
    assert str(p) in str(e.value) and "expected" in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []


def test_lenient_reads_damaged_stack(tmp_path, zcyx):
    p = tmp_path / "in.tif"
    tifffile.imwrite(p, zcyx, imagej=True, metadata={"axes": "ZCYX"})
    raw = p.read_bytes()
    p.write_bytes(raw[: len(raw) // 3])
    v = read_tiff(p, lenient=True, quiet=True)
    assert v.size == (6, 8, 1)
