"""Figures of the study: one module per stage, each writing its PNG and PDF."""

from __future__ import annotations

from pathlib import Path


def save(fig, png, pdf=None) -> None:
    """Write ``fig`` to ``png`` (and ``pdf``), 200 dpi, each atomically; close it."""
    import matplotlib.pyplot as plt

    from kirigami.files import atomic_path

    for path in (png, pdf):
        if path is None:
            continue
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=200, bbox_inches="tight", format=Path(path).suffix.lstrip("."))
    plt.close(fig)


def save_stem(fig, stem) -> None:
    """:func:`save` as ``stem.png`` and ``stem.pdf``."""
    stem = Path(stem)
    save(fig, stem.with_name(stem.name + ".png"), stem.with_name(stem.name + ".pdf"))
