"""Sphinx extension: the results record, the value role, tables as CSV, provenance lines.

* **The value role** ``{val}`key```: the text the chapter's kernel glued under ``key``
  (``C.num``, ``C.text``; the chapter record, ``nav/book/record_schema.py``), parsed as MyST, in a
  node that carries the key. A key the chapter did not glue is an error.
* **Results record** (``record.json`` in the HTML site, schema: ``nav/book/record_schema.py``):
  the chapter records merged with what only the doctree knows (where each value appears, the
  tables' cells, the captions as printed, the numbers a reader sees), the ``nav report --json``
  the Makefile made, the digests of ``data/`` and ``nav/``. Nothing of myst-nb is read or wrapped:
  a figure or table is matched to its record by its label (the key of ``C.figure``/``C.table``).
* **CSV**: each table with a caption is written to ``_tables/tab-<number>-<name>.csv``
  (``tab-3-1-readings.csv`` is Table 3.1): the cell text as the page shows it in plain text (inline
  math and units without LaTeX, ``m \\times 10^{e}`` as ``me``, an ASCII minus), and beside each
  column of numbers a ``(full precision)`` column with the unrounded values the chapter record
  keeps (``nav.book.tables.MystTable``). The caption links it.
* **Provenance**: a figure or table whose record has a provenance (``nav.book.trace``: the
  function given to ``C.run`` and the ``data/`` files its records were read from) gets a line
  under its caption naming them; in HTML these link into the site's own source view (``_code/``),
  a function at its ``def``, a data file at the line of the first field read (``data_lines``).
* **The site around it** (the typeset PDF, ``_code/``, the page of ``make diff``):
  ``record_site.py``.
"""

from __future__ import annotations

import csv
import io
import json
import posixpath
import re
import sys
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective, SphinxRole

from nav.book import record_schema as schema

sys.path.insert(0, str(Path(__file__).resolve().parent))
import record_reader  # noqa: E402
import record_site  # noqa: E402
from record_site import CODE_DIR  # noqa: E402

logger = logging.getLogger(__name__)

RECORD_NAME = "record.json"
TABLE_DIR = "_tables"
SCHEMA = schema.SCHEMA  # nav/book/record_schema.py


# --------------------------------------------------------------------------
# the chapter records (written by the kernels) and the value role
# --------------------------------------------------------------------------
_RECORDS: dict[Path, tuple[float, Any]] = {}


def _json(path: Path) -> Any:
    """The JSON of ``path``, read again only when the file changed (each process reads it once)."""
    stamp = path.stat().st_mtime_ns
    kept = _RECORDS.get(path)
    if kept is None or kept[0] != stamp:
        kept = _RECORDS[path] = (stamp, json.loads(path.read_text(encoding="utf-8")))
    return kept[1]


def chapter_record(env: Any, docname: str) -> dict[str, Any]:
    """What the kernel of chapter ``docname`` glued (``nav.book.record_schema``); empty if nothing."""
    folder = Path(env.mystnb_config.execution_cache_path).resolve().parent / schema.RECORDS_DIR
    if not (folder / schema.INDEX).is_file():
        return {}  # nothing executed by preexec.py: a chapter is then not in the cache (cache_only)
    try:
        key = _json(folder / schema.INDEX).get(docname)
        return _json(folder / f"{key}.json") if key else {}
    except OSError as exc:
        raise RuntimeError(f"{docname}: no chapter record ({exc}): book/_ext/preexec.py writes "
                           "them before Sphinx starts; run make again") from None


class ValueRole(SphinxRole):
    """``{val}`key```: the text the chapter glued under ``key`` (``C.num``, ``C.text``), parsed as
    MyST, in a node that carries the key (where the record says the value appears)."""

    def run(self) -> tuple[list[nodes.Node], list[nodes.system_message]]:
        entry = chapter_record(self.env, self.env.docname).get("values", {}).get(self.text)
        if entry is None:
            msg = self.inliner.reporter.error(
                f"{{val}}`{self.text}`: the chapter glued no value under this key (C.num, C.text)",
                line=self.lineno)
            return [self.inliner.problematic(self.rawtext, self.rawtext, msg)], [msg]
        children, messages = self.inliner.parse(entry["text"], self.lineno, self.inliner, self.inliner.parent)
        node = nodes.inline("", "", *children)
        node["record_glue"] = self.text
        return [node], messages


