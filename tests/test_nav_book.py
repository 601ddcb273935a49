"""The presentation layer: the one number formatter and the chapter helper.

Oracles: the formatting rule written out by hand for each case; myst-nb's own
``glue`` for the shape of a glued output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from nav import units
from nav.book import chapter, fmt, trace


@pytest.mark.parametrize(
    "value, digits, text",
    [
        (30.0, 4, "30"),  # given exactly by its digits: no trailing zeros
        (2.004, 3, "2.00"),  # rounded: the zeros the key's 3 digits ask for are kept
        (88.97, 3, "89.0"),
        (5.40999, 4, "5.410"),
        (9.8, 6, "9.8"),  # an input, as given
        (0.29166, 4, "0.2917"),
        (12345.6, 4, "12346"),  # more integer digits than `digits`: printed whole
        (7, 4, "7"),
        (np.int64(7), 4, "7"),
        (0.0, 4, "0"),
        (None, 4, "—"),
        (math.nan, 4, "—"),
        (1.5e-5, 4, "{math}`{1.5\\times 10^{-5}}`"),
        (-2.3456e6, 3, "{math}`{-2.35\\times 10^{6}}`"),
        (1.00004e-5, 3, "{math}`{1.00\\times 10^{-5}}`"),
    ],
)
def test_number_rule(value, digits, text):
    assert fmt.number(value, digits) == text


def test_a_table_column_uses_one_rule():
    """The rule written out by hand: a column with a rounded value keeps the
    trailing zeros of all its values (2.00 beside 14.4 at 3 digits); a column
    of exact values prints them as given; outside a column 2.0 is 2."""
    three = lambda v: fmt.number(v, 3)  # noqa: E731
    assert fmt.column([2.0, 14.44, None, "n/a"], three) == ["2.00", "14.4", "—", "n/a"]
    assert fmt.column([2.0, 14.4, 30], three) == ["2", "14.4", "30"]
    assert fmt.number(2.0, 3) == "2"


def test_myst_table_keeps_trailing_zeros_per_column():
    """Table 11.2's case: 2.004 beside 14.4 at 3 digits is 2.00."""
    import pandas as pd

    from nav.book.tables import myst_table

    md = myst_table(pd.DataFrame({"a": [2.004, 14.4], "b": [3.0, 4.0]}, index=["x", "y"]),
                    "c", "tab-x", formatter=lambda v: fmt.number(v, 3)).markdown
    assert "| x | 2.00 | 3 |" in md and "| y | 14.4 | 4 |" in md


def test_number_markups_share_one_rule():
    assert fmt.number(1.5e-5, 2, "mathtext") == "$1.5\\times 10^{-5}$"
    assert fmt.number(1.5e-5, 2, "latex") == "1.5\\times 10^{-5}"
    assert fmt.number(0.25, 2, "mathtext") == fmt.number(0.25, 2) == "0.25"


def test_signed_pct_fixes_rounding_to_a_power_of_ten():
    """Bug fix: ``analysis._pct(0.997)`` printed "+1e+02" (Python's ``.2g`` of
    99.7). 99.7 % to two significant digits is 100 %."""
    assert fmt.signed_pct(0.997) == "+100"
    assert fmt.signed_pct(-0.012345) == "−1.2"
    assert fmt.signed_pct(2.5) == "+250"
    assert fmt.signed_pct(1e-5) == "<0.01"
    assert fmt.signed_pct(None) == "—"


def test_display_units_are_si_scales():
    assert fmt.to_unit(units.DEG, "deg") == pytest.approx(1.0)
    assert fmt.to_unit(2 * units.KM, "km") == pytest.approx(2.0)
    assert fmt.to_unit(0.0123, "%") == pytest.approx(1.23)
    with pytest.raises(ValueError, match="unknown display unit"):
        fmt.to_unit(1.0, "furlong")


@pytest.fixture
def published(monkeypatch):
    """What the chapter helper put in the chapter record, in call order: ``(None, {"nav": entry})``."""
    import IPython.display

    from nav.book import record_schema

    out = []

    class Logged(record_schema.ChapterRecord):
        def value(self, key, *args):
            super().value(key, *args)
            out.append((None, {"nav": self.values[key]}))

        def figure(self, key, *args):
            super().figure(key, *args)
            out.append((None, {"nav": self.figures[key]}))

        def table(self, key, *args):
            super().table(key, *args)
            out.append((None, {"nav": self.tables[key]}))

    monkeypatch.setattr(chapter, "RECORD", Logged())
    monkeypatch.setattr(IPython.display, "display", lambda *args, **kw: None)
    return out


def test_num_is_recorded_with_its_si_value_and_printed_text(published):
    C = chapter.Chapter(".")
    assert C.num("sigma_deg", 0.5 * units.DEG, "deg", 3) is None  # a cell ending with it shows nothing
    assert published[0][1]["nav"] == {"key": "sigma_deg", "value": pytest.approx(0.5 * units.DEG),
                                      "si_unit": "rad", "unit": "deg", "text": "0.5", "si": True}
    C.text("name", "LN-100S")
    assert published[1][1]["nav"] == {"key": "name", "value": None, "si_unit": None, "unit": "",
                                      "text": "LN-100S", "si": False}  # a text is no SI value
    C.num("bad", math.nan, "deg")
    assert published[2][1]["nav"]["value"] == "nan"  # the record is JSON: a NaN is its text


