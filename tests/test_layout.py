"""The layout of nav (issue 9): one concept per module, math apart from presentation, and
chapters that compute only through ``C.run`` (issue 22, step 2: ``CHAPTER_RULE``).

Oracles: the rules themselves, read off the source with ``ast``.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

NAV = Path(__file__).resolve().parents[1] / "nav"
MATH = sorted(p for p in NAV.rglob("*.py") if "book" not in p.relative_to(NAV).parts)
BOOK = sorted((NAV / "book").glob("*.py"))
# What each part of nav may import from nav (the rules of the subpackages' docstrings).
FOUNDATION = {"units"}
MAY_IMPORT = {
    "units": set(),
    "data": {"units", "data"},
    "model": {"units", "data", "model"},
    "memo": {"units", "data", "model", "memo"},
    "approach": {"units", "data", "model", "memo", "approach"},
    "report": {"units", "data", "model", "memo"},
    "studies": {"units", "data", "model", "memo", "approach", "report", "studies"},
    "capture": {"units", "data", "model", "approach", "capture"},
    "__main__": {"units", "data", "model", "memo", "approach", "report", "studies", "capture"},
    "__init__": set(),
}


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            mod = ("." * node.level) + (node.module or "")
            out.add(mod)
            out |= {f"{mod}.{a.name}" for a in node.names}
    return out


@pytest.mark.parametrize("path", MATH, ids=lambda p: p.name)
def test_math_modules_import_neither_matplotlib_nor_the_presentation_layer(path):
    bad = {m for m in _imports(path) if m.startswith("matplotlib") or m.startswith(".book") or "nav.book" in m
           or m == "pandas"}
    assert not bad, bad


@pytest.mark.parametrize("path", MATH + BOOK, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_module_and_function_sizes(path):
    """No module over 500 lines, no function over 60 (nav/data/__init__.py is split by another change)."""
    text = path.read_text()
    if path.name != "data.py":
        assert len(text.splitlines()) <= 500
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            assert node.end_lineno - node.lineno + 1 <= 60, node.name


def _part(path: Path) -> str:
    rel = path.relative_to(NAV).parts
    return rel[0] if len(rel) > 1 else path.stem


def _nav_parts_imported(text: str, rel: tuple[str, ...]) -> set[str]:
    """The parts of nav (subpackage or top-level module) that the module at ``nav/<rel>`` imports,
    absolute or relative."""
    out = set()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = rel[:-1][: len(rel) - node.level]
            names = list(base) + (node.module.split(".") if node.module else [])
            out.add(names[0] if names else None)
            if not names:
                out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "nav":
            parts = node.module.split(".")
            out |= {parts[1]} if len(parts) > 1 else {a.name for a in node.names}
        elif isinstance(node, ast.Import):
            out |= {a.name.split(".")[1] for a in node.names if a.name.startswith("nav.")}
    return out - {None}


@pytest.mark.parametrize("path", MATH, ids=lambda p: p.relative_to(NAV).as_posix())
def test_each_part_of_nav_imports_only_what_its_docstring_allows(path):
    """Oracle: the layering stated in the subpackages' ``__init__`` docstrings (units < data <
    model < memo < approach, report; studies and capture above them; nothing below the book
    imports it)."""
    part = _part(path)
    assert part in MAY_IMPORT, f"{path}: a new part of nav needs its rule here and in its __init__ docstring"
    bad = _nav_parts_imported(path.read_text(), path.relative_to(NAV).parts) - MAY_IMPORT[part] - {part}
    assert not bad, f"{path.relative_to(NAV)} imports {sorted(bad)}"


def test_the_layering_rule_catches_a_wrong_import():
    """The rule is not vacuous: a model module importing the approach physics (absolute) or the
    memo (relative) is seen, and a sibling import is its own part."""
    text = "from nav.approach import kepler\nfrom ..memo import errata\nfrom . import attitude\nimport nav.data\n"
    assert _nav_parts_imported(text, ("model", "x.py")) == {"approach", "memo", "model", "data"}
    assert {"approach", "memo"} <= _nav_parts_imported(text, ("model", "x.py")) - MAY_IMPORT["model"]


def test_every_subpackage_says_what_belongs_there_and_what_it_may_import():
    for init in sorted(NAV.glob("*/__init__.py")):
        doc = ast.get_docstring(ast.parse(init.read_text())) or ""
        assert "May import" in doc and len(doc.split("\n\n")[0]) > 20, init


def test_no_pyplot_in_the_presentation_layer():
    for path in BOOK:
        assert "matplotlib.pyplot" not in _imports(path), path.name


def test_errata_rules_are_small():
    """Each errata / convention / reading-note rule of the registry (``nav.memo.errata.RULES``,
    read off its source) is well under 40 lines."""
    tree = ast.parse((NAV / "memo" / "errata.py").read_text())
    rules_node = next(n for n in tree.body if isinstance(n, ast.AnnAssign) and getattr(n.target, "id", "") == "RULES")
    names = {e.attr if isinstance(e, ast.Attribute) else e.id for e in rules_node.value.elts}
    rules = [n for name in ("errata.py", "convention_notes.py", "reading_notes.py")
             for n in ast.parse((NAV / "memo" / name).read_text()).body if isinstance(n, ast.FunctionDef)
             and n.name in names]
    assert len(rules) == len(names) >= 15
    assert max(n.end_lineno - n.lineno + 1 for n in rules) < 40


# --- issue 22 step 2: the presentation layer computes nothing ---------------------------------
BOOK_MAY_CALL = ("nav.data", "nav.book")
"""The nav modules whose functions nav.book may call: the data layer (``nav.data.load``, the
read recorder ``nav.data.lineage``: no math) and itself. Everything else of nav is math: a
builder gets its results from the chapter (``C.run(nav_function, ...)``), so the provenance of
a figure or table is the function given to ``C.run`` (``nav.book.trace``)."""


def _nav_callees(source: str) -> list[tuple[int, str]]:
    """``(line, "nav.module.name")`` of every call in ``source`` whose callee is, by its
    imports, a name of a nav module: ``f(...)`` after ``from nav.m import f``, ``m.f(...)``
    after ``from nav import m`` / ``import nav.m as m``, ``m.sub.f(...)``. A name is resolved
    by the imports of the module and of the function the call is in, minus that function's
    parameters and assignments (a local ``data`` is not ``nav.data``). Classes count as
    callees too: constructing a result is computing it (the rule allows none outside
    ``BOOK_MAY_CALL``)."""
    tree = ast.parse(source)

    def bindings(node: ast.AST, package: str = "nav.book") -> dict[str, str]:
        out: dict[str, str] = {}
        for sub in ast.walk(node):
            if isinstance(sub, ast.Import):
                for a in sub.names:
                    if a.name.split(".")[0] == "nav":
                        out[a.asname or "nav"] = a.name if a.asname else "nav"
            elif isinstance(sub, ast.ImportFrom):
                base = sub.module or ""
                if sub.level:
                    base = package + ("." + base if base else "")
                if base.split(".")[0] == "nav":
                    for a in sub.names:
                        out[a.asname or a.name] = f"{base}.{a.name}"
        return out

    def locals_of(fn: ast.AST) -> set[str]:
        names = {a.arg for a in ast.walk(fn) if isinstance(a, ast.arg)}
        names |= {n.id for n in ast.walk(fn) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
        return names


    top = {k: v for k, v in bindings(ast.Module(body=[s for s in tree.body if isinstance(s, (ast.Import, ast.ImportFrom))],
                                                type_ignores=[])).items()}
    found = []
    scopes = [(tree, top)] + [(fn, {**{k: v for k, v in top.items() if k not in locals_of(fn)}, **bindings(fn)})
                              for fn in ast.walk(tree) if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef))]
    seen: set[int] = set()
    for scope, names in reversed(scopes):  # innermost function first: its bindings win
        for call in ast.walk(scope):
            if not isinstance(call, ast.Call) or id(call) in seen:
                continue
            seen.add(id(call))
            parts = _dotted(call.func)
            if parts and parts[0] in names:
                found.append((call.lineno, ".".join([names[parts[0]], *parts[1:]])))
    return sorted(found)


def _refused(source: str) -> list[str]:
    return [f"line {line}: {name}" for line, name in _nav_callees(source)
            if not any(name == m or name.startswith(m + ".") for m in BOOK_MAY_CALL)]


@pytest.mark.parametrize("path", BOOK, ids=lambda p: p.name)
def test_the_presentation_layer_calls_no_nav_math(path):
    refused = _refused(path.read_text())
    assert not refused, f"nav/book/{path.name} calls nav math (give the builder a C.run result instead): {refused}"


def test_the_presentation_rule_sees_a_call_into_nav_math():
    source = '''
from nav.model import budget
from nav.memo.conventions import allan_curves
import nav.report as rep
from nav import data, units
from . import fmt

def builder(A, g):
    c = allan_curves(A, g)
    s = budget.attitude_shares(1, 2, 3, 4, 5)
    x = units.to_micro_g(1.0)
    return rep.translation_summary(1, 2), fmt.number(c), data.load()

def shadowed(data):
    return data.items()
'''
    assert _refused(source) == ["line 9: nav.memo.conventions.allan_curves", "line 10: nav.model.budget.attitude_shares",
                                "line 11: nav.units.to_micro_g", "line 12: nav.report.translation_summary"]


# --- issue 22 step 2: chapters compute only through C.run -------------------------------------
CHAPTER_RULE = """A chapter (``book/ch*.md`` and the front page ``book/index.md``) is narrative over nav
calls: every number it glues is computed by a nav function it gives to
``C.run(nav_function, ...)``, and the chapter itself only picks fields of the results and
hands them to the chapter helper ``C``. Read off the code cells with ``ast`` (all cells of a
chapter as one module, at their lines of the file), the rule refuses

