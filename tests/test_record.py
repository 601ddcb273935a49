"""The results record, the CSV tables, the site's PDF, the call tracer and the comparison.

Fast: the site checks read the built site (skip when it is not built); the
rest are unit tests with their own oracles (git's blob ids, hashlib, the
memo's error model, hand-made records and figures).
"""

from __future__ import annotations

import csv
import hashlib
import html
import io
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book" / "_ext"))
sys.path.insert(0, str(ROOT / "tools"))

import compare  # noqa: E402
import diff as diff_tool  # noqa: E402  (tools/diff.py)
import record_reader  # noqa: E402
import records  # noqa: E402

PDF_NAME = "em-3455-00-005.pdf"


@pytest.fixture(scope="module")
def record(html_dir: Path) -> dict:
    path = html_dir / "record.json"
    assert path.is_file(), "the site has no record.json"
    return json.loads(path.read_text(encoding="utf-8"))


# --------------------------------------------------------------------------
# the record in the built site
# --------------------------------------------------------------------------
def test_record_is_sorted_and_complete(html_dir: Path, record: dict) -> None:
    text = (html_dir / "record.json").read_text(encoding="utf-8")
    assert text == json.dumps(record, sort_keys=True, indent=1, ensure_ascii=False) + "\n"
    for key in ("values", "tables", "figures", "report", "digests", "chapters", "sources_digest"):
        assert key in record, key
    assert len(record["values"]) > 100, "too few glued values: is the glue reader broken?"
    for key, v in record["values"].items():
        assert {"key", "value", "unit", "text", "chapter", "appears"} <= v.keys(), key
        assert key == f"{v['chapter']}::{v['key']}"


