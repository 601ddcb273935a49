"""Make jupyter-cache and Sphinx notice changes to ``nav/`` and ``data/``.

jupyter-cache keys an executed notebook on its own code cells only, and Sphinx
re-reads a chapter only when the chapter file changes. Neither sees an edit to
the imported ``nav`` package or to the assumptions in ``data/``. The Makefile
runs this script before every build: when the digest of ``nav/`` and
``data/`` differs from the one recorded at the previous build, it drops the
cached executions of the chapters that import ``nav`` and the Sphinx
environment, so those chapters (and only those) are executed again.

After a build, ``--verify`` checks that ``nav/`` and ``data/`` did not change
while it ran: if they did, the executed chapters may mix old and new numbers,
so the digest record is dropped (the next build re-executes them) and the
build fails instead of publishing.

Usage: python book/_ext/cache_sync.py ROOT STAGE [--verify]
"""

from __future__ import annotations

import hashlib
import re
import shutil
import sys
from pathlib import Path

USES_NAV = re.compile(r"^\s*(import nav\b|from nav\b)", re.MULTILINE)


def inputs_digest(root: Path) -> str:
    """SHA-256 over the names and contents of nav/**/*.py and data/**."""
    digest = hashlib.sha256()
    files = sorted(
        [p for p in (root / "nav").rglob("*.py")]
        + [p for p in (root / "data").rglob("*") if p.is_file()]
    )
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def chapters_using_nav(book: Path) -> list[Path]:
    return sorted(
        p.resolve() for p in book.rglob("*.md")
        if "_build" not in p.parts and USES_NAV.search(p.read_text(encoding="utf-8"))
    )


def ensure_cache(cache_dir: Path) -> None:
    """Create the jupyter-cache database before Sphinx starts.

    The chapters are executed by parallel Sphinx workers; on a cold build each
    would otherwise try to create the cache's tables at the same moment
    ("table settings already exists").
    """
    from jupyter_cache import get_cache

    get_cache(cache_dir).list_cache_records()


def main(root: Path, stage: Path) -> int:
    stamp = stage / "inputs.sha256"
    new = inputs_digest(root)
    old = stamp.read_text().strip() if stamp.exists() else None
    cache_dir = stage / ".jupyter_cache"
    stage.mkdir(parents=True, exist_ok=True)
    if old == new:
        ensure_cache(cache_dir)
        return 0
    dropped = []
    if cache_dir.exists():
        from jupyter_cache import get_cache

        targets = {str(p) for p in chapters_using_nav(root / "book")}
        cache = get_cache(cache_dir)
        for record in cache.list_cache_records():
            if str(Path(record.uri).resolve()) in targets:
                cache.remove_cache(record.pk)
                dropped.append(Path(record.uri).name)
        shutil.rmtree(stage / "_build" / ".doctrees", ignore_errors=True)
        print(
            "==> nav/ or data/ changed: re-executing "
            + (", ".join(sorted(dropped)) if dropped else "(no cached chapter)")
        )
    ensure_cache(cache_dir)
    stamp.write_text(new + "\n")
    return 0


def verify(root: Path, stage: Path) -> int:
    stamp = stage / "inputs.sha256"
    recorded = stamp.read_text().strip() if stamp.exists() else None
    if recorded == inputs_digest(root):
        return 0
    stamp.unlink(missing_ok=True)
    print(
        "error: nav/ or data/ changed while the book was building; "
        "nothing was published, run make again",
        file=sys.stderr,
    )
    return 1


if __name__ == "__main__":
    root, stage = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    sys.exit(verify(root, stage) if "--verify" in sys.argv[3:] else main(root, stage))
