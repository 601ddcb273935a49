"""Compare the provenance of every figure and table of two results records.

    python tools/compare_provenance.py OLD/record.json NEW/record.json [--ignore calls]

Prints one line per figure or table whose provenance differs (key by key, ``curves``
compared as data), and exits 1 if any does. ``--ignore KEY`` leaves a provenance key out
of the comparison (``calls``, the profiler's list that issue 22 removed); an empty
``data_files`` / ``data_lines`` equals an absent one (the provenance line shows neither).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


def provenance_of(record: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """``{"figures/<label>" or "tables/<label>": provenance}``."""
    return {f"{kind}/{label}": item.get("provenance") or {}
            for kind in ("figures", "tables") for label, item in record.get(kind, {}).items()}


def normalized(prov: dict[str, Any], ignore: set[str]) -> dict[str, Any]:
    return {k: v for k, v in prov.items() if k not in ignore and v not in ([], {}, None)}


def differences(old: dict[str, Any], new: dict[str, Any], ignore: set[str]) -> list[str]:
    a, b = provenance_of(old), provenance_of(new)
    out = [f"{k}: only in the old record" for k in sorted(a.keys() - b.keys())]
    out += [f"{k}: only in the new record" for k in sorted(b.keys() - a.keys())]
    for k in sorted(a.keys() & b.keys()):
        pa, pb = normalized(a[k], ignore), normalized(b[k], ignore)
        out += [f"{k}: curves differ" if f == "curves" else f"{k}: {f}: {json.dumps(pa.get(f))} -> {json.dumps(pb.get(f))}"
                for f in sorted(pa.keys() | pb.keys()) if pa.get(f) != pb.get(f)]
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--ignore", action="append", default=[], help="a provenance key to leave out")
    args = parser.parse_args(argv)
    diff = differences(json.loads(args.old.read_text()), json.loads(args.new.read_text()), set(args.ignore))
    print("\n".join(diff) if diff else "provenance identical")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