def _page_text(html_dir: Path, doc: str) -> str:
    raw = (html_dir / f"{doc}.html").read_text(encoding="utf-8")
    raw = re.sub(r"<(script|style)\b.*?</\1>", " ", raw, flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", raw)).split())


def test_printed_text_is_on_its_page(html_dir: Path, record: dict) -> None:
    """Oracle: the published page. Each text the record says a chapter prints is on that page."""
    pages: dict[str, str] = {}
    missing = []
    for key, v in record["values"].items():
        for a in v["appears"]:
            page = pages.setdefault(a["chapter"], _page_text(html_dir, a["chapter"]))
            if re.search(r"[\\$^_]", a["text"]):
                continue  # math: typeset by MathJax, not plain text
            if " ".join(a["text"].split()) not in page:
                missing.append(f"{key}: {a['text']!r}")
    assert not missing, f"{len(missing)} printed values not on their page: {missing[:10]}"


def test_values_in_the_memo_figures_have_labels(record: dict) -> None:
    v = record["values"]["ch3_results::horizon_h"]
    figures = {a["figure"] for a in v["appears"] if a["figure"]}
    assert {"fig-3-1", "fig-3-2", "fig-3-3", "fig-3-4"} <= figures, figures


ATTITUDE_FILES = ["data/gyros.toml", "data/scenario.toml", "data/star_tracker.toml"]
TRANSLATION_FILES = ["data/accelerometer.toml", "data/approach_nav.toml",
                     "data/approach_nav_covariance.csv", "data/scenario.toml"]


@pytest.mark.parametrize("label, function, files", [
    ("fig-3-1", "nav.model.sigmas.attitude_curves", ATTITUDE_FILES),
    ("fig-3-2", "nav.model.sigmas.translation_curves", TRANSLATION_FILES),
    ("fig-3-3", "nav.model.sigmas.translation_curves", TRANSLATION_FILES),
    ("fig-3-4", "nav.model.sigmas.translation_curves", TRANSLATION_FILES),
])
def test_memo_figures_name_their_model_and_its_data(record: dict, label: str, function: str,
                                                    files: list[str]) -> None:
    """Oracle: the memo's models. Figure 3.1 is eq. (1.1): gyros and star tracker;
    Figures 3.2-3.4 are eq. (1.6) and the velocity formula: accelerometer and the
    approach-navigation covariance (eq. 2.3); all on the scenario's time grid.
    The figure is drawn by a presentation function, computed by the model."""
    prov = record["figures"][label]["provenance"]
    assert prov["function"] == function, prov.get("functions")
    assert prov["data_files"] == files
    assert prov["shown_by"]["function"] == "nav.book.figures." + (
        "attitude_figure" if label == "fig-3-1" else "translation_figure")
    assert (ROOT / prov["file"]).read_text().splitlines()[prov["line"] - 1].startswith(
        "def " + function.rsplit(".", 1)[1])


def test_memo_tables_name_a_nav_computation(record: dict) -> None:
    """The 30-h tables of chapters 1-4 are computed by nav (not by the
    presentation layer), from the data files of both models."""
    labels = [k for k in record["tables"] if re.match(r"tab-[1-4]-", k)
              and k not in ("tab-2-star-tracker", "tab-2-gyros", "tab-2-accelerometer", "tab-2-approach")]
    assert {"tab-1-horizon", "tab-3-attitude", "tab-3-position", "tab-3-velocity", "tab-4-horizon"} <= set(labels)
    for label in labels:
        prov = record["tables"][label]["provenance"]
        assert not prov["function"].startswith("nav.book."), (label, prov["function"])
        assert set(ATTITUDE_FILES + TRANSLATION_FILES) <= set(prov["data_files"]), label
    for label, name in [("tab-2-star-tracker", "star_tracker"), ("tab-2-gyros", "gyros"),
                        ("tab-2-accelerometer", "accelerometer")]:
        assert record["tables"][label]["provenance"]["data_files"] == [f"data/{name}.toml"], label


def test_digests_are_the_files(record: dict) -> None:
    """Oracle: hashlib over the files of data/ and nav/ now."""
    for top in ("data", "nav"):
        want = {p.relative_to(ROOT).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
                for p in sorted((ROOT / top).rglob("*")) if p.is_file() and "__pycache__" not in p.parts
                and (top == "data" or p.suffix == ".py")}
        assert record["digests"][top] == want, f"record digests of {top}/ are stale: run make html"


def test_record_report_is_the_cli(record: dict) -> None:
    out = subprocess.run([sys.executable, "-m", "nav", "report", "--json", "--data", str(ROOT / "data")],
                         cwd=ROOT, capture_output=True, text=True, check=True)
    assert record["report"] == record_reader.normalize_report(json.loads(out.stdout), ROOT)


def _html_tables(page: Path) -> dict[str, list[list[str]]]:
    """The cells of each table of a built page, parsed from the HTML (not the doctree)."""
    from test_book_tables import html_tables

    return {k: t["head"] + t["body"] for k, t in html_tables(page).items()}


def test_each_table_has_its_csv(html_dir: Path, record: dict) -> None:
    """Oracle: the table cells in the published HTML (parsed independently of the doctree)."""
    checked = 0
    for page in sorted(html_dir.glob("*.html")):
        text = page.read_text(encoding="utf-8")
        for label, cells in _html_tables(page).items():
            link = record["tables"][label]["csv"]
            assert link in text, f"{page.name}: table {label} does not link {link}"
            rows = _shown_columns(list(csv.reader(io.StringIO((html_dir / link).read_text(encoding="utf-8")))))
            assert len(rows) == len(cells), f"{link}: {len(rows)} rows, the table {len(cells)}"
            for got, shown in zip(rows, cells):
                assert len(got) == len(shown), f"{link}: {got} vs {shown}"
                for g, w in zip(got, shown):
                    if "\\(" not in w:
                        assert g == w.replace("\u2212", "-"), f"{link}: {g!r}, the page shows {w!r}"
                    elif _tex_number(w) is not None:  # typeset math: the same number
                        assert float(g) == pytest.approx(_tex_number(w), rel=1e-12), (link, g, w)
            checked += 1
    assert checked >= 5, f"only {checked} tables with CSV"


def _tex_number(cell: str) -> float | None:
    """The number of a cell that is one math expression: 1.5, -2.1\\times 10^{-8}."""
    m = re.fullmatch(r"\\\(\{?(-?[0-9.]+)(?:\\times 10\^\{(-?[0-9]+)\})?\}?\\\)", cell.strip())
    return float(m.group(1)) * 10.0 ** int(m.group(2) or 0) if m else None


FULL = " (full precision)"


def _shown_columns(rows: list[list[str]]) -> list[list[str]]:
    """A table's CSV without its full-precision columns: the cells the page shows."""
    keep = [j for j, h in enumerate(rows[0]) if not h.endswith(FULL)] if rows else []
    return [[r[j] for j in keep] for r in rows]


def _half_unit(shown: str) -> float | None:
    """Half a unit of the last printed digit of a number's text ("2.00" -> 0.005), None for a non-number."""
    from decimal import Decimal, InvalidOperation

    try:
        d = Decimal(shown.lstrip("+"))
    except InvalidOperation:
        return None
    return 0.5 * 10.0 ** d.as_tuple().exponent if d.is_finite() else None


def test_every_csv_parses_as_numbers(html_dir: Path, record: dict) -> None:
    """Oracle: Python's csv reader and float(), and the printed digits. Each
    numbered table's CSV is named after its number; it holds no LaTeX and no
    typographic minus; every full-precision cell is a float, and the displayed
    number beside it is that float rounded to the digits it prints."""
    tables = {k: t for k, t in record["tables"].items() if t["caption"]}
    assert len(tables) >= 20, len(tables)
    full_cells = 0
    for label, t in sorted(tables.items()):
        name = t["csv"]
        if t.get("number"):
            assert re.fullmatch(rf"_tables/tab-{t['number'].replace('.', '-')}-[a-z0-9-]+\.csv", name), (label, name)
        text = (html_dir / name).read_text(encoding="utf-8")
        for bad in ("\u2212", "\\", "{", "}", "$"):
            assert bad not in text, f"{name}: {bad!r} in a script's CSV"
        rows = list(csv.reader(io.StringIO(text)))
        head = rows[0]
        for j in [j for j, h in enumerate(head) if h.endswith(FULL)]:
            assert head[j] == head[j - 1] + FULL, (name, head[j])
            for r in rows[1:]:
                if not r[j]:
                    continue
                x = float(r[j])
                full_cells += 1
                half = _half_unit(r[j - 1])
                if half is None:  # a number printed as m e-notation keeps its mantissa's digits
                    continue
                assert abs(float(r[j - 1]) - x) <= half * (1 + 1e-9) + 1e-12 * abs(x), (name, r[j - 1], r[j])
    assert full_cells >= 100, f"only {full_cells} full-precision cells"


def test_record_captions_are_the_printed_ones(record: dict) -> None:
    """Oracle: the labels and placeholders a reader never sees. No caption holds
    a raw label (eq-1-1, fig-3-1) or an unfilled %s; every numbered table
    carries its number; every figure curve has a name (no matplotlib _child0)
    and its axes' labels."""
    raw = re.compile(r"\b(?:eq|fig|tab|sec)-[0-9a-z]+-[0-9a-z]+|%s")
    for kind in ("tables", "figures"):
        for label, item in record[kind].items():
            assert not raw.search(item["caption"]), (label, item["caption"])
    numbered = [t for t in record["tables"].values() if t["caption"]]
    assert numbered and all(re.fullmatch(r"\d+\.\d+", t["number"] or "") for t in numbered)
    assert all(re.fullmatch(r"\d+\.\d+", f["number"] or "") for f in record["figures"].values())
    curves = [c for f in record["figures"].values() for c in (f.get("curves") or [])]
    assert len(curves) >= 20
    for c in curves:
        assert c["label"] and not c["label"].startswith("_"), c["label"]
        assert {"x_label", "x_unit", "y_label", "y_unit"} <= c.keys()
    assert any(c["x_unit"] == "h" for c in curves)


def test_curves_are_named_and_carry_units() -> None:
    import matplotlib.figure

    from nav.book import trace

    fig = matplotlib.figure.Figure()
    ax = fig.add_subplot()
    ax.plot([0, 1], [2, 3], label="MIMU")
    ax.axvline(30.0)
    ax.set_xlabel("time since separation (h)")
    ax.set_ylabel("1-sigma [deg]")
    got = trace.figure_curves(fig)
    assert [c["label"] for c in got] == ["MIMU", "marker at x = 30"]
    assert (got[0]["x_unit"], got[0]["y_unit"]) == ("h", "deg")


def test_csv_name_carries_the_table_number() -> None:
    import record as rec

    assert rec.csv_name("tab-3-readings", (3, 1)) == "tab-3-1-readings.csv"
    assert rec.csv_name("tab-entry-angles", (11, 2)) == "tab-11-2-angles.csv"
    assert rec.csv_name("ch6-table-1", None) == "ch6-table-1.csv"


def test_csv_units_are_plain_text() -> None:
    """Oracle: the plain text written out by hand."""
    import record as rec

    assert rec.tex_to_text(r"\mathrm{deg}/\sqrt{\mathrm{h}}") == "deg/sqrt(h)"
    assert rec.tex_to_text(r"P(3{:}6,\ldots)") == "P(3:6,...)"
    assert rec.tex_to_text(r"{-2.1\times 10^{-8}}") == "-2.1e-8"
    assert rec.csv_rows([["x", "a"]], [["r", "\u22121.5"]], [[None, -1.5004]]) == [
        ["x", "a", "a" + FULL], ["r", "-1.5", "-1.5004"]]


def test_site_pdf_is_the_built_pdf(html_dir: Path) -> None:
    site_pdf = html_dir / PDF_NAME
    built = ROOT / "_build" / "pdf" / PDF_NAME
    pages = [p for p in html_dir.glob("*.html") if "<footer" in p.read_text(encoding="utf-8")]
    linked = [p.name for p in pages if f'href="{PDF_NAME}"' in p.read_text(encoding="utf-8")]
    if not site_pdf.exists():
        assert not linked, f"pages link a PDF the site does not have: {linked[:5]}"
        pytest.skip("the site ships no PDF (built by make html alone, or the PDF is of other sources)")
    assert built.is_file() and site_pdf.read_bytes() == built.read_bytes(), "the site's PDF is not the built one"
    assert sorted(linked) == sorted(p.name for p in pages), "not every page links the PDF"
    assert "window.print()" not in (html_dir / "ch3_results.html").read_text(encoding="utf-8")


# --------------------------------------------------------------------------
# unit tests
# --------------------------------------------------------------------------
def test_chapters_show_values_by_the_books_role_and_figures_by_their_label() -> None:
    """Oracle: the chapters' own text. A value is shown with ``{val}`` (the chapter record), never
    with a paste role of myst-nb (whose nodes the record would have to wrap to find); a glued
    figure's key is its ``:name:``, by which the record finds its provenance."""
    for md in sorted((ROOT / "book").glob("*.md")):
        text = md.read_text(encoding="utf-8")
        assert not re.findall(r"\{glue(?::(?:text|md|any))?\}`", text), md.name
        assert not re.findall(r"```\{glue(?::(?:md|any|math))?\}", text), md.name
        for key, name in re.findall(r"```\{glue:figure\} (\S+)\n(?::[a-z]+:.*\n)*?:name: (\S+)", text):
            assert key == name, (md.name, key, name)
    assert re.findall(r"```\{glue:figure\} (\S+)\n:name: (\S+)", "```{glue:figure} a\n:name: b\n")  # the rule sees one


def test_blob_id_is_gits() -> None:
    data = (ROOT / "data" / "gyros.toml").read_bytes()
    out = subprocess.run(["git", "hash-object", "--stdin"], input=data, capture_output=True, check=True)
    assert record_reader.blob_id(data) == out.stdout.decode().strip()


def test_compare_finds_changes_beyond_rtol() -> None:
    def rec(**vals):
        return {"values": {f"ch::{k}": {"key": k, "value": v, "unit": None, "text": None, "chapter": "ch",
                                        "appears": []} for k, v in vals.items()}}
    d = compare.compare(rec(a=1.0, b=2.0, c=3.0, s="x"), rec(a=1.0 + 1e-12, b=2.2, d=1.0, s="y"), 1e-9)
    assert [c.key for c in d.changed] == ["ch::b", "ch::s"]  # numbers first (by rank and size), then texts
    assert math.isclose(d.changed[0].rel, 0.1)
    assert d.unchanged == 1 and d.added == ["ch::d"] and d.removed == ["ch::c"]


def test_compare_aligns_table_rows_by_name() -> None:
    """A row inserted in the middle is one added row; the rows below it are unchanged."""
    def rec(rows):
        return {"tables": {"t": {"header": [["quantity", "value"]], "rows": rows, "chapter": "ch"}}}
    old = [["att a", "1"], ["att a", "2"], ["pos x", "3"], ["vel x", "4"]]
    new = [["att a", "1"], ["att a", "5"], ["att c", "9"], ["pos x", "3"], ["vel x", "4"]]
    d = compare.compare(rec(old), rec(new), 1e-9)
    assert [(c.key, c.old, c.new) for c in d.cells["t"]] == [
        ("t[2,1] att a", "2", "5"), ("t[3,0] att c", None, "att c"), ("t[3,1] att c", None, "9")]
    d = compare.compare(rec(new), rec(old), 1e-9)  # and removed the other way round
    assert [(c.old, c.new) for c in d.cells["t"]] == [("5", "2"), ("att c", None), ("9", None)]


def test_flatten_names_list_items_by_key() -> None:
    assert compare.flatten({"gyro": [{"key": "m", "arw": 1}, {"key": "l", "arw": 2}], "h": 30}) == \
        {"gyro[m].arw": 1, "gyro[m].key": "m", "gyro[l].arw": 2, "gyro[l].key": "l", "h": 30}


def test_tracer_names_the_memo_models_inputs() -> None:
    """Oracle: the memo's models. Attitude (eq. 1.1) uses the gyro and the star tracker only;
    translation uses the accelerometer and the approach-navigation covariance (eq. 2.3)."""
    import nav.data
    import nav.model.sigmas
    from nav.book import trace

    A = nav.data.load(ROOT / "data")
    t = nav.model.sigmas.time_grid(A)
    _, att = trace.run(nav.model.sigmas.attitude_curves, A, t)
    assert att["function"] == "nav.model.sigmas.attitude_curves" and att["file"] == "nav/model/sigmas.py"
    assert (ROOT / att["file"]).read_text().splitlines()[att["line"] - 1].startswith("def attitude_curves")
    assert att["data_files"] == ["data/gyros.toml", "data/star_tracker.toml"]
    _, tr = trace.run(nav.model.sigmas.translation_curves, A, t)
    assert tr["function"] == "nav.model.sigmas.translation_curves"
    assert tr["data_files"] == ["data/accelerometer.toml", "data/approach_nav.toml",
                                "data/approach_nav_covariance.csv"]
    _, anonymous = trace.run(lambda: nav.model.sigmas.translation_curves(A, t))
    assert "function" not in anonymous, "a function not given to run is not guessed from its calls"
    assert anonymous["data_files"] == tr["data_files"]
    from nav.data import lineage

    assert type(A.gyros[0]).__getattribute__ is lineage.Record.__getattribute__, "nothing is patched"


def test_tracer_records_the_curves_drawn() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from nav.book import trace

    def build():
        fig, ax = plt.subplots()
        ax.plot([1.0, 2.0], [3.0, 4.0], label="a")
        return fig

    fig, prov = trace.run(build)
    plt.close(fig)
    assert prov == {"curves": [{"axes": 0, "label": "a", "x": [1.0, 2.0], "y": [3.0, 4.0],
                                "x_label": "", "x_unit": "", "y_label": "", "y_unit": ""}]}


def test_revisions_from_release_tags(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The title page's revision and change log, read from a scratch repository's tags."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("provenance_ext", ROOT / "book" / "_ext" / "provenance.py")
    ext = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ext)
    monkeypatch.delenv("BOOK_GIT_COMMIT", raising=False)
    env = {"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t"}
    for k, v in env.items():
        monkeypatch.setenv(k, v)

    def git(*args: str) -> None:
        subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)

    assert ext.revisions(tmp_path) == {"revision": "draft", "log": []}  # not even a repository
    git("init", "-q")
    (tmp_path / "f").write_text("1")
    git("add", "f")
    git("commit", "-qm", "one")
    git("tag", "-a", "rev-A", "-m", "First issue")
    assert ext.revisions(tmp_path)["revision"] == "rev-A"
    (tmp_path / "f").write_text("2")
    git("commit", "-qam", "two")
    assert ext.revisions(tmp_path)["revision"] == "draft after rev-A"
    git("tag", "-a", "rev-B", "-m", "ARW from the datasheet\n\nChanged values since rev-A: 7 of 250")
    got = ext.revisions(tmp_path)
    assert got["revision"] == "rev-B"
    assert [(e["tag"], e["subject"], e["changed"]) for e in got["log"]] == [
        ("rev-B", "ARW from the datasheet", "7 of 250 values changed since rev-A"),
        ("rev-A", "First issue", "")]
    (tmp_path / "f").write_text("3")  # modified, not committed: a draft
    assert ext.revisions(tmp_path)["revision"] == "draft after rev-B"



