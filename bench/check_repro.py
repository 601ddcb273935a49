#!/usr/bin/env python3
"""Two clean builds of the current tree must agree (``make check-repro``).

The sources are copied twice into scratch directories (different paths, same
length) and each copy is built from nothing with ``make`` under the same
``SOURCE_DATE_EPOCH`` (default: HEAD's time), ``FORCE_SOURCE_DATE=1`` and
``BOOK_GIT_COMMIT`` (default: this checkout's). Then every file of
``_build/html`` must be byte-identical once the build-date stamp
(``span.provenance-date``) is removed from the pages, and the PDFs
byte-identical or with the same page count, text of every page and image /
Form XObject streams (a differing /ID or info dictionary is reported, not
failed). A differing file is shown as a short diff. ``.ci/check_cross_python.py``
runs the same comparison, with only pages and PDF text failing.

Usage: .venv/bin/python bench/check_repro.py [--keep] [--workdir DIR]
Exit status 0 on PASS, 1 on a difference, 2 when a build fails.
"""

from __future__ import annotations

import argparse
import difflib
import hashlib
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any, Iterator

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scratch import HTML_REL, PDF_REL, ROOT, clean_env, git_commit, git_epoch, make, scratch_repo  # noqa: E402

NAME = "em-3455-00-005"  # the copies' folder: the same path length for every copy
DATE_STAMP = re.compile(rb'(<span class="provenance-date">)[^<]*(</span>)')
TEXT_SUFFIXES = {".html", ".js", ".css", ".txt", ".md", ".svg", ".json", ".inv", ".buildinfo", ".xml"}


def tree(root: Path) -> dict[str, Path]:
    return {p.relative_to(root).as_posix(): p for p in sorted(root.rglob("*")) if p.is_file()}


def short_diff(a: bytes, b: bytes, name: str, limit: int = 16) -> str:
    """A few lines of unified diff (long lines cut around their first difference)."""
    if Path(name).suffix not in TEXT_SUFFIXES:
        return (f"    binary: {len(a)} vs {len(b)} bytes, sha256 "
                f"{hashlib.sha256(a).hexdigest()[:12]} vs {hashlib.sha256(b).hexdigest()[:12]}")
    la, lb = (x.decode("utf-8", "replace").splitlines() for x in (a, b))
    out = list(difflib.unified_diff(la, lb, "build-1/" + name, "build-2/" + name, n=1, lineterm=""))
    minus = [ln for ln in out if ln.startswith("-") and not ln.startswith("---")]
    plus = [ln for ln in out if ln.startswith("+") and not ln.startswith("+++")]
    other = dict(zip(minus, plus)) | dict(zip(plus, minus))

    def cut(line: str) -> str:
        if len(line) <= 160:
            return line
        i = next((k for k, (x, y) in enumerate(zip(line, other.get(line, ""))) if x != y), len(line))
        start = max(0, i - 60)
        return ("..." if start else "") + line[start:start + 140] + "..."
    return "\n".join("    " + cut(ln) for ln in out[:limit]) + ("\n    ..." if len(out) > limit else "")


def compare_sites(a: Path, b: Path, strict: bool = True) -> tuple[list[str], list[str]]:
    """(failures, notes) between two published sites: the files must be the same and
    agree apart from the pages' date stamp; with ``strict`` False only a page
    (``*.html``) that differs fails, another file is a note."""
    ta, tb = tree(a), tree(b)
    fails = [f"  only in build 1: {n}" for n in sorted(ta.keys() - tb.keys())]
    fails += [f"  only in build 2: {n}" for n in sorted(tb.keys() - ta.keys())]
    notes = []
    for name in sorted(ta.keys() & tb.keys()):
        da, db = ta[name].read_bytes(), tb[name].read_bytes()
        if name.endswith(".html"):
            da, db = DATE_STAMP.sub(rb"\1\2", da), DATE_STAMP.sub(rb"\1\2", db)  # the pages less their date
        if da != db:
            page = name.endswith(".html")
            (fails if strict or page else notes).append(f"  differs: {name}\n{short_diff(da, db, name)}")
    return fails, notes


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
    return {"pages": [{"text": page.extract_text() or "",
                       "xobjects": sorted(_xobjects(page.get("/Resources"), set()))} for page in reader.pages],
            "info": {str(k): str(v) for k, v in (reader.metadata or {}).items()},
            "id": [bytes(x.original_bytes).hex() if hasattr(x, "original_bytes") else str(x)
                   for x in (reader.trailer.get("/ID") or [])]}


