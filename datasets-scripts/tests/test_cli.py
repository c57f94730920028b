import os
import subprocess
import sys
from pathlib import Path

import nibabel as nib
import numpy as np
import pytest

from conftest import no_temp_files
from mvr_datasets.cli import convert_main, datasets_main, embed_main, main, plot_main, prepare_main
from mvr_datasets.scene import read_scene


def test_pipeline_points_to_scene(tmp_path, rng):
    # three "cell types" on an 8x8x4 grid, a quarter of the voxels without cells
    rows = ["x,y,z,CD3,CD8,CD20"]
    prof = np.array([[20, 1, 1], [1, 20, 1], [1, 1, 20]], float)
    for z in range(4):
        for y in range(8):
            for x in range(8):
                if (x + y) % 4 == 3:
                    continue
                t = (x // 3) % 3
                v = rng.poisson(prof[t])
                rows.append(f"{x},{y},{z},{v[0]},{v[1]},{v[2]}")
    csv = tmp_path / "cells.csv"
    csv.write_text("\n".join(rows) + "\n")
    raw, empty = tmp_path / "raw.nii.gz", tmp_path / "empty.npy"
    assert convert_main(["-q", "points", str(csv), str(raw), "--grid", "8,8,4", "--empty-mask", str(empty)]) == 0
    prep, mask = tmp_path / "prep.nii", tmp_path / "mask.npy"
    assert prepare_main(["-q", str(raw), str(prep), "--normalise", "arcsinh", "--cofactor", "5",
                         "--mask-in", str(empty), "--mask-out", str(mask)]) == 0
    m = np.load(mask)
    assert m.dtype == np.uint8 and m.shape == (256,) and m.sum() == np.load(empty).sum() == 64
    out = tmp_path / "scene"
    assert embed_main(["-q", str(prep), "--mask", str(mask), "--out-dir", str(out), "--iterations", "250",
                       "--name", "cells", "--mode", "material-nn"]) == 0
    s = read_scene(out / "scene.json")
    assert s["volume"] == {"file": "../prep.nii", "mask": "../mask.npy"}
    assert s["name"] == "cells" and s["settings"] == {"mode": "material-nn"}
    emb = np.load(out / s["embedding"]["file"])
    assert emb.shape == (256, 2) and emb.dtype == np.dtype("<f4")
    assert nib.load(out / s["volume"]["file"]).shape == (8, 8, 4, 3)
    assert len(s["transfer_function"]["regions"]) >= 2
    assert no_temp_files(tmp_path) == []


def test_errors_exit_2_with_message(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z,v\n0,0,0,oops\n")
    out = tmp_path / "o.nii"
    assert convert_main(["points", str(bad), str(out), "--grid", "2,2,2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mvr-convert: error: ") and "bad.csv: line 2, column 'v': expected a number" in err
    assert not out.exists()
    assert prepare_main([str(tmp_path / "none.nii"), str(out)]) == 2
    assert "none.nii: file: expected an existing NIfTI file" in capsys.readouterr().err
    assert convert_main(["tiff", str(bad), str(out), "--index", "T"]) == 2
    assert "--index: expected NAME=INDEX" in capsys.readouterr().err
    assert plot_main([str(bad), str(tmp_path / "p.png")]) == 2
    assert datasets_main(["realdata", "--out", str(tmp_path), "--only", "nope"]) == 2
    assert no_temp_files(tmp_path) == []


def test_embed_embedding_only(tmp_path, blob_volume):
    from mvr_datasets.volume import write_nifti

    vol, _ = blob_volume
    write_nifti(vol, tmp_path / "v.nii")
    e = tmp_path / "e.npy"
    assert embed_main(["-q", str(tmp_path / "v.nii"), "--embedding", str(e), "--no-scene", "--method", "tsne",
                       "--iterations", "100", "--max-points", "400", "--placement", "knn"]) == 0
    assert np.load(e).shape == (1200, 2) and sorted(p.name for p in tmp_path.iterdir()) == ["e.npy", "v.nii"]
    assert embed_main(["-q", str(tmp_path / "v.nii")]) == 2  # no output given


def test_bad_outputs_and_options_exit_2_before_any_work(tmp_path, blob_volume, capsys):
    from mvr_datasets.volume import write_nifti

    vol, _ = blob_volume
    v = tmp_path / "v.nii"
    write_nifti(vol, v)
    # An output not named .npy (np.save appended .npy to the temporary name: a traceback and a
    # stray file); options the embedding libraries would reject with a traceback.
    cases = [(["--embedding", str(tmp_path / "e.f32"), "--no-scene"], "--embedding"),
             (["--out-dir", str(tmp_path / "o"), "--perplexity", "0"], "--perplexity"),
             (["--out-dir", str(tmp_path / "o"), "--perplexity", "nan"], "--perplexity"),
             (["--out-dir", str(tmp_path / "o"), "--knn-k", "0"], "--knn-k"),
             (["--out-dir", str(tmp_path / "o"), "--seed", "-1"], "--seed"),
             (["--out-dir", str(tmp_path / "o"), "--iterations", "-5"], "--iterations")]
    for args, opt in cases:
        assert embed_main(["-q", str(v)] + args) == 2, args
        err = capsys.readouterr().err
        assert err.startswith("mvr-embed: error: ") and opt in err and "Traceback" not in err, err
    assert prepare_main(["-q", str(v), str(tmp_path / "p.nii"), "--mask-out", str(tmp_path / "bg")]) == 2
    assert "--mask-out" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.nii"]


def test_quiet_after_the_subcommand(tmp_path, capsys):
    assert datasets_main(["list", "-q"]) == 0
    src = tmp_path / "a.nii"
    nib.save(nib.Nifti1Image(np.arange(24, dtype=np.float32).reshape(2, 3, 4), np.eye(4)), src)
    assert convert_main(["nifti", str(src), str(tmp_path / "b.nii"), "-q"]) == 0
    assert capsys.readouterr().err == ""


def test_module_dispatch(capsys):
    assert main([]) == 2
    assert main(["datasets", "list"]) == 0
    assert "small_64D" in capsys.readouterr().out


def test_console_scripts_installed():
    bindir = Path(sys.executable).parent
    for name in ("mvr-convert", "mvr-prepare", "mvr-embed", "mvr-plot", "mvr-datasets"):
        assert (bindir / name).is_file(), f"{name} missing in {bindir}: run cmake/setup-venv.sh"
    r = subprocess.run([str(bindir / "mvr-plot"), "--help"], capture_output=True, text=True,
                       env={**os.environ, "PYTHONWARNINGS": "error"})
    assert r.returncode == 0 and "ms_per_frame" in r.stdout


def test_version_flag():
    with pytest.raises(SystemExit) as e:
        convert_main(["--version"])
    assert e.value.code == 0
