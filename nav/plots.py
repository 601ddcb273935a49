"""Figures of the book (matplotlib), shared style and output set-up.

Call :func:`setup` once at the top of a chapter: figures are then emitted as
SVG (HTML) and PDF (LaTeX) vector graphics, with deterministic content so
that two builds of the same commit give identical files.
"""

from __future__ import annotations

import os

import matplotlib

# Fixed timestamp for figure metadata (the memo's date, 14 Nov 2000) unless
# the build sets SOURCE_DATE_EPOCH itself: SVG/PDF bytes do not depend on the clock.
MEMO_EPOCH = "974160000"


def setup() -> None:
    """Vector, reproducible figure output for the book's chapters."""
    os.environ.setdefault("SOURCE_DATE_EPOCH", MEMO_EPOCH)
    matplotlib.rcParams.update(
        {
            "svg.hashsalt": "em-3455-00-005",
            "svg.fonttype": "path",
            "pdf.fonttype": 42,
            "figure.figsize": (7.0, 4.2),
            "figure.dpi": 100,
            "axes.grid": True,
            "grid.alpha": 0.35,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "legend.frameon": False,
            "font.size": 10,
        }
    )
    try:
        from matplotlib_inline.backend_inline import set_matplotlib_formats
    except ImportError:  # outside a kernel
        return
    set_matplotlib_formats("svg", "pdf")
