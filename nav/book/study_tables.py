"""Tables of chapters 5-10 (verification, error budget, trade study,
conventions, what-if): builders that take nav results and return a numbered
MyST table (``nav.book.tables.myst_table``); the caption comes from the chapter."""

from __future__ import annotations

import math
from typing import Any

import pandas as pd

from nav.model import attitude, budget
from nav.memo import conventions
from nav import units
from nav.studies import whatif
from nav.model.budget import Budget
from nav.memo.quotations import QUOTES
from nav.model.translation import AXES
from . import fmt, labels
from .fmt import short_name
from .tables import MystTable, cell, myst_table, with_latex_columns

P_ENTRIES = (("p_{11}", "rad²"), ("p_{12}", "rad²/s"), ("p_{22}", "rad²/s²"))
"""Labels and units of the steady-state entries (p11, p12, p22)."""


def _digits(d: int):
    return lambda v: cell(v, d)


def _p_label(name: str, i: int) -> str:
    label, unit = P_ENTRIES[i]
    return f"{name}, {{math}}`{label}(0)` ({unit})"


# --- chapter 5 ------------------------------------------------------------------
def steady_state_table(A: Any, checks: dict, caption: str, name: str) -> MystTable:
    """Closed form vs Riccati steady state per gyro and entry (``verification.SteadyStateCheck``)."""
    rows = {_p_label(short_name(c.name), i): {"closed form (1.2)–(1.5)": c.closed[i], "Riccati": c.riccati[i],
                                              "relative difference": c.rel[i]}
            for c in checks.values() for i in range(3)}
    return myst_table(pd.DataFrame.from_dict(rows, orient="index"), caption, name, index_header="gyro, entry")


def worst_table(A: Any, ss: dict, att: dict, trn: dict, mc: dict, caption: str, name: str) -> MystTable:
    """Largest discrepancy of each closed form against each oracle."""
    band = lambda c: f"{int(c.inside.sum())} of {c.t.size}"  # noqa: E731
    rows = {f"attitude, {short_name(g.name)}": {
        "(1.2)–(1.5) vs Riccati": ss[g.key].worst, "closed form vs Van Loan": att[g.key].worst,
        "Monte Carlo σ vs closed form": mc[g.key].worst, "times inside the band": band(mc[g.key])} for g in A.gyros}
    rows.update({k: {"(1.2)–(1.5) vs Riccati": "—", "closed form vs Van Loan": c.worst,
                     "Monte Carlo σ vs closed form": mc[k].worst, "times inside the band": band(mc[k])}
                 for k, c in trn.items()})
    return myst_table(pd.DataFrame.from_dict(rows, orient="index"), caption, name, formatter=_digits(2),
                      index_header="quantity")


def sampled_filter_table(sf: dict, caption: str, name: str) -> MystTable:
    """Continuous vs sampled steady state and the horizon 1-sigma from each (deg)."""
    rows = {}
    cols = ("continuous (1.2)–(1.5)", "sampled, before update", "sampled, after update", "after / continuous − 1")
    for v in sf.values():
        for i in range(3):
            vals = (v.continuous[i], v.pre[i], v.post[i], v.post[i] / v.continuous[i] - 1.0)
            rows[_p_label(short_name(v.name), i)] = dict(zip(cols, vals))
        vals = (v.sigma_continuous / units.DEG, v.sigma_pre / units.DEG, v.sigma_post / units.DEG,
                v.sigma_post / v.sigma_continuous - 1.0)
        rows[f"{short_name(v.name)}, 1-sigma at {fmt.number(v.t_s / units.HOUR, 6)} h (deg)"] = dict(zip(cols, vals))
    return myst_table(pd.DataFrame.from_dict(rows, orient="index"), caption, name, index_header="gyro, quantity")