* a call of a nav math function (any name of nav outside ``PRESENTATION``, resolved through
  the cells' imports: ``from nav.approach import x``, ``import nav.model.foo as F``,
  ``from nav import units``) anywhere but as the first argument of ``C.run``, which must be
  such a function, named through the imports and given, not called (not a lambda, not a
  method of a result);
* a call of anything else that is not on the allow-list below: a method of a result
  (``R.attitude_share(...)``, ``B.of(...).max()``), a reduction (``max``, ``min``, ``sum``,
  ``sorted``, ``abs``), a class of another library (``Path(...)``);
* arithmetic anywhere (``+ - * / ** %``, a unary minus) but the joining of texts (an operand
  is a string literal, an f-string or a choice of texts), and a comparison with a float
  literal (a threshold: it belongs to nav, beside the number it judges);
* in the value argument of ``C.num``, ``C.nums``, ``C.axes``, ``C.per_gyro``, ``C.span`` and
  ``C.gyro_list``, besides: ``and``/``or``, a conditional expression, a comparison, or any
  call but ``C.run(...)``, a shaping builtin and a view method. A value is a name, a field
  (``res.field``, a property of a result included), an item (``res.map["key"]``, ``v[0]``),
  a literal, a display or comprehension of those, or a ``lambda g: g.field`` of a gyro.

