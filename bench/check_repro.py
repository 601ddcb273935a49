#!/usr/bin/env python3
"""Two clean builds of the current tree must agree (``make check-repro``).

The sources of the working tree are copied twice into scratch directories
(different paths, same length) and each copy is built from scratch with
``make`` (every chapter executed) under the same ``SOURCE_DATE_EPOCH``,
``FORCE_SOURCE_DATE=1`` and ``BOOK_GIT_COMMIT``. Then:

* HTML: every file of ``_build/html`` must be byte-identical, after removing
  the build-date stamp (``span.provenance-date``) from the HTML pages; a
  differing file is reported with a short diff;
* PDF: byte-identical is reported as such; otherwise page count, the text of
  every page and the image / Form XObject streams must be equal, and what
  differs (the /ID trailer, the info dictionary, ...) is reported.

Prints a PASS/FAIL summary; exit status 0 on PASS, 1 on a difference,
2 when a build fails.

Usage: .venv/bin/python bench/check_repro.py [--keep] [--workdir DIR]
                                            [--epoch S] [--commit C] [--parallel]
"""

from __future__ import annotations

import argparse
import concurrent.futures
import difflib
import hashlib
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Iterator

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scratch import HTML_REL, PDF_REL, ROOT, clean_env, git_commit, git_epoch, make, scratch_repo  # noqa: E402

DATE_STAMP = re.compile(rb'(<span class="provenance-date">)[^<]*(</span>)')
ERROR_WORD = re.compile(r"(?<!\w)(error|Error|ERROR|Traceback)(?!\w)")
TEXT_SUFFIXES = {".html", ".js", ".css", ".txt", ".md", ".svg", ".json", ".inv", ".buildinfo", ".xml"}


# --------------------------------------------------------------------------
# HTML
# --------------------------------------------------------------------------
def normalize_html(data: bytes) -> bytes:
    """The page without its build-date stamp."""
    return DATE_STAMP.sub(rb"\1\2", data)


def tree(root: Path) -> dict[str, Path]:
    return {p.relative_to(root).as_posix(): p for p in sorted(root.rglob("*")) if p.is_file()}


def short_diff(a: bytes, b: bytes, name: str, context: int = 1, limit: int = 16) -> str:
    """A few lines of unified diff (long lines cut around the first difference)."""
    if Path(name).suffix not in TEXT_SUFFIXES and not name.endswith(".html"):
        return (f"    binary: {len(a)} vs {len(b)} bytes, sha256 "
                f"{hashlib.sha256(a).hexdigest()[:12]} vs {hashlib.sha256(b).hexdigest()[:12]}")
    la = a.decode("utf-8", "replace").splitlines()
    lb = b.decode("utf-8", "replace").splitlines()

    def cut(line: str, other: str) -> str:
        if len(line) <= 160:
            return line
        i = next((k for k, (x, y) in enumerate(zip(line, other)) if x != y), min(len(line), len(other)))
        start = max(0, i - 60)
        return ("..." if start else "") + line[start:start + 140] + "..."

    out = []
    for line in difflib.unified_diff(la, lb, "build-1/" + name, "build-2/" + name, n=context, lineterm=""):
        out.append(line)
        if len(out) >= limit:
            out.append("...")
            break
    # shorten long changed lines against their counterpart
    minus = [ln for ln in out if ln.startswith("-") and not ln.startswith("---")]
    plus = [ln for ln in out if ln.startswith("+") and not ln.startswith("+++")]
    pairs = dict(zip(minus, plus)) | dict(zip(plus, minus))
    return "\n".join("    " + cut(ln, pairs.get(ln, "")) for ln in out)


def compare_html(a: Path, b: Path) -> list[str]:
    """Differences between two published sites, as report paragraphs."""
    ta, tb = tree(a), tree(b)
    problems = []
    for name in sorted(ta.keys() - tb.keys()):
        problems.append(f"  only in build 1: {name}")
    for name in sorted(tb.keys() - ta.keys()):
        problems.append(f"  only in build 2: {name}")
    for name in sorted(ta.keys() & tb.keys()):
        da, db = ta[name].read_bytes(), tb[name].read_bytes()
        if da == db:
            continue
        if name.endswith(".html"):
            da, db = normalize_html(da), normalize_html(db)
            if da == db:
                continue
        problems.append(f"  differs: {name}\n{short_diff(da, db, name)}")
    return problems


