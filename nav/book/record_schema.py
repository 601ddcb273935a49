"""The results record's schema: one module for the kernel that writes it, the build that merges it,
and the tools that compare it.

**The chapter record** (``CHAPTER_SCHEMA``) is written by the kernel that executed the chapter:
``nav.book.chapter`` fills ``RECORD`` as the chapter calls ``C.num``, ``C.text``, ``C.figure`` and
``C.table``, and the last cell that runs (the dependency probe of ``book/_ext/preexec.py``) writes
it to ``_build/stage/.chapter_records/<cache key>.json`` beside the dependency record;
``index.json`` there names the current one of each chapter. Nothing of it passes through myst-nb.

* ``values``: key -> value entry: ``value`` the number in SI (``None`` for a text; a non-finite
  number as its text, "nan"), ``si_unit`` its SI unit ("rad", "m/s²", "1" for a ratio, "" when the
  chapter gave no unit; ``None`` for a text), ``unit`` the display unit it is printed in ("deg",
  "µrad", "h", "%"), ``text`` what the page prints (MyST: a power of ten is a ``{math}`` role),
  ``si`` whether ``value`` is a number in SI;
* ``figures``: key -> ``{key, kind: "figure", alt, provenance}``; the key is the figure's label
  (``{glue:figure} key`` with ``:name: key``), ``provenance`` as ``nav.book.trace.run`` gives it,
  with ``curves`` the data drawn;
* ``tables``: key -> ``{key, kind: "table", provenance, values}``; the key is the table's label,
  ``values`` its body before rounding (``tables.MystTable``; ``None`` if none).

**The results record** (``SCHEMA``, ``record.json`` in the site; ``book/_ext/record.py``) merges the
chapter records with what only the built pages know, where each value appears:

* ``values``: "chapter::key" -> the value entry, with ``chapter`` and ``appears``: a list of
  ``{chapter, section, figure, table, text, number, label}`` (``number`` as the reader names the
  place, "Table 3.2" or "§3.1"; ``label`` the explicit label to link it by, or ``None``); a value
  computed but never printed is not in the record;
* ``tables``: label -> ``{chapter, caption, header, rows, provenance, section, number, csv}``
  (cells as shown, ``number`` "3.2" or ``None``, ``csv`` the file of the site);
* ``figures``: label -> ``{chapter, caption, glue, provenance, curves, number}``;
* ``report`` (``python -m nav report --json``), ``digests`` (``data/`` and ``nav/``, by file),
  ``chapters`` (titles), ``order`` (reading order), ``commit``, ``sources_digest``, ``tree_key``.

Keys are sorted and nothing depends on the clock: two builds of the same sources write the same
bytes. A record of schema 1 has no ``si_unit``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

SCHEMA = "em-3455-00-005/results-record/2"
CHAPTER_SCHEMA = "em-3455-00-005/chapter-record/1"
RECORDS_DIR = ".chapter_records"
"""Beside jupyter-cache's folder: the chapter records, by cache key, and ``index.json``."""
INDEX = "index.json"


def json_number(value: Any) -> Any:
    """A value as the record keeps it: a non-finite float as its text ("nan", "inf")."""
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return value


def value_entry(key: str, value: float | None, si_unit: str | None, unit: str, text: str) -> dict[str, Any]:
    """One value entry (module docstring); ``value`` in SI or ``None`` for a text."""
    number = value is not None
    return {"key": key, "value": json_number(None if value is None else float(value)),
            "si_unit": si_unit if number else None, "unit": unit, "text": text, "si": number}


def is_number(entry: dict[str, Any]) -> bool:
    """A value entry holds a finite number (in SI; a text or a non-finite number is compared as text)."""
    value = entry.get("value")
    return value is not None and not isinstance(value, str)


def compared(entry: dict[str, Any], number: bool) -> Any:
    """What a comparison of two records compares: the SI value of a number, else the printed text."""
    return entry["value"] if number else (entry.get("text") or entry.get("value"))


@dataclass
class ChapterRecord:
    """What one chapter's kernel computed and glued (module docstring); the last entry of a key wins."""

    values: dict[str, dict[str, Any]] = field(default_factory=dict)
    figures: dict[str, dict[str, Any]] = field(default_factory=dict)
    tables: dict[str, dict[str, Any]] = field(default_factory=dict)

    def value(self, key: str, value: float | None, si_unit: str | None, unit: str, text: str) -> None:
        self.values[key] = value_entry(key, value, si_unit, unit, text)

    def figure(self, key: str, alt: str, provenance: dict[str, Any]) -> None:
        self.figures[key] = {"key": key, "kind": "figure", "alt": alt, "provenance": provenance}

    def table(self, key: str, provenance: dict[str, Any], values: Any = None) -> None:
        self.tables[key] = {"key": key, "kind": "table", "provenance": provenance, "values": values}

    def as_json(self) -> dict[str, Any]:
        """The record as strict JSON data: every non-finite number as its text (``json_number``)."""
        return _finite({"schema": CHAPTER_SCHEMA, "values": self.values, "figures": self.figures,
                        "tables": self.tables})


def _finite(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [_finite(v) for v in data]
    return json_number(data)
