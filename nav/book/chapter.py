"""The chapter helper: one call at the top of every chapter.

    C = nav.book.chapter.start()

sets up figure output (``nav.book.style``), finds the data directory
(``NAV_DATA_DIR``, else ``../data`` from the chapter's directory) and loads
lazily what the chapter uses: ``C.A`` the assumptions (``nav.data.load``),
``C.R`` the horizon results (``nav.report.horizon_results``). Numbers, texts,
figures and tables reach the page through it, in one glue style:

* ``C.num(key, value, unit="", digits=4)``: ``value`` in SI, printed in
  ``unit`` by ``nav.book.fmt.number``; in prose ``{val}`key```;
* ``C.text(key, text)``: a MyST text, shown the same way (``C.nums``, ``C.texts``
  take a mapping key -> value);
* ``C.figure(key, builder, *args, alt=..., **kw)``: a matplotlib Figure glued as
  ``key`` (``{glue:figure} key`` directive, ``:name: key``), ``alt`` its required description;
* ``C.table(key, builder, *args, **kw)``: a table displayed in place;
* ``C.run(function, *args, **kw)``: ``function(*args, **kw)``, computed under
  the call tracer (``nav.book.trace``). A result computed this way and later
  given to ``C.figure`` or ``C.table`` (as an argument, or an item of a
  tuple, list or dict argument) brings its provenance along: the figure
  names the ``nav`` function that computed its curves and the data files that
  function read, not only the presentation function that drew them. The
  provenance of ``run``'s own inputs is joined in the same way (a table built
  from ``C.R`` names ``nav.report.horizon_results``). ``C.R`` is computed
  this way; so are the fields of a dataclass result (``curves.position_m``).

What the chapter glues is kept in ``RECORD``, the chapter record
(``nav.book.record_schema``): numbers and texts with their SI value, SI unit,
display unit and printed text; figures with their description and
provenance; tables with their provenance and unrounded body. The last cell
that runs in the kernel (``book/_ext/preexec.py``'s probe) writes it
(``chapter_record``); the prose shows a value with the book's own role,
``{val}`key```, which reads it (``book/_ext/record.py``). Only a figure's
image passes through myst-nb (``{glue:figure} key``, its ``:name:`` the key).

``files_read()`` lists the data files whose records the chapter has read a
field of (``nav.data.lineage.session``), relative to the parent
of the data directory (the repository for the default ``data/``): the data part
of the chapter's dependency record (``book/_ext/preexec.py``).
"""

from __future__ import annotations

import os
from functools import cached_property
from pathlib import Path
from typing import Any, Callable, Mapping

from nav.data import lineage

from . import fmt, record_schema, style, trace

GLUE_PREFIX = "application/papermill.record/"
"""myst-nb's mime prefix of glued (not displayed) outputs (``myst_nb.glue``)."""

RECORD = record_schema.ChapterRecord()
"""What this kernel's chapter glued (module docstring)."""


def chapter_record() -> dict[str, Any]:
    """The chapter record of this kernel, as JSON (``nav.book.record_schema``)."""
    return RECORD.as_json()

def files_read() -> list[str]:
    """Data files whose records had a field read in this kernel, relative to
    the data directory's parent (``nav.data.lineage.files_read``)."""
    return lineage.files_read()


def default_data_dir() -> Path:
    """``NAV_DATA_DIR`` if set, else ``../data`` (chapters run in book/)."""
    return Path(os.environ.get("NAV_DATA_DIR", Path.cwd().parent / "data"))


def _glue(data: dict[str, Any], key: str) -> None:
    """Glue a mime bundle under ``key`` as ``myst_nb.glue`` does (``scrapbook`` metadata)."""
    from IPython.display import display

    metadata = {"scrapbook": {"name": key, "mime_prefix": GLUE_PREFIX}}
    display({GLUE_PREFIX + k: v for k, v in data.items()}, raw=True, metadata=metadata)


