"""Error budgets: each term's share of the variance at time t.

Attitude (per gyro): the terms of eq. (1.1). Position / velocity (per axis of
the memo frame): initial approach-nav covariance, accel bias stability q2,
calibrated accel bias c33(0), read noise q0 and velocity random walk q1
(``propagate_exact`` split term by term). Shares are fractions summing to 1.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import attitude, translation
from .data import Assumptions
from .translation import POSITION, VELOCITY

if TYPE_CHECKING:  # pandas is imported lazily: the CLI does not need it
    import pandas as pd

FloatArray = NDArray[np.float64]

INITIAL = "initial nav"
BIAS_STABILITY = "accel bias stability q2"
CALIBRATION = "bias calibration c33"
READ_NOISE = "read noise q0"
VELOCITY_RANDOM_WALK = "velocity random walk q1"
TRANSLATION_TERMS = (INITIAL, BIAS_STABILITY, CALIBRATION, READ_NOISE, VELOCITY_RANDOM_WALK)
AXES = ("x", "y", "z")


def shares(terms: dict[str, ArrayLike]) -> dict[str, FloatArray]:
    """Each term divided by the sum of all terms (fractions summing to 1)."""
    arrays = {k: np.asarray(v, dtype=float) for k, v in terms.items()}
    total = sum(arrays.values())
    return {k: v / total for k, v in arrays.items()}


def attitude_shares(t: ArrayLike, q1: float, q2: float, r: float, b: float) -> dict[str, FloatArray]:
    """Share of each term of eq. (1.1) in the attitude variance at t (s)."""
    return shares(attitude.variance_terms(t, q1, q2, r, b))


# Which terms of eq. (1.6) / c22(t) (nav.translation) make up each budget entry.
# The cross terms c13, c23 are zero here: the accel bias is uncorrelated with
# the approach-navigation errors at separation.
_GROUPS = {
    "position": {
        INITIAL: ("c11", "2 c12 t", "c22 t^2", "c13 t^2", "c23 t^3"),
        BIAS_STABILITY: ("q2 t^5/20",),
        CALIBRATION: ("c33 t^4/4",),
        READ_NOISE: ("q0 t",),
        VELOCITY_RANDOM_WALK: ("q1 t^3/3",),
    },
    "velocity": {
        INITIAL: ("c22", "2 c23 t"),
        BIAS_STABILITY: ("q2 t^3/3",),
        CALIBRATION: ("c33 t^2",),
        READ_NOISE: (),
        VELOCITY_RANDOM_WALK: ("q1 t",),
    },
}


def translation_terms(
    P6_si: ArrayLike,
    t: ArrayLike,
    q0: float,
    q1: float,
    q2: float,
    c33: float,
    quantity: str = "position",
) -> dict[str, FloatArray]:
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
    rr = np.diag(P[POSITION, POSITION])
    rv = np.diag(P[POSITION, VELOCITY])
    vv = np.diag(P[VELOCITY, VELOCITY])
    out = {name: np.zeros((t.size, 3)) for name in _GROUPS[quantity]}
    for k in range(3):
        C0 = translation.initial_covariance(c11=rr[k], c12=rv[k], c22=vv[k], c33=c33)
        if quantity == "position":
            terms = translation.position_terms(t, C0, q0, q1, q2)
        else:
            terms = translation.velocity_terms(t, C0, q1, q2)
        for name, keys in _GROUPS[quantity].items():
            out[name][:, k] = sum((terms[key] for key in keys), np.zeros(t.size))
    return out


def translation_shares(
    P6_si: ArrayLike,
    t: ArrayLike,
    q0: float,
    q1: float,
    q2: float,
    c33: float,
    quantity: str = "position",
) -> dict[str, FloatArray]:
    """Shares of ``translation_terms`` per axis, each shape (len(t), 3)."""
    return shares(translation_terms(P6_si, t, q0, q1, q2, c33, quantity))


# --------------------------------------------------------------------------
# DataFrames from the loaded assumptions
# --------------------------------------------------------------------------
def _t(assumptions: Assumptions, t_s: float | None) -> float:
    return assumptions.scenario.horizon_s if t_s is None else float(t_s)


def attitude_budget(assumptions: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """Rows = gyro keys, columns = terms of eq. (1.1), values = shares at t_s
    (default the horizon)."""
    import pandas as pd

    t = _t(assumptions, t_s)
    st = assumptions.star_tracker
    rows = {
        g.key: {k: float(v) for k, v in attitude_shares(t, g.q1, g.q2, st.r, st.b).items()}
        for g in assumptions.gyros
    }
    return pd.DataFrame.from_dict(rows, orient="index")


def translation_budget(
    assumptions: Assumptions, t_s: float | None = None, quantity: str = "position"
) -> pd.DataFrame:
    """Rows = memo-frame axes x, y, z, columns = terms, values = shares at t_s."""
    import pandas as pd

    t = _t(assumptions, t_s)
    a = assumptions.accelerometer
    s = translation_shares(assumptions.approach_nav.P_si, t, a.q0, a.q1, a.q2, a.c33, quantity)
    return pd.DataFrame({k: v[0] for k, v in s.items()}, index=list(AXES))


def position_budget(assumptions: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """``translation_budget`` for position."""
    return translation_budget(assumptions, t_s, "position")


def velocity_budget(assumptions: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """``translation_budget`` for velocity."""
    return translation_budget(assumptions, t_s, "velocity")
