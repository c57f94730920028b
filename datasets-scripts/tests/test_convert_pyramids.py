"""OME-Zarr and OME-TIFF pyramids: every level / region / channel selection against a numpy slice of
the level array, lazy reading (garbage outside the region is never decoded; the traced peak memory
stays far below the level's size) and clear errors."""
from __future__ import annotations

import tracemalloc

import nibabel as nib
import numpy as np
import pytest

from conftest import no_temp_files
from mvr_datasets.cli import convert_main
from mvr_datasets.convert_omezarr import read_ome_zarr
from mvr_datasets.convert_tiff import read_tiff
from mvr_datasets.errors import DatasetError
from pyramid_files import (CHANNELS, corrupt_tiff_outside, corrupt_zarr_outside, level_of, write_ome_tiff,
                           write_ome_zarr)

CHUNKS = (1, 4, 8, 8)


@pytest.fixture
def full(rng):
    return rng.integers(0, 60000, size=(3, 6, 32, 40), dtype=np.uint16)  # C, Z, Y, X


def expected(full, level, roi=(slice(None),) * 3, channels=(0, 1, 2)):
    """The oracle: numpy slicing of the level array, as X, Y, Z, C float32."""
    a = level_of(full, level)[list(channels)]
    sx, sy, sz = roi
    return np.transpose(a[:, sz, sy, sx], (3, 2, 1, 0)).astype(np.float32)


CASES = [  # level, roi spec, roi slices (x, y, z), channels spec, channel indices
    (0, None, (slice(None),) * 3, None, (0, 1, 2)),
    (0, "3:29,5:17,1:5", (slice(3, 29), slice(5, 17), slice(1, 5)), "CD8,DAPI", (2, 0)),
    (1, ":,2:9,", (slice(None), slice(2, 9), slice(None)), "1", (1,)),
    (1, "7:20,0:16,5:6", (slice(7, 20), slice(0, 16), slice(5, 6)), None, (0, 1, 2)),
    (2, None, (slice(None),) * 3, "CD3,CD8", (1, 2)),
    (2, "1:9,3:8,0:6", (slice(1, 9), slice(3, 8), slice(0, 6)), "2,0,1", (2, 0, 1)),
]


@pytest.mark.parametrize("version", ["0.4", "0.5"])
@pytest.mark.parametrize("level,roi,sl,chan,idx", CASES)
def test_ome_zarr_level_roi_channels(tmp_path, full, version, level, roi, sl, chan, idx):
    p = write_ome_zarr(tmp_path / "img.ome.zarr", full, version=version, chunks=CHUNKS)
    v = read_ome_zarr(p, level=level, roi=roi, channels=chan, quiet=True)
    np.testing.assert_array_equal(v.data, expected(full, level, sl, idx))
    assert v.channel_names == [CHANNELS[i] for i in idx]
    assert v.spacing == (0.25 * 2 ** level, 0.25 * 2 ** level, 1.5)


@pytest.mark.parametrize("level,roi,sl,chan,idx", CASES)
def test_ome_tiff_level_roi_channels(tmp_path, full, level, roi, sl, chan, idx):
    p = write_ome_tiff(tmp_path / "img.ome.tif", full)
    v = read_tiff(p, level=level, crop=roi, channels=chan, require_ome=True, quiet=True)
    np.testing.assert_array_equal(v.data, expected(full, level, sl, idx))
    assert v.channel_names == [CHANNELS[i] for i in idx]
    assert v.spacing == (0.25 * 2 ** level, 0.25 * 2 ** level, 1.5)


def test_roi_drawn_on_a_coarse_level_read_at_full_resolution(tmp_path, full):
    z = write_ome_zarr(tmp_path / "img.ome.zarr", full, chunks=CHUNKS)
    t = write_ome_tiff(tmp_path / "img.ome.tif", full)
    # a box x 2:5, y 1:3 on level 2 (x, y halved twice) is x 8:20, y 4:12 at level 0; z is not downsampled
    want = expected(full, 0, (slice(8, 20), slice(4, 12), slice(2, 4)))
    for v in (read_ome_zarr(z, level=0, roi="2:5,1:3,2:4", roi_level=2, quiet=True),
              read_tiff(t, level=0, crop="2:5,1:3,2:4", roi_level=2, quiet=True)):
        np.testing.assert_array_equal(v.data, want)
    # the other way, with rounding: x 3:13, y 5:11 at level 0 covers x 0.75:3.25, y 1.25:2.75 of
    # level 2, so x 0:4, y 1:3 are read (lower bounds down, upper bounds up)
    want = expected(full, 2, (slice(0, 4), slice(1, 3), slice(0, 6)))
    for v in (read_ome_zarr(z, level=2, roi="3:13,5:11,:", roi_level=0, quiet=True),
              read_tiff(t, level=2, crop="3:13,5:11,:", roi_level=0, quiet=True)):
        np.testing.assert_array_equal(v.data, want)


