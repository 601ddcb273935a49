"""An analyst's what-if, end to end: edit data/, build, find the new numbers in
the book, and `make diff` lists exactly what the edit changed.

A scratch git repository holds two commits: the current sources, then the
same with the what-if matrix of issue 23 edited into data/ as an analyst would
edit it: in data/gyros.toml a different LN-100S angle random walk and a third
[[gyro]] table, in data/scenario.toml a 10-h horizon, and the approach
covariance P (data/approach_nav_covariance.csv) scaled by 4. The edits are
independent, so one build carries them all. `make diff BASE=HEAD~1 PDF=1`
there builds the edited book, HTML and PDF (the base's record is this
checkout's build: the record cache is seeded with `_build/html/record.json`,
so there is one execution, shared by every test here). Then

* what-if: the results chapters (ch1, ch3) show the numbers that
  ``python -m nav report --json --data <edited>`` computes (the edited LN-100S
  also by hand, eqs. 1.1-1.5), the tables list the third gyro, and so does the
  terminal report;
* diff: the work tree holds no generated file afterwards (git status); the
  terminal summary leads with the ``nav report`` results, and the first value
  it lists is the LN-100S 30-h attitude as printed, old -> new, in deg (its old
  text the memo's 0.2917, eqs. 1.1-1.5 by hand); the page, read in Chromium
  (tests/test_browser.py), holds every row in its table and every "where" is a
  link that resolves;
* diff: the assumptions table lists exactly the edited fields, old -> new (the
  changed ARW, the fields of the added gyro, the horizon and the 36 entries of
  P); ``nav report``: exactly the results that differ between two independent
  ``python -m nav report --json`` runs on the two data folders; glued values:
  what depends on none of the edits stays (the accelerometer's own numbers,
  the correlations of P, which a scale leaves alone, the MIMU's steady state
  at separation), what the edits scale follows by hand (the errors at
  separation twice the base's: sqrt(4)), and the horizon table of chapter 1
  holds the attitude of every gyro by hand at 10 h (eqs. 1.1-1.5);
* the invariants of issue 23 on the built HTML and the PDF text: the errata,
  conventions and reading notes (set and count) are those of the untouched
  data; no "both"/"the two" gyros and every gyro named where the gyros are
  listed; the validity note exactly when a gyro passes the small-angle limit;
  every sentence chosen by a comparison (``nav.book.claims`` and the other
  thresholds of chapters 1, 3, 4, 7, 8 and the summary) agrees with the glued
  values next to it, in the untouched book as in the edited one;
* ``make diff PDF=1``: the site links the PDF of this build, the same file as
  _build/pdf, and the PDF carries the page "Changes since" as an appendix.

Marked slow; the build prints its time.
"""

from __future__ import annotations

import html
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "book" / "_ext"))
sys.path.insert(0, str(ROOT / "tools"))

import compare  # noqa: E402
import record_reader  # noqa: E402
from nav.book.fmt import number  # noqa: E402  (the book's one number formatter)
from scratch import clean_env, scratch_repo  # noqa: E402  (bench/scratch.py, shared with the benchmarks)

GYRO, OLD_ARW, NEW_ARW = "ln100s", 0.0007, 0.0015  # deg/sqrt(h): the memo's LN-100S, the edit (issue 23)
OLD_HORIZON_H, NEW_HORIZON_H = 30.0, 10.0  # data/scenario.toml: the memo's 30 h, the edit
P_FACTOR = 4.0  # data/approach_nav_covariance.csv: every entry times 4 (sigmas times 2)
PDF_NAME = "em-3455-00-005.pdf"
THIRD = {
    "key": "fog3",
    "name": "Hypothetical FOG-3 (what-if)",
    "arw_deg_per_sqrt_h": 0.002,
    "arw_sigma_divisor": 1,
    "bias_stability_deg_per_h": 1.0,  # its 30-h attitude 1-sigma is far beyond the small-angle model
    "bias_stability_sigma_divisor": 1,
    "bias_stability_interval_h": 1.0,
}

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not (ROOT / ".venv" / "bin" / "jupyter-book").exists(),
        reason="the locked environment (.venv) is not installed: run `make env`",
    ),
]


def _toml_value(v):
    return f'"{v}"' if isinstance(v, str) else repr(v)


def _git(repo: Path, *args: str) -> str:
    env = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@t"}
    return subprocess.run(["git", *args], cwd=repo, env=env, capture_output=True, text=True,
                          check=True).stdout


def _edit_gyros(path: Path) -> None:
    """The analyst's edit: the LN-100S ARW (the table with key = "ln100s"), a third gyro."""
    text = path.read_text(encoding="utf-8")
    head, sep, tail = text.partition(f'key = "{GYRO}"')
    assert sep, f"no {GYRO} gyro in data/gyros.toml"
    m = re.search(r"arw_deg_per_sqrt_h\s*=\s*([0-9.eE+-]+)", tail)
    assert m and float(m.group(1)) == OLD_ARW, f"the {GYRO} ARW in {path} is not the memo's {OLD_ARW}"
    tail = tail[:m.start(1)] + repr(NEW_ARW) + tail[m.end(1):]
    third = "\n[[gyro]]\n" + "".join(f"{k} = {_toml_value(v)}\n" for k, v in THIRD.items())
    path.write_text(head + sep + tail + third, encoding="utf-8")


