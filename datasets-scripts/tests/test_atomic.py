import numpy as np
import pytest

from mvr_datasets.atomic import AtomicGroup, atomic_open, atomic_path
from conftest import no_temp_files


def test_atomic_open_replaces_only_on_success(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(target, "w") as f:
            f.write("half")
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert no_temp_files(tmp_path) == []
    with atomic_open(target, "w") as f:
        f.write("new")
    assert target.read_text() == "new"
    assert no_temp_files(tmp_path) == []


def test_atomic_path_keeps_extension_for_writers(tmp_path):
    target = tmp_path / "sub" / "vol.nii.gz"
    with atomic_path(target) as tmp:
        assert tmp.name.endswith("vol.nii.gz") and tmp.parent == target.parent
        tmp.write_bytes(b"x")
    assert target.read_bytes() == b"x"


def test_atomic_path_without_output_fails_and_leaves_nothing(tmp_path):
    with pytest.raises(FileNotFoundError):
        with atomic_path(tmp_path / "never.npy"):
            pass
    assert list(tmp_path.iterdir()) == []


def test_atomic_open_rejects_read_modes(tmp_path):
    with pytest.raises(ValueError):
        with atomic_open(tmp_path / "x", "r"):
            pass


def test_group_all_or_nothing(tmp_path):
    a, b = tmp_path / "a.npy", tmp_path / "b.npy"
    with pytest.raises(ValueError):
        with AtomicGroup() as g:
            np.save(g.path(a), np.zeros(3))
            raise ValueError("second file failed")
    assert not a.exists() and not b.exists() and no_temp_files(tmp_path) == []
    with AtomicGroup() as g:
        np.save(g.path(a), np.zeros(3))
        np.save(g.path(b), np.ones(3))
        g.commit()
    assert np.load(b).sum() == 3 and no_temp_files(tmp_path) == []


def test_group_without_commit_discards(tmp_path):
    with AtomicGroup() as g:
        g.path(tmp_path / "x.txt").write_text("x")
    assert list(tmp_path.iterdir()) == []


def test_group_rejects_same_target_twice(tmp_path):
    with AtomicGroup() as g:
        g.path(tmp_path / "x")
        with pytest.raises(ValueError):
            g.path(tmp_path / "x")


def test_group_makes_missing_folders_and_its_errors_name_the_target(tmp_path):
    deep = tmp_path / "a" / "b" / "c.txt"
    with AtomicGroup() as g:
        g.path(deep).write_text("x")
        with pytest.raises(ValueError, match=r"c\.txt: written twice in one group"):
            g.path(deep)
        g.commit()
    assert deep.read_text() == "x"
    with pytest.raises(FileNotFoundError, match=r"never\.txt: nothing was written to .*\.tmp-"):
        with AtomicGroup() as g:
            g.path(tmp_path / "a" / "never.txt")
            g.commit()
    assert no_temp_files(tmp_path) == []
