"""Computations behind the errata and reading notes (``nav.memo.errata``): the
numbers each entry quotes, computed from the assumptions with nav's models,
and the effect of the memo's printed values on the horizon 1-sigma."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np
from numpy.typing import ArrayLike

from nav.model import attitude, translation
from nav.memo import reconstruction
from nav import units
from nav.data import Accelerometer, Assumptions
from nav.memo.quotations import QUOTES
from nav.model.sigmas import accel_params, gyro_params


def correlation(P: Any) -> np.ndarray:
    """Correlation matrix D^-1/2 P D^-1/2 of a covariance P, D = diag(P).

    A component of zero variance (known exactly; its row and column of P are
    zero, ``nav.data.schema.check_covariance``) gets a zero row and column: D^-1/2
    is then the pseudo-inverse of D^1/2, and the eigenvalues are those of the
    other components' correlation matrix plus a zero for each such component."""
    P = np.asarray(P, dtype=float)
    d = np.sqrt(np.diag(P))
    dd = np.outer(d, d)
    return np.divide(P, dd, out=np.zeros_like(P), where=dd > 0)


@dataclass(frozen=True)
class CorrelationSummary:
    """Correlation of the printed approach covariance (eq. 2.3): the y-z
    correlation, the eigenvalues of the correlation matrix (ascending) and how
    many are below 1e-3 of the largest."""

    rho_yz: float
    eigenvalues: np.ndarray
    n_small: int
    small_max: float


def approach_correlation(A: Assumptions) -> CorrelationSummary:
    """``CorrelationSummary`` of the covariance as printed in data/."""
    nav = A.approach_nav
    R = correlation(np.array(nav.covariance))
    ev = np.linalg.eigvalsh(R)
    small = ev < 1e-3 * ev[-1]
    labels = list(nav.labels)
    return CorrelationSummary(float(R[labels.index("y"), labels.index("z")]), ev, int(small.sum()),
                              float(ev[small].max()) if small.any() else math.nan)


def accel_q2_standard_rel_diff(acc: Accelerometer) -> float:
    """|q2 with the standard convention / the memo's printed q2 - 1| of the accelerometer
    (``Accelerometer.q2_standard``, ``memo_q2_m2_per_s5``; dimensionless)."""
    return abs(acc.q2_standard / acc.memo_q2_m2_per_s5 - 1.0)


def indefiniteness(P: Any, digits: int = 5) -> dict[str, float]:
    """How far a printed covariance is from positive semi-definite.

    ``min_corr_eig``: min eigenvalue of D^-1/2 P D^-1/2; ``half_unit``: half a
    unit in the last printed digit of each entry (``digits`` significant);
    ``min_corr_eig_inflated``: the same after adding that half unit to each
    variance (a change within the rounding); ``max_entry_change_half_units``:
    the largest entry change of the rank-one nearest-PSD correction, in half
    units of the entry's last digit. An entry 0 is taken as exact (no half
    unit; a zero variance, a component known exactly, stays zero)."""
    P = np.asarray(P, dtype=float)
    d = np.sqrt(np.diag(P))
    w, V = np.linalg.eigh(correlation(P))
    exponent = np.floor(np.log10(np.abs(np.where(P == 0, 1.0, P))))
    half = np.where(P == 0, 0.0, 0.5 * 10.0 ** (exponent - (digits - 1)))
    w_inf = np.linalg.eigvalsh(correlation(P + np.diag(np.diag(half))))
    corr_fix = np.abs(-w[0] * np.outer(V[:, 0], V[:, 0]) * np.outer(d, d))
    var = np.diag(P) > 0
    return {"min_corr_eig": float(w[0]), "min_eig": float(np.linalg.eigvalsh(P)[0]),
            "n_negative": int(np.sum(w < 0)), "min_corr_eig_inflated": float(w_inf[0]),
            "max_entry_change_half_units": float(np.max(np.divide(corr_fix, half, out=np.zeros_like(half),
                                                                  where=half > 0))),
            "max_variance_half_unit_rel": float(np.max(np.diag(half)[var] / np.diag(P)[var], initial=0.0))}


@dataclass(frozen=True)
class VelocityFormulaCheck:
    """Along the first principal velocity axis at ``t_s`` (s): the velocity sigma from
    c22(t) (m/s) against eq. (1.6) read literally with c11 := D_1 (m^2/s^2): a number
    whose units mix m^2/s^2 and m^2 (``literal_sigma``, and ``ratio`` = literal / c22)."""

    t_s: float
    d1: float
    c22_sigma: float
    literal_sigma: float
    ratio: float


