#!/usr/bin/env python3
"""``make diff`` / ``make diff-check``: what changed since another revision.

Compares the results record of this build (``_build/html/record.json``, made
by ``make html``) with the record of ``--base`` (default: the latest release
tag before HEAD, else ``HEAD~1``), built or reused by ``tools/records.py``.

* prints the summary: changed / unchanged / added / removed values, the
  changed assumptions of ``data/``, the largest changes first;
* ``make diff`` also writes the page "Changes since <base>"
  (``book/_changes.md``, not tracked) and rebuilds the HTML with it
  (``--pdf``: and the PDF, as an appendix); exit status 0;
* ``--check`` (``make diff-check``): no page; exit status 1 when a value, a
  table cell, a ``nav report`` result or a figure curve changed by more
  than ``--rtol`` (default 1e-9).

A base revision this clone does not have (a shallow clone) is one line on
stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare as cmp  # noqa: E402
import records  # noqa: E402
from records import ROOT, record_reader  # noqa: E402

PAGE = ROOT / "book" / "_changes.md"
FIG_DIR = ROOT / "book" / "_changes_files"
SHOW = 15


def fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return "—" if value is None else str(value)


def fmt_rel(rel: float | None) -> str:
    if rel is None:
        return "changed"
    return "new (was 0)" if rel == float("inf") else f"{100 * rel:+.3g} %"


def summary(d: cmp.Diff, base: dict, new: dict, rtol: float) -> str:
    lines = [f"==> changes since {base['revision']} ({base['commit']}) in this build ({new.get('commit', '')}):",
             f"  values: {len(d.changed)} changed, {d.unchanged} unchanged, {len(d.added)} added, "
             f"{len(d.removed)} removed (relative tolerance {rtol:g})"]
    for c in d.data:
        lines.append(f"  data/ {c.key}: {fmt(c.old)} -> {fmt(c.new)}")
    for c in d.changed[:SHOW]:
        where = ", ".join(c.where[:3])
        lines.append(f"  {fmt_rel(c.rel):>12}  {c.key}: {fmt(c.old)} -> {fmt(c.new)}"
                     + (f" {c.unit}" if c.unit else "") + (f"  [{where}]" if where else ""))
    if len(d.changed) > SHOW:
        lines.append(f"  ... and {len(d.changed) - SHOW} more")
    cells = sum(len(v) for v in d.cells.values())
    if cells:
        lines.append(f"  table cells: {cells} changed in " + ", ".join(k for k, v in d.cells.items() if v))
    if d.report:
        lines.append(f"  nav report: {len(d.report)} results changed")
    for label, worst in d.curves.items():
        lines.append(f"  figure {label}: curves changed (largest relative change {fmt_rel(worst)})")
    return "\n".join(lines)


def _esc(text: Any) -> str:
    return (fmt(text).replace("|", "\\|").replace("`", "'").replace("{", "\\{").replace("}", "\\}")
            .replace("$", "\\$").replace("*", "\\*").replace("_", "\\_"))


def _table(headers: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(headers) + " |", "|" + " --- |" * len(headers)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out + [""]


def _figures(d: cmp.Diff, base: dict, new: dict) -> list[str]:
    """Overlay of the two revisions' curves of each figure both records hold."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = []
    FIG_DIR.mkdir(parents=True, exist_ok=True)
    for label in sorted(set(base.get("figures", {})) & set(new.get("figures", {}))):
        old_c, new_c = base["figures"][label].get("curves"), new["figures"][label].get("curves")
        if not old_c or not new_c:
            continue
        fig, ax = plt.subplots(figsize=(6.5, 3.6))
        for c in new_c:
            if len(c["x"]) > 1:
                ax.loglog(c["x"], c["y"], lw=1.2, label=None if c["label"].startswith("_") else c["label"])
        for c in old_c:
            if len(c["x"]) > 1:
                ax.loglog(c["x"], c["y"], "k--", lw=0.8)
        ax.set_xlabel("x as drawn (new: solid, " + base["revision"] + ": dashed)")
        if any(not str(line.get_label()).startswith("_") for line in ax.get_lines()):
            ax.legend(fontsize=7)
        for ext in ("svg", "pdf"):
            fig.savefig(FIG_DIR / f"{label}.{ext}", metadata={"Date": None} if ext == "svg" else
                        {"CreationDate": None})
        plt.close(fig)
        state = f"changed by up to {fmt_rel(d.curves[label])}" if label in d.curves else "unchanged"
        out += [f"```{{figure}} _changes_files/{label}.*", f":name: changes-{label}", "",
                f"The curves of {{numref}}`{label}`: this build (solid) and {base['revision']} "
                f"(dashed); {state}.", "```", ""]
    return out