The allow-list (what is presentation, not computation):

``PRESENTATION``       calls of ``nav.book.*`` (the presentation layer: ``test_the_presentation_
                       layer_calls_no_nav_math`` proves it calls no nav math) and ``nav.data.*`` (the data layer: loading
                       and validating ``data/``, no computation beyond the SI conversion of a spec)
``C.<method>``         the chapter helper's methods (``C = nav.book.chapter.start()``), ``C.span``,
                       ``C.per_gyro``, ``C.gyro_list`` included (presentation of a mapping)
``SHAPING_BUILTINS``   builtins that build or walk a mapping or a sequence, or count it
``SHAPING_METHODS``    ``VIEW_METHODS`` (of a mapping, the flat view of an array) and the text
                       methods of a string
local functions        a function the chapter itself defines (its body is held to the same rule)
comparisons            of texts (``e == "separation"``) and of integers (``len(x) == 1``:
                       grammar, singular or plural)"""

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "book").glob("ch*.md")) + [ROOT / "book" / "index.md"]

PRESENTATION = ("nav.book", "nav.data")
"""Modules of nav a chapter may call outside ``C.run``: presentation and data loading."""
SHAPING_BUILTINS = frozenset({"dict", "list", "tuple", "zip", "enumerate", "len", "range", "str"})
"""Builtins that build or walk a mapping or a sequence, or count it (``len(A.gyros)``); not
``max``/``min``/``sum``/``sorted``/``abs``/``round``/``float``/``int``: those compute."""
VIEW_METHODS = frozenset({"items", "values", "keys", "ravel"})
"""Methods of a value that only view it: of a mapping (``items``, ``values``, ``keys``) and the
flat view of an array (``ravel``, e.g. a grid's values given to ``C.span``)."""
SHAPING_METHODS = VIEW_METHODS | {"replace", "join", "format"}
"""Methods of a value a chapter may call: the views, and the text methods of a string
(``replace``, ``join``, ``format``)."""
VALUE_ARGUMENT = {"num": 1, "nums": 0, "axes": 1, "per_gyro": 1, "span": 2, "gyro_list": 1}
"""Position of the value argument of each gluing method of ``C`` (``value``, ``values``)."""
VALUE_KEYWORD = {"num": "value", "nums": "values", "axes": "values", "per_gyro": "values", "span": "values",
                 "gyro_list": "values"}
CHAPTER_HELPER = "nav.book.chapter.start"


def code_cells(markdown: str) -> list[tuple[int, str]]:
    """``(line of the cell's first code line in the file, source)`` of every ``{code-cell}``
    of a MyST notebook, its ``:option:`` lines (and a ``---`` options block) left out as
    blank lines, so that line numbers stay those of the file."""
    cells, lines, i = [], markdown.splitlines(), 0
    while i < len(lines):
        if lines[i].startswith("```{code-cell}"):
            start, body, i = i + 2, [], i + 1
            in_yaml = i < len(lines) and lines[i].strip() == "---"
            while i < len(lines) and not lines[i].startswith("```"):
                line = lines[i]
                if in_yaml:
                    in_yaml = not (line.strip() == "---" and body)
                    body.append("")
                elif not body or all(not b for b in body):
                    body.append("" if re.match(r"^:\w[\w-]*:", line) else line)
                else:
                    body.append(line)
                i += 1
            cells.append((start, "\n".join(body)))
        i += 1
    return cells


@dataclass(frozen=True)
class Refusal:
    line: int
    what: str

    def __str__(self) -> str:
        return f"line {self.line}: {self.what}"


def _bindings(tree: ast.AST) -> dict[str, str]:
    """Name -> the dotted nav name it is bound to by an import (``nav`` for ``import nav.x``)."""
    out: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                out[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom):
            for a in node.names:
                out[a.asname or a.name] = f"{node.module}.{a.name}"
    return out


def _dotted(node: ast.AST) -> list[str] | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    return [node.id, *reversed(parts)] if isinstance(node, ast.Name) else None


class _Rule:
    """The checks of the module docstring over one chapter's cells (one ``ast`` tree)."""

    def __init__(self, tree: ast.Module) -> None:
        self.imports = _bindings(tree)
        self.local_functions = {n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}
        self.helpers = {t.id for n in ast.walk(tree) if isinstance(n, ast.Assign) and isinstance(n.value, ast.Call)
                        and self.resolve(n.value.func) == CHAPTER_HELPER for t in n.targets if isinstance(t, ast.Name)}
        self.refused: list[Refusal] = []
        self.given: set[int] = set()  # ids of the first arguments of C.run
        self.tree = tree

    def resolve(self, func: ast.AST) -> str | None:
        """The dotted name of ``func`` when its root is an imported name, else None."""
        parts = _dotted(func)
        if parts and parts[0] in self.imports:
            return ".".join([self.imports[parts[0]], *parts[1:]])
        return None

    def helper_method(self, func: ast.AST) -> str | None:
        parts = _dotted(func)
        return parts[1] if parts and len(parts) == 2 and parts[0] in self.helpers else None

    def check(self) -> list[Refusal]:
        for node in ast.walk(self.tree):
            if isinstance(node, ast.Call):
                self.call(node)
            elif isinstance(node, (ast.BinOp, ast.UnaryOp, ast.Compare)):
                self.arithmetic(node)
        return sorted(set(self.refused), key=lambda r: (r.line, r.what))

    def refuse(self, node: ast.AST, what: str) -> None:
        self.refused.append(Refusal(node.lineno, what))

    def call(self, node: ast.Call) -> None:
        method = self.helper_method(node.func)
        if method is not None:
            self.helper_call(node, method)
            return
        name = self.resolve(node.func)
        if name is not None:
            if name.startswith("nav.") and not name.startswith(tuple(p + "." for p in PRESENTATION)):
                self.refuse(node, f"{name}(...) called outside C.run (give it to C.run)")
            elif not name.startswith("nav."):
                self.refuse(node, f"{name}(...) is not presentation")
            return
        if isinstance(node.func, ast.Name):
            if node.func.id not in SHAPING_BUILTINS | self.local_functions:
                self.refuse(node, f"{node.func.id}(...) computes (move it into nav)")
        elif isinstance(node.func, ast.Attribute) and node.func.attr not in SHAPING_METHODS:
            self.refuse(node, f".{node.func.attr}(...) of a result computes (move it into nav)")

    def arithmetic(self, node: ast.AST) -> None:
        """Arithmetic anywhere in the cells: numbers are nav's, a threshold too."""
        if isinstance(node, ast.BinOp) and not (_stringy(node.left) or _stringy(node.right)):
            self.refuse(node, f"arithmetic {ast.unparse(node)[:60]} (move it into nav)")
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)) \
                and not isinstance(node.operand, ast.Constant):
            self.refuse(node, f"arithmetic {ast.unparse(node)[:60]} (move it into nav)")
        elif isinstance(node, ast.Compare) and any(isinstance(c, ast.Constant) and isinstance(c.value, float)
                                                   for c in (node.left, *node.comparators)):
            self.refuse(node, f"threshold {ast.unparse(node)[:60]} (a threshold is nav's)")

    def helper_call(self, node: ast.Call, method: str) -> None:
        if method == "run":
            fn = node.args[0] if node.args else None
            if fn is None or not (self.resolve(fn) or "").startswith("nav."):
                self.refuse(node, "C.run's first argument must be a nav function named through the imports, "
                                  "given (not called)")
            return
        if method not in VALUE_ARGUMENT:
            return
        pos, kw = VALUE_ARGUMENT[method], VALUE_KEYWORD[method]
        values = [node.args[pos]] if len(node.args) > pos else [k.value for k in node.keywords if k.arg == kw]
        for value in values:
            bad = self.not_plain(value)
            if bad is not None:
                self.refuse(bad, f"C.{method}'s value computes ({type(bad).__name__}: {ast.unparse(bad)[:60]})")

    def not_plain(self, node: ast.AST) -> ast.AST | None:
        """The first part of a value argument that computes, or None (module docstring)."""
        if isinstance(node, (ast.Constant, ast.Name, ast.JoinedStr)):
            return None
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant):
            return None
        if isinstance(node, ast.Attribute):
            return self.not_plain(node.value)
        if isinstance(node, ast.Starred):
            return self.not_plain(node.value)
        if isinstance(node, ast.Subscript):
            return self.not_plain(node.value) or self.not_plain(node.slice)
        if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
            return next((b for b in map(self.not_plain, node.elts) if b is not None), None)
        if isinstance(node, ast.Dict):
            return next((b for b in map(self.not_plain, [*node.keys, *node.values]) if b is not None), None)
        if isinstance(node, (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp)):
            parts = [node.key, node.value] if isinstance(node, ast.DictComp) else [node.elt]
            parts += [p for g in node.generators for p in (g.iter, *g.ifs)]
            return next((b for b in map(self.not_plain, parts) if b is not None), None)
        if isinstance(node, ast.Lambda):
            return self.not_plain(node.body)
        if isinstance(node, ast.Call):
            if self.helper_method(node.func) == "run":
                return None
            if isinstance(node.func, ast.Name) and node.func.id in SHAPING_BUILTINS and not node.keywords:
                return next((b for b in map(self.not_plain, node.args) if b is not None), None)
            if isinstance(node.func, ast.Attribute) and node.func.attr in VIEW_METHODS:
                return self.not_plain(node.func.value)
        return node


