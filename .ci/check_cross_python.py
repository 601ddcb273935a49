#!/usr/bin/env python3
"""The report must not depend on the interpreter (``make check-cross``).

Builds the current tree from scratch on another Python (``--python``; default
3.13, or 3.11 when the default environment is 3.13; its locked environment is
made by ``make env PYTHON=...``) and compares it with a clean build on the
default environment: one built here, or one already made under the same
``SOURCE_DATE_EPOCH`` / ``BOOK_GIT_COMMIT`` (``--reference``, e.g. a copy kept
by ``bench/check_repro.py --keep``). The comparison is check_repro's, with
only the pages (identical apart from the build-date stamp, the same set of
files) and the PDF's page count and page text failing: other differences
(image bytes, the PDF's embedded streams) are listed, as the numbers, prose,
tables and captions are in the text.

Usage: .venv/bin/python .ci/check_cross_python.py [--python PY] [--reference REPO]
           [--workdir DIR] [--keep] [--which]
Exit status 0 on PASS, 1 on a difference, 2 when a build fails.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

import check_repro as repro  # noqa: E402
from scratch import find_python, scratch_repo, venv_of, version_of  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = repro.arguments(__doc__)
    parser.add_argument("--python", help="the other interpreter, e.g. /usr/bin/python3.13")
    parser.add_argument("--which", action="store_true",
                        help="print the other interpreter that would be used, and exit")
    parser.add_argument("--reference", type=Path,
                        help="a scratch copy already built on the default environment (same epoch/commit)")
    args = parser.parse_args(argv)
    default_xy = version_of(str(ROOT / ".venv" / "bin" / "python")) or ""
    python = args.python or find_python([xy for xy in ("3.13", "3.11") if xy != default_xy])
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
    env, work = repro.stamped_env(), repro.workdir(args, "em-cross-")
    default = args.reference.resolve() if args.reference else scratch_repo(work / "default" / repro.NAME)
    other = scratch_repo(work / "other-0" / repro.NAME, venv=venv_of(python))
    print(f"==> check-cross: build 1 {default} (Python {default_xy}), build 2 {other} (Python "
          f"{version_of(python)}), SOURCE_DATE_EPOCH={env['SOURCE_DATE_EPOCH']}, "
          f"BOOK_GIT_COMMIT={env['BOOK_GIT_COMMIT']}", flush=True)
    if not repro.build([other] if args.reference else [default, other], env, work, 2 if args.reference else 1):
        return 2
    return repro.finish(repro.compare(default, other, strict=False), work, keep=args.keep or args.workdir is not None)


if __name__ == "__main__":
    sys.exit(main())