# --------------------------------------------------------------------------
# make diff (issue 23): units, order, a page that renders
# --------------------------------------------------------------------------
def test_si_unit_of_each_display_unit() -> None:
    """Oracle: the definitions of the units (BIPM SI brochure; g0 = 9.80665 m/s² by
    definition): one display unit in SI, and the SI unit it is expressed in."""
    sys.path.insert(0, str(ROOT))
    from nav.book import fmt

    one = {"deg": (math.pi / 180, "rad"), "µrad": (1e-6, "rad"), "h": (3600.0, "s"), "day": (86400.0, "s"),
           "min": (60.0, "s"), "km": (1000.0, "m"), "km/s": (1000.0, "m/s"), "g": (9.80665, "m/s²"),
           "µg": (9.80665e-6, "m/s²"), "km²": (1e6, "m²"), "deg/h": (math.pi / 180 / 3600, "rad/s"),
           "%": (0.01, "1"), "ppm": (1e-6, "1"), "m/s": (1.0, "m/s"), "": (1.0, "")}
    for unit, (si, si_unit) in one.items():
        assert fmt.si_unit(unit) == si_unit, unit
        assert fmt.to_unit(si, unit) == pytest.approx(1.0, rel=1e-12), unit
    with pytest.raises(ValueError):
        fmt.si_unit("furlong")


