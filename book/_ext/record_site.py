"""The site around the book (part of the ``record`` extension, see record.py).

* **The typeset PDF**: the theme's "print this page" button is replaced by a
  link to the PDF of the LaTeX build, copied into the site, and the footer of
  every page links it, when that PDF was built from the same sources (it
  carries the sources digest in its keywords); otherwise the site offers no
  PDF, never a stale one. When the same make run builds the PDF beside the
  HTML (``BOOK_PDF_PENDING``), the pages link it already and publish.py
  copies it into the site after both builds, once its digest matches.
* **The source view** ``_code/``: highlighted copies of ``nav/`` and ``data/``
  with line anchors, the targets of the provenance links (offline).
* **The page "Changes since ..."** of ``make diff``: ``tools/diff.py`` writes
  it to ``_build/changes/_changes.md`` (figures in ``_changes_files/`` beside
  it), the tracked stub ``book/_changes.md`` includes it; the stub is added to
  the table of contents when the page was written for these sources.
"""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.util import logging

import compat
import record_reader

logger = logging.getLogger(__name__)

CODE_DIR = "_code"


def _root(app: Sphinx) -> Path:
    return Path(app.srcdir).resolve().parent


CODE_PAGE = """<!DOCTYPE html>
<html lang="en" data-theme="light">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<link rel="stylesheet" href="{up}_static/pygments.css">
<style>
body {{ font-family: system-ui, sans-serif; margin: 1.5rem auto; max-width: 60rem; padding: 0 1rem; }}
pre {{ font-size: 0.85rem; line-height: 1.35; overflow-x: auto; }}
.highlight .linenos {{ color: #888; user-select: none; padding-right: 1em; }}
.highlight span[id^="L-"] {{ display: block; scroll-margin-top: 30vh; }}
.highlight span[id^="L-"]:target {{ background-color: #fff0a8; box-shadow: inset 4px 0 0 #d4a000; }}
.code-back {{ font-family: system-ui, sans-serif; font-size: 0.8rem; color: #555; padding-left: 2em; user-select: none; }}
.code-referrers {{ font-size: 0.9rem; }}
</style>
</head>
<body>
<p><a href="{up}index.html">EM-3455-00-005</a> · source view</p>
<h1>{title}</h1>
{referrers}{body}
</body>
</html>
"""
"""A source page: standalone (the theme's page template cost 1.5 s for the 60-odd
files on every build), with the site's highlighting style and line anchors; the
line a link targets is highlighted (``:target``) and carries links back to the
tables and figures whose provenance links it, listed above the code too."""
CODE_MANIFEST = ".digests.json"


Referrer = tuple[int | None, str, str]
"""(line or None, page and anchor relative to the site, "Table 3.1")."""


def _anchor(label: str, item: dict[str, Any]) -> str:
    """The HTML id of a table or figure: its label, else (a table without one,
    named ``<doc>-table-<i>`` by record.py) its section."""
    if label.startswith(f"{item['chapter']}-table-"):
        return item.get("section") or ""
    return label


def referrers(record: dict[str, Any]) -> dict[str, list[Referrer]]:
    """{source file: its referrers}: the lines of nav/ and data/ the provenance
    lines under the tables and figures of ``record`` link, with those tables
    and figures (the links record.py writes: functions, shown_by, data files)."""
    out: dict[str, set[Referrer]] = {}
    for kind, items in (("Table", record.get("tables", {})), ("Figure", record.get("figures", {}))):
        for label, item in items.items():
            prov = item.get("provenance") or {}
            if not prov:
                continue
            name = f"{kind} {item['number']}" if item.get("number") else f"{kind} {label}"
            anchor = _anchor(label, item)
            href = f"{item['chapter']}.html" + (f"#{anchor}" if anchor else "")
            functions = prov.get("functions") or [prov]
            spots = [(f["file"], f.get("line", 1)) for f in functions if f.get("file")]
            shown = prov.get("shown_by")
            if shown and shown.get("file") and shown.get("function") not in {f.get("function") for f in functions}:
                spots.append((shown["file"], shown.get("line", 1)))
            lines = prov.get("data_lines") or {}
            spots += [(f, lines.get(f)) for f in prov.get("data_files") or []]
            for file, line in spots:
                out.setdefault(file, set()).add((line, href, name))
    return {f: sorted(r, key=lambda r: (r[0] or 0, r[2], r[1])) for f, r in out.items()}


