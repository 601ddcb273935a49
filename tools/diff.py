#!/usr/bin/env python3
"""``make diff`` / ``make diff-check``: what changed since another revision (README, "make diff").

Compares the results record of this build (``_build/html/record.json``) with the
record of ``--base`` (default: the latest release tag before HEAD, else
``HEAD~1``), built or reused by ``tools/records.py``, ranked by ``tools/compare.py``.
Prints the summary; ``make diff`` also writes the page "Changes since <base>" to
``_build/changes/`` (included by the tracked stub ``book/_changes.md``, so the
work tree gets no generated file) and rebuilds the HTML with it (``--pdf``: the
HTML and the PDF, with the page as an appendix). ``--check`` writes no page and
exits 1 when a value, table cell, ``nav report`` result or curve changed by more
than ``--rtol``. A base revision this clone lacks (a shallow clone): one line
on stderr, exit status 2.
"""

from __future__ import annotations

import argparse
import difflib
import json
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare as cmp  # noqa: E402
import records  # noqa: E402
from records import ROOT, record_reader  # noqa: E402

sys.path.insert(0, str(ROOT))
from nav.book.fmt import number  # noqa: E402  (the book's one number formatter)

PAGE = ROOT / "_build" / "changes" / "_changes.md"  # included by book/_changes.md (record_site.py)
FIG_DIR = PAGE.parent / "_changes_files"
FIG_REF = "../_build/changes/_changes_files"  # the figures as the page's stub (in book/) names them
PDF_NAME = "em-3455-00-005.pdf"
SHOW, SHOW_REPORT, SHOW_CELLS = 15, 8, 8
ARROW = "→"


def fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return "—" if value is None else str(value)


def fmt_rel(rel: float | None, near_zero: bool = False) -> str:
    if rel is None:
        return "changed"
    text = "new (was 0)" if rel == float("inf") else f"{100 * rel:+.3g} %"
    return f"{text} (near 0)" if near_zero else text


SUPERSCRIPT = str.maketrans("0123456789-+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺")
POWER = re.compile(r"\{math\}`\{?(-?[0-9.]+)\\times 10\^\{(-?[0-9]+)\}\}?`")
TEX_WORDS = {"ell": "ℓ", "sigma": "σ", "times": "×", "circ": "°", "cdot": "·", "mu": "µ", "pi": "π",
             "theta": "θ", "phi": "φ", "psi": "ψ", "omega": "ω", "Delta": "Δ", "delta": "δ", "approx": "≈",
             "le": "≤", "ge": "≥", "pm": "±", "infty": "∞", "alpha": "α", "beta": "β", "tau": "τ"}


def tex_plain(text: str) -> str:
    """Readable Unicode for the TeX left in a recorded table cell or glued text:
    powers of ten as 1.2×10⁻⁵, \\mathrm{x} -> x, \\sqrt{x} -> √x, \\ell -> ℓ,
    x^{2} -> x²; a control word it does not know loses its backslash."""
    t = POWER.sub(lambda m: f"{m.group(1)}×10{m.group(2).translate(SUPERSCRIPT)}", str(text))
    t = re.sub(r"\{math\}`([^`]*)`", r"\1", t).replace("$", "")
    for _ in range(3):  # nested groups, innermost first
        t = re.sub(r"\\(?:mathrm|text|mathit|operatorname|mathbf|boldsymbol)\{([^{}]*)\}", r"\1", t)
        t = re.sub(r"\\sqrt\{([^{}]*)\}", lambda m: "√" + (m.group(1) if len(m.group(1)) == 1 else f"({m.group(1)})"), t)
        t = re.sub(r"\^\{([-+0-9]+)\}", lambda m: m.group(1).translate(SUPERSCRIPT), t)
        t = re.sub(r"\^([0-9])", lambda m: m.group(1).translate(SUPERSCRIPT), t)
    t = re.sub(r"\\([A-Za-z]+)", lambda m: TEX_WORDS.get(m.group(1), m.group(1)), t)
    t = t.replace("\\,", " ").replace("\\ ", " ").replace("\\%", "%").replace("{", "").replace("}", "")
    return " ".join(t.split()) if "\n" not in t else t


def shown(c: cmp.Change, side: str) -> str:
    """What the page printed, old or new (the value itself for a text or a schema-1 record)."""
    text = c.old_text if side == "old" else c.new_text
    value = c.old if side == "old" else c.new
    return tex_plain(text) if text is not None else fmt(value)


def unit_of(c: cmp.Change) -> str:
    return f" {c.unit}" if c.unit and c.unit != "1" else ""