class ValueDirective(SphinxDirective):
    """```{val} key```: the block form of ``{val}`` (a glued MyST text of several paragraphs)."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        key = self.arguments[0]
        entry = chapter_record(self.env, self.env.docname).get("values", {}).get(key)
        if entry is None:
            raise self.error(f"{{val}} {key}: the chapter glued no value under this key (C.num, C.text)")
        node = nodes.container()
        node["record_glue"] = key
        self.state.nested_parse(StringList(entry["text"].splitlines(), self.get_source_info()[0]),
                                self.content_offset, node)
        return [node]


# --------------------------------------------------------------------------
# reading: where each value appears, the tables and figures of a chapter
# --------------------------------------------------------------------------
def _text(node: nodes.Node) -> str:
    return " ".join(node.astext().split())


SCI = re.compile(r"\{?(-?[0-9.]+)\s*\\times\s*10\^\{(-?[0-9]+)\}\}?")
MATHRM = re.compile(r"\\(?:mathrm|text|mathit|operatorname)\{([^{}]*)\}")


SQRT = re.compile(r"\\sqrt\{([^{}]*)\}")
SUBSUP = re.compile(r"([_^])\{([^{}]*)\}")
STRUCTURAL = r"(?:mathrm|text|mathit|operatorname|sqrt)(?![A-Za-z])"
COMMAND = re.compile(r"\\(?!" + STRUCTURAL + r")([A-Za-z]+)\s*(?=([A-Za-z])?)")
TEX_WORDS = {"times": " x ", "cdot": " * ", "ldots": "...", "dots": "...", "cdots": "...", "mu": "µ",
             "circ": " deg", "pm": " +/- ", "le": " <= ", "ge": " >= ", "approx": " ~ ", "left": "", "right": ""}


def tex_to_text(tex: str) -> str:
    """Plain text of the inline math of a table cell: m \\times 10^{e} -> me, \\mathrm{x} -> x,
    \\sqrt{h} -> sqrt(h), p_{11} -> p_11, 3{:}6 -> 3:6, \\sigma -> sigma; no backslash or brace is left."""
    text = SCI.sub(lambda m: f"{m.group(1)}e{m.group(2)}", tex)
    text = COMMAND.sub(lambda m: TEX_WORDS.get(m.group(1), m.group(1)) + (" " if m.group(2) else ""), text)
    text = text.replace("\\,", " ").replace("\\ ", " ").replace("\\;", " ").replace("\\!", "")
    before = None
    while before != text:  # innermost groups first: \sqrt{\mathrm{s}}, \sqrt{p_{11}(0)}
        before = text
        text = SQRT.sub(r"sqrt(\1)", MATHRM.sub(r"\1", SUBSUP.sub(r"\1\2", text)))
    text = text.replace("\\", "").replace("{", "").replace("}", "")
    return " ".join(text.split())


def cell_text(node: nodes.Node) -> str:
    """What a table cell shows, as text; its math as ``tex_to_text``."""
    if isinstance(node, nodes.math):
        return tex_to_text(node.astext())
    if isinstance(node, nodes.Text):
        return str(node)
    return "".join(cell_text(c) for c in node.children)


def _label(node: nodes.Element) -> str | None:
    ids = node.get("ids") or []
    names = node.get("names") or []
    for name in names:  # an explicit label, e.g. (sec-velocity)= or :name:
        if name in ids:
            return name
    return ids[0] if ids else None


def _context(node: nodes.Node) -> dict[str, str | None]:
    where: dict[str, str | None] = {"section": None, "figure": None, "table": None}
    parent = node.parent
    while parent is not None:
        for kind, cls in (("table", nodes.table), ("figure", nodes.figure), ("section", nodes.section)):
            if isinstance(parent, cls) and where[kind] is None:
                where[kind] = _label(parent)
        parent = parent.parent
    return where


def _table_id(table: nodes.table, docname: str, index: int) -> str:
    return _label(table) or f"{docname}-table-{index + 1}"


def table_cells(table: nodes.table) -> tuple[list[list[str]], list[list[str]]]:
    """(header rows, body rows) of a docutils table: the text of each cell."""
    header: list[list[str]] = []
    body: list[list[str]] = []
    for group in table.findall(nodes.tgroup):
        for part, rows in ((nodes.thead, header), (nodes.tbody, body)):
            for section in group.children:
                if isinstance(section, part):
                    for row in section.children:
                        rows.append([" ".join(cell_text(entry).split()) for entry in row.children])
    return header, body


def _on_doctree_read(app: Sphinx, doctree: nodes.document) -> None:
    """Where each value of the chapter record appears; the tables and figures with their
    provenance (matched by label: the key of ``C.table`` and ``C.figure`` is the label)."""
    env, doc = app.env, app.env.docname
    rec = chapter_record(env, doc)
    entry = env.__dict__.setdefault("record_docs", {}).setdefault(doc, {})
    entry["values"] = rec.get("values", {})
    appears: dict[str, list[dict[str, Any]]] = {}
    for node in doctree.findall(nodes.Element):
        if node.get("record_glue") is not None and _text(node):  # an empty text shows nothing
            appears.setdefault(node["record_glue"], []).append(
                {"chapter": doc, **_context(node), "text": _text(node)})
    entry["appears"] = appears
    shown = rec.get("tables", {})
    tables, entry["table_values"] = {}, {}
    for i, table in enumerate(doctree.findall(nodes.table)):
        titles = [c for c in table.children if isinstance(c, nodes.title)]
        header, body = table_cells(table)
        label = _table_id(table, doc, i)
        made = shown.get(label, {})
        tables[label] = {"chapter": doc, "caption": _text(titles[0]) if titles else "", "header": header,
                         "rows": body, "provenance": made.get("provenance"), "section": _context(table)["section"]}
        entry["table_values"][label] = made.get("values")
    entry["tables"] = tables
    figures, made_figures = {}, rec.get("figures", {})
    for fig in doctree.findall(nodes.figure):
        label = _label(fig)
        if not label:
            continue
        made = made_figures.get(label, {})
        for image in fig.findall(nodes.image) if made.get("alt") else ():
            image.setdefault("alt", made["alt"])  # C.figure's description: the image's alt text
        captions = [c for c in fig.children if isinstance(c, nodes.caption)]
        figures[label] = {"chapter": doc, "caption": _text(captions[0]) if captions else "",
                          "glue": label if made else None, "provenance": made.get("provenance")}
    entry["figures"] = figures
    for kind, key in [("figure", k) for k in made_figures if k not in figures] + [
            ("table", k) for k in shown if k not in doctree.ids and f"equation-{k}" not in doctree.ids]:
        logger.warning(f"C.{kind}({key!r}) is shown under no {kind} labelled {key!r} (:name: {key})",
                       location=doc)


def _on_purge_doc(app: Sphinx, env: Any, docname: str) -> None:
    env.__dict__.setdefault("record_docs", {}).pop(docname, None)


def _on_merge_info(app: Sphinx, env: Any, docnames: set[str], other: Any) -> None:
    mine = env.__dict__.setdefault("record_docs", {})
    for name, entry in getattr(other, "record_docs", {}).items():
        if name in docnames:
            mine[name] = entry


# --------------------------------------------------------------------------
# writing: CSV links, provenance lines, the record
# --------------------------------------------------------------------------
def _rel(docname: str, target: str) -> str:
    return posixpath.relpath(target, posixpath.dirname(docname) or ".")


def _code_ref(app: Sphinx, docname: str, item: dict[str, Any], html: bool) -> nodes.Node:
    """The name of a nav function, linked to its line in the site's source view."""
    func = item.get("function", "?")
    if html and item.get("file"):
        uri = _rel(docname, f"{CODE_DIR}/{item['file']}.html") + f"#L-{item.get('line', 1)}"
        return nodes.reference("", "", nodes.literal(func, func), refuri=uri, internal=True)
    return nodes.literal(func, func)


