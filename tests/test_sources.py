"""The sources of the book are defined once (mk/sources.mk), and the site/PDF pairing sees all of them.

* The Makefile's list (GNU find over mk/sources.mk, ``make print-sources``)
  and ``book/_ext/book_sources.py``'s (os.walk over the same file) are two
  independent readings of the definition: they must name the same files.
* A change of any file under ``book/_latex/`` (the LaTeX class and theme)
  makes the site stop linking the PDF built before it: on a scratch copy of
  the sources, a PDF carrying the copy's sources digest is linked by the
  HTML build's configuration step (``record_site._on_config_inited``, the
  step that decides what the pages link), and after the edit it is not.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book" / "_ext"))
import book_sources  # noqa: E402
import record_reader  # noqa: E402

PDF_NAME = "em-3455-00-005.pdf"
LATEX = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "book" / "_latex").rglob("*") if p.is_file())


def _make_list(root: Path) -> set[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL", "MFLAGS")}
    out = subprocess.run(["make", "-s", "print-sources"], cwd=root, env=env, capture_output=True,
                         text=True, check=True)
    return set(out.stdout.split())


def test_makefile_and_python_name_the_same_sources() -> None:
    listed = {p.relative_to(ROOT).as_posix() for p in book_sources.files(ROOT)}
    assert listed == _make_list(ROOT)
    assert set(LATEX) <= listed and {"uv.lock", "_config.yml", "nav/__init__.py"} <= listed


def test_what_is_no_source() -> None:
    for rel in ("nav/__pycache__/x.cpython-311.pyc", "book/_build/x.md", "data/.gyros.toml.swp",
                "data/gyros.toml~", "README.md", "tests/test_sources.py", "nav/x.txt"):
        assert not book_sources.is_source(rel), rel
    assert book_sources.is_source("data/anything.csv") and book_sources.is_source("book/_latex/emmemo.cls")


def _linked_pdf(repo: Path) -> Path | None:
    """What the HTML build of ``repo`` links (the config-inited step of record_site)."""
    import record_site

    app = SimpleNamespace(srcdir=str(repo / "book"), provenance={"commit": "0123456789ab"})
    config = SimpleNamespace(html_theme_options={})
    os.environ.pop(record_site.PENDING, None)
    record_site._on_config_inited(app, config)
    linked = "provenance-pdf" in config.html_theme_options.get("extra_footer", "")
    assert linked == (app.record_pdf is not None)
    return app.record_pdf


@pytest.fixture()
def repo(tmp_path: Path) -> Path:
    """A copy of the sources with a PDF of them in ``_build/pdf`` (its digest written as the LaTeX build does)."""
    for src in book_sources.files(ROOT):
        dst = tmp_path / src.relative_to(ROOT)
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)
    pdf = tmp_path / "_build" / "pdf" / PDF_NAME
    pdf.parent.mkdir(parents=True)
    digest = record_reader.sources_digest(tmp_path, "0123456789ab")
    pdf.write_bytes(b"%PDF-1.5\n1 0 obj << /Keywords (sources-digest " + digest.encode() + b") >> endobj\n%%EOF\n")
    return tmp_path


@pytest.mark.parametrize("rel", LATEX)
def test_a_latex_change_unlinks_the_old_pdf(repo: Path, rel: str) -> None:
    assert _linked_pdf(repo) == repo / "_build" / "pdf" / PDF_NAME
    with open(repo / rel, "a", encoding="utf-8") as f:
        f.write("% edited\n")
    assert _linked_pdf(repo) is None, f"the site still links the PDF built before {rel} changed"