def where_text(c: cmp.Change, chapters: dict[str, str]) -> str:
    """Where a value appears, as the terminal shows it: "Table 3.2", "§3.1" or the chapter's title."""
    return ", ".join(dict.fromkeys(w if isinstance(w, str) else w.get("number") or
                                   chapters.get(w.get("chapter", ""), w.get("chapter", "")) for w in c.where))


def _cell_labels(table: dict[str, Any], c: cmp.Change) -> tuple[str, str]:
    """The column header of a changed cell and, when its table has a column "unit"
    (the 30-h tables), " <its unit>" in the cell's row."""
    m = re.match(r".*\[(\d+),(\d+)\]", c.key)
    row, col = (int(m.group(1)), int(m.group(2))) if m else (0, 0)
    header = (table.get("header") or [[]])[-1]
    rows = (table.get("header") or []) + (table.get("rows") or [])
    at = next((i for i, h in enumerate(header) if h.strip().lower() == "unit"), None)
    unit = rows[row][at] if m and at not in (None, col) and row < len(rows) and at < len(rows[row]) else ""
    return tex_plain(header[col] if col < len(header) else ""), f" {tex_plain(unit)}" if unit else ""


def num4(value: Any) -> str:
    """A ``nav report`` number as the book prints it (4 significant digits)."""
    return tex_plain(number(value, 4, "text")) if isinstance(value, (int, float)) else fmt(value)


def report_shown(d: cmp.Diff) -> list[cmp.Change]:
    """The changed ``nav report`` results less the twin in rad of a result also given in deg."""
    keys = {c.key for c in d.report}
    return [c for c in d.report if not (c.key.endswith("_rad") and c.key[:-4] + "_deg" in keys)]


def horizon_cells(d: cmp.Diff) -> list[tuple[str, cmp.Change]]:
    cells = [(label, c) for label, cells in d.cells.items() if cmp.HORIZON_TABLES.match(label) for c in cells]
    return sorted(cells, key=lambda lc: lc[1].old is None or lc[1].new is None)  # changed, then added / removed


def summary(d: cmp.Diff, base: dict, new: dict, rtol: float) -> str:
    lines = [f"==> changes since {base['revision']} ({base['commit']}) in this build ({new.get('commit', '')}):",
             f"  values: {len(d.changed)} changed, {d.unchanged} unchanged, {len(d.added)} added, "
             f"{len(d.removed)} removed (relative tolerance {rtol:g})"]
    for c in d.data:
        lines.append(f"  data/ {c.key}: {fmt(c.old)} -> {fmt(c.new)}")
    report = report_shown(d)
    if report:
        lines.append(f"  nav report: {len(d.report)} results changed, the attitude at the horizon first:")
        for c in report[:SHOW_REPORT]:
            unit = f" {c.unit}" if c.unit else ""
            lines.append(f"    {fmt_rel(c.rel, c.near_zero):>12}  {c.key.removeprefix('report::')}: "
                         f"{num4(c.old)} {ARROW} {num4(c.new)}{unit}")
        if len(report) > SHOW_REPORT:
            lines.append(f"    ... and {len(report) - SHOW_REPORT} more")
    cells = horizon_cells(d)
    if cells:
        lines.append(f"  horizon tables: {len(cells)} cells changed")
        tables = new.get("tables", {})
        for label, c in cells[:SHOW_CELLS]:
            head, unit = _cell_labels(tables.get(label, {}), c)
            lines.append(f"    {fmt_rel(c.rel):>12}  {label} {c.key.split('] ', 1)[-1]} [{head}]: "
                         f"{tex_plain(fmt(c.old))} {ARROW} {tex_plain(fmt(c.new))}{unit}")
        if len(cells) > SHOW_CELLS:
            lines.append(f"    ... and {len(cells) - SHOW_CELLS} more")
    if d.changed:
        lines.append("  values, headlines first (near zero last):")
    chapters = new.get("chapters", {})
    for c in d.changed[:SHOW]:
        where = where_text(c, chapters)
        if c.rel is None:
            lines.append(f"    {'changed':>12}  {c.key}" + (f"  [{where}]" if where else ""))
            continue
        lines.append(f"    {fmt_rel(c.rel, c.near_zero):>12}  {shown(c, 'old')} {ARROW} {shown(c, 'new')}"
                     f"{unit_of(c)}  {c.key}" + (f"  [{where}]" if where else ""))
    if len(d.changed) > SHOW:
        lines.append(f"    ... and {len(d.changed) - SHOW} more")
    other = sum(len(v) for k, v in d.cells.items()) - len(cells)
    if other:
        lines.append(f"  other table cells: {other} changed in "
                     + ", ".join(k for k, v in d.cells.items() if v and not cmp.HORIZON_TABLES.match(k)))
    for label, worst in d.curves.items():
        lines.append(f"  figure {label}: curves changed (largest relative change {fmt_rel(worst)})")
    return "\n".join(lines)


