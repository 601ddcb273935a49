"""The baseline's conventions and the standard ones (issue: reproduce first, then correct).

The book's baseline is what the memo computed, with the conventions behind
its derived parameters (``data/accelerometer.toml``: ``baseline_convention``
and the ``convention.<name>`` sets; for the memo g = 9.8 m/s^2 and 30-day
months, the reading that reproduces its printed accelerometer q2). The
standard conventions, shown beside the baseline as the correction, are
definitions rather than assumptions: standard gravity g0 = 9.80665 m/s^2
(exact) and the month of a Julian year (365.25 d / 12).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from nav.model import translation
from nav import units
from nav.data import Assumptions

STANDARD = "standard"
"""Name of the standard convention set (as in ``data/accelerometer.toml``)."""
STANDARD_GRAVITY_M_PER_S2: float = units.STANDARD_GRAVITY
STANDARD_MONTH_DAYS: float = units.MONTH / units.DAY
FloatArray = NDArray[np.float64]


def standard_convention(assumptions: Assumptions) -> Assumptions:
    """The same assumptions with the accelerometer's derived parameters under the
    standard conventions (g0, Julian-year months); every spec unchanged."""
    acc = replace(assumptions.accelerometer, convention=STANDARD,
                  gravity_m_per_s2=STANDARD_GRAVITY_M_PER_S2, month_days=STANDARD_MONTH_DAYS)
    return replace(assumptions, accelerometer=acc)


def is_standard(assumptions: Assumptions) -> bool:
    """True when the baseline already uses the standard conventions."""
    acc = assumptions.accelerometer
    return acc.gravity_m_per_s2 == STANDARD_GRAVITY_M_PER_S2 and acc.month_days == STANDARD_MONTH_DAYS


AXES = ("x", "y", "z")


@dataclass(frozen=True)
class ConventionCase:
    """Derived parameters and horizon 1-sigma (SI, memo frame x, y, z) under one convention."""

    name: str
    gravity_m_per_s2: float
    month_days: float
    q2_m2_per_s5: float
    position_m: FloatArray
    velocity_m_per_s: FloatArray
    memo_procedure_position_m: FloatArray
    perfect_imu_position_m: FloatArray


def convention_case(assumptions: Assumptions, t_s: float | None = None) -> ConventionCase:
    """``ConventionCase`` of ``assumptions`` at t_s (default: the horizon): exact 6x6
    propagation (with the IMU and with a perfect one) and the velocity-axes procedure."""
    A, acc = assumptions, assumptions.accelerometer
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    P = A.approach_nav.P_si
    imu = (acc.q0, acc.q1, acc.q2, acc.c33)
    exact = translation.axis_sigmas(translation.propagate_exact(P, [t], *imu))[0]
    perfect = translation.axis_sigmas(translation.propagate_perfect_imu(P, [t]))[0]
    memo = np.sqrt(translation.propagate_memo(P, [t], *imu).position_var[0])
    return ConventionCase(acc.convention, acc.gravity_m_per_s2, acc.month_days, acc.q2,
                          exact[:3], exact[3:], memo, perfect[:3])


@dataclass(frozen=True)
class ConventionComparison:
    """The baseline (the data's convention) beside the standard convention."""

    t_s: float
    baseline: ConventionCase
    standard: ConventionCase

    def rel_diff(self, field_name: str) -> FloatArray | float:
        """standard / baseline - 1 of a field of ``ConventionCase`` (0 where both are 0)."""
        s = np.asarray(getattr(self.standard, field_name), dtype=float)
        b = np.asarray(getattr(self.baseline, field_name), dtype=float)
        same = s == b
        return np.where(same, 0.0, s / np.where(same, 1.0, b) - 1.0)

    def to_json(self) -> dict:
        """Plain-JSON form: per quantity {baseline, standard, rel_diff}, per axis where 3-D."""
        out: dict = {"t_s": self.t_s, "conventions": {}}
        for case in (self.baseline, self.standard):
            out["conventions"]["baseline" if case is self.baseline else "standard"] = {
                "name": case.name, "gravity_m_per_s2": case.gravity_m_per_s2, "month_days": case.month_days}
        out["q2_m2_per_s5"] = {"baseline": self.baseline.q2_m2_per_s5, "standard": self.standard.q2_m2_per_s5,
                               "rel_diff": float(self.rel_diff("q2_m2_per_s5"))}
        for f in ("position_m", "velocity_m_per_s", "memo_procedure_position_m", "perfect_imu_position_m"):
            b, s, r = (getattr(self.baseline, f), getattr(self.standard, f), self.rel_diff(f))
            out[f] = {k: {a: float(v[i]) for i, a in enumerate(AXES)}
                      for k, v in (("baseline", b), ("standard", s), ("rel_diff", r))}
        return out


def convention_comparison(assumptions: Assumptions, t_s: float | None = None) -> ConventionComparison:
    """The baseline and the standard-convention results at t_s, side by side."""
    t = assumptions.scenario.horizon_s if t_s is None else float(t_s)
    return ConventionComparison(t, convention_case(assumptions, t),
                                convention_case(standard_convention(assumptions), t))


def rel_diff_magnitudes(comparison: ConventionComparison, field_name: str) -> FloatArray | float:
    """|standard / baseline - 1| of a field of ``ConventionCase`` (``ConventionComparison.rel_diff``;
    dimensionless, per memo-frame axis for a 3-vector field)."""
    return abs(comparison.rel_diff(field_name))


def largest_rel_diff_magnitude(comparison: ConventionComparison, field_name: str) -> float:
    """The largest ``rel_diff_magnitudes`` of a 3-vector field over the memo-frame axes."""
    return max(rel_diff_magnitudes(comparison, field_name))

