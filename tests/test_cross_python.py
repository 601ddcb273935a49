"""The comparison of `make check-cross` (.ci/check_cross_python.py: check_repro's with
``strict=False``) is not vacuous: it ignores the build-date stamp only, fails on a
changed number in a page or in the PDF text, and lists (without failing) other files
that differ."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

import check_repro  # noqa: E402

PAGE = ('<html><body><p>sigma = {value} arcsec</p>'
        '<span class="provenance-date">{date}</span></body></html>')


def site(root: Path, value: str, date: str, image: bytes) -> Path:
    (root / "_images").mkdir(parents=True)
    (root / "ch3.html").write_text(PAGE.format(value=value, date=date))
    (root / "_images" / "fig.png").write_bytes(image)
    return root


def test_the_date_stamp_alone_is_ignored(tmp_path: Path) -> None:
    a = site(tmp_path / "a", "12.3", "14 Dec 2026", b"png")
    b = site(tmp_path / "b", "12.3", "15 Dec 2026", b"png")
    assert check_repro.compare_sites(a, b, strict=False) == ([], [])


def test_a_changed_number_fails_and_other_files_are_notes(tmp_path: Path) -> None:
    a = site(tmp_path / "a", "12.3", "14 Dec 2026", b"png-1")
    b = site(tmp_path / "b", "12.4", "14 Dec 2026", b"png-2")
    fails, notes = check_repro.compare_sites(a, b, strict=False)
    assert len(fails) == 1 and "ch3.html" in fails[0] and "12.4" in fails[0]
    assert len(notes) == 1 and "fig.png" in notes[0]


def test_a_missing_page_fails(tmp_path: Path) -> None:
    a = site(tmp_path / "a", "1", "d", b"x")
    b = site(tmp_path / "b", "1", "d", b"x")
    (b / "ch3.html").unlink()
    fails, _ = check_repro.compare_sites(a, b, strict=False)
    assert fails == ["  only in build 1: ch3.html"]


def pdf(path: Path, text: str) -> Path:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with matplotlib.rc_context({"pdf.fonttype": 42}):
        fig = plt.figure(figsize=(3, 2))
        fig.text(0.1, 0.5, text)
        fig.savefig(path, format="pdf", metadata={"CreationDate": None})
        plt.close(fig)
    return path


def test_pdf_text_must_agree(tmp_path: Path) -> None:
    pytest.importorskip("pypdf")
    same = check_repro.compare_pdf(pdf(tmp_path / "a.pdf", "sigma 12.3"), pdf(tmp_path / "b.pdf", "sigma 12.3"),
                                   strict=False)
    assert same[0] == []
    fails, _ = check_repro.compare_pdf(pdf(tmp_path / "c.pdf", "sigma 12.3"), pdf(tmp_path / "d.pdf", "sigma 12.4"),
                                       strict=False)
    assert len(fails) == 1 and "page 1" in fails[0]
