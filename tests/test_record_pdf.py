"""The PDF's revision and provenance lines (pypdf), as tests/test_pdf.py.

* The title page names the memo number with the revision git gives for the
  commit (``git describe`` over the ``rev-*`` tags: the tag of the commit, or
  "draft after <last tag>", or "draft") and one change-log line per tag.
* The PDF carries the sources digest of the site's record (so the site can
  tell it is its own PDF).
* Every figure and table whose record entry has a provenance has the line
  "Computed by <function> ..." in the PDF, naming its data files.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest

pypdf = pytest.importorskip("pypdf", reason="pypdf is not installed (dev dependency group)")

ROOT = Path(__file__).resolve().parents[1]


def _git(*args: str) -> str:
    out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)
    return out.stdout.strip() if out.returncode == 0 else ""


@pytest.fixture(scope="module")
def text(pdf_path: Path) -> list[str]:
    return [" ".join((p.extract_text() or "").split()) for p in pypdf.PdfReader(str(pdf_path)).pages]


def test_title_page_names_the_revision(text: list[str]) -> None:
    exact = _git("describe", "--tags", "--exact-match", "--match", "rev-*", "HEAD")
    last = _git("describe", "--tags", "--abbrev=0", "--match", "rev-*", "HEAD")
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no"))
    want = exact if exact and not dirty else (f"draft after {last}" if last else "draft")
    title = text[0]
    assert "EM-3455-00-005, revision: " + want in title, title[:400]
    for tag in _git("tag", "--list", "rev-*").split():
        assert tag in title, f"change log misses {tag}"


def test_pdf_carries_the_site_digest(pdf_path: Path, html_dir: Path) -> None:
    record = json.loads((html_dir / "record.json").read_text(encoding="utf-8"))
    keywords = str((pypdf.PdfReader(str(pdf_path)).metadata or {}).get("/Keywords", ""))
    digest = re.search(r"sources-digest ([0-9a-f]{64})", keywords)
    assert digest, keywords
    shipped = (html_dir / pdf_path.name).exists()
    assert shipped == (digest.group(1) == record["sources_digest"]), \
        "the site ships a PDF of other sources, or does not ship its own"


def test_provenance_lines_under_captions(text: list[str], html_dir: Path) -> None:
    record = json.loads((html_dir / "record.json").read_text(encoding="utf-8"))
    items = [(k, v["provenance"]) for kind in ("figures", "tables")
             for k, v in record[kind].items() if v.get("provenance", {}) and v["provenance"].get("function")]
    if not items:
        pytest.skip("no figure or table is built through the chapter helper (nav.book.chapter) yet")
    whole = re.sub(r"\s+", "", " ".join(text))  # lines break inside long names
    for label, prov in items:
        functions = [f["function"] for f in prov.get("functions") or [prov]]
        line = "Computed by " + ", ".join(functions)
        files = prov.get("data_files") or []
        shown = (prov.get("shown_by") or {}).get("function")
        full = (line + (" from " + ", ".join(files) if files else "")
                + (f"; shown by {shown}" if shown and shown not in functions else "") + ".")
        assert re.sub(r"\s+", "", full) in whole, f"{label}: no provenance line {full!r} in the PDF"
