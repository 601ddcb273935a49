"""Comparison of two results records (schema: ``nav/book/record_schema.py``): what changed.

``compare(old, new, rtol)`` returns the changed, unchanged, added and removed
values, the changed table cells, ``nav report`` results and figure curves,
and the changed assumptions of ``data/`` (field by field, read from git and
the working tree). A number changed when its relative change exceeds
``rtol``; any other value when it differs.

A changed value carries its SI values (``old``, ``new``, compared: ``rel`` is
the relative change of the SI value) and what the page prints (``old_text``,
``new_text``, in the display unit ``unit``; ``si_unit`` the SI unit).

**Order: headlines first.** The changed values are ranked

0. a value whose old (new) value is a 1-sigma attitude at the horizon of
   the old (new) ``nav report`` (``HEADLINE``: the memo's 30-h attitude
   table, its headline; a gyro added or removed counts on its side),
1. a value whose old and new values are those of another changed ``nav
   report`` result (its inputs, ``parameters``, left out), or one shown in a
   30-h table (``HORIZON_TABLES``),
2. any other number, 3. texts,
4. numbers near zero (below),

and by the size of the relative change within a rank, then in book order.

**Near zero.** A relative change from a value that is essentially zero says
nothing (a share of 0.005 % that becomes 0.9 % is "+1.7e+04 %"). A change is
from near zero when the old SI value (the reference of the relative change)
is below the floor of its SI unit, ``NEAR_ZERO`` (1 µrad; 0.1 % for a ratio;
1 cm, 10 µm/s, 1 µg, 1 ms, ...), or, for a unit without a floor (a number
the chapter gave in no unit), below 1e-6 of the value's own scale: the
largest magnitude of its old and new values and of the values of the same
name in other chapters (``_scales``). Such changes are listed last and never
as a headline. The floors are presentation thresholds of the diff (assumed,
not physics): a few thousandths of the star tracker's 333 µrad noise, a
tenth of a percent for ratios (the memo prints three to four digits), and
the like.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
import re
import tomllib
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from nav.book import record_schema as schema  # noqa: E402  (the record's schema, documented there)


NEAR_ZERO: dict[str, float] = {
    "rad": 1e-6, "1": 1e-3, "m": 1e-2, "m/s": 1e-5, "m/s²": 9.80665e-6, "s": 1e-3,
    "rad/s": 1e-6 / 3600, "m²": 1e-4, "m²/s²": 1e-10, "rad²": 1e-12,
}
"""SI unit -> the magnitude below which a value is near zero (module docstring)."""

HORIZON_TABLES = re.compile(r"^tab-[0-9a-z]+-horizon$")
"""Labels of the 30-h (scenario horizon) tables: tab-1-horizon, tab-3-..., by the book's naming."""

HEADLINE = re.compile(r"^attitude\.[^.]+\.sigma_(rad|deg)$")
"""The headline ``nav report`` results: the 1-sigma attitude of each gyro at the horizon."""

SUFFIX_UNITS = (("_rad2_per_s", "rad²/s"), ("_rad2", "rad²"), ("_m_per_s", "m/s"), ("_m", "m"),
                ("_rad", "rad"), ("_deg", "deg"), ("_s", "s"), ("_h", "h"))
"""``nav report --json`` names its results with their unit: "sigma_deg" is in deg."""


@dataclass
class Change:
    key: str
    old: Any
    new: Any
    rel: float | None  # relative change of the SI value (None: not numbers)
    unit: str | None = None  # the display unit of the printed texts
    chapter: str = ""
    where: list[Any] = field(default_factory=list)  # str, or {"chapter", "number", "label"}
    old_text: str | None = None  # as printed (MyST); None: print the value
    new_text: str | None = None
    si_unit: str | None = None
    near_zero: bool = False
    rank: int = 2

    @property
    def size(self) -> float:
        return math.inf if self.rel is None else abs(self.rel)


def near_zero(old: Any, new: Any, si_unit: str | None, scale: float = 0.0) -> bool:
    """The old SI value below the floor of ``si_unit``, else below 1e-6 of the
    value's scale (``scale``, |old|, |new|: module docstring)."""
    a, b = _number(old), _number(new)
    if a is None or b is None:
        return False
    floor = NEAR_ZERO.get(si_unit or "")
    if floor is None:
        floor = 1e-6 * max(scale, abs(a), abs(b))
    return abs(a) < floor


def report_unit(key: str) -> str:
    """The unit of a ``nav report`` result from its name ("" when it names none)."""
    leaf = re.split(r"[.\[\]]", key.rstrip("]"))[-1]
    return next((u for suffix, u in SUFFIX_UNITS if leaf.endswith(suffix)), "")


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


def _where(entry: dict[str, Any]) -> list[dict[str, Any]]:
    """Where a value appears: {"chapter", "number" ("Table 3.2", "§3.1" or None), "label"}
    (a schema-1 record has no number: its table, figure or section id is kept as "id")."""
    out: list[dict[str, Any]] = []
    for a in entry.get("appears", []):
        w = {"chapter": a.get("chapter", ""), "number": a.get("number"), "label": a.get("label"),
             "id": a.get("table") or a.get("figure") or a.get("section")}
        if w not in out:
            out.append(w)
    return out