def velocity_formula_check(A: Assumptions, t_s: float | None = None) -> VelocityFormulaCheck:
    """Section 3.2 says each principal velocity variance D_k was propagated
    with eq. (1.6): ``VelocityFormulaCheck`` at t_s (default the horizon)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc = A.accelerometer
    D, _ = translation.velocity_principal_axes(A.approach_nav.P_si)
    c22 = float(translation.velocity_variance(t, translation.initial_covariance(c22=D[0], c33=acc.c33),
                                              acc.q1, acc.q2))
    lit = float(translation.position_variance(t, translation.initial_covariance(c11=D[0], c33=acc.c33),
                                              acc.q0, acc.q1, acc.q2))
    return VelocityFormulaCheck(t, float(D[0]), math.sqrt(c22), math.sqrt(lit), math.sqrt(lit / c22))


@dataclass(frozen=True)
class VelocityFormulaExact:
    """The scalar velocity variance against the exact 6x6 velocity at ``t_s`` (s): the
    largest |scalar / exact - 1| over the memo-frame axes and the largest exact sigma (m/s)."""

    t_s: float
    worst_rel: float
    sigma_max: float


def velocity_formula_unprinted_check(A: Assumptions, t_s: float | None = None) -> VelocityFormulaExact:
    """The velocity variance c22(t) = c22 + 2 c23 t + c33 t^2 + q1 t + q2 t^3/3 on each
    memo-frame axis (c22 = P_vv,ii, c23 = 0) vs the exact 6x6 velocity (``VelocityFormulaExact``)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc, P = A.accelerometer, A.approach_nav.P_si
    exact = translation.axis_sigmas(translation.propagate_exact(P, [t], acc.q0, acc.q1, acc.q2, acc.c33))[0, 3:]
    scalar = np.sqrt([float(translation.velocity_variance(
        t, translation.initial_covariance(c22=P[3 + i, 3 + i], c33=acc.c33), acc.q1, acc.q2)) for i in range(3)])
    return VelocityFormulaExact(t, float(np.max(np.abs(scalar / exact - 1.0))), float(exact.max()))


def figure_3_4_wording(A: Assumptions, t_s: float | None = None) -> dict[str, Any]:
    """Perfect-IMU position sigma at t_s (m) from the initial position and
    velocity errors (the caption) vs from the initial velocity only (the text,
    sqrt(P_vv) t), per memo-frame axis, and their relative differences (SI: s, m, 1)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    P = A.approach_nav.P_si
    both = translation.axis_sigmas(translation.propagate_perfect_imu(P, [t]))[0, :3]
    vel_only = np.sqrt(np.diag(P)[3:]) * t
    # 0 where both are 0 (an axis whose position and velocity variances are 0: known exactly)
    ratio = np.divide(vel_only, both, out=np.full_like(both, np.inf), where=both != 0)
    rel = np.where(vel_only == both, 0.0, ratio - 1.0)
    k = int(np.argmax(np.abs(rel)))
    return {"t_s": t, "both_m": both, "velocity_only_m": vel_only, "rel": rel,
            "worst_axis": translation.AXES[k], "worst_rel": float(abs(rel[k])), "worst_signed_rel": float(rel[k])}


@dataclass(frozen=True)
class ImpactRow:
    """One quantity's horizon 1-sigma (SI) with the data, with the memo's printed
    q1, q2, and with the section 2.3 star tracker."""

    quantity: str
    unit: str
    data: float
    memo_prints: float
    general_tracker: float


def errata_impact(A: Assumptions, t_s: float | None = None) -> list[ImpactRow]:
    """1-sigma at t_s (attitude per gyro in rad, position m and velocity m/s
    per axis) with the data as loaded vs with the memo's printed values
    (gyro q1, q2, accel q2) vs with the 300 urad star tracker of section 2.3."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    st, acc = A.star_tracker, A.accelerometer
    rows = []
    nea_23 = QUOTES["general_nea"].value * units.MICRO_RAD  # section 2.3 item 6
    r300 = units.star_tracker_r(nea_23, st.delta)
    for g in A.gyros:
        mq1 = g.q1 if g.memo_q1_rad2_per_s is None else g.memo_q1_rad2_per_s
        mq2 = g.q2 if g.memo_q2_rad2_per_s3 is None else g.memo_q2_rad2_per_s3
        rows.append(ImpactRow(f"attitude, {g.name}", "deg", float(attitude.sigma(t, g.q1, g.q2, st.r, st.b)),
                              float(attitude.sigma(t, mq1, mq2, st.r, st.b)),
                              float(attitude.sigma(t, g.q1, g.q2, r300, nea_23))))
    P = A.approach_nav.P_si
    q2m = acc.q2 if acc.memo_q2_m2_per_s5 is None else acc.memo_q2_m2_per_s5
    base = translation.axis_sigmas(translation.propagate_exact(P, [t], acc.q0, acc.q1, acc.q2, acc.c33))[0]
    memo = translation.axis_sigmas(translation.propagate_exact(P, [t], acc.q0, acc.q1, q2m, acc.c33))[0]
    for i, (what, unit) in enumerate([("position", "km")] * 3 + [("velocity", "m/s")] * 3):
        rows.append(ImpactRow(f"{what} {translation.AXES[i % 3]}", unit, base[i], memo[i], base[i]))
    return rows