def test_chapter_record_is_json(published):
    import json

    C = chapter.Chapter(".")
    C.num("a", 1.0, "s")
    C.table("tab-x", lambda n: "x" * n, 3)
    rec = json.loads(json.dumps(chapter.chapter_record(), allow_nan=False))
    assert rec["values"]["a"]["value"] == 1.0 and rec["tables"]["tab-x"]["provenance"] == {}


def test_glue_prefix_is_myst_nb_s():
    myst_glue = pytest.importorskip("myst_nb.ext.glue")
    assert chapter.GLUE_PREFIX == myst_glue.GLUE_PREFIX


def test_table_carries_provenance(published):
    C = chapter.Chapter(".")
    C.table("tab-x", lambda n: "x" * n, 3)
    assert published[0][1]["nav"] == {"key": "tab-x", "kind": "table", "provenance": {}, "values": None}


@pytest.mark.heavy
def test_figure_names_the_function_that_computed_its_inputs(published):
    """Oracle: the memo's attitude model (eq. 1.1) reads the gyros and the star
    tracker only; the time grid reads the scenario. A figure drawn from the
    fields of results computed with ``C.run`` names the computing function
    first (the one with the most nav calls), the time grid after it, the union
    of their files, and the presentation function as ``shown_by``."""
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import nav.model.sigmas

    root = Path(__file__).resolve().parents[1]
    C = chapter.Chapter(root / "data")
    t = C.run(nav.model.sigmas.time_grid, C.A)
    curves = C.run(nav.model.sigmas.attitude_curves, C.A, t)
    field = next(iter(curves.values()))  # one gyro's curve: an item of the result

    def draw(x, y):
        fig, ax = plt.subplots()
        ax.plot(x, np.ones_like(x))
        return fig

    C.figure("fig-x", draw, t, field, alt="a test curve over time")
    plt.close("all")
    prov = published[-1][1]["nav"]["provenance"]
    assert [f["function"] for f in prov["functions"]] == ["nav.model.sigmas.attitude_curves", "nav.model.sigmas.time_grid"]
    assert prov["function"] == "nav.model.sigmas.attitude_curves"
    assert prov["data_files"] == ["data/gyros.toml", "data/scenario.toml", "data/star_tracker.toml"]
    assert "shown_by" not in prov  # draw is not a nav function
    line = (root / prov["file"]).read_text().splitlines()[prov["line"] - 1]
    assert line.startswith("def attitude_curves")


def test_merge_keeps_a_builder_without_computed_inputs():
    own = {"function": "nav.book.x.f", "functions": [{"function": "nav.book.x.f"}]}
    assert trace.merge(own, []) == own
    assert trace.merge(own, [{"data_files": ["d"]}]) == own  # an input without a function is no origin
    shown = {"shown_by": {"function": "nav.book.x.f"}}
    up = {"function": "nav.a.g", "functions": [{"function": "nav.a.g"}], "data_files": ["d"], "data_lines": {"d": 3}}
    got = trace.merge(shown, [up])
    assert got["function"] == "nav.a.g" and got["data_files"] == ["d"] and got["data_lines"] == {"d": 3}
    assert got["shown_by"] == shown["shown_by"] and "calls" not in got
    computed = {"function": "nav.b.h", "functions": [{"function": "nav.b.h"}], "data_lines": {"d": 2}}
    assert [f["function"] for f in trace.merge(computed, [up], own_first=True)["functions"]] == ["nav.b.h", "nav.a.g"]
    assert [f["function"] for f in trace.merge(computed, [up])["functions"]] == ["nav.a.g", "nav.b.h"]
    assert trace.merge(computed, [up])["data_lines"] == {"d": 2}  # the smaller line of the two


def test_trace_stub_signature():
    assert trace.run(lambda a, b=0: a + b, 1, b=2) == (3, {})


def test_start_loads_lazily_and_records_the_files_read(tmp_path, monkeypatch):
    import shutil
    from pathlib import Path

    from nav.data import lineage

    data = tmp_path / "data"
    shutil.copytree(Path(__file__).resolve().parents[1] / "data", data)
    monkeypatch.setenv("NAV_DATA_DIR", str(data))
    monkeypatch.setattr(lineage, "_SESSION", [])  # this chapter's reads only
    C = chapter.start()
    assert "A" not in vars(C)  # nothing loaded before it is used
    assert C.A.gyros and chapter.files_read() == []  # loading reads no field; Assumptions has no file
    C.A.gyros[0].q1  # a property of a gyro reads its fields: data/gyros.toml
    C.A.approach_nav.P_si  # the covariance comes from the CSV, its units from the TOML
    assert chapter.files_read() == ["data/approach_nav.toml", "data/approach_nav_covariance.csv", "data/gyros.toml"]


