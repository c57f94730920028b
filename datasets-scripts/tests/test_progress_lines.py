"""mvr-embed --progress-lines: 'progress <done>/<total> <stage>' lines on stdout that rise from 0 to
100 through the fit and the placement (what mvr-studio's progress bar shows); without the option
stdout stays empty, and -q silences the stderr log but not the progress lines."""
import re

import numpy as np

from mvr_datasets.cli import embed_main

LINE = re.compile(r"^progress (\d+)/(\d+) (\S.*)$")


def _lines(out: str) -> list[tuple[int, int, str]]:
    rows = []
    for line in out.splitlines():
        m = LINE.match(line)
        assert m, f"not a progress line: {line!r}"
        rows.append((int(m[1]), int(m[2]), m[3]))
    return rows


def test_progress_lines_rise_through_fit_and_placement(tmp_path, blob_volume, capsys):
    from mvr_datasets.volume import write_nifti

    vol, _ = blob_volume
    write_nifti(vol, tmp_path / "v.nii")
    out = tmp_path / "o"
    # 1200 voxels, 400 fitted: the placement runs in chunks of 200 (4 chunks)
    assert embed_main(["-q", "--progress-lines", str(tmp_path / "v.nii"), "--out-dir", str(out), "--method", "tsne",
                       "--iterations", "100", "--max-points", "400", "--place-chunk", "200"]) == 0
    cap = capsys.readouterr()
    assert cap.err == ""  # -q: no log
    rows = _lines(cap.out)
    done = [d for d, _, _ in rows]
    assert all(t == 100 for _, t, _ in rows)
    assert done[0] == 0 and done[-1] == 100 and rows[-1][2] == "done"
    assert done == sorted(done)
    fit = [d for d, _, s in rows if s.startswith("t-SNE fit")]
    place = [d for d, _, s in rows if s.startswith("placing the points not fitted")]
    assert len(fit) >= 3 and 10 < min(fit) and max(fit) <= 80, rows  # by iteration, inside the fit's span
    assert len(place) == 4 and 80 < place[0] < place[-1] == 90, rows  # one per chunk
    assert (out / "scene.json").is_file() and np.load(out / "embedding.npy").shape == (1200, 2)


def test_no_progress_lines_without_the_option(tmp_path, blob_volume, capsys):
    from mvr_datasets.volume import write_nifti

    vol, _ = blob_volume
    write_nifti(vol, tmp_path / "v.nii")
    assert embed_main([str(tmp_path / "v.nii"), "--out-dir", str(tmp_path / "o"), "--method", "umap",
                       "--max-points", "400"]) == 0
    cap = capsys.readouterr()
    assert cap.out == "" and "mvr-embed: wrote" in cap.err