def _edit_horizon(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    old = f"horizon_h = {OLD_HORIZON_H!r}"
    assert text.count(old) == 1, f"no {old!r} in {path}"
    path.write_text(text.replace(old, f"horizon_h = {NEW_HORIZON_H!r}"), encoding="utf-8")


def _scale_covariance(path: Path) -> None:
    """Every number of the CSV times P_FACTOR (header and comment lines kept)."""
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            out.append(",".join(repr(P_FACTOR * float(c)) for c in line.split(",")))
        except ValueError:
            out.append(line)
    path.write_text("\n".join(out) + "\n", encoding="utf-8")


def _csv_cells(text: str) -> dict[str, str]:
    """The covariance file's cells by state name, read with csv (the oracle of the data table)."""
    import csv
    import io

    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
    return {f"[{n},{h}]": v for n, r in zip(rows[0], rows[1:]) for h, v in zip(rows[0], r)}


def _report(repo: Path, rev: str, tmp: Path) -> dict:
    data = tmp / f"data-{rev.replace('~', '_')}"
    data.mkdir()
    for name in _git(repo, "ls-tree", "--name-only", f"{rev}:data").split():
        (data / name).write_text(_git(repo, "show", f"{rev}:data/{name}"), encoding="utf-8")
    out = subprocess.run([sys.executable, "-m", "nav", "report", "--json", "--data", str(data)],
                         cwd=ROOT, capture_output=True, text=True, check=True)
    return compare.flatten(json.loads(out.stdout))


def _env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL", "MFLAGS")}


@pytest.fixture(scope="module")
def diffed(tmp_path_factory: pytest.TempPathFactory) -> dict:
    t0 = time.perf_counter()
    tmp = tmp_path_factory.mktemp("whatif")
    repo = scratch_repo(tmp / "repo", ROOT)
    (repo / ".gitignore").write_text("/.venv\n/.tools\n/_build/\n__pycache__/\n")  # make diff writes under _build/
    _git(repo, "init", "-q")
    _git(repo, "add", "-A")
    _git(repo, "commit", "-qm", "base: the current sources")
    _edit_gyros(repo / "data" / "gyros.toml")
    _edit_horizon(repo / "data" / "scenario.toml")
    _scale_covariance(repo / "data" / "approach_nav_covariance.csv")
    _git(repo, "commit", "-qam", f"what-if: {GYRO} ARW {NEW_ARW}, a third gyro, horizon {NEW_HORIZON_H:g} h, "
         f"P x {P_FACTOR:g}")
    cache = tmp / "records"
    cache.mkdir()
    main_record = ROOT / "_build" / "html" / "record.json"
    seeded = False
    if main_record.is_file():  # share this checkout's build as the base's record
        rec = json.loads(main_record.read_text(encoding="utf-8"))
        if rec.get("tree_key") == record_reader.tree_key_of(_ls_tree(repo, "HEAD~1")):
            shutil.copy(main_record, cache / f"{rec['tree_key']}.json")
            seeded = True
    env = clean_env(BOOK_RECORD_CACHE=str(cache))
    env.pop("NAV_DATA_DIR", None)
    out = subprocess.run(["make", "diff", "BASE=HEAD~1", "PDF=1"], cwd=repo, env=env, capture_output=True,
                         text=True)
    seconds = time.perf_counter() - t0
    print(f"\n[test_what_if] make diff in a scratch repository: {seconds:.0f} s "
          f"({'1 build: base record shared' if seeded else '2 builds'})")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    page = (repo / "_build" / "html" / "_changes.html")
    base_key = record_reader.tree_key_of(_ls_tree(repo, "HEAD~1"))
    status = _git(repo, "status", "--porcelain", "--untracked-files=all")
    pdf = repo / "_build" / "pdf" / PDF_NAME
    pdf_text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True,
                              check=True).stdout if pdf.is_file() else ""
    return {"repo": repo, "tmp": tmp, "stdout": out.stdout, "status": status, "pdf_text": pdf_text,
            "page": page.read_text(encoding="utf-8") if page.is_file() else "",
            "new": json.loads((repo / "_build" / "html" / "record.json").read_text(encoding="utf-8")),
            "base": json.loads((cache / f"{base_key}.json").read_text(encoding="utf-8"))}


@pytest.fixture(scope="module")
def scratch(diffed: dict) -> Path:
    """The scratch repository, its working tree at the edit."""
    return diffed["repo"]


@pytest.fixture(scope="module")
def built(scratch: Path) -> Path:
    """The edited book's site (built by `make diff`)."""
    return scratch / "_build" / "html"


@pytest.fixture(scope="module")
def report(scratch: Path) -> dict:
    out = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "python"), "-m", "nav", "report", "--json", "--data", str(scratch / "data")],
        cwd=ROOT, capture_output=True, text=True, check=True, env=_env(),
    )
    return json.loads(out.stdout)


