"""Atomic file output: write to a temporary file beside the target, then rename.

A failed write (an exception anywhere inside the ``with`` block) removes the temporary file and
leaves any previous version of the target untouched, so nothing is ever half-written.
"""
from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path
from typing import Iterator


def _temp_name(target: Path) -> Path:
    # Keep the full original name (and so its extensions: .nii.gz, .npy, .png) at the end, because
    # writers such as nibabel, numpy and matplotlib choose the format from the extension.
    return target.with_name(f".tmp-{secrets.token_hex(4)}-{target.name}")


def _fsync_dir(d: Path) -> None:
    try:
        fd = os.open(d, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _fsync_file(p: Path) -> None:
    with open(p, "rb+") as f:
        os.fsync(f.fileno())


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike) -> Iterator[Path]:
    """Yields a temporary path to write; renames it onto ``target`` on success."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temp_name(target)
    try:
        yield tmp
        if not tmp.exists():
            raise FileNotFoundError(f"{tmp}: the writer produced no file")
        _fsync_file(tmp)
        os.replace(tmp, target)
        _fsync_dir(target.parent)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


@contextlib.contextmanager
def atomic_open(target: str | os.PathLike, mode: str = "w", **kwargs) -> Iterator:
    """Like ``open`` but atomic (text or binary write modes only)."""
    if not any(c in mode for c in "wx") or "+" in mode or "a" in mode:
        raise ValueError(f"atomic_open: mode {mode!r} is not a write mode")
    with atomic_path(target) as tmp:
        with open(tmp, mode.replace("x", "w"), **kwargs) as f:
            yield f


class AtomicGroup:
    """Several files that appear together or not at all.

    ``path(target)`` hands out temporary paths; ``commit()`` renames all of them. Leaving the
    ``with`` block by an exception (or without commit) removes every temporary file. The renames
    themselves are individually atomic; a crash in the middle of commit() can leave a subset of the
    new files, never a partial file.
    """

    def __init__(self) -> None:
        self._pending: list[tuple[Path, Path]] = []
        self._committed = False

    def path(self, target: str | os.PathLike) -> Path:
        target = Path(target)
        if any(t == target for _, t in self._pending):
            raise ValueError(f"{target}: written twice in one group")
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = _temp_name(target)
        self._pending.append((tmp, target))
        return tmp

    def commit(self) -> list[Path]:
        for tmp, target in self._pending:
            if not tmp.exists():
                raise FileNotFoundError(f"{target}: nothing was written to {tmp}")
        for tmp, _ in self._pending:
            _fsync_file(tmp)
        for tmp, target in self._pending:
            os.replace(tmp, target)
        for d in {t.parent for _, t in self._pending}:
            _fsync_dir(d)
        self._committed = True
        return [t for _, t in self._pending]

    def discard(self) -> None:
        for tmp, _ in self._pending:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()

    def __enter__(self) -> "AtomicGroup":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None or not self._committed:
            self.discard()
