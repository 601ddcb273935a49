"""Sphinx extension: provenance stamp and memo-style PDF for the re-issue.

* Stamps the git commit of the sources and the build date on every HTML page
  (footer) and on the PDF title page. ``SOURCE_DATE_EPOCH`` (the
  reproducible-builds convention) replaces the clock, ``BOOK_GIT_COMMIT``
  ``git rev-parse`` (e.g. a tarball), when set.
* Gives the PDF a memo title page and the revision (README, "Cutting a
  release"): the release tag ``rev-*`` of the commit (a later commit is a
  draft), the commit, the build date and the change log of the release tags
  with the changed-value count ``make release`` wrote into each; the HTML
  front page shows the same block. A plain build only reads tags.
* Writes the sources digest (``record_reader.sources_digest``) into the PDF's
  keywords, so that the HTML build can tell whether a PDF is its own.
* Drops code-cell sources from the PDF (the HTML keeps them behind toggles),
  and makes the bibliography of the ``references`` page the unnumbered closing
  chapter (LaTeX sets it as its own chapter anyway: the page would leave an
  empty numbered one).

The stamp lives in configuration values that only affect writing (the
theme's ``extra_footer`` and the LaTeX ``maketitle``), so a new stamp makes
Sphinx rewrite every page but never re-read or re-execute a chapter; the
Makefile rebuilds when the commit (or the modified state) changes.
"""

from __future__ import annotations

import datetime as _dt
from html import escape as html_escape
import os
import re
import subprocess
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx import addnodes
from sphinx.application import Sphinx
from sphinx.config import Config
from sphinx.transforms.post_transforms import SphinxPostTransform

import sys as _sys

_sys.path.insert(0, str(Path(__file__).resolve().parent))
import compat  # noqa: E402
import record_reader  # noqa: E402

RELEASE_TAGS = "rev-*"
CHANGED = re.compile(r"^Changed values since (\S+): (\d+) of (\d+)", re.M)


def _git(args: list[str], cwd: Path) -> str:
    try:
        return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def provenance(srcdir: Path) -> dict[str, str]:
    """Commit, commit date and build date of the sources under ``srcdir``."""
    commit = os.environ.get("BOOK_GIT_COMMIT", "").strip()
    if not commit:
        commit = _git(["rev-parse", "--short=12", "HEAD"], srcdir) or "unknown"
        if commit != "unknown" and _git(["status", "--porcelain", "--untracked-files=no"], srcdir):
            commit += "+modified"
    head = commit.split("+")[0]
    epoch = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    built = _dt.datetime.fromtimestamp(int(epoch), tz=_dt.timezone.utc) if epoch else _dt.datetime.now(_dt.timezone.utc)
    return {"commit": commit,
            "commit_date": _git(["log", "-1", "--format=%cd", "--date=format:%Y-%m-%d", head], srcdir)
            if head != "unknown" else "",
            "build_date": built.strftime("%Y-%m-%d %H:%M UTC")}


def revisions(srcdir: Path) -> dict[str, Any]:
    """Release tags (``rev-*``), newest first, and the revision of HEAD.

    ``{"revision": "rev-B" | "draft after rev-B" | "draft", "log": [{"tag",
    "date", "subject", "changed"}]}`` where ``changed`` is the line "N of M
    values changed since rev-A" that ``make release`` wrote into the tag
    message, or "".
    """
    if os.environ.get("BOOK_GIT_COMMIT", "").strip():
        return {"revision": os.environ.get("BOOK_REVISION", "").strip() or "draft", "log": []}
    fmt = "%(refname:short)%00%(creatordate:format:%Y-%m-%d)%00%(contents:subject)%00%(contents:body)%1e"
    # newest first; tags of the same second by name (the last --sort is the primary key)
    out = _git(["for-each-ref", "--sort=-version:refname", "--sort=-creatordate", f"--format={fmt}",
                f"refs/tags/{RELEASE_TAGS}"], srcdir)
    log = []
    for chunk in out.split("\x1e"):
        parts = chunk.strip("\n").split("\0")
        if len(parts) < 4 or not parts[0]:
            continue
        tag, date, subject, body = parts[:4]
        m = CHANGED.search(body)
        changed = f"{m.group(2)} of {m.group(3)} values changed since {m.group(1)}" if m else ""
        log.append({"tag": tag, "date": date, "subject": subject, "changed": changed})
    exact = _git(["describe", "--tags", "--exact-match", "--match", RELEASE_TAGS, "HEAD"], srcdir)
    dirty = bool(_git(["status", "--porcelain", "--untracked-files=no"], srcdir))
    if exact and not dirty:
        revision = exact
    else:
        last = _git(["describe", "--tags", "--abbrev=0", "--match", RELEASE_TAGS, "HEAD"], srcdir)
        revision = f"draft after {last}" if last else "draft"
    return {"revision": revision, "log": log}


