#!/usr/bin/env python3
"""Benchmark of the build (``make bench``).

In a scratch copy of the repository (``.venv`` shared through a symlink):

1. cold ``make``: HTML + PDF from nothing, every chapter executed;
2. no-op ``make``: nothing changed, must not start Sphinx;
3. one-chapter prose edit: a sentence appended to ``book/ch4_comments.md``,
   then ``make`` (re-reads that chapter, executes nothing, rebuilds the PDF);

then the nav kernel benchmark ``bench/bench_nav.py --json`` when present.
Prints a table against the goals (cold <= 90 s, no-op <= 1 s, one-chapter
edit <= 25 % of cold) and writes everything as JSON with ``--json OUT``.

Exit status 0 when every build succeeded (goals missed are reported, and
fail the run only with ``--strict``); 1 when a build failed.

Usage: .venv/bin/python bench/bench_build.py [--json OUT] [--keep] [--strict] [--no-nav]
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scratch import ROOT, clean_env, git_commit, make, scratch_repo  # noqa: E402

GOAL_COLD_S = 90.0
GOAL_NOOP_S = 1.0
GOAL_EDIT_FRACTION = 0.25
EDITED_CHAPTER = Path("book/ch4_comments.md")
SENTENCE = "\nThis sentence was appended by the build benchmark to time a prose-only edit.\n"
ERROR_WORD = re.compile(r"(?<!\w)(error|Error|ERROR|Traceback)(?!\w)")
EXECUTED = re.compile(r"([\w.-]+\.md): Executed notebook in ([0-9.]+) seconds")
PHASES = {
    "==> checking data/": "check data",
    "==> building HTML": "html",
    "==> publishing": "publish html",
    "==> building PDF": "pdf",
}


def run_make(repo: Path, label: str) -> dict[str, Any]:
    """Time one ``make``; split it into phases by its ``==>`` lines."""
    marks: list[tuple[float, str]] = []

    def show(t: float, line: str) -> None:
        for prefix, phase in PHASES.items():
            if line.startswith(prefix):
                marks.append((t, phase))
        if line.startswith("==>") or ERROR_WORD.search(line):
            print(f"  [{label} {t:6.1f}s] {line.strip()}", flush=True)

    rc, seconds, lines = make(repo, on_line=show)
    phases: dict[str, float] = {}
    for (t, phase), nxt in zip(marks, marks[1:] + [(seconds, "")]):
        phases[phase] = phases.get(phase, 0.0) + (nxt[0] - t)
    executed = sorted({ln.split(":")[0].rsplit("/", 1)[-1] for _, ln in lines
                       if "Executing notebook" in ln})
    execution_s = {}
    for _, ln in lines:
        m = EXECUTED.search(ln)
        if m:
            execution_s[m.group(1)] = float(m.group(2))
    result = {
        "seconds": round(seconds, 3),
        "exit": rc,
        "sphinx_started": any(p in ("html", "pdf") for _, p in marks),
        "executed": executed,
        "execution_s": execution_s,
        "phases_s": {k: round(v, 3) for k, v in phases.items()},
    }
    if rc != 0:
        result["log_tail"] = [ln for _, ln in lines[-40:]]
    return result


def nav_benchmark() -> dict[str, Any]:
    script = ROOT / "bench" / "bench_nav.py"
    if not script.exists():
        return {"skipped": "bench/bench_nav.py not present"}
    py = ROOT / ".venv" / "bin" / "python"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "nav.json"
        t0 = time.perf_counter()
        proc = subprocess.run([str(py if py.exists() else sys.executable), str(script), "--json", str(out)],
                              cwd=ROOT, env=clean_env(PYTHONPATH=str(ROOT)), capture_output=True,
                              text=True, timeout=1800)
        seconds = time.perf_counter() - t0
        if proc.returncode != 0 or not out.exists():
            return {"error": f"bench_nav.py exit {proc.returncode}", "stderr": proc.stderr[-2000:]}
        res = json.loads(out.read_text())
    print(proc.stdout.rstrip())
    return {"seconds": round(seconds, 3), "results": res}


def table(rows: list[tuple[str, float | None, str, bool | None]]) -> str:
    w = max([34] + [len(r[0]) for r in rows])
    out = [f"{'step':<{w}} {'seconds':>9}  {'goal':<26} {'met':<4}", "-" * (w + 43)]
    for name, seconds, goal, ok in rows:
        s = f"{seconds:9.2f}" if seconds is not None else f"{'-':>9}"
        met = {True: "yes", False: "NO", None: ""}[ok]
        out.append(f"{name:<{w}} {s}  {goal:<26} {met}".rstrip())
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", metavar="OUT", type=Path, help="write the results as JSON to OUT")
    parser.add_argument("--workdir", type=Path, help="where the scratch copy goes (default: a new temp dir)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copy")
    parser.add_argument("--strict", action="store_true", help="exit 1 when a goal is missed")
    parser.add_argument("--no-nav", action="store_true", help="skip bench/bench_nav.py")
    args = parser.parse_args(argv)

    load_start = list(os.getloadavg())
    work = args.workdir or Path(tempfile.mkdtemp(prefix="em-bench-"))
    work.mkdir(parents=True, exist_ok=True)
    repo = scratch_repo(work / "em-3455-00-005")
    print(f"==> bench: scratch copy of {ROOT} in {repo} (load average {load_start[0]:.2f} "
          f"on {os.cpu_count()} CPUs)", flush=True)

    build: dict[str, Any] = {}
    failed = None
    print("==> cold make (HTML + PDF, every chapter executed)", flush=True)
    build["cold"] = run_make(repo, "cold")
    if build["cold"]["exit"] == 0:
        print("==> no-op make", flush=True)
        build["noop"] = run_make(repo, "no-op")
        print(f"==> prose-only edit of {EDITED_CHAPTER}, then make", flush=True)
        with (repo / EDITED_CHAPTER).open("a", encoding="utf-8") as fh:
            fh.write(SENTENCE)
        build["edit"] = run_make(repo, "edit")
    for name, res in build.items():
        if res["exit"] != 0:
            failed = name
            print(f"make failed in the {name} step:\n  " + "\n  ".join(res.get("log_tail", [])))
            break

    cold = build.get("cold", {}).get("seconds")
    noop = build.get("noop", {}).get("seconds")
    edit = build.get("edit", {}).get("seconds")
    goals = {
        "cold_s": GOAL_COLD_S,
        "noop_s": GOAL_NOOP_S,
        "edit_fraction_of_cold": GOAL_EDIT_FRACTION,
    }
    met = {
        "cold": None if cold is None else cold <= GOAL_COLD_S,
        "noop": None if noop is None else (noop <= GOAL_NOOP_S and not build["noop"]["sphinx_started"]),
        "edit": None if (edit is None or not cold) else edit <= GOAL_EDIT_FRACTION * cold,
    }

    nav = {"skipped": "--no-nav"} if args.no_nav else nav_benchmark()

    rows = [
        ("cold make (execution included)", cold, f"<= {GOAL_COLD_S:g} s", met["cold"]),
        ("no-op make", noop, f"<= {GOAL_NOOP_S:g} s, no Sphinx", met["noop"]),
        ("one-chapter prose edit", edit,
         f"<= {GOAL_EDIT_FRACTION:.0%} of cold" + (f" ({GOAL_EDIT_FRACTION * cold:.1f} s)" if cold else ""),
         met["edit"]),
    ]
    for step in ("cold", "edit"):
        for phase, secs in build.get(step, {}).get("phases_s", {}).items():
            rows.append((f"  {step}: {phase}", secs, "", None))
    for name, secs in sorted(build.get("cold", {}).get("execution_s", {}).items(), key=lambda kv: -kv[1]):
        rows.append((f"  cold: execute {name}", secs, "", None))
    if nav.get("seconds") is not None:
        rows.append(("nav kernel benchmark (bench_nav)", nav["seconds"], "see bench_nav goals", None))
    print()
    print(table(rows))
    if build.get("cold"):
        print(f"cold make executed {len(build['cold']['executed'])} chapters; "
              f"the edit executed {build.get('edit', {}).get('executed', '-')}")
    if "skipped" in nav or "error" in nav:
        print(f"nav benchmark: {nav.get('skipped') or nav.get('error')}")

    report = {
        "date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
        "commit": git_commit(),
        "machine": {"platform": platform.platform(), "python": platform.python_version(),
                    "cpus": os.cpu_count(), "load_average_start": load_start,
                    "load_average_end": list(os.getloadavg())},
        "goals": goals,
        "met": met,
        "build": build,
        "nav": nav,
    }
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.keep or failed:
        print(f"scratch copy kept in {repo}")
    elif args.workdir is None:
        shutil.rmtree(work, ignore_errors=True)
    if failed:
        return 1
    if args.strict and not all(v for v in met.values() if v is not None):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