def _text(page: Path) -> str:
    """Visible text of an HTML page (tags dropped, entities decoded, spaces collapsed)."""
    raw = page.read_text(encoding="utf-8")
    raw = re.sub(r"<(script|style)\b.*?</\1>", " ", raw, flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", raw)).split())


def _tables(page: Path) -> str:
    raw = page.read_text(encoding="utf-8")
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", t)) for t in re.findall(r"<table\b.*?</table>", raw, re.S))


def _renderings(x: float) -> set[str]:
    return {f"{x:.4g}", f"{x:.3g}", number(x, 4), number(x, 3), f"{x:.4f}"}


def _hand_sigma_deg(arw_deg_sqrt_h: float, bias_deg_h: float, t: float = 108000.0) -> float:
    """Eqs. (1.1)-(1.5) by hand: q1 = (ARW deg/60)^2, q2 = (bias deg/3600)^2 / 3600 s,
    r = 0.5 s (333 urad)^2, b = 333 urad (memo section 2.1), at 30 h, in deg."""
    deg = 3.141592653589793 / 180
    q1, q2 = (arw_deg_sqrt_h * deg / 60) ** 2, (bias_deg_h * deg / 3600) ** 2 / 3600
    r, b = 0.5 * 333e-6**2, 333e-6
    ell = (q1 + 2 * (r * q2) ** 0.5) ** 0.5
    var = q2 / 3 * t**3 + q2**0.5 * ell * t**2 + (2 * (r * q2) ** 0.5 + q1) * t + r**0.5 * ell + b**2
    return var**0.5 / deg


def test_report_sees_the_edit(report: dict) -> None:
    assert set(report["attitude"]) == {"mimu", "ln100s", THIRD["key"]}
    q1 = report["parameters"]["gyros"]["ln100s"]["q1_rad2_per_s"]
    assert q1 == pytest.approx((NEW_ARW * 3.141592653589793 / 180 / 60) ** 2, rel=1e-12)


def test_results_chapters_show_the_new_numbers(built: Path, report: dict) -> None:
    pages = {name: _text(built / f"{name}.html") for name in ("ch1_covariance_analysis", "ch3_results")}
    both = " ".join(pages.values())
    for key in ("ln100s", THIRD["key"]):
        sigma_deg = report["attitude"][key]["sigma_deg"]
        assert _renderings(sigma_deg) & set(re.findall(r"[0-9.]+", both)), (key, sigma_deg)
    # the edited LN-100S (bias stability 0.003 deg/h as the memo, ARW NEW_ARW) by
    # hand at the edited horizon, as chapter 3 prints it; the old ARW's value there is gone
    t = NEW_HORIZON_H * 3600.0
    new, old = _hand_sigma_deg(NEW_ARW, 0.003, t), _hand_sigma_deg(OLD_ARW, 0.003, t)
    assert report["attitude"]["ln100s"]["sigma_deg"] == pytest.approx(new, rel=1e-9)
    assert number(new, 4) in pages["ch3_results"].split()
    assert number(old, 4) not in pages["ch3_results"].split()


def test_third_gyro_in_the_tables(built: Path) -> None:
    short = THIRD["name"].split(" (")[0]
    for name in ("ch3_results", "ch7_error_budget", "ch8_trade_study", "ch9_conventions"):
        assert short in _tables(built / f"{name}.html"), name


def test_beyond_the_memo_chapters_follow(built: Path, report: dict) -> None:
    text = _text(built / "ch8_trade_study.html")
    for key in ("ln100s", THIRD["key"]):
        sigma_deg = report["attitude"][key]["sigma_deg"]
        assert _renderings(sigma_deg) & set(re.findall(r"[0-9.]+", text)), key


def test_terminal_report_shows_them(scratch: Path, report: dict) -> None:
    out = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "python"), "-m", "nav", "report", "--data", str(scratch / "data")],
        cwd=ROOT, capture_output=True, text=True, check=True, env=_env(),
    ).stdout
    assert THIRD["key"] in out
    for key in ("ln100s", THIRD["key"]):
        assert f"{report['attitude'][key]['sigma_deg']:.4f}" in out
    assert f"{report['parameters']['gyros']['ln100s']['q1_rad2_per_s']:.4e}" in out


# --- make diff ---------------------------------------------------------------
def _ls_tree(repo: Path, rev: str) -> list[tuple[str, str]]:
    rows = []
    for line in _git(repo, "ls-tree", "-r", rev).splitlines():
        meta, path = line.split("\t", 1)
        rows.append((path, meta.split()[2]))
    return rows


def _changed(diffed: dict) -> compare.Diff:
    return compare.compare(diffed["base"], diffed["new"], 1e-9)


def test_page_and_summary_list_exactly_the_edited_assumptions(diffed: dict) -> None:
    out = diffed["stdout"]
    lines = re.findall(r"^  data/ (.*)$", out, re.M)
    added = {f"data/gyros.toml: gyro[{THIRD['key']}].{k}: — -> {v:g}" if isinstance(v, float)
             else f"data/gyros.toml: gyro[{THIRD['key']}].{k}: — -> {v}" for k, v in THIRD.items()}
    want = {f"data/gyros.toml: gyro[{GYRO}].arw_deg_per_sqrt_h: {OLD_ARW:g} -> {NEW_ARW:g}",
            f"data/scenario.toml: horizon_h: {OLD_HORIZON_H:g} -> {NEW_HORIZON_H:g}"} | added
    csv_path = "data/approach_nav_covariance.csv"
    old_p, new_p = (_csv_cells(_git(diffed["repo"], "show", f"{rev}:{csv_path}")) for rev in ("HEAD~1", "HEAD"))
    assert len(old_p) == 36 and old_p.keys() == new_p.keys()
    want |= {f"{csv_path}: {k}: {old_p[k]} -> {new_p[k]}" for k in old_p}  # every entry, named by its state
    assert set(lines) == want and len(lines) == len(want), sorted(set(lines) ^ want)[:10]
    assert "Changes since HEAD~1" in diffed["page"], "no page _changes.html"
    assert f"gyro[{GYRO}].arw" in diffed["page"].replace("\\", "")


def _value(record: dict, key: str) -> float:
    return record["values"][key]["value"]