# --------------------------------------------------------------------------
# the page (MyST): list tables, so that a cell can hold any block
# --------------------------------------------------------------------------
def _esc(text: Any) -> str:
    """Plain text as MyST inline text (no markup of its own)."""
    return re.sub(r"([\\`*_{}\[\]<>$|#~^])", r"\\\1", fmt(text))


def _fence(text: str, lang: str = "text") -> list[str]:
    ticks = "`" * max(3, 1 + max((len(m) for m in re.findall(r"`+", text)), default=0))
    return [f"{ticks}{lang}", *text.splitlines(), ticks]


def _inline(text: Any) -> list[str]:
    """A value as the page shows it: MyST as printed; several lines as a literal block."""
    s = fmt(text)
    if "\n" in s:
        return _fence(s)
    if re.search(r"\[\^|\{glue|\(\S+\)=|^#", s):  # footnotes, glue, targets: not for a second page
        return [f"`{s}`" if "`" not in s else _esc(s)]
    return [s]


def _plain(text: Any) -> list[str]:
    """A value of data/ (plain text, no markup): escaped; several lines as a literal block."""
    s = fmt(text)
    return _fence(s) if "\n" in s else [_esc(s)]


def _text_change(old: Any, new: Any, base_name: str) -> list[str]:
    o, n = fmt(old), fmt(new)
    if "\n" in o or "\n" in n:
        diff = difflib.unified_diff(o.splitlines(), n.splitlines(), base_name, "this build", lineterm="", n=1)
        return _fence("\n".join(diff), "diff")
    return [*_inline(o), "", ARROW, "", *_inline(n)]


def _list_table(headers: list[str], rows: list[list[list[str]]], widths: list[int]) -> list[str]:
    """A {list-table}: each cell a list of MyST lines (blocks allowed)."""
    out = [":::{list-table}", ":header-rows: 1", f":widths: {' '.join(map(str, widths))}", ":class: changes", ""]
    for row in [[[h] for h in headers], *rows]:
        for i, cell in enumerate(row):
            lines = cell or [""]
            out.append(("* - " if i == 0 else "  - ") + lines[0])
            out += [("    " + line) if line else "" for line in lines[1:]]
    return out + [":::", ""]


def where_links(c: cmp.Change, chapters: dict[str, str]) -> str:
    """Where a value appears, as links: {ref}`Table 3.2 <label>`, {doc}`§3.1 <chapter>`."""
    out = []
    for w in c.where:
        if isinstance(w, str):
            continue
        doc, number, label = w.get("chapter", ""), w.get("number"), w.get("label")
        if doc not in chapters:
            continue
        if label and number:
            out.append(f"{{ref}}`{number} <{label}>`")
        elif number:
            out.append(f"{{doc}}`{number} <{doc}>`")
        else:
            out.append(f"{{doc}}`{doc}`")
    if not out and c.chapter in chapters:
        out.append(f"{{doc}}`{c.chapter}`")
    return ", ".join(dict.fromkeys(out))


def _value_rows(changes: list[cmp.Change], chapters: dict[str, str], base_name: str) -> list[list[list[str]]]:
    rows = []
    for c in changes:
        name = [f"`{c.key.split('::')[-1]}`", "", where_links(c, chapters) or "—"]
        if c.rel is None:
            rows.append([name, _text_change(c.old, c.new, base_name), ["changed"]])
            continue
        old = c.old_text if c.old_text is not None else _esc(c.old)
        new = c.new_text if c.new_text is not None else _esc(c.new)
        unit = f" {_esc(c.unit)}" if c.unit and c.unit != "1" else ""
        rows.append([name, [f"{old} {ARROW} {new}{unit}"], [_esc(fmt_rel(c.rel, c.near_zero))]])
    return rows


