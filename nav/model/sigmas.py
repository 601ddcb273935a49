"""1-sigma of the loaded assumptions: the SI parameter tuples of a gyro and of
the accelerometer, and the attitude and position/velocity 1-sigma over time
(memo Figures 3.1-3.4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav.model import attitude, translation
from nav.data import Assumptions, Gyro

FloatArray = NDArray[np.float64]


def gyro_params(A: Assumptions, g: Gyro) -> tuple[float, float, float, float]:
    """(q1, q2, r, b) of gyro ``g`` with the star tracker of ``A`` (SI)."""
    st = A.star_tracker
    return g.q1, g.q2, st.r, st.b


def cubic_crossover_times(A: Assumptions) -> dict[str, float]:
    """Per gyro key, the time (s) at which the cubic term q2 t^3/3 of eq. (1.1) equals
    its constant p11(0) + b^2 (``attitude.cubic_crossover_time``)."""
    return {g.key: attitude.cubic_crossover_time(*gyro_params(A, g)) for g in A.gyros}


def accel_params(A: Assumptions) -> tuple[float, float, float, float]:
    """(q0, q1, q2, c33) of the accelerometer (SI)."""
    a = A.accelerometer
    return a.q0, a.q1, a.q2, a.c33


def translation_sigmas(A: Assumptions, t: ArrayLike) -> FloatArray:
    """Per-axis 1-sigma [x, y, z (m), vx, vy, vz (m/s)] at t (s); shape (len(t), 6)."""
    return translation.axis_sigmas(translation.propagate_exact(A.approach_nav.P_si, t, *accel_params(A)))


def attitude_sigma(A: Assumptions, g: Gyro, t: ArrayLike) -> FloatArray:
    """Attitude 1-sigma (rad) of gyro ``g`` at t (s), eq. (1.1)."""
    return attitude.sigma(t, *gyro_params(A, g))


@dataclass(frozen=True)
class TranslationCurves:
    """1-sigma curves of one propagation case over ``t`` (s, t > 0).

    ``position_m`` / ``velocity_m_per_s``: memo-frame x, y, z (shape (n, 3));
    ``*_principal``: principal axes, descending (n, 3); ``*_rss``: RSS of x, y, z (n,).
    """

    t: np.ndarray
    position_m: np.ndarray
    velocity_m_per_s: np.ndarray
    position_principal_m: np.ndarray
    velocity_principal_m_per_s: np.ndarray
    position_rss_m: np.ndarray
    velocity_rss_m_per_s: np.ndarray


def time_grid(assumptions) -> np.ndarray:
    """The scenario's log-spaced grid without t = 0 (log axes), ending at the horizon."""
    t = assumptions.scenario.time_grid_s()
    return t[t > 0]


def attitude_curves(assumptions, t: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Attitude 1-sigma (rad) per gyro name over t (s), eq. (1.1)."""
    t = time_grid(assumptions) if t is None else np.asarray(t, dtype=float)
    st = assumptions.star_tracker
    return {g.name: attitude.sigma(t, g.q1, g.q2, st.r, st.b) for g in assumptions.gyros}


def translation_curves(assumptions, t: np.ndarray | None = None, perfect_imu: bool = False) -> TranslationCurves:
    """Exact 6x6 propagation of the approach covariance (Figures 3.2-3.4)."""
    t = time_grid(assumptions) if t is None else np.asarray(t, dtype=float)
    P = assumptions.approach_nav.P_si
    if perfect_imu:
        Pt = translation.propagate_perfect_imu(P, t)
    else:
        a = assumptions.accelerometer
        Pt = translation.propagate_exact(P, t, a.q0, a.q1, a.q2, a.c33)
    sig = translation.axis_sigmas(Pt)
    pos, vel = sig[:, translation.POSITION], sig[:, translation.VELOCITY]
    return TranslationCurves(
        t=t,
        position_m=pos,
        velocity_m_per_s=vel,
        position_principal_m=translation.principal_sigmas(Pt[:, translation.POSITION, translation.POSITION]),
        velocity_principal_m_per_s=translation.principal_sigmas(Pt[:, translation.VELOCITY, translation.VELOCITY]),
        position_rss_m=translation.rss(pos),
        velocity_rss_m_per_s=translation.rss(vel),
    )