def test_exactly_the_dependent_values_change(diffed: dict, report: dict, tmp_path: Path) -> None:
    """Which values follow the edits, by the models' dependencies and by hand.

    Unchanged (they depend on none of the edits): the accelerometer's own numbers
    (ch2, the calibration window of ch4), the correlations of P (a scale leaves a
    correlation matrix alone), the memo's errata (below). Scaled: the errors at
    separation are twice the base's (sqrt(P_FACTOR), t = 0: no horizon, no gyro).
    By hand at the new horizon: every gyro's attitude in chapter 1's horizon table
    (eqs. 1.1-1.5) and every position row (eq. 1.6 on the memo-frame diagonal of
    the scaled P, which is exact for an isotropic IMU, section 3.3)."""
    d, base, new = _changed(diffed), diffed["base"], diffed["new"]
    keys = {c.key for c in d.changed}
    assert "ch3_results::att_list" in keys, sorted(keys)  # the attitude sentence of ch3 names every gyro
    same = ["ch2_assumptions::acc_q2", "ch2_assumptions::c33", "ch2_assumptions::cal_sigma",
            "ch2_assumptions::rho_yz",
            "ch4_comments::cw_T_one_count", "ch4_comments::cw_ug_two_residuals", "ch1_covariance_analysis::b_urad"]
    for key in same:
        assert key not in keys and _value(new, key) == pytest.approx(_value(base, key), rel=1e-12), key
    assert new["values"]["ch2_assumptions::definiteness"]["text"] == base["values"]["ch2_assumptions::definiteness"]["text"]
    for key in ("ch3_results::vel_rss_0", "ch3_results::pos_rss_0"):  # t = 0; the exact propagation to 1e-8
        assert _value(new, key) == pytest.approx(math.sqrt(P_FACTOR) * _value(base, key), rel=1e-8), key
    # the one value that goes: ch7's sentence that the calibration sets the position error, now
    # empty (the approach navigation leads y; an empty text is not recorded)
    assert d.removed == ["ch7_error_budget::pos_setter"], d.removed
    a = _report(diffed["repo"], "HEAD~1", tmp_path)
    b = compare.flatten(report)  # the edited data: the work tree of the scratch repository is HEAD
    want = {k for k in a.keys() | b.keys() if a.get(k) != b.get(k)} - {"data_dir"}  # the folder
    assert {c.key.removeprefix("report::") for c in d.report} == want
    # chapter 1's horizon table: every row changes (the horizon), the third gyro's are added
    rows = {r[0] + " " + r[2]: r[1] for r in new["tables"]["tab-1-horizon"]["rows"]}
    t = NEW_HORIZON_H * 3600.0
    specs = {"Honeywell MIMU": (0.025 / 3, 0.05 / 3), "Litton LN-100S": (NEW_ARW, 0.003),
             THIRD["name"].split(" (")[0]: (THIRD["arw_deg_per_sqrt_h"], THIRD["bias_stability_deg_per_h"])}
    for name, (arw, bias) in specs.items():
        assert rows[f"Attitude, per axis, {name} deg"] == number(_hand_sigma_deg(arw, bias, t), 4), name
    acc = report["parameters"]["accelerometer"]
    q0, q1, q2, c33 = acc["q0_m2_per_s"], acc["q1_m2_per_s3"], acc["q2_m2_per_s5"], acc["c33_m2_per_s4"]
    P = [[P_FACTOR * float(v) * 1e6 for v in r.split(",")]  # km -> m
         for r in _git(diffed["repo"], "show", "HEAD~1:data/approach_nav_covariance.csv").splitlines()[2:]]
    for k, axis in enumerate("xyz"):
        c11, c12, c22 = P[k][k], P[k][k + 3], P[k + 3][k + 3]
        var = q2 / 20 * t**5 + c33 / 4 * t**4 + q1 / 3 * t**3 + c22 * t**2 + (2 * c12 + q0) * t + c11
        assert rows[f"Position, {axis} km"] == number(math.sqrt(var) / 1000, 4), axis
    cells = {(c.key.split("] ", 1)[1], c.old is None) for c in d.cells["tab-1-horizon"]}
    assert ("Attitude, per axis, " + THIRD["name"].split(" (")[0], True) in cells
    assert {k for k, added in cells if not added} == {r[0] for r in base["tables"]["tab-1-horizon"]["rows"]}
    for c in d.changed:  # the page lists every changed value
        assert c.key.split("::")[1] in diffed["page"].replace("\\_", "_"), c.key


