"""Digests of the sources, and the ``nav report`` of a record, for the build and the diff tools.

Shared by ``record.py`` (the results record), ``record_site.py`` and ``tools/`` (records of
other revisions). The schema of the record: ``nav/book/record_schema.py``.

No Sphinx import: this module runs under any revision's environment.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Any, Iterable

import book_sources  # beside this file: the one definition of the sources (mk/sources.mk)


def normalize_report(report: dict[str, Any], root: Path) -> dict[str, Any]:
    """``nav report --json`` with its data folder relative to ``root`` (builds in other places agree)."""
    if isinstance(report.get("data_dir"), str):
        path = Path(report["data_dir"])
        if path.is_absolute() and path.resolve().is_relative_to(root.resolve()):
            report = {**report, "data_dir": path.resolve().relative_to(root.resolve()).as_posix()}
    return report


# --------------------------------------------------------------------------
# digests
# --------------------------------------------------------------------------
is_source = book_sources.is_source
_source_files = book_sources.files


def blob_id(data: bytes) -> str:
    """The git blob id of ``data`` (what ``git hash-object`` prints)."""
    return hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()


def tree_key_of(listing: Iterable[tuple[str, str]]) -> str:
    """Key of a set of sources: SHA-256 over sorted (path, git blob id) of the source files.

    The same for a checkout (``tree_key``) and a commit (``git ls-tree -r``), so
    a record built from a working tree is found again for a commit with the
    same sources.
    """
    h = hashlib.sha256()
    for rel, blob in sorted((r, b) for r, b in listing if is_source(r)):
        h.update(f"{rel}\0{blob}\n".encode())
    return h.hexdigest()


def tree_key(root: Path) -> str:
    return tree_key_of((p.relative_to(root).as_posix(), blob_id(p.read_bytes()))
                       for p in _source_files(root))


def environment_digest(root: Path) -> str:
    """SHA-256 of the interpreter version and ``root/uv.lock``: what a result
    computed by this environment depends on besides the sources."""
    import sys

    lock = root / "uv.lock"
    h = hashlib.sha256(sys.version.encode())
    h.update(lock.read_bytes() if lock.is_file() else b"")
    return h.hexdigest()


def file_digests(root: Path, top: str) -> dict[str, str]:
    """``{relative path: sha256}`` of the files under ``root/top`` that the build reads."""
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(_source_files(root))
        if p.relative_to(root).parts[0] == top
    }


def sources_digest(root: Path, stamp: str = "") -> str:
    """SHA-256 over the build's source files (names and contents) and ``stamp``.

    ``stamp`` is the commit stamp the outputs carry, so that a site and a PDF
    with the same digest show the same commit.
    """
    h = hashlib.sha256(stamp.encode() + b"\0")
    for p in sorted(_source_files(root)):
        h.update(p.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


PDF_KEYWORD = re.compile(rb"sources-digest[ :]([0-9a-f]{64})")


def pdf_digest(path: Path) -> str | None:
    """The sources digest a PDF of this book carries in its keywords (None if none)."""
    if not path.is_file():
        return None
    try:
        from pypdf import PdfReader

        keywords = (PdfReader(str(path)).metadata or {}).get("/Keywords") or ""
        m = PDF_KEYWORD.search(str(keywords).encode())
        if m:
            return m.group(1).decode()
    except Exception:  # noqa: BLE001 - no pypdf, or an unreadable PDF: scan the bytes
        pass
    m = PDF_KEYWORD.search(path.read_bytes())
    return m.group(1).decode() if m else None