def _stringy(node: ast.AST) -> bool:
    """A text: a string literal, an f-string, or a choice or a join of texts."""
    if isinstance(node, ast.Constant):
        return isinstance(node.value, str)
    if isinstance(node, ast.JoinedStr):
        return True
    if isinstance(node, ast.IfExp):
        return _stringy(node.body) or _stringy(node.orelse)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        return _stringy(node.left) or _stringy(node.right)
    return False


def refusals(source: str) -> list[Refusal]:
    """What the rule refuses in the code of one chapter (its cells joined in order)."""
    return _Rule(ast.parse(source)).check()


def chapter_source_of(markdown: str) -> str:
    """The cells of a MyST notebook as one module, each at its own lines of the file."""
    lines: list[str] = []
    for start, source in code_cells(markdown):
        lines += [""] * (start - 1 - len(lines)) + source.splitlines()
    return "\n".join(lines) + "\n"


def chapter_source(path: Path) -> str:
    """``chapter_source_of`` a chapter file."""
    return chapter_source_of(path.read_text())


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_chapters_compute_only_through_c_run(path):
    refused = refusals(chapter_source(path))
    assert not refused, f"{path.name} computes outside C.run:\n" + "\n".join(map(str, refused))


SYNTHETIC = '''\
import nav.book.chapter
import nav.model.budget as B
from nav import report, units
from nav.book import claims, fmt

C = nav.book.chapter.start()
A, R = C.A, C.R
b = C.run(B.attitude_budget, A)
ok = C.run(report.attitude_sigma_rad, R)
C.per_gyro("ok", ok, "deg", 3)
C.per_gyro("ok_field", lambda g: g.bias_stability_interval_s, "h", 3)
C.nums({f"n_{k}": len(v) for k, v in ok.items()}, "", 2)
C.text("ok_text", fmt.short_name(A.star_tracker.name) + " leads" if claims.leads_everywhere("q2", b) else "")
C.num("bad_max", max(ok.values()), "deg", 3)
C.num("bad_ratio", R.with_imu.position_rss_m / R.perfect_imu.position_rss_m, "", 3)
x = B.attitude_budget(A)
C.span("lo", "hi", b.of("q2"), "%", 3)
C.num("bad_units", units.to_micro_g(1e-5), "", 3)
C.run(lambda: 1.0)
C.text("bad_threshold", "small" if ok["a"] < 0.1 else "large")
C.num("bad_neg", -R.t_s, "h", 3)
C.run(R.attitude_share, "q2")
'''


