"""Tables for the book: a DataFrame rendered as a real MyST table.

Jupyter Book 1 prints a DataFrame as a monospace dump in the PDF. A chapter
instead displays :func:`myst_table`, whose only rich output is MyST Markdown:
myst-nb parses it into a docutils table, so the HTML gets an HTML table and
the PDF a LaTeX table, both numbered, captioned and referable by ``name``.
"""

from __future__ import annotations

import math
from typing import Callable

import pandas as pd

Formatter = Callable[[object], str]


def fmt_sig(value: object, digits: int = 4) -> str:
    """Format a number to ``digits`` significant digits (plain or e-notation)."""
    if isinstance(value, str):
        return value
    x = float(value)  # type: ignore[arg-type]
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if -3 <= exponent < 6:
        decimals = max(digits - 1 - exponent, 0)
        return f"{x:.{decimals}f}"
    return f"{x:.{digits - 1}e}"


def _cell(text: str) -> str:
    return text.replace("|", r"\|").replace("\n", " ")


class MystTable:
    """Display object whose rich representation is a MyST ``table`` directive."""

    def __init__(self, markdown: str, plain: str) -> None:
        self.markdown = markdown
        self.plain = plain

    def _repr_markdown_(self) -> str:
        return self.markdown

    def __repr__(self) -> str:
        return self.plain


def myst_table(
    df: pd.DataFrame,
    caption: str,
    name: str,
    *,
    formatter: Formatter = fmt_sig,
    index: bool = True,
    index_header: str = "",
    align: str = "right",
) -> MystTable:
    """Render ``df`` as a numbered MyST table with ``caption`` and label ``name``.

    Numbers are formatted by ``formatter`` (4 significant digits by default);
    strings pass through. Column names and index labels may contain MyST
    inline markup such as ``{math}`` roles.
    """
    headers = ([index_header] if index else []) + [str(c) for c in df.columns]
    rows = []
    for label, row in df.iterrows():
        cells = [formatter(v) for v in row.tolist()]
        rows.append(([str(label)] if index else []) + cells)
    aligns = (["left"] if index else []) + [align] * len(df.columns)
    sep = {"left": ":---", "right": "---:", "center": ":---:"}
    lines = [
        "| " + " | ".join(_cell(h) for h in headers) + " |",
        "| " + " | ".join(sep[a] for a in aligns) + " |",
    ]
    lines += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in rows]
    fence = "````"
    markdown = "\n".join(
        [f"{fence}{{table}} {caption}", f":name: {name}", ":align: center", ""]
        + lines
        + [fence]
    )
    return MystTable(markdown, df.to_string())