def test_shallow_clone_says_so(tmp_path: Path) -> None:
    """A clone without the base revision: one line, non-zero exit (nothing built)."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "tools", src / "tools", ignore=shutil.ignore_patterns("__pycache__"))
    (src / "book" / "_ext").mkdir(parents=True)
    for name in ("record_reader.py", "book_sources.py"):  # the digests and the one definition of the sources
        shutil.copy(ROOT / "book" / "_ext" / name, src / "book" / "_ext")
    (src / "mk").mkdir()
    shutil.copy(ROOT / "mk" / "sources.mk", src / "mk")
    shutil.copytree(ROOT / "nav", src / "nav", ignore=shutil.ignore_patterns("__pycache__"))  # diff's formatter
    _git(src, "init", "-q")
    _git(src, "add", "-A")
    _git(src, "commit", "-qm", "one")
    (src / "f").write_text("2")
    _git(src, "add", "f")
    _git(src, "commit", "-qm", "two")
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--depth", "1", f"file://{src}", str(clone)], check=True)
    out = subprocess.run([sys.executable, "tools/diff.py"], cwd=clone, capture_output=True, text=True)
    assert out.returncode == 2, (out.returncode, out.stdout, out.stderr)
    assert out.stderr.count("\n") == 1 and "shallow clone" in out.stderr, out.stderr
    assert not out.stdout


# --- issue 23: a what-if never changes what the book says about the memo -------------------------

MEMO_KINDS = ("tab-6-errata", "tab-6-conventions", "tab-6-notes")


def test_errata_conventions_and_notes_are_those_of_the_untouched_memo(diffed: dict) -> None:
    """Oracle: the untouched book (the base record). The edit changes data/, not the memo:
    the errata, conventions and reading notes (count and every cell) are the base's, and
    chapter 6 lists the edit as a change of data/ instead."""
    new, base = diffed["new"], diffed["base"]
    for table in MEMO_KINDS:
        assert new["tables"][table]["rows"] == base["tables"][table]["rows"], table
    for key in ("n_errata", "n_conventions", "n_notes"):
        assert new["values"][f"ch6_errata::{key}"]["value"] == base["values"][f"ch6_errata::{key}"]["value"]
    assert base["values"]["ch6_errata::n_changes"]["value"] == 0
    # the edit: one changed field of the LN-100S, one added gyro, the horizon and P
    assert new["values"]["ch6_errata::n_changes"]["value"] == 4
    changed = " ".join(" ".join(map(str, r)) for r in new["tables"]["tab-6-changed"]["rows"])
    for what in (f"gyro {GYRO}: arw_deg_per_sqrt_h", f"gyro {THIRD['key']}", "scenario: horizon_h",
                 "approach covariance P"):
        assert what in changed, what


def _prose(page: Path) -> str:
    """The page's text without code cells, tables, figures and the navigation."""
    s = page.read_text(encoding="utf-8")
    s = re.sub(r"<(script|style|table|nav|figure)\b.*?</\1>", " ", s, flags=re.S)
    s = re.sub(r'<div class="cell_input.*?</div>\s*</div>', " ", s, flags=re.S)
    main = re.search(r'<main\b.*?</main>', s, flags=re.S)
    return html.unescape(re.sub(r"<[^>]+>", " ", main.group(0) if main else s))