def _value(key: str, value, unit: str = "", si_unit: str = "", text: str | None = None, chapter: str = "ch1",
           number: str | None = "§1.1", label: str | None = None, table: str | None = None) -> dict:
    return {"key": key, "value": value, "si_unit": si_unit, "unit": unit, "si": value is not None,
            "text": text if text is not None else str(value), "chapter": chapter,
            "appears": [{"chapter": chapter, "section": "s", "figure": None, "table": table, "text": "",
                         "number": number, "label": label}]}


def _records(old_values: dict, new_values: dict, **extra) -> tuple[dict, dict]:
    chapters = {"index": "Home", "ch1": "One", "ch2": "Two", "ch10": "Ten"}
    base = {"values": old_values, "chapters": chapters, "revision": "HEAD~1", "commit": "abc", **extra.get("old", {})}
    new = {"values": new_values, "chapters": chapters, "order": ["index", "ch1", "ch2", "ch10"], "commit": "def",
           **extra.get("new", {})}
    return base, new


def test_diff_shows_a_value_in_urad_as_printed() -> None:
    """A value held in rad and printed in µrad: the summary shows the printed texts, old -> new,
    in µrad, and the relative change of the value (1e-4 rad -> 1.5e-4 rad: +50 %)."""
    base, new = _records({"ch1::align_urad": _value("align_urad", 1e-4, "µrad", "rad", "100")},
                         {"ch1::align_urad": _value("align_urad", 1.5e-4, "µrad", "rad", "150")})
    d = compare.compare(base, new, 1e-9)
    (c,) = d.changed
    assert c.rel == pytest.approx(0.5) and c.si_unit == "rad"
    out = diff_tool.summary(d, base, new, 1e-9)
    assert re.search(r"\+50 %  100 → 150 µrad  ch1::align_urad  \[§1\.1\]", out), out
    assert "100 → 150 µrad" in diff_tool.page(d, base, new, 1e-9)


