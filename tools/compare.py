"""Comparison of two results records (``book/_ext/record.py``): what changed.

``compare(old, new, rtol)`` returns the changed, unchanged, added and removed
values, the changed table cells, ``nav report`` results and figure curves,
and the changed assumptions of ``data/`` (field by field, read from git and
the working tree). A number changed when its relative change exceeds
``rtol``; any other value when it differs.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
import tomllib
from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass
class Change:
    key: str
    old: Any
    new: Any
    rel: float | None  # relative change (None: not numbers)
    unit: str | None = None
    chapter: str = ""
    where: list[str] = field(default_factory=list)

    @property
    def size(self) -> float:
        return math.inf if self.rel is None else abs(self.rel)


@dataclass
class Diff:
    changed: list[Change] = field(default_factory=list)
    unchanged: int = 0
    added: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    cells: dict[str, list[Change]] = field(default_factory=dict)
    report: list[Change] = field(default_factory=list)
    curves: dict[str, float] = field(default_factory=dict)  # figure -> largest relative change
    data: list[Change] = field(default_factory=list)

    @property
    def any_change(self) -> bool:
        return bool(self.changed or self.added or self.removed or self.report or self.curves
                     or any(self.cells.values()))


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or value is None:
        return None
    if isinstance(value, (int, float)):
        return float(value)
    try:
        return float(str(value).replace("\u2212", "-").replace(",", ""))
    except ValueError:
        return None


def relative(old: Any, new: Any) -> tuple[bool, float | None]:
    """(differs, relative change); numbers compare by value, the rest by equality."""
    a, b = _number(old), _number(new)
    if a is None or b is None:
        return old != new, None
    if a == b or (math.isnan(a) and math.isnan(b)):
        return False, 0.0
    return True, (math.inf if a == 0 else (b - a) / abs(a))


def _where(entry: dict[str, Any]) -> list[str]:
    out = []
    for a in entry.get("appears", []):
        label = a.get("table") or a.get("figure") or a.get("section") or ""
        out.append(f"{a.get('chapter', '')}:{label}" if label else a.get("chapter", ""))
    return sorted(set(out))


def _values(old: dict, new: dict, rtol: float, diff: Diff) -> None:
    ov, nv = old.get("values", {}), new.get("values", {})
    diff.added = sorted(nv.keys() - ov.keys())
    diff.removed = sorted(ov.keys() - nv.keys())
    for key in sorted(ov.keys() & nv.keys()):
        o, n = ov[key], nv[key]
        a, b = (o["value"], n["value"]) if o.get("value") is not None else (o.get("text"), n.get("text"))
        differs, rel = relative(a, b)
        if differs and (rel is None or abs(rel) > rtol):
            diff.changed.append(Change(key, a, b, rel, n.get("unit"), n.get("chapter", ""),
                                       _where(n) or _where(o)))
        else:
            diff.unchanged += 1


def _row_pairs(rows_o: list[list], rows_n: list[list]) -> list[tuple[int, list, list]]:
    """(row index, old row, new row) of one table in two records.

    The rows are aligned by their first cell (the row's name: "Attitude, per
    axis, Litton LN-100S") with difflib's sequence matcher, so that rows added
    or removed (a third gyro) are those rows ([] on the other side) and do not
    shift every row below them; rows in matched or replaced runs pair by
    position. The index is the row's in the new table (the old one's for a
    removed row).
    """
    names_o = [r[0] if r else None for r in rows_o]
    names_n = [r[0] if r else None for r in rows_n]
    pairs: list[tuple[int, list, list]] = []
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(None, names_o, names_n, autojunk=False).get_opcodes():
        for k in range(max(i2 - i1, j2 - j1)):
            ro = rows_o[i1 + k] if i1 + k < i2 else []
            rn = rows_n[j1 + k] if j1 + k < j2 else []
            pairs.append((j1 + k if rn else i1 + k, ro, rn))
    return pairs


def _cells(old: dict, new: dict, rtol: float, diff: Diff) -> None:
    ot, nt = old.get("tables", {}), new.get("tables", {})
    for label in sorted(ot.keys() & nt.keys()):
        changes = []
        rows_o = ot[label].get("header", []) + ot[label].get("rows", [])
        rows_n = nt[label].get("header", []) + nt[label].get("rows", [])
        for r, ro, rn in _row_pairs(rows_o, rows_n):
            for c in range(max(len(ro), len(rn))):
                a = ro[c] if c < len(ro) else None
                b = rn[c] if c < len(rn) else None
                differs, rel = relative(a, b)
                if differs and (rel is None or abs(rel) > rtol):
                    head = (rn or ro)[0] if (rn or ro) else ""
                    changes.append(Change(f"{label}[{r},{c}] {head}", a, b, rel, None,
                                          nt[label].get("chapter", "")))
        diff.cells[label] = changes


def flatten(obj: Any, prefix: str = "") -> dict[str, Any]:
    """``{"a.b[key]": leaf}`` of nested dicts and lists (list items by their ``key`` when they have one)."""
    if isinstance(obj, dict):
        out = {}
        for k in sorted(obj):
            out.update(flatten(obj[k], f"{prefix}.{k}" if prefix else str(k)))
        return out
    if isinstance(obj, list) and obj and not all(isinstance(x, dict) for x in obj):
        return {prefix: obj}
    if isinstance(obj, list):
        out = {}
        for i, x in enumerate(obj):
            out.update(flatten(x, f"{prefix}[{x.get('key', i)}]"))
        return out
    return {prefix: obj}


def _report(old: dict, new: dict, rtol: float, diff: Diff) -> None:
    fo, fn = flatten(old.get("report", {})), flatten(new.get("report", {}))
    for key in sorted(fo.keys() | fn.keys()):
        differs, rel = relative(fo.get(key), fn.get(key))
        if differs and (rel is None or abs(rel) > rtol):
            diff.report.append(Change(f"report::{key}", fo.get(key), fn.get(key), rel))


def _curves(old: dict, new: dict, rtol: float, diff: Diff) -> None:
    of, nf = old.get("figures", {}), new.get("figures", {})
    for label in sorted(of.keys() & nf.keys()):
        co, cn = of[label].get("curves") or [], nf[label].get("curves") or []
        if not co or not cn:
            continue
        worst = 0.0 if len(co) == len(cn) else math.inf
        for a, b in zip(co, cn):
            for x, y in zip(a["y"], b["y"]):
                differs, rel = relative(x, y)
                if differs:
                    worst = max(worst, math.inf if rel is None else abs(rel))
        if worst > rtol:
            diff.curves[label] = worst


def _data_fields(name: str, text: str | None) -> dict[str, Any]:
    if text is None:
        return {}
    if name.endswith(".toml"):
        return flatten(tomllib.loads(text))
    if name.endswith(".csv"):
        rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
        return {f"[{r[0]},{h}]": v for r in rows[1:] for h, v in zip(rows[0][1:], r[1:])} if rows else {}
    return {"(file)": text}


def _data(old: dict, new: dict, read: Callable[[str, str], str | None], diff: Diff) -> None:
    od, nd = old.get("digests", {}).get("data", {}), new.get("digests", {}).get("data", {})
    for path in sorted(od.keys() | nd.keys()):
        if od.get(path) == nd.get(path):
            continue
        fo, fn = _data_fields(path, read("old", path)), _data_fields(path, read("new", path))
        for key in sorted(fo.keys() | fn.keys()):
            if fo.get(key) != fn.get(key):
                _, rel = relative(fo.get(key), fn.get(key))
                diff.data.append(Change(f"{path}: {key}", fo.get(key), fn.get(key), rel))


def compare(old: dict, new: dict, rtol: float,
            read: Callable[[str, str], str | None] = lambda side, path: None) -> Diff:
    """What changed from record ``old`` to record ``new`` (module docstring).

    ``read(side, path)`` returns the text of data file ``path`` in the old or
    new revision (for the field-by-field table of changed assumptions).
    """
    diff = Diff()
    _values(old, new, rtol, diff)
    _cells(old, new, rtol, diff)
    _report(old, new, rtol, diff)
    _curves(old, new, rtol, diff)
    _data(old, new, read, diff)
    diff.changed.sort(key=lambda c: (-c.size, c.key))
    return diff