def oracle_horizon_table(A: Any, att: dict, trn: dict, mc: dict, sf: dict, caption: str, name: str) -> MystTable:
    """1-sigma at the horizon by the closed forms and by each oracle."""
    last = lambda x, scale: math.sqrt(float(x[-1])) / scale  # noqa: E731
    rows = {f"attitude, {short_name(g.name)}": {
        "unit": "deg", "closed form": last(att[g.key].closed, units.DEG), "Van Loan": last(att[g.key].oracle, units.DEG),
        "Monte Carlo": last(mc[g.key].mc, units.DEG), "sampled filter": sf[g.key].sigma_post / units.DEG}
        for g in A.gyros}
    for key, c in trn.items():
        scale, unit = (units.KM, "km") if key.startswith("position") else (1.0, "m/s")
        rows[key] = {"unit": unit, "closed form": last(c.closed, scale), "Van Loan": last(c.oracle, scale),
                     "Monte Carlo": last(mc[key].mc, scale), "sampled filter": "—"}
    return myst_table(pd.DataFrame.from_dict(rows, orient="index"), caption, name, formatter=_digits(5),
                      index_header="quantity")


# --- chapter 6 ------------------------------------------------------------------
def errata_impact_table(rows: list, caption: str, name: str) -> MystTable:
    """``memo_checks.errata_impact`` rows in their display units (deg, km, m/s)."""

    scale = {"deg": units.DEG, "km": units.KM, "m/s": 1.0}
    cols = ["unit", "from the specifications", "memo's printed q1, q2",
            f"star tracker {fmt.number(QUOTES['general_nea'].value, 6)} µrad"]
    df = pd.DataFrame([[r.unit, r.data / scale[r.unit], r.memo_prints / scale[r.unit],
                        r.general_tracker / scale[r.unit]] for r in rows],
                      index=[r.quantity for r in rows], columns=cols)
    return myst_table(df, caption, name, formatter=_digits(5), index_header="quantity")


def data_changes_table(changes: tuple, caption: str, name: str) -> MystTable:
    """``memo_specs.data_changes`` as rows: what, the memo's value, the data's ("none"
    as the one row when data/ holds the memo's inputs)."""
    rows = [[c.what, c.memo, c.data] for c in changes] or [["none: data/ holds the memo's inputs", None, None]]
    df = pd.DataFrame([r[1:] for r in rows], index=[r[0] for r in rows], columns=["memo", "data/"])
    return myst_table(df, caption, name, formatter=_digits(5), index_header="input")


# --- chapter 7 ------------------------------------------------------------------
def _small(v: object) -> str:
    """Budget cell: 3 significant digits, 1 for the tiny values printed as m x 10^e."""
    return cell(v, 3 if isinstance(v, str) or v == 0 or abs(v) >= 1e-3 else 1)  # type: ignore[operator]


def _budget_frame(B: Budget, names: dict, term_labels: dict, scale: float, unit: str) -> pd.DataFrame:
    """Share (%) and 'alone' 1-sigma of each term per column, and a total row."""
    cols = {}
    for j, c in enumerate(B.columns):
        cols[f"{names[c]}: share (%)"] = list(100 * B.share[:, j]) + [100.0]
        cols[f"{names[c]}: alone ({unit})"] = [math.sqrt(v) / scale for v in B.variance[:, j]] + \
            [math.sqrt(B.total[j]) / scale]
    return pd.DataFrame(cols, index=[term_labels[k] for k in B.terms] + ["total"])


def attitude_budget_table(A: Any, B: Budget, caption: str, name: str) -> MystTable:
    """Attitude budget (eq. 1.1) per gyro: shares and 'alone' 1-sigma (deg)."""
    names = {g.key: short_name(g.name) for g in A.gyros}
    df = _budget_frame(B, names, labels.ATTITUDE_TERMS, units.DEG, "deg")
    n = 2 * len(B.columns)
    return with_latex_columns(myst_table(df, caption, name, formatter=_small, index_header="term of (1.1)"),
                              [26] + [74 / n] * n, longtable=False)


def translation_budget_table(B: Budget, quantity: str, caption: str, name: str) -> MystTable:
    """Position (km) or velocity (m/s) budget per memo-frame axis."""
    pos = quantity == "position"
    df = _budget_frame(B, {ax: ax for ax in AXES}, labels.POSITION_TERMS if pos else labels.VELOCITY_TERMS,
                       units.KM if pos else 1.0, "km" if pos else "m/s")
    return with_latex_columns(myst_table(df, caption, name, formatter=_small, index_header="term"),
                              [22] + [13] * 6, longtable=False)


