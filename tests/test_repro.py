"""The comparison logic of ``bench/check_repro.py`` (fast; no build).

``make check-repro`` runs the two clean builds; these tests make sure its
comparisons are not vacuous: the build-date stamp is the only thing ignored,
and a differing page, a missing file or a different PDF are reported.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load() -> ModuleType:
    path = ROOT / "bench" / "check_repro.py"
    if not path.exists():
        pytest.skip("bench/check_repro.py is missing")
    sys.path.insert(0, str(path.parent))
    spec = importlib.util.spec_from_file_location("check_repro", path)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def repro() -> ModuleType:
    return _load()


PAGE = ('<html><body><p>Result 1.234 m</p><footer><p class="provenance">Memo EM-3455-00-005 '
        're-issued from sources at git commit <code class="provenance-commit">abc123</code>; '
        'built <span class="provenance-date">{date}</span>.</p></footer></body></html>\n')


def _site(root: Path, date: str, result: str = "1.234", extra: bool = False) -> Path:
    (root / "_static").mkdir(parents=True)
    (root / "index.html").write_text(PAGE.format(date=date).replace("1.234", result))
    (root / "_static" / "a.css").write_text("body{}\n")
    if extra:
        (root / "extra.html").write_text("x")
    return root


def test_build_date_stamp_is_ignored(repro: ModuleType, tmp_path: Path) -> None:
    a = _site(tmp_path / "a", "2026-01-01 10:00 UTC")
    b = _site(tmp_path / "b", "2027-12-31 23:59 UTC")
    assert repro.compare_sites(a, b) == ([], [])


def test_differing_page_and_missing_file_are_reported(repro: ModuleType, tmp_path: Path) -> None:
    a = _site(tmp_path / "a", "2026-01-01 10:00 UTC")
    b = _site(tmp_path / "b", "2026-01-01 10:00 UTC", result="1.235", extra=True)
    problems, notes = repro.compare_sites(a, b)
    assert notes == []  # strict: every file must agree
    assert any("only in build 2: extra.html" in p for p in problems)
    differs = [p for p in problems if "differs: index.html" in p]
    assert differs and "1.234" in differs[0] and "1.235" in differs[0]


def test_commit_stamp_is_not_ignored(repro: ModuleType, tmp_path: Path) -> None:
    a = _site(tmp_path / "a", "d")
    b = _site(tmp_path / "b", "d")
    (b / "index.html").write_text((b / "index.html").read_text().replace("abc123", "def456"))
    assert repro.compare_sites(a, b)[0]


def test_pdf_comparison(repro: ModuleType, tmp_path: Path) -> None:
    pypdf = pytest.importorskip("pypdf")

    def pdf(path: Path, width: float) -> Path:
        w = pypdf.PdfWriter()
        w.add_blank_page(width=width, height=792)
        with path.open("wb") as fh:
            w.write(fh)
        return path

    a = pdf(tmp_path / "a.pdf", 612)
    fails, notes = repro.compare_pdf(a, a)
    assert fails == [] and "byte-identical" in notes[0]
    b = pdf(tmp_path / "b.pdf", 612)
    c = tmp_path / "c.pdf"
    w = pypdf.PdfWriter()
    w.add_blank_page(width=612, height=792)
    w.add_blank_page(width=612, height=792)
    with c.open("wb") as fh:
        w.write(fh)
    fails, _ = repro.compare_pdf(a, c)
    assert any("page count differs: 1 vs 2" in n for n in fails)
    fails_ab, _ = repro.compare_pdf(a, b)
    assert fails_ab == []  # same content (at most the /ID differs)