def _back_links(refs: list[Referrer], up: str, line: int | None) -> str:
    import html

    return ", ".join(f'<a class="code-back-link" href="{html.escape(up + href)}">{html.escape(name)}</a>'
                     for at, href, name in refs if at == line)


def _referrers_html(refs: list[Referrer], up: str) -> str:
    """The list above the code: each linked line and what links it."""
    if not refs:
        return ""
    items = []
    for line in sorted({r[0] for r in refs}, key=lambda x: x or 0):
        where = f'<a href="#L-{line}">line {line}</a>' if line else "the file"
        items.append(f"<li>{where} ← {_back_links(refs, up, line)}</li>")
    return ('<nav class="code-referrers" aria-label="Linked from"><p>Linked from the book:</p>\n<ul>\n'
            + "\n".join(items) + "\n</ul></nav>\n")


_EMPTY_ANCHOR = re.compile(r'<a id="L-\d+" name="L-\d+"></a>')
_LINE = re.compile(r'(<span id="L-(\d+)">[^\n]*)\n')


def _annotate(body: str, refs: list[Referrer], up: str) -> str:
    """The back links at the end of each line that is linked."""
    linked = {r[0] for r in refs if r[0]}

    def sub(m: re.Match[str]) -> str:
        line = int(m.group(2))
        if line not in linked:
            return m.group(0)
        return f'{m.group(1)}<span class="code-back">← {_back_links(refs, up, line)}</span>\n'
    return _LINE.sub(sub, body)