def _scales(values: dict[str, Any]) -> dict[str, float]:
    """The largest magnitude held under each key name (the part after "chapter::")."""
    scale: dict[str, float] = {}
    for key, v in values.items():
        x = _number(v.get("value")) if isinstance(v.get("value"), (int, float)) else None
        name = key.split("::")[-1]
        if x is not None and math.isfinite(x):
            scale[name] = max(scale.get(name, 0.0), abs(x))
    return scale


def _report_results(old: dict, new: dict) -> dict[str, list]:
    """The ``nav report`` results to rank the values by: the old and the new
    headline values (``HEADLINE``, in rad; a gyro added or removed has one
    side) and the (old, new) pairs of the other changed results (not
    ``parameters``, its inputs)."""
    fo, fn = flatten(old.get("report", {})), flatten(new.get("report", {}))
    out: dict[str, list] = {"old": [], "new": [], "pairs": []}
    for key in fo.keys() | fn.keys():
        a, b = _number(fo.get(key)), _number(fn.get(key))
        if a == b or key.startswith("parameters") or key.endswith("_deg"):  # _deg: the twin of _rad
            continue
        if HEADLINE.match(key):
            out["old"] += [a] if a is not None else []
            out["new"] += [b] if b is not None else []
        elif a is not None and b is not None:
            out["pairs"].append((a, b))
    return out


def _matches(x: float | None, values: list[float]) -> bool:
    return x is not None and any(math.isclose(x, v, rel_tol=1e-12, abs_tol=0.0) for v in values)


def _rank(c: Change, entry: dict[str, Any], results: dict[str, list]) -> int:
    if c.rel is None:
        return 3
    if c.near_zero:
        return 4
    a, b = _number(c.old), _number(c.new)
    if _matches(a, results["old"]) or _matches(b, results["new"]):
        return 0
    tables = {a.get("table") or "" for a in entry.get("appears", [])}
    pair = any(_matches(a, [p]) and _matches(b, [q]) for p, q in results["pairs"])
    if pair or any(HORIZON_TABLES.match(t) for t in tables):
        return 1
    return 2


def _values(old: dict, new: dict, rtol: float, diff: Diff) -> None:
    ov, nv = old.get("values", {}), new.get("values", {})
    diff.added = sorted(nv.keys() - ov.keys())
    diff.removed = sorted(ov.keys() - nv.keys())
    scales, results = _scales(nv), _report_results(old, new)
    for key in sorted(ov.keys() & nv.keys()):
        o, n = ov[key], nv[key]
        number = schema.is_number(o)
        a, b = schema.compared(o, number), schema.compared(n, number)
        differs, rel = relative(a, b)
        if differs and (rel is None or abs(rel) > rtol):
            si_unit = n.get("si_unit", o.get("si_unit"))
            c = Change(key, a, b, rel, n.get("unit"), n.get("chapter", ""), _where(n) or _where(o),
                       old_text=o.get("text") if number else None, new_text=n.get("text") if number else None,
                       si_unit=si_unit,
                       near_zero=rel is not None and near_zero(a, b, si_unit, scales.get(key.split("::")[-1], 0.0)))
            c.rank = _rank(c, n, results)
            diff.changed.append(c)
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
    """Changed ``nav report`` results: the 30-h attitude first (a gyro's
    added or removed after the changed), then the other results, then the
    inputs (``parameters``) and the other added or removed results, the
    near-zero ones last; by size within each."""
    fo, fn = flatten(old.get("report", {})), flatten(new.get("report", {}))
    for key in sorted(fo.keys() | fn.keys()):
        differs, rel = relative(fo.get(key), fn.get(key))
        if differs and (rel is None or abs(rel) > rtol):
            unit = report_unit(key)
            si = {"deg": "rad", "h": "s"}.get(unit, unit)
            scale = {"deg": math.pi / 180, "h": 3600.0}.get(unit, 1.0)
            a, b = _number(fo.get(key)), _number(fn.get(key))
            nz = rel is not None and near_zero(a * scale if a is not None else None,
                                               b * scale if b is not None else None,
                                               si if unit else "1" if ".shares." in key else "")
            rank = 4 if nz else 3 if key.startswith("parameters") or (rel is None and not HEADLINE.match(key)) \
                else 0 if HEADLINE.match(key) else 1
            diff.report.append(Change(f"report::{key}", fo.get(key), fn.get(key), rel, unit, si_unit=si,
                                      near_zero=nz, rank=rank))
    diff.report.sort(key=lambda c: (c.rank, c.rel is None, -c.size, c.key))  # added, removed: after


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
        if not rows:
            return {}
        # rows by position, not by their first cell (a value: an edit would rename the row);
        # a square matrix with named columns names its rows the same (P, eq. 2.3: [x,ydot])
        head, body = rows[0], rows[1:]
        names = head if len(body) == len(head) else [str(i + 1) for i in range(len(body))]
        return {f"[{n},{h}]": v for n, r in zip(names, body) for h, v in zip(head, r)}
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
    order = {doc: i for i, doc in enumerate(new.get("order") or [])}
    diff.changed.sort(key=lambda c: (c.rank, -c.size, order.get(c.chapter, len(order)), c.key))
    return diff
