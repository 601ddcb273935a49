"""Figure output and the one figure style of the book.

:func:`setup` (called by ``nav.book.chapter.start``) fixes the timestamp of
figure metadata, so that two builds of one commit give identical files.
``Chapter.figure`` applies the style (:func:`apply`) before a builder makes a
figure and displays what :func:`render` makes of it: SVG for HTML, PDF for
LaTeX. Figure builders create ``matplotlib.figure.Figure`` objects directly (no
pyplot state, nothing to close). matplotlib is imported by the first figure:
a chapter without figures never loads it (0.3-0.5 s of every such kernel).
"""

from __future__ import annotations

import base64
import io
import os
from typing import Any

MEMO_EPOCH = "974160000"
"""Fixed timestamp of figure metadata (the memo's date, 14 Nov 2000) unless the
build sets SOURCE_DATE_EPOCH itself: SVG/PDF bytes do not depend on the clock."""

RC = {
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
"""The book's matplotlib style."""


def setup() -> None:
    """Deterministic figure files for the chapter (``SOURCE_DATE_EPOCH``)."""
    os.environ.setdefault("SOURCE_DATE_EPOCH", MEMO_EPOCH)


def apply() -> None:
    """The book's style (:data:`RC`) for the figures made from here on."""
    import matplotlib

    matplotlib.rcParams.update(RC)


FORMATS = (("image/svg+xml", "svg"), ("application/pdf", "pdf"))
"""The mime types of a figure and their matplotlib formats: SVG for the HTML
site, PDF for the LaTeX build (text, base64-encoded as IPython's formatters do)."""


def render(fig: Any) -> dict[str, str]:
    """The display bundle of a matplotlib figure: ``text/plain`` and :data:`FORMATS`.

    What IPython's inline formatters make of it (a tight bounding box, padded
    by ``savefig.pad_inches``), with the layout computed once for both
    formats: the layout engine (constrained layout, most of a figure's cost)
    runs in one draw, then the figure keeps its positions and each format is
    one more draw. Formatting each format separately ran the layout and the
    bounding box twice per format.
    """
    import matplotlib

    fig.draw_without_rendering()
    bbox = fig.get_tightbbox().padded(matplotlib.rcParams["savefig.pad_inches"])
    with matplotlib.rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
        fig.set_layout_engine(None)  # positions kept; no engine: savefig draws once
    bundle = {"text/plain": repr(fig)}
    for mime, fmt in FORMATS:
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, bbox_inches=bbox, dpi=fig.dpi,
                    facecolor=fig.get_facecolor(), edgecolor=fig.get_edgecolor())
        data = buf.getvalue()
        bundle[mime] = data.decode("utf-8") if fmt == "svg" else base64.b64encode(data).decode("ascii")
    return bundle