def write_code_pages(app: Sphinx, out: Path, digests: dict[str, dict[str, str]],
                     refs: dict[str, list[Referrer]] | None = None) -> set[str]:
    """Highlighted copies of nav/*.py and data/* in ``out/_code`` (the provenance
    links' targets, offline), with the back links ``refs`` (``referrers``); a
    page is written again only when its file, its referrers or this module
    changed (``digests``, the record's, against the manifest of the last build).
    Returns the pages."""
    import hashlib
    import json

    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import TextLexer, get_lexer_for_filename

    root, code_dir = _root(app), out / CODE_DIR
    manifest = code_dir / CODE_MANIFEST
    try:
        old = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        old = {}
    refs = refs or {}
    writer = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()  # this page's code and template

    def key(rel: str, digest: str) -> str:
        return hashlib.sha256(json.dumps([digest, writer, refs.get(rel, [])]).encode()).hexdigest()
    files = {rel: key(rel, d) for top in ("nav", "data") for rel, d in digests[top].items()}
    # linespans: each line its own element, the target of #L-<n> (lineanchors
    # only puts an empty anchor before it); lineanchors names the numbers' links
    formatter = HtmlFormatter(linenos="inline", linespans="L", lineanchors="L", anchorlinenos=True,
                              cssclass="highlight")
    for rel, digest in files.items():
        page = code_dir / f"{rel}.html"
        if old.get(rel) == digest and page.is_file():
            continue
        code = (root / rel).read_text(encoding="utf-8")
        try:
            lexer = get_lexer_for_filename(rel, code)
        except Exception:  # noqa: BLE001 - unknown suffix: plain text
            lexer = TextLexer()
        page.parent.mkdir(parents=True, exist_ok=True)
        up = "../" * len(Path(rel).parts)  # _code/ and the folders of rel
        body = _EMPTY_ANCHOR.sub("", highlight(code, lexer, formatter))
        mine = refs.get(rel, [])
        page.write_text(CODE_PAGE.format(title=rel, up=up, referrers=_referrers_html(mine, up),
                                         body=_annotate(body, mine, up)), encoding="utf-8")
    code_dir.mkdir(parents=True, exist_ok=True)
    manifest.write_text(json.dumps(files, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return {f"{CODE_DIR}/{rel}.html" for rel in files}


# --------------------------------------------------------------------------
# the typeset PDF in the site
# --------------------------------------------------------------------------
PDF_HREF = "@record-pdf@"  # replaced by the page's relative path to the PDF
PENDING = "BOOK_PDF_PENDING"  # the PDF this make run builds beside the HTML (module docstring)


def _on_config_inited(app: Sphinx, config: Any) -> None:
    """Offer the typeset PDF when it was built from these sources (after provenance.py)."""
    stamp = getattr(app, "provenance", {}).get("commit", "")
    digest = record_reader.sources_digest(_root(app), stamp)
    pending = os.environ.get(PENDING)
    pdf = Path(pending) if pending else next(  # the PDF the LaTeX build published, if ours
        (p for p in sorted((_root(app) / "_build" / "pdf").glob("*.pdf")) if record_reader.pdf_digest(p) == digest),
        None)
    app.record_pdf = pdf  # type: ignore[attr-defined]
    app.record_pdf_pending = bool(pending)  # type: ignore[attr-defined]
    if pdf is not None:
        # A theme option: when the PDF comes or goes, Sphinx rewrites every page.
        options = dict(config.html_theme_options or {})
        options["extra_footer"] = (options.get("extra_footer", "")
                                   + f'<p class="provenance-pdf"><a href="{PDF_HREF}">The typeset PDF '
                                   f"of this report</a> ({pdf.name}).</p>")
        config.html_theme_options = options


CHANGES_DOC = "_changes"
CHANGES_PAGE = Path("_build") / "changes" / f"{CHANGES_DOC}.md"
"""The page of make diff, relative to the repository (included by book/_changes.md)."""
DIGEST_LINE = re.compile(r"<!-- sources-digest ([0-9a-f]{64}) -->")


def _on_config_inited_changes(app: Sphinx, config: Any) -> None:
    """Add the "Changes since ..." page of ``make diff`` (book/_changes.md) to the book.

    Only when it was written for these sources (else it would be stale) and,
    in the PDF, only when asked for (``BOOK_CHANGES_PDF=1``, ``make diff PDF=1``).
    Runs after sphinx-external-toc parsed _toc.yml (priority 900).
    """
    page = _root(app) / CHANGES_PAGE
    pattern = f"{CHANGES_DOC}.md"
    m = DIGEST_LINE.search(page.read_text(encoding="utf-8")) if page.is_file() else None
    stamp = getattr(app, "provenance", {}).get("commit", "")
    fresh = bool(m) and m.group(1) == record_reader.sources_digest(_root(app), stamp)
    latex = Path(app.outdir).name == "latex"
    if not fresh or (latex and os.environ.get("BOOK_CHANGES_PDF") != "1"):
        if pattern not in config.exclude_patterns:
            config.exclude_patterns = [*config.exclude_patterns, pattern]
        if not fresh and page.is_file():
            logger.info("[record] %s was written for other sources: left out (run make diff)", pattern)
        return
    config.exclude_patterns = [p for p in config.exclude_patterns if p != pattern]
    compat.add_toc_page(config, CHANGES_DOC, "Changes")


def _on_html_page_context(app: Sphinx, pagename: str, templatename: str,
                          context: dict[str, Any], doctree: Any) -> None:
    pdf = getattr(app, "record_pdf", None)
    footer = context.get("theme_extra_footer")
    if pdf is not None and isinstance(footer, str):
        context["theme_extra_footer"] = footer.replace(PDF_HREF, context["pathto"](pdf.name, 1))
    compat.set_pdf_button(context, None if pdf is None else context["pathto"](pdf.name, 1),
                          "The typeset PDF of the whole report")


def publish(app: Sphinx, out: Path, record: dict[str, Any]) -> None:
    """After the HTML build: ship the PDF if it is ours, drop a stale changes
    page, write the source view (``record``: this build's)."""
    pdf = getattr(app, "record_pdf", None)
    for old in out.glob("*.pdf"):
        old.unlink()
    if pdf is not None and not getattr(app, "record_pdf_pending", False):
        shutil.copyfile(pdf, out / pdf.name)
    if CHANGES_DOC not in app.env.found_docs:
        (out / f"{CHANGES_DOC}.html").unlink(missing_ok=True)
    written = write_code_pages(app, out, record["digests"], referrers(record))
    for page in (out / CODE_DIR).rglob("*.html"):  # sources since removed from nav/ or data/
        if page.relative_to(out).as_posix() not in written:
            page.unlink()


def connect(app: Sphinx) -> None:
    app.connect("config-inited", _on_config_inited, priority=850)
    app.connect("config-inited", _on_config_inited_changes, priority=950)
    app.connect("html-page-context", _on_html_page_context, priority=600)