def provenance_functions(prov: dict[str, Any]) -> list[dict[str, Any]]:
    """The computing functions of a provenance, the main one first."""
    return prov.get("functions") or [{k: prov[k] for k in ("function", "file", "line") if k in prov}]


def _provenance_line(app: Sphinx, docname: str, prov: dict[str, Any], html: bool) -> nodes.paragraph:
    """"Computed by f[, g] from data/a.toml, ...; shown by h." (links in HTML)."""
    para = nodes.paragraph(classes=["record-provenance"])
    para += nodes.Text("Computed by ")
    functions = provenance_functions(prov)
    for i, item in enumerate(functions):
        if i:
            para += nodes.Text(", ")
        para += _code_ref(app, docname, item, html)
    files = prov.get("data_files") or []
    if files:
        para += nodes.Text(" from ")
        for i, name in enumerate(files):
            if i:
                para += nodes.Text(", ")
            if html:  # at the line of the first field read there (trace.py, data_lines)
                line = (prov.get("data_lines") or {}).get(name)
                uri = _rel(docname, f"{CODE_DIR}/{name}.html") + (f"#L-{line}" if line else "")
                para += nodes.reference("", "", nodes.literal(name, name), refuri=uri, internal=True)
            else:
                para += nodes.literal(name, name)
    shown = prov.get("shown_by")
    if shown and shown.get("function") not in {f.get("function") for f in functions}:
        para += nodes.Text("; shown by ")
        para += _code_ref(app, docname, shown, html)
    para += nodes.Text(".")
    return para


