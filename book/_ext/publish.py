"""Move a finished build into place, so that readers only ever see a whole one.

``publish.py [--verify ROOT] [--pdf PDF] SRC DEST``

* ``--verify ROOT``: first check (``preexec.py --check``) that no chapter,
  module or data file changed while Sphinx ran; if one did, publish nothing
  and exit 1 (the next ``make`` executes the changed chapters again).
* SRC a directory (the HTML site): it is copied to ``DEST.new``, then
  ``DEST`` -> ``DEST.old`` and ``DEST.new`` -> ``DEST`` are renamed with
  SIGINT/SIGTERM held, and ``DEST.old`` is removed. Should the process die
  between the two renames anyway (SIGKILL, power), the next run puts
  ``DEST.old`` back first.
* ``--pdf PDF`` (SRC the site): the site's pages link PDF (the same make run
  built it beside the HTML): PDF must carry the sources digest of the site's
  ``record.json``, else nothing is published and the exit is 1 (a stale or
  missing PDF is never linked); it is copied into ``DEST.new`` before the swap.
* SRC a file (the PDF): copied to ``DEST.tmp`` and renamed over ``DEST``
  (one atomic rename).

``PUBLISH_TEST_PAUSE=S`` sleeps S seconds after the copy and inside the held
section (used by the interrupt tests only).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import sys
import time
from pathlib import Path

HELD = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}


def _pause() -> None:
    pause = float(os.environ.get("PUBLISH_TEST_PAUSE") or 0)
    if pause:
        time.sleep(pause)


def recover(dest: Path) -> None:
    """Undo a swap that was cut between its two renames."""
    old = dest.with_name(dest.name + ".old")
    if old.is_dir() and not dest.exists():
        os.rename(old, dest)


def _reuse_or_copy(src: Path, dest: Path):
    """copy2, or a hard link to the published file when it is the same file.

    Published files are never written in place (a site is replaced as a
    whole), so a file of the stage with the size and mtime of its published
    copy (copy2 keeps the mtime) can share that copy: the MathJax and theme
    files are not copied again on every build.
    """
    def copy(s: str, d: str) -> str:
        old = dest / Path(s).relative_to(src)
        try:
            a, b = os.stat(s), os.stat(old)
            if a.st_size == b.st_size and a.st_mtime_ns == b.st_mtime_ns:
                os.link(old, d)
                return d
        except OSError:
            pass
        return shutil.copy2(s, d)
    return copy


def check_pdf(site: Path, pdf: Path) -> str | None:
    """Why ``pdf`` may not be shipped with ``site`` (None: same sources digest)."""
    import record_reader  # beside this script

    try:
        want = json.loads((site / "record.json").read_text(encoding="utf-8"))["sources_digest"]
    except (OSError, ValueError, KeyError) as exc:
        return f"{site / 'record.json'}: no sources_digest ({exc})"
    got = record_reader.pdf_digest(pdf)
    if got != want:
        return f"{pdf}: {'not built' if not pdf.is_file() else 'built from other sources'} (sources digest {got}, site {want})"
    return None


def publish_dir(src: Path, dest: Path, pdf: Path | None = None) -> None:
    new, old = dest.with_name(dest.name + ".new"), dest.with_name(dest.name + ".old")
    recover(dest)
    for leftover in (new, old):
        shutil.rmtree(leftover, ignore_errors=True)
    shutil.copytree(src, new, symlinks=True, copy_function=_reuse_or_copy(src, dest))
    if pdf is not None:
        shutil.copy2(pdf, new / pdf.name)
    _pause()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, HELD)
    try:
        if dest.exists():
            os.rename(dest, old)
        _pause()
        os.rename(new, dest)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
    shutil.rmtree(old, ignore_errors=True)


def publish_file(src: Path, dest: Path) -> None:
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(dest.name + ".tmp")
    shutil.copy2(src, tmp)
    _pause()
    os.replace(tmp, dest)


def main(argv: list[str]) -> int:
    opts: dict[str, str] = {}
    while argv[:1] in (["--verify"], ["--pdf"]):
        opts[argv[0]], argv = argv[1], argv[2:]
    if "--verify" in opts:
        import preexec  # beside this script

        if preexec.main([opts["--verify"], "--check"]) != 0:
            return 1
    src, dest = Path(argv[0]), Path(argv[1])
    if not src.exists():
        print(f"error: {src} was not built", file=sys.stderr)
        return 1
    if not src.is_dir():
        publish_file(src, dest)
        return 0
    pdf = Path(opts["--pdf"]) if "--pdf" in opts else None
    why = check_pdf(src, pdf) if pdf is not None else None
    if why:
        print(f"error: the site links the PDF, but {why}: {dest} not published", file=sys.stderr)
        return 1
    publish_dir(src, dest, pdf)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