def test_near_zero_value_is_no_headline() -> None:
    """A share of 5e-7 (0.00005 %, below the 0.1 % floor of a ratio) that becomes 9e-3 changes by
    +1.7e4 %; the attitude 0.2917 -> 0.2943 deg by +0.9 %: the attitude is listed first, the
    share last and marked near zero. Limits: a value at the floor is not near zero."""
    deg = math.pi / 180
    old = {"ch2::imp_pct": _value("imp_pct", 5.01375e-07, "%", "1", "5.014e-05", "ch2"),
           "ch1::att_deg": _value("att_deg", 0.2917 * deg, "deg", "rad", "0.2917")}
    new = {"ch2::imp_pct": _value("imp_pct", 8.77872e-05, "%", "1", "0.008779", "ch2"),
           "ch1::att_deg": _value("att_deg", 0.2943 * deg, "deg", "rad", "0.2943")}
    base, rec = _records(old, new)
    d = compare.compare(base, rec, 1e-9)
    assert [c.key for c in d.changed] == ["ch1::att_deg", "ch2::imp_pct"]
    assert d.changed[1].near_zero and not d.changed[0].near_zero
    out = diff_tool.summary(d, base, rec, 1e-9).splitlines()
    at = out.index("  values, headlines first (near zero last):")
    assert "0.2917 → 0.2943 deg" in out[at + 1] and "(near 0)" in out[at + 2]
    assert not compare.near_zero(1e-3, 2e-3, "1") and compare.near_zero(0.999e-3, 2e-3, "1")
    assert compare.near_zero(1e-12, 1.0, "") and not compare.near_zero(1e-3, 1.0, "")  # own scale


