"""One compat module (book/_ext/compat.py) holds every use of another package's internals.

Oracles: the rules read off the source with ``ast`` (each shown to catch a
sample of what it forbids), and ``uv.lock``, whose pinned versions must lie
inside the ranges the compat module accepts, while a version outside makes
its guard fail with a line naming the package and the version.
"""

from __future__ import annotations

import ast
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book" / "_ext"))
import compat  # noqa: E402

COMPAT = ROOT / "book" / "_ext" / "compat.py"
PACKAGES = {"myst_nb", "jupyter_cache", "jupyter_book", "sphinx", "docutils", "sphinx_external_toc",
            "sphinx_book_theme", "sphinx_thebe", "myst_parser", "nbclient", "nbformat",
            "sphinx_multitoc_numbering", "sphinx_jupyterbook_latex", "cProfile", "pstats"}
DOCUMENTED = {"_exit"}  # os._exit: a documented public function of the standard library
SCANNED = sorted(p for d in ("book/_ext", "tools", "bench", ".ci", "nav") for p in (ROOT / d).rglob("*.py")
                 if p != COMPAT and "__pycache__" not in p.parts)


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _ours(trees: list[ast.AST]) -> set[str]:
    """Private names the project defines itself (functions, classes, attributes it assigns)."""
    out = set()
    for tree in trees:
        for n in ast.walk(tree):
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                out.add(n.name)
            elif isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store):
                out.add(n.attr)
            elif isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store):
                out.add(n.id)
    return {x for x in out if _private(x)}


def violations(tree: ast.AST, ours: set[str]) -> list[str]:
    """Uses of another package's internals in ``tree``: line and what."""
    found, imported = [], set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            for a in n.names:
                if a.name.split(".")[0] in PACKAGES:
                    imported.add((a.asname or a.name).split(".")[0])
                    if any(_private(p) for p in a.name.split(".")):
                        found.append(f"{n.lineno}: import of the private module {a.name}")
        elif isinstance(n, ast.ImportFrom) and (n.module or "").split(".")[0] in PACKAGES:
            imported.update(a.asname or a.name for a in n.names)
            if any(_private(p) for p in n.module.split(".")) or any(_private(a.name) for a in n.names):
                found.append(f"{n.lineno}: private import from {n.module}")
    for n in ast.walk(tree):
        if (isinstance(n, ast.Attribute) and _private(n.attr) and n.attr not in ours | DOCUMENTED
                and not (isinstance(n.value, ast.Name) and n.value.id in ("self", "cls"))):
            found.append(f"{n.lineno}: private attribute .{n.attr}")
        if (isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in ("getattr", "setattr", "hasattr")
                and len(n.args) > 1 and isinstance(n.args[1], ast.Constant) and isinstance(n.args[1].value, str)
                and _private(n.args[1].value) and n.args[1].value not in ours):
            found.append(f"{n.lineno}: {n.func.id}(..., {n.args[1].value!r})")
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id == "setattr" and n.args:
            base = n.args[0]
            while isinstance(base, ast.Attribute):
                base = base.value
            if isinstance(base, ast.Name) and base.id in imported:
                found.append(f"{n.lineno}: setattr on {base.id} (another package's object)")
        if isinstance(n, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
            for target in n.targets if isinstance(n, ast.Assign) else [n.target]:
                base = target
                while isinstance(base, ast.Attribute):
                    base = base.value
                if isinstance(target, ast.Attribute) and isinstance(base, ast.Name) and base.id in imported:
                    found.append(f"{n.lineno}: assignment to {ast.unparse(target)} (patches another package)")
    return found


def test_no_internals_outside_the_compat_module() -> None:
    trees = {p: ast.parse(p.read_text(encoding="utf-8")) for p in SCANNED}
    ours = _ours(list(trees.values()))
    bad = [f"{p.relative_to(ROOT)}:{v}" for p, t in trees.items() for v in violations(t, ours)]
    assert len(trees) > 60 and ROOT / "book" / "_ext" / "record.py" in trees
    assert not bad, "uses of another package's internals outside book/_ext/compat.py:\n" + "\n".join(bad)


@pytest.mark.parametrize("snippet", [
    "from sphinx.builders.html._assets import _JavaScript",
    "import myst_nb._private",
    "from sphinx.domains.std import StandardDomain\nStandardDomain._resolve_numref_xref(d, e)",
    "workers = getattr(pool, '_processes', None)",
    "from myst_nb.core.execute.cache import NotebookClientCache\nNotebookClientCache.start_client = f",
    "import jupyter_book.sphinx\njupyter_book.sphinx.build_sphinx = f",
    "from myst_nb.core.render import NbElementRenderer\nsetattr(NbElementRenderer, name, f)",
], ids=["private module", "private package module", "private attribute", "getattr string",
        "patched class", "patched module", "setattr"])
def test_the_rule_sees_each_kind_of_internal_use(snippet: str) -> None:
    assert violations(ast.parse(snippet), set()), snippet


def test_what_compat_itself_does_is_seen_by_the_rule() -> None:
    """Moved back out of compat.py, its own code would fail the layout test (6 of its 13
    touchpoints are visible to ``ast``: private names, getattr strings, patched imports; the
    others are public-looking names of internal objects: a configuration object, template context)."""
    assert len(violations(ast.parse(COMPAT.read_text(encoding="utf-8")), set())) >= 6


def _locked() -> dict[str, str]:
    lock = tomllib.loads((ROOT / "uv.lock").read_text(encoding="utf-8"))
    return {p["name"]: p["version"] for p in lock["package"] if "version" in p}


def test_the_locked_versions_are_inside_the_guarded_ranges() -> None:
    locked = _locked()
    for dist, (low, high) in compat.TESTED.items():
        if dist == "python":
            continue
        assert compat._key(low) <= compat._key(locked[dist]) < compat._key(high), (dist, locked[dist])
        compat.require(dist)  # and the environment of the tests has them


@pytest.mark.parametrize("dist", sorted(set(compat.TESTED) - {"python"}))
def test_a_version_outside_the_range_stops_with_its_name(dist: str, monkeypatch: pytest.MonkeyPatch) -> None:
    compat.require.cache_clear()
    monkeypatch.setattr(compat, "_version", lambda d: "99.0" if d == dist else compat.importlib.metadata.version(d))
    with pytest.raises(compat.IncompatibleVersion, match=rf"^{dist} 99\.0 is installed.*{dist} >="):
        compat.require(dist)
    compat.require.cache_clear()


def test_the_build_command_fails_with_one_line(monkeypatch: pytest.MonkeyPatch, capsys) -> None:
    compat.require.cache_clear()
    monkeypatch.setitem(compat.TESTED, "jupyter-book", ("0.1", "0.2"))
    assert compat.jupyter_book(["build", "book"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: jupyter-book 1.") and err.count("\n") == 1, err
    compat.require.cache_clear()