def test_ome_zarr_reads_only_chunks_that_meet_the_roi(tmp_path, full):
    p = write_ome_zarr(tmp_path / "img.ome.zarr", full, chunks=CHUNKS, version="0.5")
    keep = (slice(1, 2), slice(4, 6), slice(8, 16), slice(16, 24))  # C, Z, Y, X
    n = corrupt_zarr_outside(p, 0, keep, CHUNKS, fmt=3)
    assert n > 100  # 3*2*4*5 = 120 chunks, one kept
    v = read_ome_zarr(p, level=0, roi="16:24,8:16,4:6", channels="CD3", quiet=True)
    np.testing.assert_array_equal(v.data, expected(full, 0, (slice(16, 24), slice(8, 16), slice(4, 6)), (1,)))
    with pytest.raises(DatasetError) as e:  # the garbage is there: a wider region cannot be decoded
        read_ome_zarr(p, level=0, roi="15:24,8:16,4:6", channels="CD3", quiet=True)
    assert "level 0" in e.value.field and "decodable" in e.value.expected


def test_ome_tiff_reads_only_tiles_that_meet_the_roi(tmp_path, full):
    p = write_ome_tiff(tmp_path / "img.ome.tif", full)
    keep = (slice(2, 3), slice(1, 3), slice(16, 32), slice(0, 16))
    n = corrupt_tiff_outside(p, 0, keep)
    assert n == 3 * 6 * 2 * 3 - 2
    v = read_tiff(p, level=0, crop="0:16,16:32,1:3", channels="CD8", quiet=True)
    np.testing.assert_array_equal(v.data, expected(full, 0, (slice(0, 16), slice(16, 32), slice(1, 3)), (2,)))
    with pytest.raises(DatasetError) as e:
        read_tiff(p, level=0, crop="0:17,16:32,1:3", channels="CD8", quiet=True)
    assert e.value.field == "image data"


def test_ome_zarr_peak_memory_is_the_cutout_not_the_level(tmp_path, rng):
    big = (np.arange(2 * 64 * 256 * 256, dtype=np.uint32) % 1000).astype(np.uint16).reshape(2, 64, 256, 256)
    p = write_ome_zarr(tmp_path / "big.ome.zarr", big, levels=1, chunks=(1, 8, 64, 64), names=["a", "b"])
    level_bytes = big.nbytes  # 16 MiB
    del big

    def peak(**kw):
        tracemalloc.start()
        try:
            v = read_ome_zarr(p, quiet=True, **kw)
            return tracemalloc.get_traced_memory()[1], v
        finally:
            tracemalloc.stop()

    small, v = peak(roi="100:132,60:92,10:18", channels="b")
    assert v.size == (32, 32, 8)
    whole, _ = peak()
    # the whole level (as float32: 2x its bytes) shows up in the trace, so a reader that decoded
    # the level and then sliced it would fail the first bound
    assert whole > 2 * level_bytes
    assert small < level_bytes / 16, f"peak {small} bytes for a 32 KiB cut-out of a {level_bytes}-byte level"


def test_time_axis_needs_an_index(tmp_path, rng):
    tczyx = rng.integers(0, 9, size=(2, 2, 3, 8, 8), dtype=np.uint8)
    p = write_ome_zarr(tmp_path / "t.ome.zarr", tczyx, axes="tczyx", chunks=(1, 1, 2, 4, 4), names=["a", "b"])
    with pytest.raises(DatasetError) as e:
        read_ome_zarr(p, quiet=True)
    assert e.value.field == "axis t" and "--index t=I" in e.value.expected
    v = read_ome_zarr(p, index={"t": 1}, level=1, quiet=True)
    np.testing.assert_array_equal(v.data, np.transpose(tczyx[1][:, :, ::2, ::2], (3, 2, 1, 0)))


def test_bioformats2raw_layout_is_followed(tmp_path, full):
    import zarr

    root = tmp_path / "b2r.zarr"
    zarr.open_group(str(root), mode="w", zarr_format=2).attrs["bioformats2raw.layout"] = 3
    write_ome_zarr(root / "0", full, chunks=CHUNKS)
    v = read_ome_zarr(root, level=1, channels="CD3", quiet=True)
    np.testing.assert_array_equal(v.data, expected(full, 1, channels=(1,)))
    with pytest.raises(DatasetError) as e:
        read_ome_zarr(root, series=1, quiet=True)
    assert e.value.field == "--series"