def _book_order(new: dict) -> list[str]:
    order = list(new.get("order") or [])
    rest = sorted(set(new.get("chapters", {})) - set(order),
                  key=lambda d: [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", d)])
    return order + rest


def _numbers(curve: dict) -> tuple[list[float], list[float]]:
    """x and y of a recorded curve with a non-number (a NaN recorded as text, None) as NaN."""
    f = lambda v: float(v) if isinstance(v, (int, float)) else math.nan  # noqa: E731
    return [f(v) for v in curve["x"]], [f(v) for v in curve["y"]]


def _figures(d: cmp.Diff, base: dict, new: dict) -> list[str]:
    """Overlays of the two revisions' curves, for the figures whose curves changed;
    one sentence for the others."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out, same = [], []
    shutil.rmtree(FIG_DIR, ignore_errors=True)
    for label in sorted(set(base.get("figures", {})) & set(new.get("figures", {}))):
        old_c, new_c = base["figures"][label].get("curves"), new["figures"][label].get("curves")
        if not old_c or not new_c:
            continue
        if label not in d.curves:
            same.append(label)
            continue
        FIG_DIR.mkdir(parents=True, exist_ok=True)
        fig, ax = plt.subplots(figsize=(6.5, 3.6))
        xs = [x for c in old_c + new_c for x in _numbers(c)[0] if math.isfinite(x)]
        ys = [y for c in old_c + new_c for y in _numbers(c)[1] if math.isfinite(y)]
        for c in new_c:
            if len(c["x"]) > 1:
                ax.plot(*_numbers(c), lw=1.2, label=None if c["label"].startswith("_") else c["label"])
        for c in old_c:
            if len(c["x"]) > 1:
                ax.plot(*_numbers(c), "k--", lw=0.8)
        if xs and min(xs) > 0:
            ax.set_xscale("log")
        if ys and min(ys) > 0:
            ax.set_yscale("log")
        ax.set_title(f"curves of {label}: this build (solid), {base['revision']} (dashed)", fontsize=8)
        if any(not str(line.get_label()).startswith("_") for line in ax.get_lines()):
            ax.legend(fontsize=7)
        for ext in ("svg", "pdf"):
            fig.savefig(FIG_DIR / f"changes-{label}.{ext}", metadata={"Date": None} if ext == "svg" else
                        {"CreationDate": None})
        plt.close(fig)
        out += [f"```{{figure}} {FIG_REF}/changes-{label}.*", f":name: changes-{label}", "",
                f"The curves of {{numref}}`{label}` (its axes and units): this build (solid) and "
                f"{base['revision']} (dashed); changed by up to {fmt_rel(d.curves[label])}.", "```", ""]
    if same:
        out += ["Curves unchanged in " + ", ".join(f"{{numref}}`{label}`" for label in same) + ".", ""]
    return out


def pdf_state(stamp: str, pdf: bool) -> str:
    """What the site offers as its typeset PDF after this run (one sentence)."""
    if pdf:
        return "The typeset PDF of this build carries this page as an appendix (the site links it)."
    digest = record_reader.sources_digest(ROOT, stamp)
    if record_reader.pdf_digest(ROOT / "_build" / "pdf" / PDF_NAME) == digest:
        return "The site links the typeset PDF of these sources; it does not carry this page (make diff PDF=1)."
    return ("The site links no typeset PDF: the last one built (_build/pdf) is of other sources. "
            "`make` or `make diff PDF=1` builds it.")


def page(d: cmp.Diff, base: dict, new: dict, rtol: float, pdf: bool = False) -> str:
    stamp = new.get("commit", "")
    b = base["revision"]
    chapters = new.get("chapters", {})
    lines = [f"<!-- sources-digest {record_reader.sources_digest(ROOT, stamp)} -->",
             "<!-- written by make diff (tools/diff.py); not a source file -->", "",
             f"# Changes since {_esc(b)}", "",
             f"This build (commit `{stamp}`) against revision `{b}` (commit "
             f"`{base['commit']}`): {len(d.changed)} values changed by more than {rtol:g} (relative), "
             f"{d.unchanged} unchanged, {len(d.added)} added, {len(d.removed)} removed. "
             f"Values are shown as printed, in the unit printed; the change is that of the value. "
             f"Headlines first: the attitude at the horizon, other `nav report` results and the horizon tables; "
             f"values near zero last (tools/compare.py).", "", _esc(pdf_state(stamp, pdf)), ""]
    lines += ["## Assumptions changed", ""]
    lines += _list_table(["data file: field", b, "this build"],
                         [[[_esc(c.key)], _plain(c.old), _plain(c.new)] for c in d.data], [50, 25, 25]) \
        if d.data else ["None.", ""]
    lines += ["## Results of nav report", ""]
    lines += _list_table(["result", f"{b} {ARROW} this build", "change"],
                         [[[f"`{c.key.removeprefix('report::')}`"],
                           [f"{_esc(num4(c.old))} {ARROW} {_esc(num4(c.new))}" + (f" {c.unit}" if c.unit else "")],
                           [_esc(fmt_rel(c.rel, c.near_zero))]] for c in report_shown(d)], [50, 35, 15]) \
        if d.report else ["None.", ""]
    tables = {k: v for k, v in d.cells.items() if v}
    if tables:
        lines += ["## Table cells changed", ""]
        order = {doc: i for i, doc in enumerate(_book_order(new))}
        for label in sorted(tables, key=lambda k: (not cmp.HORIZON_TABLES.match(k),
                                                   order.get(new.get("tables", {}).get(k, {}).get("chapter"), 99), k)):
            t = new.get("tables", {}).get(label, {})
            known = label in new.get("tables", {}) and not label.startswith(tuple(chapters))
            ref = f"{{numref}}`{label}`" if known else f"{{doc}}`{t['chapter']}`" if t.get("chapter") in chapters \
                else _esc(label)
            lines += [f"In {ref}:", ""]
            lines += _list_table(["row", "column", f"{b} {ARROW} this build", "change"],
                                 [[[_esc(tex_plain(c.key.split('] ', 1)[-1]))], [_esc(_cell_labels(t, c)[0])],
                                   [f"{_esc(tex_plain(fmt(c.old)))} {ARROW} {_esc(tex_plain(fmt(c.new)))}"
                                    + _esc(_cell_labels(t, c)[1])],
                                   [_esc(fmt_rel(c.rel))]] for c in tables[label]], [35, 25, 28, 12])
    lines += ["## Values changed", ""]
    by_chapter: dict[str, list[cmp.Change]] = {}
    for c in d.changed:
        by_chapter.setdefault(c.chapter, []).append(c)
    known_order = _book_order(new)
    for doc in sorted(by_chapter, key=lambda x: known_order.index(x) if x in known_order else len(known_order)):
        title = f"{{doc}}`{doc}`" if doc in chapters else _esc(doc)
        lines += [f"### {_esc(chapters.get(doc, doc))}", "", f"In {title}:", ""]
        lines += _list_table(["value, where", f"{b} {ARROW} this build", "change"],
                             _value_rows(by_chapter[doc], chapters, b), [40, 42, 18])
    if not d.changed:
        lines += ["None.", ""]
    for title, keys in (("Values added", d.added), ("Values removed", d.removed)):
        if keys:
            lines += [f"## {title}", ""] + [f"- `{k}`" for k in keys] + [""]
    lines += ["## Figures", ""] + (_figures(d, base, new) or ["No figure curves recorded in both revisions.", ""])
    return "\n".join(lines).rstrip() + "\n"


def data_reader(base_sha: str):
    def read(side: str, path: str) -> str | None:
        if side == "new":
            p = ROOT / path
            return p.read_text(encoding="utf-8") if p.is_file() else None
        text = records.git("show", f"{base_sha}:{path}", check=False)
        return text or None
    return read


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="")
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--check", action="store_true", help="exit 1 on a change larger than rtol; no page")
    parser.add_argument("--pdf", action="store_true", help="also put the page into the PDF (appendix)")
    args = parser.parse_args(argv)
    base_rev = args.base or records.default_base()
    try:
        base_sha = records.resolve(base_rev)
    except records.NoRevision as exc:
        print(f"make diff: {exc}", file=sys.stderr)
        return 2
    current = json.loads((ROOT / "_build" / "html" / "record.json").read_text(encoding="utf-8"))
    records.cache_put(current)
    base = records.record_of(base_rev)
    d = cmp.compare(base, current, args.rtol, data_reader(base_sha))
    print(summary(d, base, current, args.rtol))
    if args.check:
        return 1 if d.any_change else 0
    PAGE.parent.mkdir(parents=True, exist_ok=True)
    PAGE.write_text(page(d, base, current, args.rtol, args.pdf), encoding="utf-8")
    # with --pdf both at once: the site publishes (and links) the PDF with the appendix
    subprocess.run(["make", "all" if args.pdf else "html"], cwd=ROOT, check=True,
                   env={**os.environ, **({"BOOK_CHANGES_PDF": "1"} if args.pdf else {})})
    print("==> page: _build/html/_changes.html" + (" (and the PDF's appendix)" if args.pdf else ""))
    site_pdf = ROOT / "_build" / "html" / PDF_NAME
    if not site_pdf.is_file():
        print(f"==> note: the site links no PDF (_build/pdf/{PDF_NAME} is of other sources or missing); "
              "`make` or `make diff PDF=1` builds it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