def test_headline_is_the_value_of_the_30h_attitude() -> None:
    """A value equal to a changed `nav report` 1-sigma attitude leads the values, before a
    larger relative change of an input (q1, +359 %), and the report leads the summary."""
    sig_old, sig_new, q_old, q_new = 0.0050909, 0.0051360, 4.15e-11, 1.90e-10
    report = lambda s, q: {"attitude": {"ln100s": {"sigma_rad": s, "sigma_deg": s * 180 / math.pi}},  # noqa: E731
                           "parameters": {"gyros": {"ln100s": {"q1_rad2_per_s": q}}}}
    old = {"ch2::q1": _value("q1", q_old, "rad²/s", "rad²/s", "4.15e-11", "ch2"),
           "ch10::att_base": _value("att_base", sig_old, "deg", "rad", "0.2917", "ch10")}
    new = {"ch2::q1": _value("q1", q_new, "rad²/s", "rad²/s", "1.9e-10", "ch2"),
           "ch10::att_base": _value("att_base", sig_new, "deg", "rad", "0.2943", "ch10")}
    base, rec = _records(old, new, old={"report": report(sig_old, q_old)}, new={"report": report(sig_new, q_new)})
    d = compare.compare(base, rec, 1e-9)
    assert [c.key for c in d.changed] == ["ch10::att_base", "ch2::q1"]
    assert diff_tool.report_shown(d)[0].key == "report::attitude.ln100s.sigma_deg"
    out = diff_tool.summary(d, base, rec, 1e-9)
    assert out.index("nav report:") < out.index("values, headlines first") < out.index("0.2917 → 0.2943 deg  ch10::att_base")
    assert "sigma_rad" not in out  # its twin in deg is shown


