"""Error budgets: each term's share of the variance at time t.

Attitude (per gyro): the terms of eq. (1.1). Position / velocity (per axis of
the memo frame): initial approach-nav covariance, accel bias stability q2,
calibrated accel bias c33(0), read noise q0 and velocity random walk q1
(``propagate_exact`` split term by term). Shares are fractions summing to 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav.model import attitude, translation
from nav.model import translation as T
from nav.data import Assumptions
from nav.model.translation import AXES

FloatArray = NDArray[np.float64]

INITIAL = "initial nav"
BIAS_STABILITY = "accel bias stability q2"
CALIBRATION = "bias calibration c33"
READ_NOISE = "read noise q0"
VELOCITY_RANDOM_WALK = "velocity random walk q1"
TRANSLATION_TERMS = (INITIAL, BIAS_STABILITY, CALIBRATION, READ_NOISE, VELOCITY_RANDOM_WALK)


def shares(terms: dict[str, ArrayLike]) -> dict[str, FloatArray]:
    """Each term divided by the sum of all terms (fractions summing to 1)."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in terms.items()}
    total = sum(arrays.values())
    return {k: v / total for k, v in arrays.items()}


def attitude_shares(t: ArrayLike, q1: float, q2: float, r: float, b: float) -> dict[str, FloatArray]:
    """Share of each term of eq. (1.1) in the attitude variance at t (s)."""
    return shares(attitude.variance_terms(t, q1, q2, r, b))


# Which terms of eq. (1.6) / c22(t) (nav.model.translation) make up each budget entry.
# The cross terms c13, c23 are zero here: the accel bias is uncorrelated with
# the approach-navigation errors at separation.
_GROUPS = {
    "position": {
        INITIAL: (T.P_C11, T.P_C12, T.P_C22, T.P_C13, T.P_C23),
        BIAS_STABILITY: (T.P_Q2,),
        CALIBRATION: (T.P_C33,),
        READ_NOISE: (T.P_Q0,),
        VELOCITY_RANDOM_WALK: (T.P_Q1,),
    },
    "velocity": {
        INITIAL: (T.V_C22, T.V_C23),
        BIAS_STABILITY: (T.V_Q2,),
        CALIBRATION: (T.V_C33,),
        READ_NOISE: (),
        VELOCITY_RANDOM_WALK: (T.V_Q1,),
    },
}


