#!/usr/bin/env python3
"""Benchmark of the build (``make bench``): medians of ``--runs N`` rounds (default 3).

In a scratch copy of the repository: cold ``make``, no-op ``make``, a prose
edit of one chapter with ``make html`` and with ``make``, an edit of the ``nav``
module the fewest chapters import; then once an edit of ``data/gyros.toml`` and
of the data file the fewest chapters read, the test suite and ``bench_nav.py``
(the README, "Benchmarks", says what each measures and the goals). Checked on
the way: every cold build executes each chapter exactly once, before Sphinx,
and Sphinx nothing; a prose edit executes nothing; an edit of a module or a
data file executes exactly the chapters whose dependency record lists it.
Every time is printed with the load average at its start (``uptime``): the
figures of a busy machine are not those of a quiet one.

Exit status 0 when every build succeeded and every check held (a missed goal is
reported, not failed); 1 otherwise.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from scratch import ROOT, clean_env, git_commit, make, scratch_repo  # noqa: E402

# the README's goals (2 cores); the suite's: 60 % of the 247 s before the pipeline rework
GOALS = {"cold": 40.0, "noop": 0.2, "edit_html": 5.0, "edit_make": 15.0, "tests": 0.60 * 247.0}
PREFERRED_CHAPTER = Path("book/ch4_comments.md")
EXECUTED = re.compile(r"([\w.-]+\.md): Executed notebook in ([0-9.]+) s(?:econds)?\b")  # preexec.py's line


def load() -> float:
    return round(os.getloadavg()[0], 2)


def run_make(repo: Path, label: str, *targets: str) -> dict[str, Any]:
    """Time one ``make``; note when each ``==>`` step started and what was executed."""
    before = load()
    rc, seconds, lines = make(repo, *targets, label=label)
    steps = [(round(t, 2), ln[4:].split(" (")[0]) for t, ln in lines if ln.startswith("==>")]
    times = {m.group(1): float(m.group(2)) for _, ln in lines if (m := EXECUTED.search(ln))}
    logs = "".join((repo / "_build" / "stage" / n).read_text(errors="replace")
                   for n in ("html.log", "pdf.log") if (repo / "_build" / "stage" / n).exists())
    result = {"seconds": round(seconds, 3), "load_before": before, "load_after": load(), "exit": rc,
              "sphinx_started": any(s.startswith("building") for _, s in steps), "executed": sorted(times),
              "execution_s": times, "sphinx_executed": "Executing notebook" in logs, "steps": steps}
    print(f"  [{label}] {seconds:.2f} s, exit {rc}, load {before} -> {result['load_after']}, "
          f"executed {len(times)}: {', '.join(sorted(times)) or '-'}", flush=True)
    if rc != 0:
        result["log_tail"] = [ln for _, ln in lines[-40:]]
    return result


def dependency_records(repo: Path) -> dict[str, dict]:
    deps = repo / "_build" / "stage" / ".exec_deps"
    records = (json.loads(f.read_text()) for f in sorted(deps.glob("*.json")))
    return {Path(rec["uri"]).name: rec for rec in records}


def readers(repo: Path, field: str) -> dict[str, list[str]]:
    """{file: the chapters whose dependency record lists it under ``field``}."""
    out: dict[str, list[str]] = {}
    for chapter, rec in sorted(dependency_records(repo).items()):
        for rel in rec.get(field, {}):
            out.setdefault(rel, []).append(chapter)
    return out


def append(path: Path, text: str) -> None:
    with path.open("a", encoding="utf-8") as fh:
        fh.write(text)
    later = time.time() + 1
    os.utime(path, (later, later))


def edit(repo: Path, rel: str, label: str, expected: list[str], checks: list[str]) -> dict[str, Any]:
    """Append a comment to the file ``rel``, ``make``: exactly ``expected`` must execute."""
    append(repo / rel, f"\n# touched by the build benchmark ({label})\n")
    res = run_make(repo, label)
    res.update(file=rel, expected=expected)
    if res["executed"] != expected:
        checks.append(f"{label}: executed {res['executed']}, the chapters whose record lists {rel} are {expected}")
    return res


def one_round(repo: Path, i: int, checks: list[str]) -> dict[str, Any]:
    """Cold, no-op, prose edits, one nav module edit."""
    shutil.rmtree(repo / "_build", ignore_errors=True)
    r: dict[str, Any] = {"cold": run_make(repo, f"cold {i}")}
    if r["cold"]["exit"] != 0:
        return r
    records = dependency_records(repo)
    if r["cold"]["sphinx_executed"]:
        checks.append(f"run {i}: Sphinx executed a chapter after the pre-execution")
    if sorted(records) != r["cold"]["executed"]:
        checks.append(f"run {i}: dependency records {sorted(records)} != executed {r['cold']['executed']}")
    r["noop"] = run_make(repo, f"no-op {i}")
    chapters = sorted((repo / "book").glob("ch*.md"))
    chapter = repo / PREFERRED_CHAPTER if (repo / PREFERRED_CHAPTER).exists() else chapters[len(chapters) // 2]
    for step, targets in (("edit_html", ("html",)), ("edit_make", ())):
        append(chapter, f"\nA sentence appended by the build benchmark (run {i}, {step}).\n")
        r[step] = run_make(repo, f"{step} {i}", *targets)
        if r[step]["executed"]:
            checks.append(f"run {i}: a prose edit executed {r[step]['executed']}")
    users = {m: c for m, c in readers(repo, "modules").items() if m.startswith("nav/")}
    if users:
        module = min(users, key=lambda m: (len(users[m]), m))  # the one the fewest chapters import
        r["nav_edit"] = edit(repo, module, f"edit {module} {i}", users[module], checks)
    return r


def data_edits(repo: Path, checks: list[str]) -> list[dict[str, Any]]:
    """``data/gyros.toml``, then the data file the fewest chapters' records list (none,
    if there is such a file): exactly the chapters that read each must execute."""
    read = readers(repo, "data")
    files = sorted(p.relative_to(repo).as_posix() for p in (repo / "data").rglob("*") if p.is_file())
    gyros = "data/gyros.toml"
    least = min((f for f in files if f != gyros), key=lambda f: (len(read.get(f, [])), f), default=None)
    out = [edit(repo, f, f"edit {f}", read.get(f, []), checks) for f in (gyros, least) if f in files]
    for res in out:
        res["read_by_no_chapter"] = not res["expected"]
    return out


def timed(label: str, cmd: list[str], **env: str) -> dict[str, Any]:
    """Run ``cmd`` in the repository; its time, exit status and the load before and after."""
    before, t0 = load(), time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=clean_env(**env), capture_output=True, text=True, timeout=3600)
    seconds = time.perf_counter() - t0
    res = {"seconds": round(seconds, 3), "exit": proc.returncode, "load_before": before, "load_after": load(),
           "summary": (proc.stdout.strip().splitlines() or [""])[-1], "stdout": proc.stdout}
    if proc.returncode:
        res["stderr"] = proc.stderr[-2000:]
    print(f"  [{label}] {seconds:.1f} s, exit {proc.returncode}, load {before} -> {res['load_after']}", flush=True)
    return res


def test_suite() -> dict[str, Any]:
    print("==> test suite: make all in the repository (not timed), then pytest as `make test` runs it", flush=True)
    subprocess.run(["make", "-s", "all"], cwd=ROOT, env=clean_env(), capture_output=True, timeout=3600)
    parallel = os.environ.get("PYTEST_PARALLEL", "-n auto --dist loadfile --no-loadscope-reorder").split()
    res = timed("tests", [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *parallel])
    del res["stdout"]
    return res


def nav_benchmark() -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "nav.json"
        res = timed("nav", [sys.executable, str(ROOT / "bench" / "bench_nav.py"), "--json", str(out)],
                    PYTHONPATH=str(ROOT))
        print(res.pop("stdout").rstrip())
        if res["exit"] == 0:
            res["results"] = json.loads(out.read_text())
    return res


def table(rows: list[tuple[str, float | None, str, float | None, bool]]) -> str:
    """The summary: step, median seconds, the runs (load average at start), goal, met."""
    w = max([36] + [len(r[0]) for r in rows])
    out = [f"{'step':<{w}} {'median s':>9}  {'runs (load avg at start)':<34} {'goal':<10} met", "-" * (w + 62)]
    for name, seconds, runs, goal, extra_ok in rows:
        s = f"{seconds:9.2f}" if seconds is not None else f"{'-':>9}"
        met = "" if seconds is None or goal is None else "yes" if seconds <= goal and extra_ok else "NO"
        out.append(f"{name:<{w}} {s}  {runs:<34} {f'<= {goal:g} s' if goal else '':<10} {met}".rstrip())
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="rounds of each build step (default 3)")
    parser.add_argument("--json", metavar="OUT", type=Path, help="write the results as JSON to OUT")
    parser.add_argument("--keep", action="store_true", help="keep the scratch copy")
    parser.add_argument("--no-nav", action="store_true", help="skip bench/bench_nav.py")
    parser.add_argument("--no-tests", action="store_true", help="skip timing the test suite")
    args = parser.parse_args(argv)

    load_start = list(os.getloadavg())
    work = Path(tempfile.mkdtemp(prefix="em-bench-"))
    repo = scratch_repo(work / "em-3455-00-005")
    print(f"==> bench: scratch copy of {ROOT} in {repo}; {args.runs} rounds; load average "
          f"{load_start[0]:.2f} on {os.cpu_count()} CPUs", flush=True)
    checks: list[str] = []
    rounds, failed = [], None
    for i in range(1, args.runs + 1):
        print(f"==> round {i} of {args.runs}: cold, no-op, prose edits, one nav module edit", flush=True)
        rounds.append(one_round(repo, i, checks))
        bad = [k for k, v in rounds[-1].items() if v["exit"] != 0]
        if bad:
            failed = f"round {i}, {bad[0]}"
            print(f"make failed in {failed}:\n  " + "\n  ".join(rounds[-1][bad[0]].get("log_tail", [])))
            break
    data = [] if failed else data_edits(repo, checks)
    tests = {"skipped": "--no-tests"} if args.no_tests or failed else test_suite()
    nav = {"skipped": "--no-nav"} if args.no_nav else nav_benchmark()

    rows, medians = [], {}
    names = {"cold": "cold make (HTML + PDF, all executed)", "noop": "no-op make",
             "edit_html": "prose edit of one chapter, make html",
             "edit_make": "prose edit of one chapter, make", "nav_edit": "one nav module edit, make"}
    for step, name in names.items():
        runs = [r[step] for r in rounds if step in r and r[step]["exit"] == 0]
        medians[step] = statistics.median(x["seconds"] for x in runs) if runs else None
        no_sphinx = not (step == "noop" and any(x["sphinx_started"] for x in runs))
        rows.append((name, medians[step], ", ".join(f"{x['seconds']:.2f} ({x['load_before']:.1f})" for x in runs),
                     GOALS.get(step), no_sphinx))
    for d in data:
        unread = " (read by no chapter)" if d["read_by_no_chapter"] else ""
        rows.append((f"edit {d['file']}{unread}, make", d["seconds"], f"({d['load_before']:.1f})", None, True))
    if "seconds" in tests:
        rows.append(("test suite (pytest after the build)", tests["seconds"],
                     f"({tests['load_before']:.1f}) exit {tests['exit']}", GOALS["tests"], True))
    if "seconds" in nav:
        rows.append(("nav kernel benchmark (bench_nav)", nav["seconds"], "", None, True))
    print("\n" + table(rows))
    if rounds and "cold" in rounds[0]:
        slowest = sorted(rounds[0]["cold"]["execution_s"].items(), key=lambda kv: -kv[1])[:3]
        print(f"cold make executed {len(rounds[0]['cold']['executed'])} chapters, each once, before Sphinx; "
              "slowest: " + ", ".join(f"{k} {v:.1f} s" for k, v in slowest))
    for d in [r["nav_edit"] for r in rounds[:1] if "nav_edit" in r] + data:
        print(f"editing {d['file']} executed {len(d['executed'])}: {', '.join(d['executed']) or '-'}"
              f" (its readers: {len(d['expected'])})")
    if tests.get("summary"):
        print(f"test suite: {tests['summary']}")
    for c in checks:
        print(f"CHECK FAILED: {c}")

    if args.json:
        report = {"date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"), "commit": git_commit(),
                  "machine": {"platform": platform.platform(), "python": platform.python_version(),
                              "cpus": os.cpu_count(), "load_average_start": load_start,
                              "load_average_end": list(os.getloadavg())},
                  "goals_s": GOALS, "medians_s": medians, "rounds": rounds, "data_edits": data, "tests": tests,
                  "checks_failed": checks, "nav": nav}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.keep or failed:
        print(f"scratch copy kept in {repo}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed or checks or tests.get("exit", 0) != 0 else 0


if __name__ == "__main__":
    sys.exit(main())
