#!/usr/bin/env python3
"""The report must not depend on the interpreter (``make check-cross``).

Builds the current tree from scratch on another Python (``--python``, its
locked environment made by ``make env PYTHON=...``) and compares the result
with a clean build on the default environment: either one already made under
the same ``SOURCE_DATE_EPOCH`` / ``BOOK_GIT_COMMIT`` (``--reference``, e.g. a
copy kept by ``bench/check_repro.py --keep``) or one built here. Passes when

* HTML: every page (``*.html``) is identical apart from the build-date stamp,
  and the site has the same files;
* PDF: same page count and the same text on every page.

Other differences (image bytes, the PDF's embedded streams, ...) are listed
but do not fail the check: the numbers, prose, tables and captions are in
the text. The comparison and the scratch builds are those of
``bench/check_repro.py``.

Usage: .venv/bin/python .ci/check_cross_python.py [--python /path/to/python3.13]
           [--reference REPO] [--workdir DIR] [--keep] [--which]
Exit status 0 on PASS, 1 on a difference, 2 when a build fails.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from check_repro import build, build_failed, finish, normalize_html, pdf_summary, short_diff, tree  # noqa: E402
from scratch import HTML_REL, PDF_REL, clean_env, git_commit, git_epoch, scratch_repo  # noqa: E402

NAME = "em-3455-00-005"  # same path length for every copy (as check_repro)


def version_of(python: str) -> str | None:
    """'X.Y' of an interpreter, None if it does not run."""
    try:
        out = subprocess.run([python, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def pick_other(default_xy: str) -> str | None:
    """3.13, else 3.11 (not the default's X.Y), from pyenv's versions or PATH."""
    roots = []
    try:
        roots.append(Path(subprocess.run(["pyenv", "root"], capture_output=True, text=True,
                                         check=True).stdout.strip()) / "versions")
    except (OSError, subprocess.CalledProcessError):
        pass
    for xy in ("3.13", "3.11"):
        if xy == default_xy:
            continue
        found = [str(p) for r in roots for p in sorted(r.glob(f"{xy}.*/bin/python3"))]
        found += [w for w in (shutil.which(f"python{xy}"),) if w]
        for candidate in found:
            if version_of(candidate) == xy:
                return candidate
    return None


def venv_of(python: str) -> Path:
    """The locked environment of ``python`` (made now if missing: ``make env PYTHON=``)."""
    env = clean_env()
    subprocess.run(["make", "env", f"PYTHON={python}"], cwd=ROOT, env=env, check=True)
    out = subprocess.run(["make", "-s", "print-venv", f"PYTHON={python}"], cwd=ROOT, env=env,
                         check=True, capture_output=True, text=True).stdout.strip()
    return (ROOT / out).resolve()


def use_venv(repo: Path, venv: Path) -> None:
    """Point the scratch copy's .venv at ``venv``; never re-sync it from there."""
    link = repo / ".venv"
    if link.is_symlink() or link.exists():
        link.unlink()
    os.symlink(venv, link)
    t = (venv / ".locked").stat().st_mtime
    for name in ("pyproject.toml", "uv.lock"):
        if (repo / name).stat().st_mtime > t:
            os.utime(repo / name, (t - 1, t - 1))


def interpreter(repo: Path) -> str:
    return subprocess.run([str(repo / ".venv" / "bin" / "python"), "--version"],
                          capture_output=True, text=True, check=True).stdout.strip()


def compare_sites(a: Path, b: Path) -> tuple[list[str], list[str]]:
    """(failures, notes): pages must agree apart from the date stamp; other files are notes."""
    ta, tb = tree(a), tree(b)
    fails = [f"  only in build 1: {n}" for n in sorted(ta.keys() - tb.keys())]
    fails += [f"  only in build 2: {n}" for n in sorted(tb.keys() - ta.keys())]
    notes = []
    for name in sorted(ta.keys() & tb.keys()):
        da, db = ta[name].read_bytes(), tb[name].read_bytes()
        if name.endswith(".html"):
            da, db = normalize_html(da), normalize_html(db)
        if da == db:
            continue
        entry = f"  differs: {name}\n{short_diff(da, db, name)}"
        (fails if name.endswith(".html") else notes).append(entry)
    return fails, notes


def compare_pdf_text(a: Path, b: Path) -> tuple[list[str], list[str]]:
    """(failures, notes): page count and page text must agree; streams are notes."""
    sa, sb = pdf_summary(a), pdf_summary(b)
    fails, notes = [], []
    if len(sa["pages"]) != len(sb["pages"]):
        fails.append(f"  page count differs: {len(sa['pages'])} vs {len(sb['pages'])}")
    for i, (pa, pb) in enumerate(zip(sa["pages"], sb["pages"]), start=1):
        if pa["text"] != pb["text"]:
            fails.append(f"  text of page {i} differs:\n"
                         + short_diff(pa["text"].encode(), pb["text"].encode(), f"page-{i}.txt"))
        if pa["xobjects"] != pb["xobjects"]:
            notes.append(f"  image/Form XObject streams of page {i} differ")
    return fails, notes


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--python", help="the other interpreter, e.g. /usr/bin/python3.13 "
                        "(default: 3.13, or 3.11 when the default environment is 3.13)")
    parser.add_argument("--which", action="store_true",
                        help="print the other interpreter that would be used, and exit")
    parser.add_argument("--reference", type=Path,
                        help="a scratch copy already built on the default environment (same epoch/commit)")
    parser.add_argument("--workdir", type=Path, help="where the scratch copies go (default: a new temp dir)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copies (always kept on FAIL)")
    parser.add_argument("--epoch", type=int, help="SOURCE_DATE_EPOCH (default: $SOURCE_DATE_EPOCH or HEAD's time)")
    parser.add_argument("--commit", help="BOOK_GIT_COMMIT (default: $BOOK_GIT_COMMIT or git rev-parse)")
    args = parser.parse_args(argv)

    epoch = args.epoch if args.epoch is not None else int(os.environ.get("SOURCE_DATE_EPOCH") or git_epoch())
    commit = args.commit or os.environ.get("BOOK_GIT_COMMIT") or git_commit()
    env = clean_env(SOURCE_DATE_EPOCH=str(epoch), FORCE_SOURCE_DATE="1", BOOK_GIT_COMMIT=commit)
    default_xy = version_of(str(ROOT / ".venv" / "bin" / "python")) or ""
    python = args.python or pick_other(default_xy)
    if python is None:
        print("error: no other Python 3.11-3.13 found: run with --python /path/to/python3.X "
              "(make check-cross OTHER_PYTHON=...)", file=sys.stderr)
        return 2
    if version_of(python) == default_xy:
        print(f"error: {python} is Python {default_xy}, as the default environment: "
              "name another interpreter", file=sys.stderr)
        return 2
    if args.which:
        print(python)
        return 0
    other_venv = venv_of(python)
    work = args.workdir or Path(tempfile.mkdtemp(prefix="em-cross-"))
    work.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    repos = []
    if args.reference:
        repos.append(args.reference.resolve())
    else:
        repos.append(scratch_repo(work / "default" / NAME))
    other = scratch_repo(work / "other-0" / NAME)
    use_venv(other, other_venv)
    repos.append(other)
    print(f"==> check-cross: {interpreter(repos[0])} ({repos[0]}) vs {interpreter(other)} ({other}), "
          f"SOURCE_DATE_EPOCH={epoch}, BOOK_GIT_COMMIT={commit}", flush=True)
    for i, repo in enumerate(repos, 1):
        if i == 1 and args.reference:
            continue
        if build_failed(i, build(repo, env, f"{interpreter(repo)}"), work):
            return 2

    print("==> comparing the two builds (build 1: default interpreter, build 2: the other)")
    html_fails, html_notes = compare_sites(repos[0] / HTML_REL, repos[1] / HTML_REL)
    pdf_fails, pdf_notes = compare_pdf_text(repos[0] / PDF_REL, repos[1] / PDF_REL)
    n_pages = sum(1 for n in tree(repos[0] / HTML_REL) if n.endswith(".html"))
    for title, lines in (("HTML pages", html_fails), ("PDF text", pdf_fails),
                         ("other differences (not failing)", html_notes + pdf_notes)):
        if lines:
            print(f"  {title}:")
            print("\n".join(lines))
    ok = not html_fails and not pdf_fails
    print(f"{'PASS' if ok else 'FAIL'}: HTML {n_pages} pages "
          f"{'identical' if not html_fails else f'{len(html_fails)} differences'} (date stamp ignored); "
          f"PDF text {'identical' if not pdf_fails else 'DIFFERENT'}; "
          f"{len(html_notes) + len(pdf_notes)} other differences ({time.perf_counter() - t0:.0f} s)")
    return finish(ok, work, keep=args.keep or args.workdir is not None)


if __name__ == "__main__":
    sys.exit(main())