FULL = " (full precision)"
"""The header suffix of a CSV column of unrounded values."""


def csv_name(label: str, number: tuple[int, ...] | list[int] | None) -> str:
    """``tab-<number>-<name>.csv``: tab-3-readings, Table 3.1 -> tab-3-1-readings.csv;
    tab-entry-angles, Table 11.2 -> tab-11-2-angles.csv (the label without its
    chapter part); the label itself when the table has no number."""
    if not number:
        return f"{label}.csv"
    name = re.sub(r"^(?:tab|table)-", "", label)
    name = re.sub(r"^[0-9a-z]+-(?=.)", "", name) if "-" in name else name
    return f"tab-{'-'.join(str(n) for n in number)}-{name}.csv"


def _table_number(app: Sphinx, docname: str, label: str) -> tuple[int, ...] | None:
    number = app.env.toc_fignumbers.get(docname, {}).get("table", {}).get(label)
    return tuple(number) if number else None


def csv_rows(header: list[list[str]], rows: list[list[str]],
             values: list[list[float | None]] | None) -> list[list[str]]:
    """The CSV of a table: its text (ASCII minus) and, after each column that
    holds numbers, that column's unrounded ``values`` (when they match the body)."""
    def ascii(row: list[str]) -> list[str]:
        return [c.replace("\u2212", "-") for c in row]

    header, rows = [ascii(r) for r in header], [ascii(r) for r in rows]
    if not values or len(values) != len(rows) or any(len(v) != len(r) for v, r in zip(values, rows)):
        return header + rows
    numeric = [j for j in range(len(rows[0]) if rows else 0) if any(v[j] is not None for v in values)]
    def widen(row: list[str], extra: list[str]) -> list[str]:
        out: list[str] = []
        for j, cell in enumerate(row):
            out.append(cell)
            if j in numeric:
                out.append(extra[j])
        return out

    head = [widen(h, [f"{c}{FULL}" for c in h]) for h in header]
    body = [widen(r, ["" if x is None else repr(float(x)) for x in v]) for r, v in zip(rows, values)]
    return head + body