def page(d: cmp.Diff, base: dict, new: dict, rtol: float) -> str:
    stamp = new.get("commit", "")
    lines = [f"<!-- sources-digest {record_reader.sources_digest(ROOT, stamp)} -->",
             "<!-- written by make diff (tools/diff.py); not a source file -->", "",
             f"# Changes since {base['revision']}", "",
             f"This build (commit `{stamp}`) against revision `{base['revision']}` (commit "
             f"`{base['commit']}`): {len(d.changed)} values changed by more than {rtol:g} (relative), "
             f"{d.unchanged} unchanged, {len(d.added)} added, {len(d.removed)} removed.", ""]
    lines += ["## Assumptions changed", ""]
    lines += _table(["data file: field", base["revision"], "this build"],
                    [[_esc(c.key), _esc(c.old), _esc(c.new)] for c in d.data]) if d.data else ["None.", ""]
    lines += ["## Values changed", ""]
    chapters = new.get("chapters", {})
    by_chapter: dict[str, list[cmp.Change]] = {}
    for c in d.changed:
        by_chapter.setdefault(c.chapter, []).append(c)
    for doc in sorted(by_chapter, key=lambda x: list(chapters).index(x) if x in chapters else 99):
        title = f"{{doc}}`{doc}`" if doc in chapters else doc
        lines += [f"### {chapters.get(doc, doc)}", "", f"In {title}:", ""]
        lines += _table(["value", "where", base["revision"], "this build", "change"],
                        [[f"`{c.key.split('::')[-1]}`", _esc(", ".join(c.where)), _esc(c.old),
                          _esc(c.new) + (f" {c.unit}" if c.unit else ""), fmt_rel(c.rel)]
                         for c in by_chapter[doc]])
    if not d.changed:
        lines += ["None.", ""]
    for title, keys in (("Values added", d.added), ("Values removed", d.removed)):
        if keys:
            lines += [f"## {title}", ""] + [f"- `{k}`" for k in keys] + [""]
    tables = {k: v for k, v in d.cells.items() if v}
    if tables:
        lines += ["## Table cells changed", ""]
        for label, changes in tables.items():
            ref = f"{{numref}}`{label}`" if label in new.get("tables", {}) and not label.startswith(
                tuple(new.get("chapters", {}))) else label
            lines += [f"In {ref}:", ""]
            lines += _table(["cell", base["revision"], "this build", "change"],
                            [[_esc(c.key), _esc(c.old), _esc(c.new), fmt_rel(c.rel)] for c in changes])
    lines += ["## Figures", ""] + (_figures(d, base, new) or ["No figure curves recorded in both revisions.", ""])
    return "\n".join(lines).rstrip() + "\n"


def data_reader(base_sha: str):
    def read(side: str, path: str) -> str | None:
        if side == "new":
            p = ROOT / path
            return p.read_text(encoding="utf-8") if p.is_file() else None
        text = records.git("show", f"{base_sha}:{path}", check=False)
        return text or None
    return read


def make(*targets: str, **env: str) -> None:
    subprocess.run(["make", *targets], cwd=ROOT, check=True, env={**os.environ, **env})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="")
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--check", action="store_true", help="exit 1 on a change larger than rtol; no page")
    parser.add_argument("--pdf", action="store_true", help="also put the page into the PDF (appendix)")
    parser.add_argument("--json", type=Path, help="also write the comparison as JSON here")
    args = parser.parse_args(argv)
    base_rev = args.base or records.default_base()
    try:
        base_sha = records.resolve(base_rev)
    except records.NoRevision as exc:
        print(f"make diff: {exc}", file=sys.stderr)
        return 2
    current = json.loads((ROOT / "_build" / "html" / "record.json").read_text(encoding="utf-8"))
    records.cache_put(current)
    base = records.record_of(base_rev)
    d = cmp.compare(base, current, args.rtol, data_reader(base_sha))
    print(summary(d, base, current, args.rtol))
    if args.json:
        args.json.write_text(json.dumps({"base": base_rev, "changed": [c.__dict__ for c in d.changed],
                                         "unchanged": d.unchanged, "added": d.added, "removed": d.removed,
                                         "data": [c.__dict__ for c in d.data]}, indent=1, default=str) + "\n")
    if args.check:
        return 1 if d.any_change else 0
    PAGE.write_text(page(d, base, current, args.rtol), encoding="utf-8")
    make("html")
    if args.pdf:
        make("pdf", BOOK_CHANGES_PDF="1")
    print(f"==> page: _build/html/_changes.html" + (" (and the PDF's appendix)" if args.pdf else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
