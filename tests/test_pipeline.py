"""The build pipeline itself, on a small copy of the project.

A scratch copy of the repository gets a four-chapter table of contents
(``uses_nav.md`` imports ``nav.data`` and reads ``data/``; ``uses_a.md``
imports the module ``nav/_probe_a.py`` and ``uses_b.md`` the module
``nav/_probe_b.py``, which imports ``_probe_a``; both probes exist only in the
scratch copy; ``plain.md`` imports nothing), then the real Makefile is driven
through the cases that matter to an analyst:

* a good build publishes the site; the chapters are executed before Sphinx
  starts and Sphinx executes nothing (a cache miss in Sphinx is an error);
  a second ``make`` starts no Sphinx;
* editing one chapter re-executes that chapter only;
* editing one nav module re-executes the chapters that imported it, directly
  or through another module, and only those; editing ``data/`` re-executes
  the chapters that read data only;
* a broken cell or an unresolved reference fails HTML and PDF builds loudly,
  naming the chapter and the error, and leaves the last good site in place.

The PDF beside the HTML and the interrupted builds: ``test_pipeline_pdf.py``
(same mini book, a project of its own, so the two files run side by side).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

HEADER = """---
jupytext:
  text_representation:
    extension: .md
    format_name: myst
kernelspec:
  display_name: Python 3
  language: python
  name: python3
---
"""

USES_NAV = HEADER + """
# Uses nav

```{code-cell} ipython3
from nav.book import chapter
C = chapter.start()
C.num("horizon", C.A.scenario.horizon_s, "h", 3)
```

The horizon is {val}`horizon` h.
"""

PLAIN = HEADER + """
# Plain

```{code-cell} ipython3
x = 6 * 7
print("answer", x)
```

Some prose.
"""

USES_A = HEADER + """
# Uses probe A

```{code-cell} ipython3
import nav._probe_a
print("a", nav._probe_a.VALUE)
```
"""

USES_B = HEADER + """
# Uses probe B

```{code-cell} ipython3
import nav._probe_b
print("b", nav._probe_b.VALUE)
```
"""

PROBE_A = "VALUE = 1\n"
PROBE_B = "from nav._probe_a import VALUE as A\n\nVALUE = A + 1\n"

TOC = """format: jb-book
root: index
chapters:
  - file: uses_nav
  - file: plain
  - file: uses_a
  - file: uses_b
"""
NOTEBOOKS = {"uses_nav", "plain", "uses_a", "uses_b"}

INDEX = """# Mini book

```{tableofcontents}
```
"""


def _have_tex() -> bool:
    return shutil.which("xelatex") is not None and shutil.which("latexmk") is not None


pytestmark = pytest.mark.skipif(
    not (ROOT / ".venv" / "bin" / "jupyter-book").exists(),
    reason="the locked environment (.venv) is not installed: run `make env`",
)


@pytest.fixture(scope="module")
def project(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the repository whose book has two small chapters."""
    dst = tmp_path_factory.mktemp("mini") / "repo"
    dst.mkdir()
    for name in ("Makefile", "_config.yml", "apt.txt", "pyproject.toml", "uv.lock"):
        shutil.copy2(ROOT / name, dst / name)
    for name in ("nav", "data", "mk"):
        if not (ROOT / name).is_dir():
            continue
        shutil.copytree(ROOT / name, dst / name, copy_function=shutil.copy2,
                        ignore=shutil.ignore_patterns("__pycache__"))
    (dst / "book" / "_ext").mkdir(parents=True)
    for f in (ROOT / "book" / "_ext").glob("*.py"):
        shutil.copy2(f, dst / "book" / "_ext" / f.name)
    shutil.copytree(ROOT / "book" / "_latex", dst / "book" / "_latex", copy_function=shutil.copy2)
    shutil.copy2(ROOT / "book" / "references.bib", dst / "book" / "references.bib")
    (dst / "book" / "index.md").write_text(INDEX)
    (dst / "book" / "uses_nav.md").write_text(USES_NAV)
    (dst / "book" / "plain.md").write_text(PLAIN)
    (dst / "book" / "uses_a.md").write_text(USES_A)
    (dst / "book" / "uses_b.md").write_text(USES_B)
    (dst / "nav" / "_probe_a.py").write_text(PROBE_A)
    (dst / "nav" / "_probe_b.py").write_text(PROBE_B)
    (dst / "_toc.yml").write_text(TOC)
    os.symlink(ROOT / ".venv", dst / ".venv")
    if (ROOT / ".tools").exists():
        os.symlink(ROOT / ".tools", dst / ".tools")
    subprocess.run(["git", "init", "-q"], cwd=dst, check=True)
    return dst