def top_terms(A: Any, B: Budget) -> str:
    """'<term> for the <gyro> (<share> %)' for each gyro, joined by '; '."""
    out = []
    for j, g in enumerate(A.gyros):
        k = B.largest(g.key)
        out.append(f"{labels.ATTITUDE_TERMS[k]} for the {short_name(g.name)} "
                   f"({fmt.number(100 * B.share[B.terms.index(k), j], 3)} %)")
    return "; ".join(out)


def dominant_terms_table(A: Any, att: Budget, pos: Budget, vel: Budget, caption: str, name: str) -> MystTable:
    """Horizon 1-sigma of each quantity and the term that dominates it."""
    rows = {}
    for what, B, term_labels, scale, unit in (
            ("attitude", att, labels.ATTITUDE_TERMS, units.DEG, "deg"),
            ("position", pos, labels.POSITION_TERMS, units.KM, "km"),
            ("velocity", vel, labels.VELOCITY_TERMS, 1.0, "m/s")):
        for j, c in enumerate(B.columns):
            k = B.largest(c)
            label = f"attitude, {short_name(A.gyro(c).name)}" if what == "attitude" else f"{what} {c}"
            rows[label] = {"unit": unit, "1-sigma": math.sqrt(B.total[j]) / scale, "largest term": term_labels[k],
                           "its share (%)": 100 * B.share[B.terms.index(k), j]}
    return myst_table(pd.DataFrame.from_dict(rows, orient="index"), caption, name, formatter=_digits(4),
                      index_header="quantity")


# --- chapter 8 ------------------------------------------------------------------
def _hours_index(t_s) -> list[str]:
    return [f"{fmt.number(t / units.HOUR, 6)} h" for t in t_s]


def horizon_attitude_table(A: Any, ht: Any, caption: str, name: str) -> MystTable:
    """Attitude 1-sigma (deg) per gyro at each trade horizon (``trade.HorizonTrade``)."""
    df = pd.DataFrame({short_name(A.gyro(k).name): v / units.DEG for k, v in ht.attitude.items()},
                      index=_hours_index(ht.t_s))
    return myst_table(df, caption, name, formatter=_digits(4), index_header="time after separation")


def horizon_translation_table(ht: Any, caption: str, name: str) -> MystTable:
    """Position (km) and velocity (m/s) 1-sigma per memo-frame axis at each trade horizon."""
    cols = {f"position {ax} (km)": ht.position[:, i] / units.KM for i, ax in enumerate(AXES)}
    cols.update({f"velocity {ax} (m/s)": ht.velocity[:, i] for i, ax in enumerate(AXES)})
    return myst_table(pd.DataFrame(cols, index=_hours_index(ht.t_s)), caption, name, formatter=_digits(4),
                      index_header="time after separation")


def horizon_rows_table(rows: Any, caption: str, name: str) -> MystTable:
    """``whatif.horizon_rows`` of the loaded assumptions: unit and 1-sigma."""
    df = pd.DataFrame({"unit": [r.unit for r in rows], "1-sigma": [fmt.to_unit(r.value, r.unit) for r in rows]},
                      index=[r.quantity for r in rows])
    return myst_table(df, caption, name, formatter=_digits(4), index_header="quantity")


# --- chapter 9 ------------------------------------------------------------------
def gyro_readings_table(A: Any, readings: Any, caption: str, name: str) -> MystTable:
    """Horizon attitude 1-sigma (deg) per gyro under each reading (``conventions.gyro_readings_by_gyro``),
    and its ratio to the memo's."""
    cols = {}
    for g in A.gyros:
        rs = readings[g.key]
        cols[f"{short_name(g.name)} (deg)"] = [r.sigma / units.DEG for r in rs]
        cols[f"{short_name(g.name)}: ratio to memo"] = [r.sigma / rs[0].sigma for r in rs]
    df = pd.DataFrame(cols, index=[labels.GYRO_READINGS[k] for k in conventions.GYRO_READINGS])
    n = 2 * len(A.gyros)
    return with_latex_columns(myst_table(df, caption, name, formatter=_digits(3),
                                         index_header="reading of the specification"),
                              [36] + [64 / n] * n, longtable=False)