def test_third_gyro_rows_and_values_are_added() -> None:
    """A third gyro: its table row is one added row (the others unchanged), its value an added
    value, its `nav report` result an added result listed after the changed ones."""
    rows = [["Attitude, MIMU", "1.623"], ["Attitude, LN-100S", "0.2917"]]
    table = lambda r: {"tab-1-horizon": {"header": [["quantity", "1σ (deg)"]], "rows": r, "chapter": "ch1"}}  # noqa: E731
    rep = lambda g: {"attitude": g}  # noqa: E731
    base, rec = _records(
        {"ch1::att_mimu": _value("att_mimu", 1.0, "deg", "rad", "1.0")},
        {"ch1::att_mimu": _value("att_mimu", 1.0, "deg", "rad", "1.0"),
         "ch1::att_fog3": _value("att_fog3", 2.0, "deg", "rad", "2.0")},
        old={"tables": table(rows), "report": rep({"ln100s": {"sigma_deg": 0.2917}})},
        new={"tables": table(rows[:1] + [["Attitude, LN-100S", "0.2943"], ["Attitude, FOG-3", "57"]]),
             "report": rep({"ln100s": {"sigma_deg": 0.2943}, "fog3": {"sigma_deg": 57.0}})})
    d = compare.compare(base, rec, 1e-9)
    assert d.added == ["ch1::att_fog3"] and not d.changed
    assert [(c.key.split("] ")[1], c.old) for c in d.cells["tab-1-horizon"]] == [
        ("Attitude, LN-100S", "0.2917"), ("Attitude, FOG-3", None), ("Attitude, FOG-3", None)]
    assert [c.key for c in d.report] == ["report::attitude.ln100s.sigma_deg", "report::attitude.fog3.sigma_deg"]
    out = diff_tool.summary(d, base, rec, 1e-9)
    assert "tab-1-horizon Attitude, FOG-3 [1σ (deg)]: — → 57" in out, out
    assert "- `ch1::att_fog3`" in diff_tool.page(d, base, rec, 1e-9)


