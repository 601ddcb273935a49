"""Readings of the memo's principal-axes procedure for position (memo section 3.2-3.3).

The memo describes a procedure for velocity only: diagonalize the velocity
block of the approach covariance, propagate each principal variance with the
scalar formula, map back. It does not say how Figures 3.3 and 3.4 (position)
were computed. Two natural readings, both reconstructions of ours:

* ``velocity_axes``: the velocity principal axes applied to position as well
  (the book's "memo procedure", ``translation.propagate_memo``);
* ``position_axes``: diagonalize the position block P(1:3,1:3) instead and
  propagate each principal position variance with eq. (1.6).

Against both stands the exact 6x6 propagation (``translation.propagate_exact``)
and ``memo_frame_diagonal``: eq. (1.6) applied to each memo-frame axis with
that axis's own c11, c12, c22. With an isotropic IMU the per-axis diagonal of
Phi P Phi^T + Q involves only that axis's entries, so this needs no
diagonalization and is exact. SI units throughout (m, m/s, s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav.model import translation

FloatArray = NDArray[np.float64]

READINGS = EXACT, VELOCITY_AXES, POSITION_AXES, MEMO_FRAME_DIAGONAL = (
    "exact", "velocity_axes", "position_axes", "memo_frame_diagonal")
"""The position readings, in the order the book shows them."""


@dataclass(frozen=True)
class PositionReadings:
    """Memo-frame position 1-sigma (m) at one time under each reading.

    ``sigma[name]`` has shape (3,) for x, y, z; ``rel[name]`` = sigma / exact - 1.
    """

    t_s: float
    sigma: dict[str, FloatArray]

    @property
    def rel(self) -> dict[str, FloatArray]:
        """Relative difference of each reading from the exact propagation (0 where
        both are 0, e.g. an axis of zero variance at t = 0; inf where only the
        exact sigma is 0: a reading that puts an error on an axis known exactly)."""
        ex = self.sigma[EXACT]
        return {k: np.where(v == ex, 0.0, np.divide(v, ex, out=np.full_like(v, np.inf), where=ex != 0) - 1.0)
                for k, v in self.sigma.items()}


def _principal_scalar(
    P: FloatArray, Q: FloatArray, c11: FloatArray, t: float, imu: tuple[float, float, float, float]
) -> FloatArray:
    """Eq. (1.6) along the columns of Q with principal c11 and the diagonal
    c12 = (Q^T P_rv Q)_kk, c22 = (Q^T P_vv Q)_kk; mapped back with Q, memo-frame
    position variances (m^2)."""
    q0, q1, q2, c33 = imu
    R, V = translation.POSITION, translation.VELOCITY
    c12 = np.diag(Q.T @ P[R, V] @ Q)
    c22 = np.diag(Q.T @ P[V, V] @ Q)
    var = np.array([
        float(translation.position_variance(
            t, translation.initial_covariance(c11=c11[k], c12=c12[k], c22=c22[k], c33=c33), q0, q1, q2))
        for k in range(3)
    ])
    return np.einsum("ik,k,ik->i", Q, var, Q)


def position_axes_variance(
    P6_si: ArrayLike, t_s: float, q0: float, q1: float, q2: float, c33: float
) -> FloatArray:
    """Memo-frame position variances (m^2) at t_s from the principal axes of
    the position block P(1:3,1:3) = Q D Q^T, eq. (1.6) along each axis."""
    P = np.asarray(P6_si, dtype=float)
    D, Q = np.linalg.eigh(P[translation.POSITION, translation.POSITION])
    return _principal_scalar(P, Q, D, float(t_s), (q0, q1, q2, c33))


def memo_frame_diagonal_variance(
    P6_si: ArrayLike, t_s: float, q0: float, q1: float, q2: float, c33: float
) -> FloatArray:
    """Eq. (1.6) on each memo-frame axis with its own P_xx, P_x,vx, P_vx,vx
    (no diagonalization): the exact per-axis position variances (m^2)."""
    P = np.asarray(P6_si, dtype=float)
    return _principal_scalar(P, np.eye(3), np.diag(P[translation.POSITION, translation.POSITION]),
                             float(t_s), (q0, q1, q2, c33))


def position_readings(
    P6_si: ArrayLike, t_s: float, q0: float, q1: float, q2: float, c33: float
) -> PositionReadings:
    """Position 1-sigma (m) at t_s under every reading of ``READINGS``.

    Pass q0 = q1 = q2 = c33 = 0 for Figure 3.4 (perfect IMU).
    """
    P = np.asarray(P6_si, dtype=float)
    t = float(t_s)
    exact = translation.propagate_exact(P, [t], q0, q1, q2, c33)[0]
    memo = translation.propagate_memo(P, [t], q0, q1, q2, c33)
    sig = {
        EXACT: np.sqrt(np.diag(exact)[:3]),
        VELOCITY_AXES: np.sqrt(memo.position_var[0]),
        POSITION_AXES: np.sqrt(position_axes_variance(P, t, q0, q1, q2, c33)),
        MEMO_FRAME_DIAGONAL: np.sqrt(memo_frame_diagonal_variance(P, t, q0, q1, q2, c33)),
    }
    return PositionReadings(t, sig)


def largest_abs_rel(readings: PositionReadings, name: str) -> float:
    """The largest |sigma / exact - 1| over the memo-frame axes of reading ``name``
    (``PositionReadings.rel``; dimensionless)."""
    return max(abs(readings.rel[name]))