# --------------------------------------------------------------------------
# PDF
# --------------------------------------------------------------------------
def _xobjects(resources: Any, seen: set[int]) -> Iterator[tuple[str, str]]:
    resources = resources.get_object() if hasattr(resources, "get_object") else resources
    if not resources or "/XObject" not in resources:
        return
    for _name, ref in resources["/XObject"].get_object().items():
        key = getattr(ref, "idnum", None)
        x = ref.get_object()
        try:
            digest = hashlib.sha256(x.get_data()).hexdigest()[:16]
        except Exception:  # noqa: BLE001 - an undecodable filter: hash the raw stream
            digest = hashlib.sha256(getattr(x, "_data", b"")).hexdigest()[:16]
        yield str(x.get("/Subtype")), digest
        if x.get("/Subtype") == "/Form" and "/Resources" in x and key not in seen:
            if key is not None:
                seen.add(key)
            yield from _xobjects(x["/Resources"], seen)


def pdf_summary(path: Path) -> dict[str, Any]:
    from pypdf import PdfReader

    reader = PdfReader(str(path))
    pages = []
    for page in reader.pages:
        pages.append({
            "text": page.extract_text() or "",
            "xobjects": sorted(_xobjects(page.get("/Resources"), set())),
        })
    info = {str(k): str(v) for k, v in (reader.metadata or {}).items()}
    ident = reader.trailer.get("/ID")
    return {"pages": pages, "info": info,
            "id": [bytes(x.original_bytes).hex() if hasattr(x, "original_bytes") else str(x)
                   for x in (ident or [])]}


def compare_pdf(a: Path, b: Path) -> tuple[bool, list[str]]:
    """(equal in content, report lines). Byte-identical PDFs are equal."""
    da, db = a.read_bytes(), b.read_bytes()
    if da == db:
        return True, [f"  PDF byte-identical ({len(da)} bytes, sha256 {hashlib.sha256(da).hexdigest()[:16]})"]
    notes = [f"  PDF not byte-identical ({len(da)} vs {len(db)} bytes)"]
    try:
        sa, sb = pdf_summary(a), pdf_summary(b)
    except ImportError:
        return False, notes + ["  (pypdf missing: cannot compare the PDF content)"]
    equal = True
    if len(sa["pages"]) != len(sb["pages"]):
        equal = False
        notes.append(f"  page count differs: {len(sa['pages'])} vs {len(sb['pages'])}")
    for i, (pa, pb) in enumerate(zip(sa["pages"], sb["pages"]), start=1):
        if pa["text"] != pb["text"]:
            equal = False
            notes.append(f"  text of page {i} differs:\n"
                         + short_diff(pa["text"].encode(), pb["text"].encode(), f"page-{i}.txt"))
        if pa["xobjects"] != pb["xobjects"]:
            equal = False
            notes.append(f"  image/Form XObject streams of page {i} differ: "
                         f"{pa['xobjects']} vs {pb['xobjects']}")
    for key in sorted(sa["info"].keys() | sb["info"].keys()):
        if sa["info"].get(key) != sb["info"].get(key):
            notes.append(f"  info {key} differs: {sa['info'].get(key)!r} vs {sb['info'].get(key)!r}")
    if sa["id"] != sb["id"]:
        notes.append(f"  trailer /ID differs: {sa['id']} vs {sb['id']}")
    if equal:
        # locate the first differing byte for the report
        i = next((k for k, (x, y) in enumerate(zip(da, db)) if x != y), min(len(da), len(db)))
        notes.append(f"  same pages, text and XObject streams; first differing byte at offset {i}: "
                     f"{da[max(0, i - 40):i + 40]!r}")
    return equal, notes


