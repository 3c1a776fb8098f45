"""Writing a figure: PNG (and PDF), 200 dpi, atomically, off-screen (matplotlib's Agg backend).

Apart from :mod:`kirigami.pipeline.step` so that a data job (a cell, a ring, a supercell) does not import
pyplot: only the modules of figure rules import this one.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from kirigami.files import atomic_path  # noqa: E402


def save_figure(fig, png, pdf=None) -> None:
    """Write ``fig`` to ``png`` (and ``pdf``), 200 dpi, each atomically; close it."""
    for path in (png, pdf):
        if path is None:
            continue
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=200, bbox_inches="tight", format=Path(path).suffix.lstrip("."))
    plt.close(fig)