def test_the_chapter_rule_sees_each_kind_of_computation():
    """The rule is not vacuous: a synthetic cell with one computation of each kind (a
    reduction and arithmetic in a value, a nav call outside ``C.run``, a method of a result,
    a unit conversion, a lambda or a result's method given to ``C.run``, a threshold, a
    negation) is refused line
    by line, and its presentation (C.run results, fields, a lambda of a gyro's field, a
    mapping comprehension with ``len``, nav.book calls, text joins) is not."""
    got = [(r.line, r.what.split(" ")[0]) for r in refusals(SYNTHETIC)]
    lines = {line for line, _ in got}
    assert lines == {14, 15, 16, 17, 18, 19, 20, 21, 22}, got
    assert (14, "max(...)") in got and (14, "C.num's") in got and (15, "arithmetic") in got
    assert (16, "nav.model.budget.attitude_budget(...)") in got
    assert (17, ".of(...)") in got and (18, "nav.units.to_micro_g(...)") in got
    assert (19, "C.run's") in got and (20, "threshold") in got and (21, "arithmetic") in got
    assert (22, "C.run's") in got  # a method of a result given to C.run is not a nav function


def test_the_chapter_rule_resolves_names_through_the_cells_imports():
    """``import nav.x.y as N``, ``from nav.x import y as N``, ``from nav import y``, and
    ``import nav.x`` with a dotted call all name the nav function called; a name the
    chapter binds itself is a value, not a module."""
    source = ("import nav.model.attitude as AT\nfrom nav.studies import trade as TR\nfrom nav import report\n"
              "import nav.memo.prints\nAT.sigma(1)\nTR.position_rss(2)\nreport.horizon_results(3)\n"
              "nav.memo.prints.round_sig(1.0, 2)\nreport = {}\n")
    assert [r.what.split("(")[0] for r in refusals(source)] == [
        "nav.model.attitude.sigma", "nav.studies.trade.position_rss", "nav.report.horizon_results",
        "nav.memo.prints.round_sig"]


def test_code_cells_keep_the_lines_of_the_file():
    """Oracle: a hand-made MyST notebook; the options of a cell are not code, and each
    code line keeps its line number of the file (a refusal names the chapter's line)."""
    md = "# T\n\n```{code-cell} ipython3\n:tags: [remove-cell]\nx = 1\n```\n\ntext\n\n" \
         "```{code-cell} ipython3\n---\ntags: [hide-input]\n---\nmax([x])\n```\n"
    cells = code_cells(md)
    assert [(start, src.strip()) for start, src in cells] == [(4, "x = 1"), (11, "max([x])")]
    assert chapter_source_of(md).splitlines()[13] == "max([x])"  # line 14 of the file
    assert [r.line for r in refusals(chapter_source_of(md))] == [14]


def test_every_chapter_has_code_cells():
    """Every chapter is an executable notebook: the rule has code to read in each (a parser
    that found none would pass every chapter)."""
    for path in CHAPTERS:
        text = path.read_text()
        assert len(code_cells(text)) == text.count("```{code-cell}") > 0, path.name