@dataclass(frozen=True)
class WorstImpact:
    """The largest relative change (dimensionless) of any ``ImpactRow`` under either
    alternative (``worst``, in row ``worst_row``), and the largest under the memo's prints
    for attitude and for translation."""

    worst: float
    worst_row: str
    memo_attitude: float
    memo_translation: float


def worst_impact(rows: Iterable[ImpactRow]) -> WorstImpact:
    """``WorstImpact`` of ``rows`` (``errata_impact``)."""
    rows = list(rows)
    memo = [abs(r.memo_prints / r.data - 1.0) for r in rows]
    gen = [abs(r.general_tracker / r.data - 1.0) for r in rows]
    att = [m for r, m in zip(rows, memo) if r.quantity.startswith("attitude")]
    tr = [m for r, m in zip(rows, memo) if not r.quantity.startswith("attitude")]
    col = memo if max(memo) >= max(gen) else gen
    k = int(np.argmax(col))
    return WorstImpact(max(max(memo), max(gen)), rows[k].quantity, max(att), max(tr))


def symbol_parallel_identity(A: Assumptions, t: ArrayLike | None = None) -> float:
    """max |((1.1) - b^2) / c22(t) - 1| over t with c22 := p11, c23 := p12,
    c33 := p22 and the gyro's q1, q2 in ``translation.velocity_variance``: the
    attitude model is the velocity level of the translation model."""
    t = A.scenario.time_grid_s() if t is None else np.asarray(t, dtype=float)
    worst = 0.0
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        p11, p12, p22 = attitude.steady_state(q1, q2, r)
        v = translation.velocity_variance(t, translation.initial_covariance(c22=p11, c23=p12, c33=p22), q1, q2)
        worst = max(worst, float(np.max(np.abs((attitude.variance(t, q1, q2, r, b) - b**2) / v - 1.0))))
    return worst


def memo_procedure_difference(A: Assumptions) -> dict[str, float]:
    """Position readings of the memo's procedure (``nav.memo.reconstruction``) at the
    horizon ``t_s`` (s), with the IMU and with a perfect IMU: memo-frame 1-sigma
    ``{imu|perfect}_{reading}_{axis}`` (m) and the relative differences from the exact
    propagation ``..._rel``, and the largest of the velocity-axes reading at t = 0 and
    the horizon (``worst_t0``, ``worst_horizon``; ``diag_worst`` of the memo-frame diagonal)."""
    t = A.scenario.horizon_s
    P, imu = A.approach_nav.P_si, accel_params(A)
    with_imu = reconstruction.position_readings(P, t, *imu)
    perfect = reconstruction.position_readings(P, t, 0.0, 0.0, 0.0, 0.0)
    at0 = reconstruction.position_readings(P, 0.0, *imu)
    out: dict[str, float] = {"t_s": t,
                             "worst_t0": float(np.max(np.abs(at0.rel[reconstruction.VELOCITY_AXES]))),
                             "worst_horizon": float(np.max(np.abs(with_imu.rel[reconstruction.VELOCITY_AXES]))),
                             "diag_worst": float(np.max(np.abs(with_imu.rel[reconstruction.MEMO_FRAME_DIAGONAL])))}
    for tag, r in (("imu", with_imu), ("perfect", perfect)):
        for name in reconstruction.READINGS:
            for i, ax in enumerate(translation.AXES):
                out[f"{tag}_{name}_{ax}"] = float(r.sigma[name][i])
                out[f"{tag}_{name}_{ax}_rel"] = float(r.rel[name][i])
    return out