def _latex_escape(text: str) -> str:
    for a, b in (("\\", r"\textbackslash{}"), ("&", r"\&"), ("%", r"\%"),
                 ("_", r"\_"), ("#", r"\#"), ("$", r"\$"), ("+", r"{+}")):
        text = text.replace(a, b)
    return text


KEYWORDS = "IMU, propagation errors, covariance analysis, Mars aerocapture, star tracker, gyro, accelerometer"
"""The PDF's keywords (besides the sources digest)."""

FRONT_MATTER = r"""% Bookmarks numbered as the chapters are.
\hypersetup{bookmarksnumbered=true}
% The front matter: contents, lists of figures and tables, in the plain page
% style (no running footer: the TOC's mark "CONTENTS" stayed on the pages up to
% chapter 1); then the summary (the front page, before chapter 1) with its own
% mark, entry in the contents and bookmark.
\makeatletter
\renewcommand{\sphinxtableofcontents}{%
  \pagenumbering{roman}%
  \begingroup\parskip\z@skip\sphinxtableofcontentshook
    \tableofcontents\clearpage\listoffigures\clearpage\listoftables
  \endgroup
  \clearpage\pagenumbering{arabic}%
  \phantomsection\addcontentsline{toc}{chapter}{Summary}\markboth{Summary}{Summary}}
\makeatother
"""


def _on_config_inited(app: Sphinx, config: Config) -> None:
    stamp = provenance(Path(app.srcdir))
    app.provenance = stamp  # type: ignore[attr-defined]
    revs = revisions(Path(app.srcdir))
    app.revisions = revs  # type: ignore[attr-defined]
    digest = record_reader.sources_digest(Path(app.srcdir).resolve().parent, stamp["commit"])
    esc = {k: _latex_escape(v) for k, v in stamp.items()}
    rev = _latex_escape(revs["revision"])
    log_lines = "".join(
        rf"{{\footnotesize \texttt{{{_latex_escape(e['tag'])}}} ({e['date']}): {_latex_escape(e['subject'])}"
        + (rf"; {_latex_escape(e['changed'])}" if e["changed"] else "") + r" \par}" + "\n"
        for e in revs["log"])
    changelog = (r"\vspace{0.4cm}{\small Change log \par}" + "\n" + log_lines) if log_lines else ""
    memo = {k: _latex_escape(str(config[k])) for k in
            ("memo_number", "memo_date", "memo_author", "memo_organisation", "memo_to")}
    title = _latex_escape(str(config.project))
    # The PDF's document information (the custom title page replaces Sphinx's
    # \sphinxmaketitle, which set it): hyperref writes it at the first
    # shipout, so before the title page.
    maketitle = rf"""
\hypersetup{{pdftitle={{{title}}}, pdfauthor={{{memo['memo_author']}}},
  pdfsubject={{JPL Interoffice Memorandum {memo['memo_number']} ({memo['memo_date']}), executable re-issue, revision {rev}}},
  pdfkeywords={{{KEYWORDS}, sources-digest {digest}}}}}
\begin{{titlepage}}
\centering
{{\large Jet Propulsion Laboratory \par}}
{{\large Interoffice Memorandum {memo['memo_number']}, revision: {rev} \par}}
{{\large {memo['memo_date']} \par}}
\vspace{{2.5cm}}
{{\LARGE\bfseries {title} \par}}
\vspace{{1.5cm}}
{{\large {memo['memo_author']} \par}}
{{\normalsize {memo['memo_organisation']} \par}}
\vspace{{0.8cm}}
{{\normalsize To: {memo['memo_to']} \par}}
\vfill
{{\normalsize Executable re-issue: every number computed from the sources at build time. \par}}
\vspace{{0.3cm}}
{{\small Sources: git commit \texttt{{{esc['commit']}}}{(' of ' + esc['commit_date']) if esc['commit_date'] else ''} \par}}
{{\small Built: {esc['build_date']} \par}}
{changelog}\end{{titlepage}}
"""
    elements = dict(config.latex_elements or {})
    elements["maketitle"] = maketitle
    elements["preamble"] = (elements.get("preamble", "") + r"""
\addto\captionsenglish{\renewcommand{\bibname}{References}}
""" + FRONT_MATTER)
    elements.setdefault("papersize", "letterpaper")
    elements.setdefault("pointsize", "11pt")
    config.latex_elements = elements
    # The footer is a theme option: Sphinx rewrites every page when it changes
    # (a new commit or build date) without re-reading or re-executing anything.
    options = dict(config.html_theme_options or {})
    options["extra_footer"] = _footer(app, stamp)
    config.html_theme_options = options


