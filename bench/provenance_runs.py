#!/usr/bin/env python3
"""N clean builds on one interpreter must give the same provenance lines (issue 22).

``make check-provenance RUNS=10 [OTHER_PYTHON=/path/to/python3.13]``: a fresh scratch
copy per run on that interpreter's locked environment (``bench/scratch.py``), ``make
html``, then every provenance of ``_build/html/record.json`` is compared with the first
run's, key by key (``tools/compare_provenance.py``); ``--reference RECORD`` compares each
run with another build's record too (the default interpreter's). The old tracer profiled
the builders, and 3 of 8 clean builds on Python 3.13.0 lost a builder's outermost calls;
the declared provenance cannot differ between runs.

Exit 0 when every run built and matched; 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

from scratch import find_python, make, scratch_repo, venv_of, version_of  # noqa: E402
from compare_provenance import differences, provenance_of  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--python", help="the interpreter (default: a Python 3.13 of pyenv or PATH)")
    parser.add_argument("--reference", type=Path, help="a record.json each run must match too")
    args = parser.parse_args(argv)
    python = args.python or find_python(["3.13"])
    if python is None:
        raise SystemExit("no Python 3.13 found: give --python (or OTHER_PYTHON=)")
    reference = json.loads(args.reference.read_text()) if args.reference else None
    venv, work = venv_of(python), Path(tempfile.mkdtemp(prefix="em-provenance-"))
    print(f"==> {args.runs} clean builds on {python} ({version_of(python)}) in {work}", flush=True)
    first, matched = None, 0
    for i in range(1, args.runs + 1):
        repo = scratch_repo(work / f"run-{i}", venv=venv)
        rc, seconds, lines = make(repo, "html")
        print(f"  run {i}: make html: exit {rc}, {seconds:.1f} s", flush=True)
        if rc != 0:
            print("\n".join(ln for _, ln in lines[-30:]))
            continue
        record = json.loads((repo / "_build" / "html" / "record.json").read_text())
        shutil.rmtree(repo, ignore_errors=True)
        first = first or record
        diff = differences(first, record, set())
        if reference is not None:
            diff += [f"against {args.reference}: {d}" for d in differences(reference, record, set())]
        print(f"  run {i}: {len(provenance_of(record))} provenances, "
              + (f"{len(diff)} differ:" if diff else "all identical"), flush=True)
        print("".join(f"    {d}\n" for d in diff), end="")
        matched += not diff
    shutil.rmtree(work, ignore_errors=True)
    print(f"==> {matched} of {args.runs} builds gave the same provenance")
    return 0 if matched == args.runs else 1


if __name__ == "__main__":
    sys.exit(main())