class Chapter:
    """What a chapter needs: data, results, and the ways to put them on the page."""

    def __init__(self, data_dir: str | os.PathLike[str]) -> None:
        self.data_dir = Path(data_dir)
        self._origins: dict[int, tuple[Any, dict[str, Any]]] = {}

    @cached_property
    def A(self) -> Any:  # noqa: N802 (the chapters' name for the assumptions)
        """The assumptions in the data directory (``nav.data.load``)."""
        from nav import data

        return data.load(self.data_dir)

    @cached_property
    def R(self) -> Any:  # noqa: N802
        """Results at the scenario horizon (``nav.report.horizon_results``)."""
        from nav import report

        return self.run(report.horizon_results, self.A)

    def run(self, function: Callable[..., Any], *args: Any, **kw: Any) -> Any:
        """``function(*args, **kw)``, its provenance kept for the figures and
        tables it feeds (module docstring)."""
        result, prov = trace.run(function, *args, **kw)
        prov = trace.merge(prov, self._inputs(args, kw), own_first=True)
        if prov.get("function"):
            for part in (result, *_parts(result)):  # the references keep the ids unique
                self._origins.setdefault(id(part), (part, prov))
        return result

    def _inputs(self, args: tuple, kw: Mapping[str, Any]) -> list[dict[str, Any]]:
        """Provenance of the arguments computed with ``run`` (argument order)."""
        found: dict[int, dict[str, Any]] = {}
        for value in (*args, *kw.values()):
            items = value.values() if isinstance(value, dict) else value if isinstance(value, (tuple, list)) else ()
            for v in (value, *items):
                hit = self._origins.get(id(v))
                if hit is not None and hit[0] is v:
                    found.setdefault(id(v), hit[1])
        return list(found.values())

    def num(self, key: str, value: Any, unit: str = "", digits: int = 4) -> None:
        """Glue ``value`` (SI) printed in ``unit`` (nothing is returned, so that a
        call ending a cell displays nothing)."""
        shown = None if value is None else fmt.to_unit(value, unit) if not _is_int(value) or unit else value
        RECORD.value(key, None if value is None else float(value), fmt.si_unit(unit), unit,
                     fmt.number(shown, digits))

    def text(self, key: str, text: str) -> None:
        """Glue a MyST text (a name, a label) under ``key``."""
        RECORD.value(key, None, None, "", str(text))

    def texts(self, texts: Mapping[str, str]) -> None:
        """``text(key, text)`` for each key -> text."""
        for key, text in texts.items():
            self.text(key, text)

    def axes(self, prefix: str, values: Any, unit: str = "", digits: int = 4) -> None:
        """``num(f"{prefix}_{axis}", value, unit, digits)`` for axis x, y, z of
        a three-vector ``values`` (memo frame)."""
        self.nums(dict(zip((f"{prefix}_x", f"{prefix}_y", f"{prefix}_z"), values, strict=True)), unit, digits)

    def per_gyro(self, prefix: str, values: Mapping[str, Any] | Callable[[Any], Any], unit: str = "",
                 digits: int = 4) -> None:
        """``num(f"{prefix}_{key}", value, unit, digits)`` for each gyro key -> value
        (``values`` a mapping, or a function of a gyro of ``C.A``)."""
        if callable(values):
            values = {g.key: values(g) for g in self.A.gyros}
        self.nums({f"{prefix}_{key}": value for key, value in values.items()}, unit, digits)

    def span(self, key_min: str, key_max: str, values: Any, unit: str = "", digits: int = 4) -> None:
        """Glue the smallest and the largest of ``values`` (None entries left
        out; both None if nothing is left) as ``key_min`` and ``key_max``."""
        v = [x for x in (values.values() if isinstance(values, Mapping) else values) if x is not None]
        self.num(key_min, min(v) if v else None, unit, digits)
        self.num(key_max, max(v) if v else None, unit, digits)

    def nums(self, values: Mapping[str, Any], unit: str = "", digits: int = 4) -> None:
        """``num(key, value, unit, digits)`` for each key -> value."""
        for key, value in values.items():
            self.num(key, value, unit, digits)

    def gyro_names(self, prefix: str = "name") -> None:
        """Glue each gyro's short name as ``{prefix}_{gyro key}``."""
        for g in self.A.gyros:
            self.text(f"{prefix}_{g.key}", fmt.short_name(g.name))

    def gyro_list(self, key: str, values: Mapping[str, Any] | Callable[[Any], Any] | None = None, unit: str = "",
                  digits: int = 4, pattern: str = "{value} for the {name}", conjunction: str = "and") -> None:
        """Glue under ``key`` a phrase generated over every gyro of ``C.A``:
        ``pattern`` (fields ``value``, the SI value printed in ``unit``, and ``name``,
        the short name) per gyro, joined as prose ("x for the A, y for the B and z
        for the C"). ``values``: gyro key -> SI value, a function of a gyro, or None
        for names only ("{name}"); a value that is a tuple is shown item by item
        (``{value[0]}``, ``{value[1]}``)."""
        def one(v: Any) -> str:
            return fmt.number(fmt.to_unit(v, unit) if not _is_int(v) or unit else v, digits)

        def shown(g: Any) -> Any:
            if values is None:
                return ""
            v = values(g) if callable(values) else values[g.key]
            return tuple(one(x) for x in v) if isinstance(v, tuple) else one(v)

        self.text(key, fmt.series([pattern.format(value=shown(g), name=fmt.short_name(g.name), unit=unit)
                                   for g in self.A.gyros], conjunction))

    def figure(self, key: str, builder: Callable[..., Any], *args: Any, alt: str, **kw: Any) -> None:
        """Build a Figure with ``builder(*args, **kw)`` in the book's style and
        glue it as ``key`` (SVG and PDF: ``nav.book.style.render``). ``alt``, a
        description of what the figure shows for a reader who cannot see it, is
        required: it becomes the image's alternative text (``{glue:figure}``'s
        ``:alt:``, by the record extension; an ``:alt:`` option overrides it)."""
        if not isinstance(alt, str) or len(alt.split()) < 3:
            raise ValueError(f"C.figure({key!r}): alt must describe the figure in words, got {alt!r}")
        style.apply()
        fig, prov = trace.run(builder, *args, **kw)
        prov = trace.merge(prov, self._inputs(args, kw))
        _glue(style.render(fig), key)
        RECORD.figure(key, alt, prov)

    def table(self, key: str, builder: Callable[..., Any], *args: Any, **kw: Any) -> None:
        """Build a table with ``builder(*args, **kw)`` and display it here."""
        from IPython.core.formatters import format_display_data
        from IPython.display import display

        tab, prov = trace.run(builder, *args, **kw)
        prov = trace.merge(prov, self._inputs(args, kw))
        data, _ = format_display_data(tab)
        display(data, raw=True)
        RECORD.table(key, prov, getattr(tab, "values", None))  # the unrounded cells, for the CSV


def _parts(value: Any) -> list[Any]:
    """The fields of a dataclass result (items of a tuple, list or dict): the
    curves of a result given to a figure one by one. Scalars and strings are
    left out (small numbers are shared objects: their id says nothing)."""
    import dataclasses
    import numbers

    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        with lineage.unrecorded():  # keeping a result's parts is not reading them
            items = [getattr(value, f.name) for f in lineage.data_fields(value)]
    elif isinstance(value, dict):
        items = list(value.values())
    elif isinstance(value, (tuple, list)):
        items = list(value)
    else:
        items = []
    return [v for v in items if not isinstance(v, (numbers.Number, str, bytes, type(None)))]


def _is_int(value: Any) -> bool:
    import numpy as np

    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def start(data_dir: str | os.PathLike[str] | None = None) -> Chapter:
    """Set up a chapter: figure style, data directory, lazy data (module docstring)."""
    style.setup()
    return Chapter(default_data_dir() if data_dir is None else data_dir)