def accel_readings_table(rs: Any, caption: str, name: str) -> MystTable:
    """Per-axis position 1-sigma (km) under each accelerometer reading (``conventions.accel_readings``)
    and the worst-axis ratio to the memo's."""
    df = pd.DataFrame([r.sigma / units.KM for r in rs], index=[labels.ACCEL_READINGS[r.key] for r in rs],
                      columns=[f"position {ax} (km)" for ax in AXES])
    memo = max(r.sigma.max() for r in rs if r.key == conventions.MEMO)
    df["ratio to memo (worst axis)"] = [r.sigma.max() / memo for r in rs]
    return with_latex_columns(myst_table(df, caption, name, formatter=_digits(4),
                                         index_header="reading of the specification"),
                              [40, 15, 15, 15, 15], longtable=False)


# --- chapter 10 -----------------------------------------------------------------
def _show(value: object) -> str:
    """A loaded value as written: floats by repr (every digit), tuples joined."""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, tuple):
        return ", ".join(_show(v) for v in value)
    return str(value)


def _field_rows(obj: Any) -> list[tuple[str, str]]:
    from nav.data.lineage import data_fields

    return [(f"`{f.name}`", _show(getattr(obj, f.name))) for f in data_fields(obj)
            if getattr(obj, f.name) is not None]


def assumption_rows(A: Any) -> list[tuple[str, str]]:
    """Every loaded field as (name, value) rows, a bold header row per file."""
    from nav import data

    rows: list[tuple[str, str]] = []
    for attr, fname in (("star_tracker", data.STAR_TRACKER_FILE), ("accelerometer", data.ACCELEROMETER_FILE),
                        ("scenario", data.SCENARIO_FILE)):
        rows += [(f"**data/{fname}**", "")] + _field_rows(getattr(A, attr))
    for i, g in enumerate(A.gyros):
        rows += [(f"**data/{data.GYROS_FILE}, `[[gyro]]` table {i + 1}**", "")] + _field_rows(g)
    nav_ = A.approach_nav
    rows.append((f"**data/{data.APPROACH_NAV_FILE}**", ""))
    rows += [(f"`{f}`", _show(getattr(nav_, f))) for f in ("frame", "position_unit", "velocity_unit", "covariance_file")]
    rows.append((f"**data/{nav_.covariance_file}**", ""))
    rows.append(("6 × 6 matrix {eq}`eq-2-3`, header " + ", ".join(nav_.state), "km², km²/s, km²/s²"))
    return rows


def n_assumption_fields(A: Any) -> int:
    """How many loaded fields ``assumption_rows`` lists (header rows not counted)."""
    return sum(1 for _, value in assumption_rows(A) if value)


def assumptions_table(A: Any, caption: str, name: str) -> MystTable:
    """``assumption_rows`` as a two-column table (long table in the PDF)."""
    df = pd.DataFrame(assumption_rows(A), columns=["field", "value"])
    return with_latex_columns(myst_table(df, caption, name, index=False, align="left"), [66, 34])


def toml_snippet(gyro: Any) -> str:
    """The ``[[gyro]]`` table of data/gyros.toml that would add ``gyro`` (MyST code block)."""
    from nav.data.lineage import data_fields

    value = lambda v: f'"{v}"' if isinstance(v, str) else f"{v:g}"  # noqa: E731
    lines = ["[[gyro]]"] + [f"{f.name} = {value(getattr(gyro, f.name))}" for f in data_fields(gyro)
                            if getattr(gyro, f.name) is not None]
    return "```toml\n" + "\n".join(lines) + "\n```"


def whatif_table(cmp: Any, caption: str, name: str) -> MystTable:
    """``whatif.compare_horizon`` in display units, a dash where a row does not exist."""
    df = pd.DataFrame({k: [fmt.to_unit(v, u) for v, u in zip(vals, cmp.units)] for k, vals in cmp.values.items()},
                      index=list(cmp.quantities))
    df.insert(0, "unit", list(cmp.units))
    return myst_table(df, caption, name, formatter=_digits(4), index_header="quantity")
