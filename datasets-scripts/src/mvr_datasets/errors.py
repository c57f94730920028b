"""Error type shared by every converter: it names the file, the field and what was expected."""
from __future__ import annotations

import os


class DatasetError(Exception):
    """An input (or option) that cannot be used.

    ``str(err)`` reads ``FILE: FIELD: expected EXPECTED, found FOUND`` so that a user can tell
    which file and which part of it is wrong without a traceback.
    """

    def __init__(self, file: str | os.PathLike | None, field: str, expected: str, found: str | None = None):
        self.file = None if file is None else os.fspath(file)
        self.field = field
        self.expected = expected
        if found is not None:
            found = " ".join(str(found).split())  # library messages can span lines
        self.found = found
        parts = []
        if self.file is not None:
            parts.append(self.file)
        if field:
            parts.append(field)
        msg = ": ".join(parts)
        msg = f"{msg}: expected {expected}" if msg else f"expected {expected}"
        if found is not None:
            msg += f", found {found}"
        super().__init__(msg)


def log(msg: str, *, quiet: bool = False) -> None:
    """Progress output goes to stderr so stdout stays machine-readable."""
    if not quiet:
        import sys

        print(msg, file=sys.stderr, flush=True)