# --------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------
def build(repo: Path, env: dict[str, str], label: str) -> tuple[int, float, str]:
    def show(t: float, line: str) -> None:
        if line.startswith("==>") or ERROR_WORD.search(line) or "Output written" in line:
            print(f"  [{label} {t:6.1f}s] {line.strip()}", flush=True)

    rc, seconds, lines = make(repo, env=env, on_line=show)
    return rc, seconds, "\n".join(line for _, line in lines[-60:])


def build_failed(i: int, result: tuple[int, float, str], work: Path) -> bool:
    """Print how build ``i`` went; on a failure also its log's tail and the FAIL line."""
    rc, seconds, tail = result
    print(f"  build {i}: make exit {rc} in {seconds:.1f} s")
    if rc != 0:
        print(tail)
        print(f"FAIL: build {i} failed (scratch copies kept in {work})")
    return rc != 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, help="where the two scratch copies go (default: a new temp dir)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copies (always kept on FAIL)")
    parser.add_argument("--epoch", type=int, help="SOURCE_DATE_EPOCH (default: $SOURCE_DATE_EPOCH or HEAD's time)")
    parser.add_argument("--commit", help="BOOK_GIT_COMMIT (default: $BOOK_GIT_COMMIT or git rev-parse)")
    parser.add_argument("--parallel", action="store_true", help="run the two builds at the same time")
    args = parser.parse_args(argv)

    epoch = args.epoch if args.epoch is not None else int(os.environ.get("SOURCE_DATE_EPOCH") or git_epoch())
    commit = args.commit or os.environ.get("BOOK_GIT_COMMIT") or git_commit()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="em-repro-"))
    work.mkdir(parents=True, exist_ok=True)
    repos = [scratch_repo(work / f"build-{i}" / "em-3455-00-005") for i in (1, 2)]
    env = clean_env(SOURCE_DATE_EPOCH=str(epoch), FORCE_SOURCE_DATE="1", BOOK_GIT_COMMIT=commit)
    print(f"==> check-repro: two clean builds of {ROOT} (SOURCE_DATE_EPOCH={epoch}, "
          f"BOOK_GIT_COMMIT={commit}) in {work}", flush=True)

    t0 = time.perf_counter()
    if args.parallel:
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            results = list(pool.map(lambda ir: build(ir[1], env, f"build {ir[0]}"), enumerate(repos, 1)))
    else:
        results = [build(r, env, f"build {i}") for i, r in enumerate(repos, 1)]
    if any(build_failed(i, r, work) for i, r in enumerate(results, 1)):
        return 2

    print("==> comparing the two builds")
    html_problems = compare_html(repos[0] / HTML_REL, repos[1] / HTML_REL)
    n_files = len(tree(repos[0] / HTML_REL))
    pdf_equal, pdf_notes = compare_pdf(repos[0] / PDF_REL, repos[1] / PDF_REL)
    pdf_bytes = (repos[0] / PDF_REL).read_bytes() == (repos[1] / PDF_REL).read_bytes()

    if html_problems:
        print(f"  HTML: {len(html_problems)} of {n_files} files differ:")
        print("\n".join(html_problems))
    else:
        print(f"  HTML: all {n_files} files identical (provenance date stamp ignored)")
    print("\n".join(pdf_notes))

    ok = not html_problems and pdf_equal
    verdict = "PASS" if ok else "FAIL"
    pdf_word = "byte-identical" if pdf_bytes else ("same content" if pdf_equal else "DIFFERENT")
    html_word = "identical" if not html_problems else f"{len(html_problems)} files differ"
    print(f"{verdict}: HTML {html_word}; PDF {pdf_word} "
          f"({time.perf_counter() - t0:.0f} s for two cold builds)")
    return finish(ok, work, keep=args.keep or args.workdir is not None)


def finish(ok: bool, work: Path, keep: bool) -> int:
    """Exit status of a comparison; the scratch copies are removed unless kept
    (asked for, or a failure to look at)."""
    if ok and not keep:
        shutil.rmtree(work, ignore_errors=True)
    else:
        print(f"  scratch copies kept in {work}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