def compare_pdf(a: Path, b: Path, strict: bool = True) -> tuple[list[str], list[str]]:
    """(failures, notes) between two PDFs: byte-identical ones agree; otherwise the
    page count and the text of every page must agree and, with ``strict``, the image
    / Form XObject streams too (else a note); the info dictionary and /ID are notes."""
    da, db = a.read_bytes(), b.read_bytes()
    if da == db:
        return [], [f"  PDF byte-identical ({len(da)} bytes, sha256 {hashlib.sha256(da).hexdigest()[:16]})"]
    notes = [f"  PDF not byte-identical ({len(da)} vs {len(db)} bytes)"]
    sa, sb = pdf_summary(a), pdf_summary(b)
    fails = []
    if len(sa["pages"]) != len(sb["pages"]):
        fails.append(f"  page count differs: {len(sa['pages'])} vs {len(sb['pages'])}")
    for i, (pa, pb) in enumerate(zip(sa["pages"], sb["pages"]), start=1):
        if pa["text"] != pb["text"]:
            fails.append(f"  text of page {i} differs:\n"
                         + short_diff(pa["text"].encode(), pb["text"].encode(), f"page-{i}.txt"))
        if pa["xobjects"] != pb["xobjects"]:
            (fails if strict else notes).append(f"  image/Form XObject streams of page {i} differ: "
                                                f"{pa['xobjects']} vs {pb['xobjects']}")
    notes += [f"  info {k} differs: {sa['info'].get(k)!r} vs {sb['info'].get(k)!r}"
              for k in sorted(sa["info"].keys() | sb["info"].keys()) if sa["info"].get(k) != sb["info"].get(k)]
    if sa["id"] != sb["id"]:
        notes.append(f"  trailer /ID differs: {sa['id']} vs {sb['id']}")
    return fails, notes


def compare(a: Path, b: Path, strict: bool = True) -> bool:
    """Print the comparison of two built copies (``compare_sites``, ``compare_pdf``) and
    its PASS/FAIL line; True when they agree."""
    print("==> comparing the two builds")
    site_fails, site_notes = compare_sites(a / HTML_REL, b / HTML_REL, strict)
    pdf_fails, pdf_notes = compare_pdf(a / PDF_REL, b / PDF_REL, strict)
    for title, lines in (("HTML", site_fails), ("PDF", pdf_fails), ("notes", site_notes + pdf_notes)):
        if lines:
            print(f"  {title}:\n" + "\n".join(lines))
    files = tree(a / HTML_REL)
    checked = f"{len(files)} files" if strict else f"{sum(n.endswith('.html') for n in files)} pages"
    ok = not site_fails and not pdf_fails
    pdf = "DIFFERENT" if pdf_fails else "byte-identical" if pdf_notes[0].startswith("  PDF byte") else \
        "same content" if strict else "same text"
    html = f"{len(site_fails)} of {checked} differ" if site_fails else f"{checked} identical"
    print(f"{'PASS' if ok else 'FAIL'}: HTML {html} (date stamp ignored); PDF {pdf}")
    return ok


def stamped_env() -> dict[str, str]:
    """The environment of the builds: the same date and commit stamps for each."""
    return clean_env(SOURCE_DATE_EPOCH=os.environ.get("SOURCE_DATE_EPOCH") or str(git_epoch()),
                     FORCE_SOURCE_DATE="1", BOOK_GIT_COMMIT=os.environ.get("BOOK_GIT_COMMIT") or git_commit())


def build(repos: list[Path], env: dict[str, str], work: Path, first: int = 1) -> bool:
    """Build each copy in turn (``first``: the number of the first); on a failure print
    its log's tail and the FAIL line."""
    for i, repo in enumerate(repos, first):
        rc, seconds, lines = make(repo, env=env, label=f"build {i}")
        print(f"  build {i}: make exit {rc} in {seconds:.1f} s")
        if rc != 0:
            print("\n".join(line for _, line in lines[-60:]))
            print(f"FAIL: build {i} failed (scratch copies kept in {work})")
            return False
    return True


def arguments(doc: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--workdir", type=Path, help="where the scratch copies go (default: a new temp dir)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copies (always kept on FAIL)")
    return parser


def workdir(args: argparse.Namespace, prefix: str) -> Path:
    work = args.workdir or Path(tempfile.mkdtemp(prefix=prefix))
    work.mkdir(parents=True, exist_ok=True)
    return work


def finish(ok: bool, work: Path, keep: bool) -> int:
    """Exit status of a comparison; the scratch copies are removed unless kept
    (asked for, or a failure to look at)."""
    if ok and not keep:
        shutil.rmtree(work, ignore_errors=True)
    else:
        print(f"  scratch copies kept in {work}")
    return 0 if ok else 1


def main(argv: list[str] | None = None) -> int:
    args = arguments(__doc__).parse_args(argv)
    env, work = stamped_env(), workdir(args, "em-repro-")
    repos = [scratch_repo(work / f"build-{i}" / NAME) for i in (1, 2)]
    print(f"==> check-repro: two clean builds of {ROOT} (SOURCE_DATE_EPOCH={env['SOURCE_DATE_EPOCH']}, "
          f"BOOK_GIT_COMMIT={env['BOOK_GIT_COMMIT']}) in {work}", flush=True)
    if not build(repos, env, work):
        return 2
    return finish(compare(*repos), work, keep=args.keep or args.workdir is not None)


if __name__ == "__main__":
    sys.exit(main())