def translation_terms(P6_si: ArrayLike, t: ArrayLike, q0: float, q1: float, q2: float, c33: float,
                      quantity: str = "position") -> dict[str, FloatArray]:
    """Per-axis variance contributions (m^2 or m^2/s^2), each shape (len(t), 3).

    Each axis of the memo frame is propagated with the scalar terms of eq. (1.6)
    (position) or c22(t) (velocity), C(0) taken from the diagonal of the
    approach covariance; the terms are then grouped into initial nav error,
    q2, c33, q0 and q1. Their sum is the diagonal of ``propagate_exact``.
    """
    if quantity not in _GROUPS:
        raise ValueError(f"quantity must be 'position' or 'velocity', got {quantity!r}")
    P = np.asarray(P6_si, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = {name: np.zeros((t.size, 3)) for name in _GROUPS[quantity]}
    for k in range(3):
        C0 = translation.axis_C0(P, k, c33)
        if quantity == "position":
            terms = translation.position_terms(t, C0, q0, q1, q2)
        else:
            terms = translation.velocity_terms(t, C0, q1, q2)
        for name, keys in _GROUPS[quantity].items():
            out[name][:, k] = sum((terms[key] for key in keys), np.zeros(t.size))
    return out


def translation_shares(P6_si: ArrayLike, t: ArrayLike, q0: float, q1: float, q2: float, c33: float,
                       quantity: str = "position") -> dict[str, FloatArray]:
    """Shares of ``translation_terms`` per axis, each shape (len(t), 3)."""
    return shares(translation_terms(P6_si, t, q0, q1, q2, c33, quantity))


@dataclass(frozen=True)
class SharesOverTime:
    """Shares of the budget terms over the scenario's time grid ``t_s`` (s), one
    panel per gyro key (attitude) or memo-frame axis (``"position x"``): term -> share per t."""

    t_s: FloatArray
    horizon_h: float
    panels: dict[str, dict[str, FloatArray]]


def attitude_shares_over_time(A: Assumptions) -> SharesOverTime:
    """``attitude_shares`` of each gyro of ``A`` on the scenario's time grid."""
    t, st = A.scenario.time_grid_s(), A.star_tracker
    return SharesOverTime(t, A.scenario.horizon_h,
                          {g.key: attitude_shares(t, g.q1, g.q2, st.r, st.b) for g in A.gyros})


def position_shares_over_time(A: Assumptions) -> SharesOverTime:
    """``translation_shares`` of the position per memo-frame axis on the scenario's time grid."""
    t, a = A.scenario.time_grid_s(), A.accelerometer
    sh = translation_shares(A.approach_nav.P_si, t, a.q0, a.q1, a.q2, a.c33, "position")
    return SharesOverTime(t, A.scenario.horizon_h,
                          {f"position {ax}": {k: v[:, i] for k, v in sh.items()} for i, ax in enumerate(AXES)})


# --------------------------------------------------------------------------
# Budgets of the loaded assumptions at one time, and crossover times
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Budget:
    """Variance contributions at one time: ``variance[i, j]`` of term
    ``terms[i]`` in column ``columns[j]`` (a gyro key or a memo-frame axis), SI."""

    terms: tuple[str, ...]
    columns: tuple[str, ...]
    variance: FloatArray

    @property
    def total(self) -> FloatArray:
        """Variance of each column (sum over the terms)."""
        return self.variance.sum(axis=0)

    @property
    def share(self) -> FloatArray:
        """Fraction of each term in its column's variance."""
        return self.variance / self.total

    def of(self, term: str) -> FloatArray:
        """Shares of ``term`` across the columns."""
        return self.share[self.terms.index(term)]

    def others(self, *terms: str) -> FloatArray:
        """Summed share of every term but ``terms``, across the columns."""
        return sum((self.of(k) for k in self.terms if k not in terms), np.zeros(len(self.columns)))

    def largest(self, column: str) -> str:
        """The term with the largest share in ``column``."""
        return self.terms[int(np.argmax(self.share[:, self.columns.index(column)]))]


@dataclass(frozen=True)
class TermShares:
    """The share of one term (or of a set of terms) in each column's variance of a
    ``Budget`` (dimensionless, per gyro key or memo-frame axis), its largest share and
    the column where it is largest."""

    shares: FloatArray
    largest: float
    column_of_largest: str


def _term_shares(B: Budget, shares_: FloatArray) -> TermShares:
    return TermShares(shares_, shares_.max(), B.columns[int(shares_.argmax())])


def term_shares(B: Budget, term: str) -> TermShares:
    """``TermShares`` of ``term`` in ``B`` (``Budget.of``)."""
    return _term_shares(B, B.of(term))


def other_shares(B: Budget, *terms: str) -> TermShares:
    """``TermShares`` of every term of ``B`` but ``terms``, summed (``Budget.others``)."""
    return _term_shares(B, B.others(*terms))


def _t(assumptions: Assumptions, t_s: float | None) -> float:
    return assumptions.scenario.horizon_s if t_s is None else float(t_s)


def attitude_budget(assumptions: Assumptions, t_s: float | None = None) -> Budget:
    """Terms of eq. (1.1) (rad^2) per gyro at t_s (default the horizon)."""
    t, st = _t(assumptions, t_s), assumptions.star_tracker
    cols = [attitude.variance_terms(t, g.q1, g.q2, st.r, st.b) for g in assumptions.gyros]
    var = np.array([[float(c[k]) for c in cols] for k in attitude.TERMS])
    return Budget(attitude.TERMS, tuple(g.key for g in assumptions.gyros), var)


def translation_budget(assumptions: Assumptions, t_s: float | None = None, quantity: str = "position") -> Budget:
    """``translation_terms`` per memo-frame axis at t_s (m^2 or m^2/s^2)."""
    t, a = _t(assumptions, t_s), assumptions.accelerometer
    terms = translation_terms(assumptions.approach_nav.P_si, t, a.q0, a.q1, a.q2, a.c33, quantity)
    var = np.array([terms[k][0] for k in TRANSLATION_TERMS])
    return Budget(TRANSLATION_TERMS, AXES, var)


def initial_bias_over_drift(assumptions: Assumptions, t_s: float | None = None) -> dict[str, float]:
    """Per gyro key, p22 t^2 / (q2 t^3 / 3) = 3 p22 / (q2 t) at t_s: the
    initial-bias term relative to the drift term of eq. (1.1)."""
    t, st = _t(assumptions, t_s), assumptions.star_tracker
    return {g.key: 3 * attitude.steady_state(g.q1, g.q2, st.r)[2] / (g.q2 * t) for g in assumptions.gyros}


def initial_bias_over_drift_max(assumptions: Assumptions, t_s: float | None = None) -> float:
    """The largest ``initial_bias_over_drift`` over the gyros (3 p22 / (q2 t), dimensionless)."""
    return max(initial_bias_over_drift(assumptions, t_s).values())


def crossover_time(t: ArrayLike, a: ArrayLike, b: ArrayLike) -> float | None:
    """First time at which series ``a`` overtakes ``b`` (linear interpolation
    of a - b in log t), or None."""
    t = np.asarray(t, dtype=float)
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    idx = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    if idx.size == 0:
        return None
    i = int(idx[0])
    lt0, lt1 = math.log(t[i]), math.log(t[i + 1])
    frac = -d[i] / (d[i + 1] - d[i])
    return math.exp(lt0 + frac * (lt1 - lt0))


def overtakes(t: ArrayLike, shares_: dict[str, FloatArray], term: str) -> float | None:
    """Time (s) from which ``term`` has the largest share (t > 0 of the grid)."""
    t = np.asarray(t, dtype=float)
    others = np.max([v for k, v in shares_.items() if k != term], axis=0)
    return crossover_time(t[1:], shares_[term][1:], others[1:])


def stops_leading(t: ArrayLike, shares_: dict[str, FloatArray], term: str) -> float | None:
    """Time (s) at which ``term`` stops having the largest share."""
    t = np.asarray(t, dtype=float)
    others = np.max([v for k, v in shares_.items() if k != term], axis=0)
    return crossover_time(t[1:], others[1:], shares_[term][1:])


@dataclass(frozen=True)
class AttitudeCrossovers:
    """Per gyro key: from when the bias stability q2 t^3/3 leads (s), and when
    the tracker bias b^2 stops leading (s); None where it does not happen."""

    bias_stability_leads_s: dict[str, float | None]
    tracker_bias_ends_s: dict[str, float | None]


def attitude_crossovers(assumptions: Assumptions) -> AttitudeCrossovers:
    """Crossover times of the attitude budget over the scenario time grid."""
    t, st = assumptions.scenario.time_grid_s(), assumptions.star_tracker
    sh = {g.key: attitude_shares(t, g.q1, g.q2, st.r, st.b) for g in assumptions.gyros}
    return AttitudeCrossovers(
        {k: overtakes(t, s, attitude.BIAS_STABILITY) for k, s in sh.items()},
        {k: stops_leading(t, s, attitude.TRACKER_BIAS) for k, s in sh.items()},
    )


def calibration_crossovers(assumptions: Assumptions) -> tuple[float | None, ...]:
    """Per memo-frame axis, the time (s) at which the calibration term c33 t^4/4
    overtakes the initial navigation error in the position variance."""
    t, a = assumptions.scenario.time_grid_s(), assumptions.accelerometer
    sh = translation_shares(assumptions.approach_nav.P_si, t, a.q0, a.q1, a.q2, a.c33, "position")
    return tuple(crossover_time(t[1:], sh[CALIBRATION][1:, i], sh[INITIAL][1:, i]) for i in range(3))


def drift_equals_calibration_s(q2: float, c33: float, quantity: str = "position") -> float:
    """Time at which the bias-stability term equals the calibration term:
    q2 t^5/20 = c33 t^4/4 at t = 5 c33/q2 (position, eq. 1.6); q2 t^3/3 = c33 t^2
    at t = 3 c33/q2 (velocity). Infinite for q2 = 0."""
    factor = {"position": 5.0, "velocity": 3.0}[quantity]
    return factor * c33 / q2 if q2 > 0 else math.inf


@dataclass(frozen=True)
class DriftCalibrationCrossover:
    """When the accelerometer's bias-stability term equals its calibration term
    (``drift_equals_calibration_s``): in the position variance, eq. (1.6), and in the
    velocity variance c22 (s), and the position time over the horizon (dimensionless)."""

    position_s: float
    velocity_s: float
    position_over_horizon: float


def drift_calibration_crossover(assumptions: Assumptions) -> DriftCalibrationCrossover:
    """``DriftCalibrationCrossover`` of the loaded accelerometer and horizon."""
    acc = assumptions.accelerometer
    t_pos = drift_equals_calibration_s(acc.q2, acc.c33, "position")
    return DriftCalibrationCrossover(t_pos, drift_equals_calibration_s(acc.q2, acc.c33, "velocity"),
                                     t_pos / assumptions.scenario.horizon_s)