def make(project: Path, *targets: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL")}
    return subprocess.run(["make", *targets], cwd=project, env=env,
                          capture_output=True, text=True, timeout=900)


def executed(result: subprocess.CompletedProcess[str]) -> set[str]:
    """Chapters executed during a build (preexec.py's one line per chapter executed)."""
    names = set()
    for line in (result.stdout + result.stderr).splitlines():
        if "Executed notebook" in line:
            names.add(Path(line.split(":")[0].strip().split()[-1]).stem)
    return names


def bump(path: Path) -> None:
    """Make sure make sees ``path`` as newer than the last build's stamp."""
    later = time.time() + 2
    os.utime(path, (later, later))


def rewrite_and_build(project: Path, path: Path, text: str) -> subprocess.CompletedProcess[str]:
    """Give ``path`` the new ``text``, then ``make html``, which must succeed."""
    path.write_text(text)
    bump(path)
    result = make(project, "html")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return result


@pytest.fixture(scope="module")
def first_build(project: Path) -> subprocess.CompletedProcess[str]:
    result = make(project, "html")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return result


def test_good_build_publishes_the_site(project: Path, first_build) -> None:
    assert executed(first_build) == NOTEBOOKS
    page = (project / "_build" / "html" / "uses_nav.html").read_text()
    horizon = float((project / "data" / "scenario.toml").read_text()
                    .split("horizon_h")[1].split("=")[1].split()[0])
    assert f'<span>{horizon:g}</span> h' in page  # the chapter record's text, by the {val} role


def test_sphinx_executed_nothing(project: Path, first_build) -> None:
    """The chapters ran before Sphinx; Sphinx took every output from the cache."""
    log = (project / "_build" / "stage" / "html.log").read_text()
    assert "Executing notebook" not in log
    assert log.count("Using cached notebook") == len(NOTEBOOKS)
    text = first_build.stdout
    assert text.index("Executed notebook") < text.index("==> building HTML")


def test_sphinx_refuses_to_execute(project: Path, first_build, tmp_path: Path) -> None:
    """A chapter missing from the cache fails the Sphinx build instead of running there."""
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL")}
    env["PYTHONPATH"] = str(project)
    result = subprocess.run(
        [str(project / ".venv" / "bin" / "python"), str(project / "book" / "_ext" / "compat.py"),
         "build", str(project / "book"), "--config", str(project / "_config.yml"),
         "--toc", str(project / "_toc.yml"), "--path-output", str(tmp_path / "out"),
         "--builder", "html"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "not in the execution cache" in output, output[-3000:]
    assert "Executed notebook" not in output


def test_dependency_record_lists_what_was_imported(project: Path, first_build) -> None:
    records = {Path(r["uri"]).stem: r for r in
               (json.loads(p.read_text()) for p in
                (project / "_build" / "stage" / ".exec_deps").glob("*.json"))}
    assert set(records) == NOTEBOOKS
    assert {"nav/_probe_a.py", "nav/_probe_b.py"} <= set(records["uses_b"]["modules"])
    assert "nav/_probe_b.py" not in records["uses_a"]["modules"]
    assert records["plain"]["modules"] == {} and records["plain"]["data"] == {}
    assert "nav/data/__init__.py" in records["uses_nav"]["modules"]
    assert list(records["uses_nav"]["data"]) == ["data/scenario.toml"]  # it reads A.scenario only
    assert records["uses_a"]["data"] == {}


def test_second_make_is_a_no_op(project: Path, first_build) -> None:
    start = time.perf_counter()
    result = make(project, "html")
    elapsed = time.perf_counter() - start
    assert result.returncode == 0
    assert "==>" not in result.stdout, result.stdout
    assert elapsed < 5.0  # generous bound for a loaded CI box; `make bench` measures it


def test_editing_one_chapter_reexecutes_only_it(project: Path, first_build) -> None:
    chapter = project / "book" / "plain.md"
    result = rewrite_and_build(project, chapter, chapter.read_text().replace("6 * 7", "6 * 8"))
    assert executed(result) == {"plain"}
    assert "answer 48" in (project / "_build" / "html" / "plain.html").read_text()


def test_prose_edit_executes_nothing(project: Path, first_build) -> None:
    chapter = project / "book" / "plain.md"
    result = rewrite_and_build(project, chapter, chapter.read_text() + "\nOne more sentence.\n")
    assert executed(result) == set()
    assert "One more sentence." in (project / "_build" / "html" / "plain.html").read_text()


def test_editing_one_module_reexecutes_its_importers_only(project: Path, first_build) -> None:
    probe_b = project / "nav" / "_probe_b.py"
    result = rewrite_and_build(project, probe_b, probe_b.read_text().replace("A + 1", "A + 10"))
    assert executed(result) == {"uses_b"}
    assert "b 11" in (project / "_build" / "html" / "uses_b.html").read_text()
    result = rewrite_and_build(project, project / "nav" / "_probe_a.py", "VALUE = 5\n")
    assert executed(result) == {"uses_a", "uses_b"}  # uses_b through _probe_b
    assert "b 15" in (project / "_build" / "html" / "uses_b.html").read_text()
    assert "a 5" in (project / "_build" / "html" / "uses_a.html").read_text()


def test_editing_data_reexecutes_the_chapters_that_read_data(project: Path, first_build) -> None:
    scenario = project / "data" / "scenario.toml"
    text = scenario.read_text()
    old = text.split("horizon_h")[1].split("=")[1].split()[0]
    result = rewrite_and_build(project, scenario,
                               text.replace(f"horizon_h = {old}", "horizon_h = 31.5"))
    assert executed(result) == {"uses_nav"}
    page = (project / "_build" / "html" / "uses_nav.html").read_text()
    assert '<span>31.5</span> h' in page


def test_editing_a_data_file_no_chapter_reads_executes_nothing(project: Path, first_build) -> None:
    """uses_nav reads data/scenario.toml only (its records know their files,
    nav.data.lineage): an edit of data/gyros.toml, loaded with it but never read,
    executes no chapter."""
    gyros = project / "data" / "gyros.toml"
    result = rewrite_and_build(project, gyros, gyros.read_text() + "\n# read by no chapter of this book\n")
    assert executed(result) == set()


def test_editing_nav_reexecutes_the_chapters_that_use_nav(project: Path, first_build) -> None:
    module = project / "nav" / "__init__.py"
    result = rewrite_and_build(project, module, module.read_text() + "\n# touched by test_pipeline\n")
    assert executed(result) == {"uses_nav", "uses_a", "uses_b"}


@pytest.fixture()
def broken(project: Path, first_build):
    chapter = project / "book" / "plain.md"
    good = chapter.read_text()
    chapter.write_text(good.replace("x = 6 * ", "x = 1 / 0 * "))
    bump(chapter)
    yield project
    chapter.write_text(good)
    bump(chapter)


def test_broken_cell_fails_the_html_build_and_keeps_the_last_good_site(broken: Path) -> None:
    site = broken / "_build" / "html" / "plain.html"
    before = site.read_bytes()
    result = make(broken, "html")
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "plain.md" in output and "ZeroDivisionError" in output, output[-3000:]
    assert "x = 1 / 0 * 8" in output  # the failing cell is shown
    assert site.read_bytes() == before


@pytest.mark.skipif(not _have_tex(), reason="no TeX: run `make system-deps`")
def test_broken_cell_fails_the_pdf_build(broken: Path) -> None:
    result = make(broken, "pdf")
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "plain" in output and "ZeroDivisionError" in output, output[-3000:]
    assert not (broken / "_build" / "pdf" / "em-3455-00-005.pdf").exists()


def failed_build_with(project: Path, chapter: Path, extra: str) -> str:
    """``make html`` with ``extra`` appended to ``chapter`` (restored after): it must fail; its output."""
    good = chapter.read_text()
    chapter.write_text(good + extra)
    bump(chapter)
    try:
        result = make(project, "html")
        assert result.returncode != 0
        return result.stdout + result.stderr
    finally:
        chapter.write_text(good)
        bump(chapter)


def test_a_value_the_chapter_did_not_glue_is_an_error(project: Path, first_build) -> None:
    """``{val}`key``` reads the chapter record its kernel wrote: a key no ``C.num`` gave fails the
    build with a line naming the key, and the last good site stays."""
    output = failed_build_with(project, project / "book" / "uses_nav.md", "\nAnd {val}`never_glued` more.\n")
    assert "never_glued" in output and "glued no value" in output, output[-3000:]
    assert "never_glued" not in (project / "_build" / "html" / "uses_nav.html").read_text()


def test_the_chapter_record_is_the_kernels(project: Path, first_build) -> None:
    """The record of uses_nav (written by its kernel's last cell) carries the value in SI and as
    printed; the index names it; plain.md, which glued nothing, has an empty record."""
    folder = project / "_build" / "stage" / ".chapter_records"
    index = json.loads((folder / "index.json").read_text())
    assert set(index) == NOTEBOOKS
    entry = json.loads((folder / f"{index['uses_nav']}.json").read_text())["values"]["horizon"]
    horizon_h = float((project / "data" / "scenario.toml").read_text()
                      .split("horizon_h")[1].split("=")[1].split()[0])
    assert entry["value"] == pytest.approx(horizon_h * 3600.0) and entry["si_unit"] == "s"
    assert entry["unit"] == "h" and entry["text"] == f"{horizon_h:g}"
    assert json.loads((folder / f"{index['plain']}.json").read_text()) == {}


def test_unresolved_reference_is_an_error(project: Path, first_build) -> None:
    output = failed_build_with(project, project / "book" / "plain.md", "\nSee {numref}`fig-does-not-exist`.\n")
    assert "fig-does-not-exist" in output, output[-3000:]


# --- the PDF in the site ------------------------------------------------------