def _paragraphs(page: Path) -> list[str]:
    s = page.read_text(encoding="utf-8")
    main = re.search(r'<main\b.*?</main>', s, flags=re.S)
    out = []
    for p in re.findall(r"<p\b.*?</p>", main.group(0) if main else s, flags=re.S):
        out.append(re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", p))))
    return out


def test_no_sentence_assumes_two_gyros(built: Path) -> None:
    """With a third gyro, no page says "both gyros" or "the two gyros"."""
    for page in sorted(built.glob("*.html")):
        text = re.sub(r"\s+", " ", _prose(page)).lower()
        for phrase in ("both gyros", "the two gyros", "both curves"):
            assert phrase not in text, f"{page.name}: {phrase!r}"


# Pages whose prose is about the analysis of data/ (not the memo's own specifications, chapters
# 2 and 6, nor one example gyro, chapter 9): a paragraph that names one data gyro names every one.
ANALYSIS_PAGES = ("index", "ch1_covariance_analysis", "ch3_results", "ch4_comments", "ch8_trade_study", "ch11_entry")


def test_every_gyro_is_named_wherever_the_gyros_are_listed(built: Path) -> None:
    names = ["Honeywell MIMU", "Litton LN-100S", THIRD["name"].split(" (")[0]]
    for stem in ANALYSIS_PAGES:
        for para in _paragraphs(built / f"{stem}.html"):
            named = [n for n in names if n in para]
            if len(named) >= 2:  # a list of the gyros
                assert named == names, f"{stem}: {para[:300]}"


def test_validity_note_exactly_when_the_limit_is_passed(built: Path, diffed: dict) -> None:
    """Oracle: eq. (1.1) by hand at the edited horizon: the third gyro's q2 term alone passes
    0.1 rad, the other two gyros stay within it; the untouched book (this checkout's build)
    has no gyro beyond the limit. In the HTML and in the PDF text."""
    t = NEW_HORIZON_H * 3600.0
    q2 = (THIRD["bias_stability_deg_per_h"] * math.pi / 180 / 3600) ** 2 / 3600
    assert math.sqrt(q2 * t**3 / 3) > 0.1
    assert max(_hand_sigma_deg(0.025 / 3, 0.05 / 3, t), _hand_sigma_deg(NEW_ARW, 0.003, t)) < math.degrees(0.1)
    text = re.sub(r"\s+", " ", _prose(built / "ch3_results.html"))
    note = re.search(r"Outside the model.s validity: (.*?) (exceeds|exceed) the", text)
    assert note and note.group(2) == "exceeds" and THIRD["name"].split(" (")[0] in note.group(1), text[:300]
    assert "MIMU" not in note.group(1) and "LN-100S" not in note.group(1)
    assert "Outside the model" in _flat(diffed["pdf_text"])
    untouched = ROOT / "_build" / "html" / "ch3_results.html"
    if untouched.is_file():
        assert "Outside the model" not in re.sub(r"\s+", " ", _prose(untouched))


def _flat(text: str) -> str:
    """PDF text on one line: hyphenation at line ends undone, spaces collapsed."""
    text = text.replace("\u2019", "'").replace("\u2018", "'")
    return " ".join(re.sub(r"(\w)-\n\s*(\w)", r"\1\2", text).split())


def test_pdf_says_what_the_html_says_about_the_memo_and_the_gyros(diffed: dict) -> None:
    """The PDF text of the edited book (``make diff PDF=1``): the errata, conventions and
    notes of the untouched book (every row of its tables, by its number and the memo's
    words, and the counts), no erratum of the old code's kind (an LN-100S q1 digit), no
    "both/the two gyros", and the third gyro named in the attitude lists."""
    pdf, base = _flat(diffed["pdf_text"]), diffed["base"]
    assert pdf, "no PDF built by make diff PDF=1"
    for table in MEMO_KINDS:  # each row of the untouched tables starts a row of the PDF's: its section, its item
        n = 0
        for row in base["tables"][table]["rows"]:
            word = re.sub(r"[^A-Za-z]", "", row[1].split()[0])[:5]  # the cell may wrap and hyphenate after it
            if len(word) >= 3:
                n += 1
                assert re.search(rf"^\s+{re.escape(row[0].split()[0])}\s+{word}", diffed["pdf_text"], re.M), row[:2]
        assert n >= 2, table
    for table, key in zip(MEMO_KINDS, ("n_errata", "n_conventions", "n_notes")):
        count = base["values"][f"ch6_errata::{key}"]["text"]
        assert count == str(len(base["tables"][table]["rows"]))
        assert re.search(rf"\(Table 6\.\d, {count} entries\)", pdf), key
    assert "LN-100S: last digit of the printed q1" not in pdf
    low = pdf.lower()
    for phrase in ("both gyros", "the two gyros", "both curves"):
        assert phrase not in low, phrase
    third = THIRD["name"].split(" (")[0]
    att_list = diffed["new"]["values"]["ch3_results::att_list"]["text"]
    assert third in att_list and " ".join(att_list.split()) in pdf


def test_make_diff_pdf_is_the_sites_pdf_with_the_page(diffed: dict) -> None:
    """``make diff PDF=1``: one PDF, the one the site links (same bytes as _build/pdf), with
    the page "Changes since" as its appendix; the page says so."""
    repo = diffed["repo"]
    site, built_pdf = repo / "_build" / "html" / PDF_NAME, repo / "_build" / "pdf" / PDF_NAME
    assert site.is_file() and site.read_bytes() == built_pdf.read_bytes()
    assert PDF_NAME in (repo / "_build" / "html" / "index.html").read_text(encoding="utf-8")
    assert "Changes since HEAD~1" in _flat(diffed["pdf_text"])
    assert "carries this page as an appendix" in diffed["page"]


TERM_ROWS = {"initial navigation error": "initial nav", "bias stability": "accel bias stability q2",
             "calibration": "bias calibration c33", "read noise": "read noise q0",
             "velocity random walk": "velocity random walk q1"}  # tab-7-* row labels -> nav.model.budget terms


def _leaders(record: dict, table: str) -> dict[str, str]:
    """Per memo-frame axis, the budget term with the largest share in a chapter-7 table (its printed shares)."""
    tab = record["tables"][table]
    heads = tab["header"][-1]
    out = {}
    for axis in "xyz":
        col = heads.index(f"{axis}: share (%)")
        rows = [r for r in tab["rows"] if r[0] != "total"]
        best = max(rows, key=lambda r: float(r[col]))
        out[axis] = next(v for k, v in TERM_ROWS.items() if best[0].startswith(k))
    return out


def _numbers(text: str, unit: str) -> list[float]:
    """The numbers printed before ``unit`` in a generated list ("85.5 % for the ...")."""
    return [float(x) for x in re.findall(rf"(?<![\w.])([0-9]+(?:\.[0-9]+)?) {re.escape(unit)}", text)]


def _sentences_agree_with_values(record: dict) -> list[str]:
    """Every sentence chosen by a comparison, against the glued values (and the chapter-7
    tables) of the same record; returns what disagrees."""
    from nav.book import claims

    v = record["values"]
    val = lambda k: v[k]["value"]  # noqa: E731
    txt = lambda k: " ".join(v.get(k, {}).get("text", "").split())  # noqa: E731 (an empty text is not recorded)
    bad = []

    def check(ok: bool, what: str) -> None:
        if not ok:
            bad.append(what)

    # chapter 7: the attitude conclusion and its 90 % threshold
    check(("nothing but the gyro bias stability" in txt("ch7_error_budget::att_conclusion"))
          == (val("ch7_error_budget::att_q2_min") > claims.ATTITUDE_SHARE_FOR_BIAS_ONLY), "ch7 att_conclusion")
    # chapter 9: the Allan reading's ratio "close to" sqrt(3) exactly when the drift term holds
    # more than the threshold for every gyro (chapter 7's share of the same budget)
    check(txt("ch9_conventions::allan_reason").startswith("close to")
          == (val("ch7_error_budget::att_q2_min") > claims.ATTITUDE_SHARE_FOR_BIAS_ONLY), "ch9 allan_reason")
    # the largest term of position and velocity, per axis, wherever a sentence names it
    lead = {"position": _leaders(record, "tab-7-position"), "velocity": _leaders(record, "tab-7-velocity")}
    for key, quantity in (("ch7_error_budget::pos_lead", "position"), ("ch7_error_budget::vel_lead", "velocity"),
                          ("ch3_results::pos_lead", "position"), ("ch3_results::vel_lead", "velocity"),
                          ("index::pos_lead", "position"), ("index::vel_lead", "velocity"),
                          ("ch4_comments::c5_pos_lead", "position")):
        text, axes = txt(key), lead[quantity]
        terms = set(axes.values())
        if len(terms) == 1:
            check(text.startswith(f"{claims.TRANSLATION_SOURCES[terms.pop()]} on every axis"), key)
        else:
            for term in terms:
                named = fmt_series([a for a in "xyz" if axes[a] == term])
                check(f"{claims.TRANSLATION_SOURCES[term]} on {named} (" in text, f"{key}: {term}")
    cal_everywhere = all(t == "bias calibration c33" for q in lead.values() for t in q.values())
    check(("drives" in txt("ch4_comments::c5_role")) == cal_everywhere, "ch4 c5_role")
    check(("single most important" in txt("ch4_comments::c5_question")) == cal_everywhere, "ch4 c5_question")
    check(bool(txt("ch7_error_budget::pos_setter"))
          == all(t == "bias calibration c33" for t in lead["position"].values()), "ch7 pos_setter")
    # the calibration term overtakes the initial error before the horizon exactly where it leads it there
    cross = txt("ch7_error_budget::pos_cal_cross")
    later = re.search(r"not before the horizon on (.*)$", cross)
    pos = record["tables"]["tab-7-position"]
    rows = {r[0]: r for r in pos["rows"]}
    heads = pos["header"][-1]
    for axis in "xyz":
        col = heads.index(f"{axis}: share (%)")
        cal = float(next(r for k, r in rows.items() if k.startswith("calibration"))[col])
        init = float(rows["initial navigation error"][col])
        check((cal > init) == (f"h on {axis}" in cross), f"ch7 pos_cal_cross {axis}")
        check((cal > init) != bool(later and (axis in later.group(1).split() or later.group(1) == "any axis")),
              f"ch7 pos_cal_cross never {axis}")
    # chapter 8: the ARW threshold, the lever of the accelerometer map, whose horizon
    el_arw = val("ch8_trade_study::el_arw_max")
    check(("nearly horizontal" in txt("ch8_trade_study::att_shape")) == (el_arw < 0.1), "ch8 att_shape")
    check(("is choosing its bias stability" in txt("ch8_trade_study::att_choice")) == (el_arw < 0.1), "ch8 att_choice")
    el = {"calibration": val("ch8_trade_study::el_cal"), "bias stability": val("ch8_trade_study::el_stab"),
          "approach navigation": val("ch8_trade_study::el_app")}
    check(txt("ch8_trade_study::pos_lever").lower().startswith(f"the {max(el, key=el.get)} is the lever"),
          "ch8 pos_lever")
    memo_h = val("ch8_trade_study::horizon_h") == OLD_HORIZON_H * 3600.0
    check(txt("ch8_trade_study::horizon_source").startswith("The memo's horizon") == memo_h, "ch8 horizon_source")
    # chapter 4: the pass terms against the coast's IMU error; who sets the gravity-model coast
    basis = val("ch4_comments::c3_basis_A")
    tilts = _numbers(txt("ch4_comments::c3_att_list"), "m/s")
    others = [val(f"ch4_comments::{k}") for k in ("c3_sf", "c3_k2", "c3_mis", "c3_gyro_g_dv")]
    smaller = max(tilts) < basis and max(others) < basis
    check((txt("ch4_comments::c3_against_basis") == "every pass term is smaller than that") == smaller, "ch4 c3")
    ratio = (val("index::entry_B_imu") / val("ch4_comments::c4_gamma_B")) ** 2
    check((txt("ch4_comments::c4_B_setter") == "set by the approach navigation") == (ratio < 0.5), "ch4 c4_B_setter")
    # chapter 1: the filtered error at separation below the tracker bias; the cubic term the largest share
    b_urad = val("ch1_covariance_analysis::b_urad") * 1e6
    gyros = len(re.findall(r"for the ", txt("ch1_covariance_analysis::share_q2_list")))
    p11, q2 = (_numbers(txt(f"ch1_covariance_analysis::{k}"), u) for k, u in (("sqrt_p11_list", "µrad"),
                                                                             ("share_q2_list", "%")))
    check(len(p11) == len(q2) == gyros and max(p11) < b_urad, "ch1 well below b")
    check(min(q2) > 50.0, "ch1 the picture is reversed")
    # the summary: the memo's own computation only when data/ changes none of its inputs
    check(txt("index::baseline_source").startswith("Reproducing the memo's own computation")
          == (val("ch6_errata::n_changes") == 0), "index baseline_source")
    return bad


def fmt_series(items: list[str]) -> str:
    from nav.book import fmt

    return fmt.series(items)


def test_every_chosen_sentence_agrees_with_the_values_beside_it(diffed: dict) -> None:
    """Oracle: the glued values and the chapter-7 budget tables of the same build. In the
    edited book (10 h, P x 4: the approach navigation leads position and velocity on y,
    the calibration is no longer the lever) and in the untouched one (the base record)."""
    assert not _sentences_agree_with_values(diffed["new"]), "edited book"
    assert not _sentences_agree_with_values(diffed["base"]), "untouched book"
    # the edit moves the choices: these sentences differ between the two books
    for key in ("ch4_comments::c5_role", "ch8_trade_study::pos_lever", "ch8_trade_study::horizon_source",
                "index::baseline_source", "ch4_comments::c3_against_basis"):
        assert diffed["new"]["values"][key]["text"] != diffed["base"]["values"][key]["text"], key


def test_chosen_sentences_are_in_the_pdf(diffed: dict) -> None:
    """The sentences checked above, as the PDF prints them (text of glued phrases without
    markup: a phrase with math is matched on its words before the first role)."""
    squash = lambda s: re.sub(r"[\s-]", "", s)  # noqa: E731 (line breaks, hyphenation)
    pdf = squash(_flat(diffed["pdf_text"]))
    for key in ("ch4_comments::c5_role", "ch8_trade_study::pos_lever", "ch8_trade_study::horizon_source",
                "ch4_comments::c3_against_basis", "ch7_error_budget::att_conclusion", "ch3_results::pos_lead",
                "index::baseline_source"):
        words = squash(diffed["new"]["values"][key]["text"].split("{")[0].replace("`", ""))
        assert words and words[:50] in pdf, (key, words[:50])


# --- issue 23, part 2: make diff in the units printed, headlines first, a page that renders ------

def test_make_diff_leaves_no_generated_file_in_the_work_tree(diffed: dict) -> None:
    assert diffed["status"] == "", diffed["status"]
    assert (diffed["repo"] / "_build" / "changes" / "_changes.md").is_file()


def test_summary_leads_with_the_headline_in_its_unit(diffed: dict, report: dict) -> None:
    """Oracle: eqs. (1.1)-(1.5) by hand for the LN-100S at 30 h, old and new ARW, printed by
    the book's formatter: the ``nav report`` results come first, the LN-100S 30-h attitude
    0.2917 -> 0.2943 deg first among them; the first value is the memo's 0.2917 deg, now
    a 30-h attitude of the edited data (``nav report --json`` on the scratch data: the
    LN-100S, or the third gyro where a chapter shows the last gyro of data/)."""
    out = diffed["stdout"]
    old = number(_hand_sigma_deg(OLD_ARW, 0.003, OLD_HORIZON_H * 3600.0), 4)
    new = number(_hand_sigma_deg(NEW_ARW, 0.003, NEW_HORIZON_H * 3600.0), 4)
    assert old == "0.2917"  # the memo's printed LN-100S attitude at 30 h
    lines = out.splitlines()
    report_at = next(i for i, line in enumerate(lines) if line.startswith("  nav report:"))
    values_at = next(i for i, line in enumerate(lines) if line.startswith("  values, headlines first"))
    assert report_at < values_at, out
    attitude = lines[report_at + 1:report_at + 4]  # the attitude results first, one a gyro, largest change first
    assert all(re.search(r"attitude\.\w+\.sigma_deg: ", line) for line in attitude), out
    assert any(re.search(rf"attitude\.{GYRO}\.sigma_deg: {re.escape(old)} → {re.escape(new)} deg", line)
               for line in attitude), out
    first = lines[values_at + 1]
    m = re.search(rf"  {re.escape(old)} → (\S+) deg  ", first)
    assert m and m.group(1) in {number(g["sigma_deg"], 4) for g in report["attitude"].values()}, first
    near = [line for line in lines[values_at + 1:] if "(near 0)" in line]
    assert all(lines.index(line) > values_at + 1 for line in near)
    assert "the site links no PDF" not in out and "(and the PDF's appendix)" in out  # make diff PDF=1


PAGE_JS = r"""
() => {
  const article = document.querySelector('article') || document.body;
  const strays = Array.from(article.querySelectorAll('p')).filter(p => !p.closest('table'))
    .map(p => p.textContent.trim()).filter(t => /^\|.*\|$/.test(t) || t.startsWith('```'));
  const rows = Array.from(article.querySelectorAll('table.changes tbody tr')).map(r => ({
    key: (r.cells[0].querySelector('code') || {textContent: ''}).textContent.trim(),
    links: Array.from(r.cells[0].querySelectorAll('a[href]')).map(a => a.href),
    pre: r.querySelectorAll('pre').length}));
  return {strays: strays, rows: rows};
}
"""


def test_page_renders_in_the_browser(diffed: dict) -> None:
    """The page as a reader sees it (headless Chromium, tests/test_browser.py): every table
    row inside its table (no Markdown row left as a paragraph), a multi-line value as a
    block in its cell, no raw TeX, every changed value in a row whose "where" is a link,
    and every link resolves."""
    from test_browser import Browser, _chromium, broken_links

    sync_api = pytest.importorskip("playwright.sync_api")
    if _chromium() is None:
        pytest.skip("Chromium is not installed")
    site = diffed["repo"] / "_build" / "html"
    pw = sync_api.sync_playwright().start()
    try:
        chromium = pw.chromium.launch(executable_path=_chromium(), args=["--no-sandbox", "--disable-gpu"])
        b = Browser(site, chromium)
        try:
            v = b.visit("_changes.html")
            tab = b.context.new_page()
            tab.goto(f"{b.origin}/_changes.html", wait_until="load")
            got = tab.evaluate(PAGE_JS)
            tab.close()
            assert not broken_links(b, v, ["_changes.html"]), broken_links(b, v, ["_changes.html"])[:10]
        finally:
            b.close()
            chromium.close()
    finally:
        pw.stop()
    assert not got["strays"], got["strays"][:5]
    assert not v.prose_tex and not v.merrors, (v.prose_tex, v.merrors)
    rows = {r["key"]: r for r in got["rows"] if r["key"]}
    for c in _changed(diffed).changed:
        key = c.key.split("::")[1]
        assert key in rows, key
        assert rows[key]["links"], f"{key}: where is no link"
    multi = [c.key.split("::")[1] for c in _changed(diffed).changed if c.rel is None and "\n" in str(c.new)]
    for key in multi:
        assert rows[key]["pre"], f"{key}: a multi-line value not shown as a block"
