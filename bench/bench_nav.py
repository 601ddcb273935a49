"""Benchmark of the nav package.

Usage: ``.venv/bin/python bench/bench_nav.py [--json OUT] [--points N] [--paths N]``

* closed forms (eqs. 1.1, 1.6, c22(t), 6x6 exact) over N time points -> points/s
  (goal >= 1e7 /s for the scalar forms);
* the full 30-h report: load data/, horizon_results, and all curves on the grid;
* Monte Carlo, 1e5 paths over the 30-h horizon (scenario steps), attitude and
  translation (goal <= 5 s each).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import timeit
from pathlib import Path
from typing import Callable

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from nav.model import attitude, translation, verify  # noqa: E402
from nav import data, report  # noqa: E402


def best_of(fn: Callable[[], object], repeat: int = 3) -> float:
    """Best wall time (s) of ``repeat`` calls."""
    return min(timeit.repeat(fn, "import gc; gc.enable()", number=1, repeat=repeat))  # gc on, as in use


def run(points: int, paths: int) -> dict:
    A = data.load()
    g, st, acc = A.gyros[0], A.star_tracker, A.accelerometer
    P = A.approach_nav.P_si
    imu = (acc.q0, acc.q1, acc.q2, acc.c33)
    t = np.linspace(0.0, A.scenario.horizon_s, points)
    C0 = translation.initial_covariance(c11=P[0, 0], c12=P[0, 3], c22=P[3, 3], c33=acc.c33)

    closed = {
        "attitude.variance (1.1)": lambda: attitude.variance(t, g.q1, g.q2, st.r, st.b),
        "translation.position_variance (1.6)": lambda: translation.position_variance(t, C0, acc.q0, acc.q1, acc.q2),
        "translation.velocity_variance": lambda: translation.velocity_variance(t, C0, acc.q1, acc.q2),
        "translation.propagate_exact 6x6": lambda: translation.propagate_exact(P, t, *imu),
    }
    best = {name: best_of(fn) for name, fn in closed.items()}
    rows = [{"name": name, "n": points, "seconds": dt, "points_per_s": points / dt} for name, dt in best.items()]

    def full_report() -> None:
        B = data.load()
        report.horizon_results(B)
        grid = B.scenario.time_grid_s()
        for gy in B.gyros:
            attitude.variance(grid, gy.q1, gy.q2, B.star_tracker.r, B.star_tracker.b)
        a = B.accelerometer
        translation.propagate_exact(B.approach_nav.P_si, grid, a.q0, a.q1, a.q2, a.c33)
        translation.propagate_perfect_imu(B.approach_nav.P_si, grid)
        translation.propagate_memo(B.approach_nav.P_si, grid, a.q0, a.q1, a.q2, a.c33)

    report_s = best_of(full_report)

    times = A.scenario.monte_carlo_times_s()
    mc = {"monte_carlo_attitude": lambda: verify.monte_carlo_attitude(g.q1, g.q2, st.r, st.b, times, paths, 1),
          "monte_carlo_translation": lambda: verify.monte_carlo_translation(C0, acc.q0, acc.q1, acc.q2, times, paths, 1)}
    return {"python": platform.python_version(), "numpy": np.__version__, "cpus": os.cpu_count(),
            "closed_forms": rows, "closed_form_goal_points_per_s": 1e7, "report_30h_seconds": report_s,
            "monte_carlo": [{"name": name, "paths": paths, "steps": int(times.size), "seconds": best_of(fn, repeat=1)}
                            for name, fn in mc.items()],
            "monte_carlo_goal_seconds": 5.0}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", metavar="OUT", help="write machine-readable results to OUT")
    parser.add_argument("--points", type=int, default=1_000_000, help="time points (default 1e6)")
    parser.add_argument("--paths", type=int, default=100_000, help="Monte Carlo paths (default 1e5)")
    args = parser.parse_args()
    res = run(args.points, args.paths)

    print(f"nav benchmark  (Python {res['python']}, numpy {res['numpy']}, {res['cpus']} CPUs)")
    print(f"{'closed form':<40}{'points':>10}{'time [ms]':>12}{'points/s':>12}  goal >= 1e7/s")
    for r in res["closed_forms"]:
        ok = "ok" if r["points_per_s"] >= 1e7 else "--"
        print(f"{r['name']:<40}{r['n']:>10d}{1e3 * r['seconds']:>12.2f}{r['points_per_s']:>12.3g}  {ok}")
    print(f"{'full 30-h report (load + results + curves)':<62}{1e3 * res['report_30h_seconds']:>12.2f} ms")
    print(f"{'Monte Carlo':<40}{'paths':>10}{'steps':>8}{'time [s]':>10}  goal <= 5 s")
    for r in res["monte_carlo"]:
        ok = "ok" if r["seconds"] <= 5.0 else "--"
        print(f"{r['name']:<40}{r['paths']:>10d}{r['steps']:>8d}{r['seconds']:>10.2f}  {ok}")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
