"""Machine-readable progress for a host that runs mvr-embed (mvr-studio's "Compute an embedding").

With ``mvr-embed --progress-lines`` every step prints one line on stdout (flushed at once):

    progress <done>/<total> <stage>

``total`` is 100 and ``done`` never decreases: reading the volume 0, the unique value vectors 5,
the fit 10-80 (t-SNE: by iteration; UMAP: its start and end), placing the points not fitted 80-90
(by chunk), the default transfer function 90, writing 95, done 100. The person-readable log on
stderr is unchanged (and ``-q`` still silences it); without the option nothing is printed here.
"""
from __future__ import annotations

import sys

TOTAL = 100
FIT = (10, 80)
PLACE = (80, 90)

_enabled = False
_last = -1


def enable(on: bool = True) -> None:
    global _enabled, _last
    _enabled = bool(on)
    _last = -1


def enabled() -> bool:
    return _enabled


def report(done: float, stage: str) -> None:
    """One line, ``done`` in [0, TOTAL] (clamped, never below the last one)."""
    global _last
    if not _enabled:
        return
    d = max(_last, min(TOTAL, max(0, int(done))))
    _last = d
    stage = " ".join(str(stage).split())  # one line
    print(f"progress {d}/{TOTAL} {stage}", file=sys.stdout, flush=True)


def span(lo_hi: tuple[int, int], fraction: float, stage: str) -> None:
    lo, hi = lo_hi
    report(lo + (hi - lo) * min(1.0, max(0.0, float(fraction))), stage)