def _write_csv(path: Path, rows: list[list[str]]) -> None:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerows(rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(buf.getvalue(), encoding="utf-8")


CAPTIONS = ".record-captions.json"
"""Beside the HTML output: the captions as the pages print them (references
resolved: "(1.1)", "Chapter 2", not "eq-1-1", "Chapter %s"), kept across
incremental builds (a page not rewritten keeps its captions)."""


def _captions_file(app: Sphinx) -> Path:
    return Path(app.outdir).parent / CAPTIONS


def _keep_captions(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """The resolved captions of this page's tables and figures, for the record."""
    found: dict[str, str] = {}
    for i, table in enumerate(doctree.findall(nodes.table)):
        titles = [c for c in table.children if isinstance(c, nodes.title)]
        if titles:
            found[_table_id(table, docname, i)] = _text(titles[0])
    for fig in doctree.findall(nodes.figure):
        captions = [c for c in fig.children if isinstance(c, nodes.caption)]
        if _label(fig) and captions:
            found[_label(fig)] = _text(captions[0])
    app.__dict__.setdefault("record_captions", {})[docname] = found


def resolved_captions(app: Sphinx) -> dict[str, dict[str, str]]:
    """Docname -> label -> resolved caption: those of earlier builds updated by this one's."""
    try:
        kept = json.loads(_captions_file(app).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        kept = {}
    kept.update(app.__dict__.get("record_captions", {}))
    return kept


def _made(env: Any) -> dict[str, dict[str, Any]]:
    """The tables' and figures' records of every chapter, by label (labels are unique in the
    book; the LaTeX builder resolves the whole book as one doctree under the root's name)."""
    out: dict[str, dict[str, Any]] = {"tables": {}, "figures": {}, "table_values": {}}
    for entry in env.__dict__.get("record_docs", {}).values():
        for kind in out:
            out[kind].update(entry.get(kind, {}))
    return out


def _on_doctree_resolved(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    html = app.builder.format == "html"
    if not html and app.builder.name != "latex":
        return
    if html:
        _keep_captions(app, doctree, docname)
    made = _made(app.env)
    for i, table in enumerate(list(doctree.findall(nodes.table))):
        titles = [c for c in table.children if isinstance(c, nodes.title)]
        label = _table_id(table, docname, i)
        if html and titles:
            header, body = table_cells(table)
            name = csv_name(label, _table_number(app, docname, label))
            _write_csv(Path(app.outdir) / TABLE_DIR / name,
                       csv_rows(header, body, made.get("table_values", {}).get(label)))
            link = nodes.reference("", "CSV", refuri=_rel(docname, f"{TABLE_DIR}/{name}"),
                                   classes=["record-csv"], internal=True)
            titles[0] += [nodes.Text(" "), link]
        prov = made.get("tables", {}).get(label, {}).get("provenance")
        if prov:
            parent, at = table.parent, table.parent.index(table) + 1
            line = [_provenance_line(app, docname, prov, html)]
            if not html:  # one page: a line split by a page break reads as two
                line = [nodes.raw("", r"\begin{samepage}", format="latex"), *line,
                        nodes.raw("", r"\end{samepage}", format="latex")]
            parent[at:at] = line
    for fig in doctree.findall(nodes.figure):
        prov = made.get("figures", {}).get(_label(fig) or "", {}).get("provenance")
        if prov:
            fig += nodes.legend("", _provenance_line(app, docname, prov, html))


def _root(app: Sphinx) -> Path:
    return Path(app.srcdir).resolve().parent


REPORT = "nav-report.json"
"""Beside the HTML output: ``python -m nav report --json``, made by the Makefile."""


def _nav_report(app: Sphinx) -> Any:
    """The ``nav report --json`` the Makefile wrote beside the output (``REPORT``)."""
    path = Path(app.outdir).parent / REPORT
    try:
        report = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise RuntimeError(f"{path}: no nav report ({exc}); the Makefile writes it: run make html") from None
    return record_reader.normalize_report(report, _root(app))


def book_order(env: Any, root_doc: str) -> list[str]:
    """The documents in reading order (the root, then its toctrees depth first)."""
    out: list[str] = []

    def walk(doc: str) -> None:
        if doc not in out:
            out.append(doc)
            for child in env.toctree_includes.get(doc, []):
                walk(child)

    walk(root_doc)
    return out


def _number_of(env: Any, labels: dict[str, Any], where: dict[str, Any]) -> dict[str, Any]:
    """Where a value appears, as the reader names it: ``{"number": "Table 3.2" | "§3.1" |
    None, "label": an explicit label ({ref} target) or None}``, the table or figure
    if it has a number, else the section."""
    doc = where.get("chapter") or ""
    for kind in ("table", "figure"):
        label = where.get(kind)
        num = env.toc_fignumbers.get(doc, {}).get(kind, {}).get(label) if label else None
        if num:
            explicit = label if labels.get(label, ("",))[0] == doc else None
            return {"number": f"{kind.title()} {'.'.join(map(str, num))}", "label": explicit}
    label = where.get("section")
    num = env.toc_secnumbers.get(doc, {}).get(f"#{label}") if label else None
    explicit = label if label and labels.get(label, ("",))[0] == doc else None
    return {"number": f"§{'.'.join(map(str, num))}" if num else None, "label": explicit}


def _number_text(app: Sphinx, docname: str, label: str) -> str | None:
    """"3.1" for Table 3.1 (None for a table without a number)."""
    number = _table_number(app, docname, label)
    return ".".join(str(n) for n in number) if number else None


def build_record(app: Sphinx) -> dict[str, Any]:
    """The results record of this build (see the module docstring)."""
    docs = app.env.__dict__.get("record_docs", {})
    found = app.env.found_docs
    labels = app.env.get_domain("std").labels
    values: dict[str, Any] = {}
    tables: dict[str, Any] = {}
    figures: dict[str, Any] = {}
    captions = resolved_captions(app)
    for doc in sorted(d for d in docs if d in found and d != "_changes"):
        entry = docs[doc]
        appears = entry.get("appears", {})
        for key, value in entry.get("values", {}).items():
            where = appears.get(key, [])
            if not where:
                continue  # glued but never printed: not a statement of the book
            where = [{**w, **_number_of(app.env, labels, w)} for w in where]
            values[f"{doc}::{key}"] = {**value, "chapter": doc, "appears": where}
        shown = captions.get(doc, {})
        tables.update({k: {**t, "caption": shown.get(k, t["caption"])} for k, t in entry.get("tables", {}).items()})
        figures.update({k: {**f, "caption": shown.get(k, f["caption"])} for k, f in entry.get("figures", {}).items()})
    for label, fig in list(figures.items()):
        prov = dict(fig.get("provenance") or {})
        curves = prov.pop("curves", None)
        number = app.env.toc_fignumbers.get(fig["chapter"], {}).get("figure", {}).get(label)
        figures[label] = {**fig, "provenance": prov or None, "curves": curves,
                          "number": ".".join(str(n) for n in number) if number else None}
    root = _root(app)
    stamp = getattr(app, "provenance", {}).get("commit", "")
    digests = {top: record_reader.file_digests(root, top) for top in ("data", "nav")}
    return {
        "schema": SCHEMA,
        "commit": stamp,
        "sources_digest": record_reader.sources_digest(root, stamp),
        "tree_key": record_reader.tree_key(root),
        "chapters": {d: _text(app.env.titles[d]) for d in sorted(found) if d in app.env.titles},
        "order": [d for d in book_order(app.env, app.config.root_doc) if d != "_changes"],
        "digests": digests,
        "values": values,
        "tables": {k: {**v, "number": _number_text(app, v["chapter"], k),
                       "csv": f"{TABLE_DIR}/{csv_name(k, _table_number(app, v['chapter'], k))}"}
                   for k, v in tables.items()},
        "figures": figures,
        "report": _nav_report(app),
    }


def _on_build_finished(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html" or app.builder.name != "html":
        return
    out = Path(app.outdir)
    record = build_record(app)
    _captions_file(app).write_text(json.dumps(resolved_captions(app), sort_keys=True), encoding="utf-8")
    keep = {t["csv"] for t in record["tables"].values()}
    for stale in sorted((out / TABLE_DIR).glob("*.csv")):  # a renamed or removed table's file
        if f"{TABLE_DIR}/{stale.name}" not in keep:
            stale.unlink()
    (out / RECORD_NAME).write_text(json.dumps(record, sort_keys=True, indent=1, ensure_ascii=False)
                                   + "\n", encoding="utf-8")
    record_site.publish(app, out, record)


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_role("val", ValueRole())
    app.add_directive("val", ValueDirective)
    app.connect("doctree-read", _on_doctree_read)
    app.connect("env-purge-doc", _on_purge_doc)
    app.connect("env-merge-info", _on_merge_info)
    app.connect("doctree-resolved", _on_doctree_resolved)
    record_site.connect(app)
    app.connect("build-finished", _on_build_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1",
            "env_version": 4}  # bump when what is read changes: Sphinx re-reads every page