def _list_table_rows(page: str) -> list[list[str]]:
    """The rows of the page's list tables: a row opens with "* - ", a cell with "  - "."""
    rows, inside = [], False
    for line in page.splitlines():
        if line.startswith(":::{list-table}"):
            inside = True
        elif line == ":::":
            inside = False
        elif inside and line.startswith("* - "):
            rows.append([line[4:]])
        elif inside and line.startswith("  - "):
            rows[-1].append(line[4:])
        elif inside and rows and (line.startswith("    ") or not line):
            rows[-1][-1] += "\n" + line[4:]
    return rows


def test_page_keeps_a_multiline_value_in_its_cell() -> None:
    """A TOML snippet (several lines, with a ``` of its own) is a block in one cell of one
    row: the page has no Markdown pipe table, and the fence is longer than any run of
    backticks in the value. Oracle: the rows read back from the page are the values."""
    old_t = 'x = 1\n[[gyro]]\n```\narw = 0.0007\n'
    new_t = 'x = 1\n[[gyro]]\n```\narw = 0.0015\n'
    base, rec = _records({"ch10::toml": _value("toml", None, text=old_t, chapter="ch10"),
                          "ch1::att": _value("att", 1.0, "deg", "rad", "57.3")},
                         {"ch10::toml": _value("toml", None, text=new_t, chapter="ch10"),
                          "ch1::att": _value("att", 1.1, "deg", "rad", "63.03")})
    d = compare.compare(base, rec, 1e-9)
    page = diff_tool.page(d, base, rec, 1e-9)
    assert not [line for line in page.splitlines() if line.startswith("|")]
    rows = _list_table_rows(page)
    (toml,) = [r for r in rows if r[0].startswith("`toml`")]
    assert len(toml) == 3 and toml[1].startswith("````diff") and toml[1].rstrip().endswith("````")
    assert "-arw = 0.0007" in toml[1] and "+arw = 0.0015" in toml[1]


def test_page_links_where_and_keeps_book_order() -> None:
    """"Where" is the number the reader sees, linked: a labelled table by {ref}, a section
    (no label of its own) by its chapter with its number; chapters in book order (ch2 before
    ch10, not the alphabetical ch10 before ch2); cells as Unicode, not raw TeX."""
    base, rec = _records(
        {"ch10::a": _value("a", 1.0, chapter="ch10", number="§10.4"),
         "ch2::b": _value("b", 1.0, chapter="ch2", number="Table 2.1", label="tab-2-gyros", table="tab-2-gyros")},
        {"ch10::a": _value("a", 2.0, chapter="ch10", number="§10.4"),
         "ch2::b": _value("b", 3.0, chapter="ch2", number="Table 2.1", label="tab-2-gyros", table="tab-2-gyros")})
    d = compare.compare(base, rec, 1e-9)
    page = diff_tool.page(d, base, rec, 1e-9)
    assert "{ref}`Table 2.1 <tab-2-gyros>`" in page and "{doc}`§10.4 <ch10>`" in page
    assert page.index("### Two") < page.index("### Ten")
    assert diff_tool.tex_plain(r"\ell (\mathrm{rad/\sqrt{s}})") == "ℓ (rad/√s)"
    assert diff_tool.tex_plain("{math}`{1.2\\times 10^{-5}}`") == "1.2×10⁻⁵"