def test_cli_ome_zarr_and_ome_tiff_write_the_volume(tmp_path, full, capsys):
    z = write_ome_zarr(tmp_path / "img.ome.zarr", full, chunks=CHUNKS)
    t = write_ome_tiff(tmp_path / "img.ome.tif", full)
    want = expected(full, 1, (slice(2, 18), slice(0, 8), slice(1, 4)), (2, 1))
    for fmt, src in (("ome-zarr", z), ("ome-tiff", t), ("tiff", t)):
        out = tmp_path / f"{fmt}.nii"
        assert convert_main([fmt, str(src), str(out), "--level", "1", "--roi", "2:18,0:8,1:4",
                             "--channels", "CD8,CD3", "-q"]) == 0
        img = nib.load(out)
        np.testing.assert_array_equal(np.asarray(img.dataobj), want)
        assert tuple(float(s) for s in img.header.get_zooms()[:3]) == (0.5, 0.5, 1.5)
    assert no_temp_files(tmp_path) == []


BAD = [  # cli args after the input and output, the field named, a piece of the expectation
    (["--level", "3"], "level", "[0, 3)"),
    (["--level", "-1"], "level", "[0, 3)"),
    (["--roi-level", "7"], "--roi-level", "[0, 3)"),
    (["--level", "1", "--roi", "0:21,:,:"], "--roi (x)", "<= 20"),
    (["--roi", "5:5,:,:"], "--roi (x)", "start < stop"),
    (["--roi", "0:4,0:4"], "--roi", "three ranges"),
    (["--channels", "CD4"], "channels", "DAPI, CD3, CD8"),
    (["--channels", "DAPI,DAPI"], "channels", "at most once"),
]


@pytest.mark.parametrize("fmt", ["ome-zarr", "ome-tiff"])
@pytest.mark.parametrize("args,field,want", BAD)
def test_bad_options_name_the_file_field_and_expectation(tmp_path, full, capsys, fmt, args, field, want):
    src = (write_ome_zarr(tmp_path / "img.ome.zarr", full, chunks=CHUNKS) if fmt == "ome-zarr"
           else write_ome_tiff(tmp_path / "img.ome.tif", full))
    out = tmp_path / "out.nii"
    assert convert_main([fmt, str(src), str(out), "-q"] + args) == 2
    err = capsys.readouterr().err
    assert str(src) in err and f": {field}: expected" in err and want in err, err
    assert not out.exists() and no_temp_files(tmp_path) == []


def test_not_a_multiscale_image(tmp_path, full, capsys):
    import zarr

    plain = tmp_path / "plain.zarr"
    zarr.open_group(str(plain), mode="w").attrs["note"] = "no NGFF here"
    arr = tmp_path / "array.zarr"
    zarr.create_array(str(arr), shape=(4, 4), dtype="u1")
    empty = tmp_path / "folder"
    empty.mkdir()
    bad_level = write_ome_zarr(tmp_path / "badpath.ome.zarr", full, chunks=CHUNKS)
    import json

    meta = json.loads((bad_level / ".zattrs").read_text())
    meta["multiscales"][0]["datasets"][2]["path"] = "nope"
    (bad_level / ".zattrs").write_text(json.dumps(meta))
    plain_tiff = tmp_path / "plain.tif"
    import tifffile

    tifffile.imwrite(plain_tiff, full[0])
    cases = [("ome-zarr", plain, "multiscales", "multiscale image"),
             ("ome-zarr", arr, "header", "Zarr group holding a multiscale image"),
             ("ome-zarr", empty, "header", "Zarr group"),
             ("ome-zarr", tmp_path / "missing.zarr", "file", "an existing OME-Zarr folder"),
             ("ome-zarr", bad_level, "multiscales.datasets[2].path", "an array of the group"),
             ("ome-tiff", plain_tiff, "OME-XML", "an OME-TIFF")]
    for fmt, src, field, want in cases:
        out = tmp_path / "out.nii"
        argv = [fmt, str(src), str(out), "-q"] + (["--level", "2"] if "badpath" in str(src) else [])
        assert convert_main(argv) == 2, src
        err = capsys.readouterr().err
        assert str(src) in err and f": {field}: expected" in err and want in err, err
        assert not out.exists()
