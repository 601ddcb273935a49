"""What-if: in-memory variants of the assumptions (``dataclasses.replace``)
and their horizon 1-sigma side by side (chapter 10)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from nav import report
from nav.data import Assumptions, Gyro
from nav.model.translation import AXES


def with_gyro(A: Assumptions, gyro: Gyro) -> Assumptions:
    """A copy of ``A`` with ``gyro`` appended to the gyros (in memory)."""
    return replace(A, gyros=tuple(A.gyros) + (gyro,))


def with_accelerometer(A: Assumptions, **changes: Any) -> Assumptions:
    """A copy of ``A`` whose accelerometer has the given fields replaced."""
    return replace(A, accelerometer=replace(A.accelerometer, **changes))


def better_gyro(g: Gyro, factor: float, key: str = "whatif") -> Gyro:
    """A hypothetical copy of ``g`` whose bias stability is divided by
    ``factor``; no memo prints."""
    name = f"Hypothetical: {g.name.split(' (')[0].strip()} with bias stability / {factor:g}"
    return replace(g, key=key, name=name, bias_stability_deg_per_h=g.bias_stability_deg_per_h / factor,
                   memo_q1_rad2_per_s=None, memo_q2_rad2_per_s3=None)


@dataclass(frozen=True)
class HorizonRow:
    """One horizon 1-sigma: its label, display unit and SI value (rad, m, m/s)."""

    quantity: str
    unit: str
    value: float


def horizon_rows(A: Assumptions, t_s: float | None = None) -> list[HorizonRow]:
    """Attitude per gyro, position per axis and RSS, velocity per axis and RSS at t_s."""
    res = report.horizon_results(A, t_s)
    w = res.with_imu
    rows = [HorizonRow(f"attitude, {a.name}", "deg", a.sigma_rad) for a in res.attitude.values()]
    rows += [HorizonRow(f"position {ax}", "km", v) for ax, v in zip(AXES, w.position_m)]
    rows.append(HorizonRow("position RSS", "km", w.position_rss_m))
    rows += [HorizonRow(f"velocity {ax}", "m/s", v) for ax, v in zip(AXES, w.velocity_m_per_s)]
    rows.append(HorizonRow("velocity RSS", "m/s", w.velocity_rss_m_per_s))
    return rows


def row_value(A: Assumptions, quantity: str) -> float:
    """The SI value of one ``horizon_rows`` row."""
    return next(r.value for r in horizon_rows(A) if r.quantity == quantity)


@dataclass(frozen=True)
class Comparison:
    """Rows of several variants side by side: ``values[name][i]`` is the value
    (SI, NaN where the row does not exist) of ``quantities[i]`` in variant ``name``."""

    quantities: tuple[str, ...]
    units: tuple[str, ...]
    values: dict[str, tuple[float, ...]]


def compare_horizon(base: Assumptions, variants: dict[str, Assumptions], t_s: float | None = None) -> Comparison:
    """``horizon_rows`` of the baseline and of each variant; rows present in
    any of them in their natural order (a row new in a variant follows the row
    it follows there)."""
    rows = {"baseline": horizon_rows(base, t_s)}
    rows.update({k: horizon_rows(v, t_s) for k, v in variants.items()})
    order = [r.quantity for r in rows["baseline"]]
    unit = {}
    for rs in rows.values():
        prev = None
        for r in rs:
            unit.setdefault(r.quantity, r.unit)
            if r.quantity not in order:
                order.insert(order.index(prev) + 1 if prev is not None else 0, r.quantity)
            prev = r.quantity
    values = {k: tuple(next((r.value for r in rs if r.quantity == q), math.nan) for q in order)
              for k, rs in rows.items()}
    return Comparison(tuple(order), tuple(unit[q] for q in order), values)


@dataclass(frozen=True)
class TwoWhatIfs:
    """Chapter 10's two in-memory what-ifs of ``A`` and the numbers its prose quotes.

    ``gyro``: a copy of ``base_gyro`` (the last gyro of ``A``) with its bias stability divided
    by ``factor`` (``better_gyro``), added as a third gyro in ``with_gyro``; ``with_window``:
    the accelerometer's calibration window ``window_s`` divided by ``factor``
    (``shorter_window_s``, s). At the horizon (``horizon_rows``): the attitude 1-sigma (rad)
    of the base gyro in ``A`` and of the new gyro in ``with_gyro`` and their ratio; the RSS
    position 1-sigma (m) of ``A`` and of ``with_window`` and their ratio (dimensionless)."""

    factor: float
    base_gyro: Gyro
    gyro: Gyro
    with_gyro: Assumptions
    with_window: Assumptions
    window_s: float
    shorter_window_s: float
    attitude_base: float
    attitude_new: float
    attitude_ratio: float
    position_base: float
    position_shorter_window: float
    position_ratio: float


def two_whatifs(A: Assumptions, factor: float) -> TwoWhatIfs:
    """``TwoWhatIfs`` of ``A`` with the improvement ``factor``."""
    base = A.gyros[-1]
    gyro = better_gyro(base, factor)
    A_gyro = with_gyro(A, gyro)
    w0 = A.accelerometer.bias_calibration_window_s
    A_cal = with_accelerometer(A, bias_calibration_window_s=w0 / factor)
    att0, att1 = row_value(A, f"attitude, {base.name}"), row_value(A_gyro, f"attitude, {gyro.name}")
    pos0, pos1 = row_value(A, "position RSS"), row_value(A_cal, "position RSS")
    return TwoWhatIfs(factor, base, gyro, A_gyro, A_cal, w0, w0 / factor, att0, att1, att1 / att0,
                      pos0, pos1, pos1 / pos0)