def test_span_and_per_gyro(published, tmp_path):
    C = chapter.Chapter(".")
    C.span("lo", "hi", {"a": 3.0, "b": None, "c": 1.0})
    C.span("lo2", "hi2", [None])
    got = {m["nav"]["key"]: m["nav"]["text"] for _, m in published}
    assert got == {"lo": "1", "hi": "3", "lo2": "—", "hi2": "—"}


def test_axes_and_texts_glue_each_item(published):
    C = chapter.Chapter(".")
    C.axes("s", [1000.0, 2000.0, 3000.0], "km", 3)
    C.texts({"name": "MIMU"})
    got = {m["nav"]["key"]: m["nav"]["text"] for _, m in published}
    assert got == {"s_x": "1", "s_y": "2", "s_z": "3", "name": "MIMU"}
    with pytest.raises(ValueError):  # not a three-vector
        C.axes("s", [1.0, 2.0])


@pytest.mark.heavy
def test_errata_glue_publishes_every_key_the_errata_prose_uses(published):
    """Oracle: the glue roles of book/ch6_errata.md's own text; each key glued once,
    and a value read from its registry entry (the NEA of section 2.1, 333 µrad)."""
    import re
    from pathlib import Path

    from nav.approach import entry_interface, refuted_claims
    from nav.memo import errata, memo_specs
    from nav.data import scenario_data
    from nav.book import errata_glue

    root = Path(__file__).resolve().parents[1]
    C = chapter.Chapter(root / "data")
    errata_glue.publish(C, errata.registry(memo_specs.memo_assumptions(C.A)), refuted_claims.refuted_claims(
        entry_interface.entry_results(C.A, scenario_data.load(root / "data"))), memo_specs.data_changes(C.A))
    glued = [m["nav"]["key"] for _, m in published]
    prose = set(re.findall(r"\{val\}`([^`]+)`", (root / "book" / "ch6_errata.md").read_text(encoding="utf-8")))
    cell = {"imp_worst_pct", "imp_worst_row", "imp_memo_att_pct", "imp_memo_pos_pct"}  # glued in the chapter's cell
    assert len(glued) == len(set(glued))
    assert set(glued) == prose - cell
    text = {m["nav"]["key"]: m["nav"]["text"] for _, m in published}
    assert text["st_nea"] == "333" and text["vb_lit"] == "P(3:6,3:6)"


def _constrained_log_figure():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.0, 4.0), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    x = np.logspace(-2, 2, 50)
    for i, ax in enumerate(axes):
        ax.loglog(x, x ** (i + 1), label=f"x^{i + 1}")
        ax.set_ylabel(f"power {i + 1} [unit]")
    axes[-1].set_xlabel("time [h]")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center")
    return fig


@pytest.mark.heavy
def test_render_is_what_ipythons_formatters_make():
    """Oracle: IPython's inline formatters (``print_figure``, tight bounding box),
    which lay the figure out again for each format. ``style.render`` lays it out
    once: the same SVG size and PDF page size (to 0.05 pt: the one layout is
    measured with one renderer's text metrics), and the PDF is a PDF."""
    import base64
    import re

    from IPython.core.pylabtools import print_figure

    from nav.book import style

    svg_ref = print_figure(_constrained_log_figure(), "svg")
    pdf_ref = print_figure(_constrained_log_figure(), "pdf")
    bundle = style.render(_constrained_log_figure())
    assert set(bundle) == {"text/plain", "image/svg+xml", "application/pdf"}
    size = lambda svg: [float(v) for v in re.search(r'viewBox="([^"]+)"', svg).group(1).split()]  # noqa: E731
    assert size(bundle["image/svg+xml"]) == pytest.approx(size(svg_ref), abs=0.05)
    pdf = base64.b64decode(bundle["application/pdf"])
    box = lambda pdf: [float(v) for v in re.search(rb"/MediaBox \[([^\]]+)\]", pdf).group(1).split()]  # noqa: E731
    assert pdf.startswith(b"%PDF") and box(pdf) == pytest.approx(box(pdf_ref), abs=0.05)
    assert bundle["text/plain"] == "<Figure size 500x400 with 2 Axes>"


def test_reads_are_recorded_per_block_and_not_while_loading():
    """Oracle: the fields read, by hand. A nested block's reads count for the outer one;
    inside ``unrecorded`` (the loaders) nothing reaches the enclosing blocks: a block
    opened there sees its own reads only."""
    from pathlib import Path

    import nav.data
    from nav.data import lineage

    A = nav.data.load(Path(__file__).resolve().parents[1] / "data")
    with lineage.reading() as outer:
        A.scenario.horizon_h
        with lineage.reading() as inner:
            A.gyros[-1].arw_deg_per_sqrt_h
        with lineage.unrecorded():
            A.accelerometer.name
            with lineage.reading() as hidden:
                A.star_tracker.nea_rad
    assert sorted(p.name for p in outer.files()) == ["gyros.toml", "scenario.toml"]
    assert sorted(p.name for p in inner.files()) == ["gyros.toml"]
    assert sorted(p.name for p in hidden.files()) == ["star_tracker.toml"]
    assert not lineage._IGNORED._by_id