def _footer(app: Sphinx, stamp: dict[str, str]) -> str:
    when = f" of {stamp['commit_date']}" if stamp["commit_date"] else ""
    rev = html_escape(app.revisions["revision"])  # type: ignore[attr-defined]
    return (
        '<p class="provenance">Memo '
        f'{app.config.memo_number} (revision <span class="provenance-revision">{rev}</span>) '
        "re-issued from sources at git commit "
        f'<code class="provenance-commit">{stamp["commit"]}</code>{when}; '
        f'built <span class="provenance-date">{stamp["build_date"]}</span>.</p>'
    )


def _front_block(app: Sphinx) -> nodes.raw:
    """The revision block of the HTML front page (memo number, revision, commit, log)."""
    stamp, revs = app.provenance, app.revisions  # type: ignore[attr-defined]
    when = f" of {stamp['commit_date']}" if stamp["commit_date"] else ""
    lines = [
        '<div class="revision-block">',
        f"<p><strong>Memo {html_escape(app.config.memo_number)}, revision "
        f'<span class="provenance-revision">{html_escape(revs["revision"])}</span></strong>; '
        f'sources at git commit <code class="revision-commit">{stamp["commit"]}</code>{when}; '
        f'built <span class="provenance-date">{stamp["build_date"]}</span>.</p>',
    ]
    if revs["log"]:
        lines.append('<p>Change log:</p><ul class="revision-log">')
        for e in revs["log"]:
            extra = f"; {html_escape(e['changed'])}" if e["changed"] else ""
            lines.append(f"<li><code>{html_escape(e['tag'])}</code> ({e['date']}): "
                         f"{html_escape(e['subject'])}{extra}</li>")
        lines.append("</ul>")
    lines.append("</div>")
    return nodes.raw("", "\n".join(lines), format="html")


def _on_doctree_resolved(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    if app.builder.format != "html" or docname != app.config.root_doc:
        return
    for section in doctree.findall(nodes.section):
        title = next((c for c in section.children if isinstance(c, nodes.title)), None)
        if title is not None:
            section.insert(section.index(title) + 1, _front_block(app))
        return


def _on_html_page_context(app: Sphinx, pagename: str, templatename: str,
                          context: dict[str, Any], doctree: Any) -> None:
    # Thebe (live code via Binder) is off, but sphinx-thebe still injects its
    # loader twice (a JavaScript redeclaration error on every page) and with
    # it a CDN address: drop both, the site stays fully offline.
    compat.drop_thebe_scripts(context)


class RemoveCodeSourceForLatex(SphinxPostTransform):
    """Remove code-cell sources (myst-nb ``cell_input`` containers) in LaTeX."""

    default_priority = 150
    formats = ("latex",)

    def run(self, **kwargs: Any) -> None:
        for node in list(self.document.findall(nodes.container)):
            if node.get("nb_element") == "cell_code_source" or "cell_input" in node["classes"]:
                node.parent.remove(node)


class UnwrapReferencesChapterForLatex(SphinxPostTransform):
    """Drop the heading of the ``references`` page in LaTeX (see module doc)."""

    default_priority = 160
    formats = ("latex",)

    def run(self, **kwargs: Any) -> None:
        for start in list(self.document.findall(addnodes.start_of_file)):
            if start.get("docname") != "references":
                continue
            for section in [c for c in start.children if isinstance(c, nodes.section)]:
                body = [c for c in section.children if not isinstance(c, nodes.title)]
                section.replace_self(body)


def setup(app: Sphinx) -> dict[str, Any]:
    for name in ("memo_number", "memo_date", "memo_author", "memo_organisation", "memo_to"):
        app.add_config_value(name, "", "env")
    app.connect("config-inited", _on_config_inited, priority=800)
    app.connect("html-page-context", _on_html_page_context)
    app.connect("doctree-resolved", _on_doctree_resolved)
    app.add_post_transform(RemoveCodeSourceForLatex)
    app.add_post_transform(UnwrapReferencesChapterForLatex)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
