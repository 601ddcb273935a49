"""The closed forms (eqs. 1.1-1.6) against independent oracles, on the
loaded assumptions: the Riccati steady state, Van Loan propagation, seeded
Monte Carlo, and the filter that samples the star tracker (chapter 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav.model import attitude, translation, verify
from nav.data import Assumptions
from nav.model.sigmas import accel_params, gyro_params
from nav.model.translation import AXES, axis_C0, nine_state_P0

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Comparison:
    """A closed form and an oracle on the same times (variances, SI)."""

    label: str
    t: FloatArray
    closed: FloatArray
    oracle: FloatArray

    @property
    def rel(self) -> FloatArray:
        """closed / oracle - 1 (0 where both are 0: a zero variance of P at t = 0,
        a component known exactly; inf where only the oracle is 0)."""
        c, o = np.asarray(self.closed, dtype=float), np.asarray(self.oracle, dtype=float)
        return np.where(c == o, 0.0, np.divide(c, o, out=np.full_like(c, np.inf), where=o != 0) - 1.0)

    @property
    def worst(self) -> float:
        """max |closed / oracle - 1| over the times."""
        return float(np.max(np.abs(self.rel)))


def attitude_vs_van_loan(A: Assumptions, t: ArrayLike | None = None) -> dict[str, Comparison]:
    """Eq. (1.1) vs the Van Loan propagation of the Riccati steady state, per gyro.

    Oracle: Phi(t) P_ss Phi(t)^T + Qd(t) (``verify.van_loan``), P_ss from
    ``solve_continuous_are``, plus b^2 (rad^2). Keys are gyro keys."""
    t = A.scenario.time_grid_s() if t is None else np.atleast_1d(np.asarray(t, dtype=float))
    out = {}
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        p11, p12, p22 = verify.riccati_steady_state(q1, q2, r)
        F, Qc = verify.attitude_model(q1, q2)
        oracle = verify.van_loan(F, Qc, [[p11, p12], [p12, p22]], t)[:, 0, 0] + b**2
        out[g.key] = Comparison(g.name, t, attitude.variance(t, q1, q2, r, b), oracle)
    return out


def translation_vs_van_loan(A: Assumptions, t: ArrayLike | None = None) -> dict[str, Comparison]:
    """Per-axis eq. (1.6) and c22(t) vs the 9-state Van Loan propagation of P.

    Closed forms: ``translation.position_variance`` / ``velocity_variance``
    with C(0) of each memo-frame axis (``axis_C0``). Oracle: the diagonal of
    the Van Loan propagation of the full 6x6 approach covariance plus c33 I.
    Keys "position x" ... "velocity z" (m^2, m^2/s^2)."""
    t = A.scenario.time_grid_s() if t is None else np.atleast_1d(np.asarray(t, dtype=float))
    q0, q1, q2, c33 = accel_params(A)
    P = A.approach_nav.P_si
    F, Qc = verify.translation_model_3d(q0, q1, q2)
    vl = np.diagonal(verify.van_loan(F, Qc, nine_state_P0(P, c33), t), axis1=1, axis2=2)
    out = {}
    for i, ax in enumerate(AXES):
        C0 = axis_C0(P, i, c33)
        out[f"position {ax}"] = Comparison(f"position {ax}", t, translation.position_variance(t, C0, q0, q1, q2), vl[:, i])
    for i, ax in enumerate(AXES):
        C0 = axis_C0(P, i, c33)
        out[f"velocity {ax}"] = Comparison(f"velocity {ax}", t, translation.velocity_variance(t, C0, q1, q2), vl[:, 3 + i])
    return out



@dataclass(frozen=True)
class SteadyStateCheck:
    """Eqs. (1.2)-(1.5) and the Riccati solution for one gyro:
    (p11 rad^2, p12 rad^2/s, p22 rad^2/s^2) each."""

    key: str
    name: str
    closed: tuple[float, float, float]
    riccati: tuple[float, float, float]

    @property
    def rel(self) -> tuple[float, float, float]:
        """closed / riccati - 1 per entry."""
        return tuple(a / b - 1.0 for a, b in zip(self.closed, self.riccati))  # type: ignore[return-value]

    @property
    def worst(self) -> float:
        """max |closed / riccati - 1|."""
        return max(abs(x) for x in self.rel)


def steady_state_vs_riccati(A: Assumptions) -> dict[str, SteadyStateCheck]:
    """Eqs. (1.2)-(1.5) vs ``solve_continuous_are`` per gyro key."""
    out = {}
    for g in A.gyros:
        q1, q2, r, _ = gyro_params(A, g)
        out[g.key] = SteadyStateCheck(g.key, g.name, attitude.steady_state(q1, q2, r),
                                      verify.riccati_steady_state(q1, q2, r))
    return out


@dataclass(frozen=True)
class MonteCarloCheck:
    """Monte Carlo sample variances against a closed form (SI variances)."""

    label: str
    t: FloatArray
    closed: FloatArray
    mc: FloatArray
    lower: FloatArray
    upper: FloatArray
    n_paths: int
    confidence: float

    @property
    def inside(self) -> NDArray[np.bool_]:
        """Whether the closed form lies in the chi-square band at each time."""
        return (self.lower <= self.closed) & (self.closed <= self.upper)

    @property
    def sigma_ratio(self) -> FloatArray:
        """Monte Carlo sample sigma / closed-form sigma."""
        return np.sqrt(self.mc / self.closed)

    @property
    def worst(self) -> float:
        """max |MC sigma / closed sigma - 1|."""
        return float(np.max(np.abs(self.sigma_ratio - 1.0)))


def monte_carlo_checks(A: Assumptions) -> dict[str, MonteCarloCheck]:
    """Seeded Monte Carlo (paths, steps, seed from data/scenario.toml).

    Attitude: ``verify.monte_carlo_attitude`` per gyro (keys = gyro keys).
    Translation: the 9-state model from the full approach covariance plus the
    calibrated accel bias (keys "position x" ... "velocity z"). Each compared
    with eq. (1.1) / the per-axis eq. (1.6) and c22(t)."""
    sc = A.scenario
    t = sc.monte_carlo_times_s()
    out: dict[str, MonteCarloCheck] = {}
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        mc = verify.monte_carlo_attitude(q1, q2, r, b, t, sc.monte_carlo_paths, sc.monte_carlo_seed)
        out[g.key] = MonteCarloCheck(g.name, t, attitude.variance(t, q1, q2, r, b), mc.variance[:, 0],
                                     mc.lower[:, 0], mc.upper[:, 0], mc.n_paths, mc.confidence)
    q0, q1, q2, c33 = accel_params(A)
    P = A.approach_nav.P_si
    F, Qc = verify.translation_model_3d(q0, q1, q2)
    mc = verify.monte_carlo(F, Qc, nine_state_P0(P, c33), t, sc.monte_carlo_paths, sc.monte_carlo_seed + 1,
                            H=np.eye(9)[:6])
    for i, ax in enumerate(AXES):
        C0 = axis_C0(P, i, c33)
        pos = translation.position_variance(t, C0, q0, q1, q2)
        vel = translation.velocity_variance(t, C0, q1, q2)
        out[f"position {ax}"] = MonteCarloCheck(f"position {ax}", t, pos, mc.variance[:, i], mc.lower[:, i],
                                                mc.upper[:, i], mc.n_paths, mc.confidence)
        out[f"velocity {ax}"] = MonteCarloCheck(f"velocity {ax}", t, vel, mc.variance[:, 3 + i],
                                                mc.lower[:, 3 + i], mc.upper[:, 3 + i], mc.n_paths, mc.confidence)
    return out


@dataclass(frozen=True)
class SampledFilter:
    """Continuous steady state (eqs. 1.2-1.5) vs the sampled filter's (SI).

    ``continuous``, ``pre``, ``post`` are (p11 rad^2, p12 rad^2/s, p22 rad^2/s^2);
    ``sigma_*`` the 1-sigma (rad) at ``t_s`` propagated with eq. (1.1) from each."""

    key: str
    name: str
    continuous: tuple[float, float, float]
    pre: tuple[float, float, float]
    post: tuple[float, float, float]
    t_s: float
    sigma_continuous: float
    sigma_pre: float
    sigma_post: float


def sampled_filter_comparison(A: Assumptions, t_s: float | None = None) -> dict[str, SampledFilter]:
    """The memo's steady state is the Delta -> 0 limit at fixed r = Delta sigma^2.

    The exact filter samples the star tracker every Delta with variance sigma^2;
    ``verify.sampled_filter_steady_state`` gives its steady state just before
    (pre) and just after (post) an update. Separation at an update means the
    free propagation (eq. 1.1) starts from ``post``."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    st = A.star_tracker
    out = {}
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        cont = attitude.steady_state(q1, q2, r)
        pre_m, post_m = verify.sampled_filter_steady_state(q1, q2, st.sigma, st.delta)
        pre = (float(pre_m[0, 0]), float(pre_m[0, 1]), float(pre_m[1, 1]))
        post = (float(post_m[0, 0]), float(post_m[0, 1]), float(post_m[1, 1]))
        s = lambda p0: float(attitude.sigma(t, q1, q2, r, b, p0=p0))  # noqa: E731
        out[g.key] = SampledFilter(g.key, g.name, cont, pre, post, t, s(cont), s(pre), s(post))
    return out


def sampled_sigma_rel_diff(A: Assumptions) -> dict[str, float]:
    """Per gyro key, |sigma(horizon) from the sampled filter's post-update
    steady state / from the continuous one - 1|."""
    return {k: abs(v.sigma_post / v.sigma_continuous - 1.0) for k, v in sampled_filter_comparison(A).items()}


@dataclass(frozen=True)
class Summary:
    """The worst discrepancies of chapter 5 (dimensionless relative differences).

    steady_state: eqs. (1.2)-(1.5) vs Riccati; van_loan_attitude /
    van_loan_translation: closed forms vs Van Loan; eps: machine epsilon;
    mc_points / mc_inside: Monte Carlo times in total and inside the band;
    mc_confidence, mc_worst: worst |MC sigma / closed sigma - 1|; mc_rel_sd:
    1/sqrt(2 N), the relative standard deviation of a sample sigma of N paths;
    sampled_pre11 / sampled_post11: largest p11 change of the sampled filter
    before / after an update (signed: + above, - below the continuous value);
    sampled_all: largest |change| of any steady-state entry; sampled_sigma:
    largest |change| of the horizon 1-sigma."""

    steady_state: float
    van_loan_attitude: float
    van_loan_translation: float
    eps: float
    mc_points: int
    mc_inside: int
    mc_confidence: float
    mc_worst: float
    mc_rel_sd: float
    sampled_pre11: float
    sampled_post11: float
    sampled_all: float
    sampled_sigma: float

    @property
    def van_loan_ulp(self) -> float:
        """The worst Van Loan discrepancy in units of the machine epsilon."""
        return max(self.van_loan_attitude, self.van_loan_translation) / self.eps

    @property
    def sampled_post11_drop(self) -> float:
        """How far the sampled filter's p11 just after an update falls below the
        continuous value at most: -``sampled_post11`` (dimensionless)."""
        return -self.sampled_post11

    @property
    def mc_outside(self) -> int:
        """Monte Carlo times outside the band."""
        return self.mc_points - self.mc_inside

    @property
    def mc_expected_outside(self) -> float:
        """Times expected outside the band: (1 - confidence) x times."""
        return (1 - self.mc_confidence) * self.mc_points


def summary(
    ss: dict[str, SteadyStateCheck], att: dict[str, Comparison], trn: dict[str, Comparison],
    mc: dict[str, MonteCarloCheck], sf: dict[str, SampledFilter], monte_carlo_paths: int,
) -> Summary:
    """``Summary`` of the checks of this module, from their results:
    ``steady_state_vs_riccati``, ``attitude_vs_van_loan``,
    ``translation_vs_van_loan``, ``monte_carlo_checks`` and
    ``sampled_filter_comparison`` of one set of assumptions, whose
    ``scenario.monte_carlo_paths`` is given last (the chapter computes each
    check once and shows it; the summary takes them rather than computing
    them all again)."""
    rel = lambda a, b: a / b - 1.0  # noqa: E731
    return Summary(
        max(c.worst for c in ss.values()),
        max(c.worst for c in att.values()), max(c.worst for c in trn.values()), float(np.finfo(float).eps),
        sum(c.t.size for c in mc.values()), sum(int(c.inside.sum()) for c in mc.values()),
        next(iter(mc.values())).confidence, max(c.worst for c in mc.values()),
        1.0 / np.sqrt(2 * monte_carlo_paths),
        max(rel(v.pre[0], v.continuous[0]) for v in sf.values()),
        min(rel(v.post[0], v.continuous[0]) for v in sf.values()),
        max(abs(rel(x, c)) for v in sf.values() for p in (v.pre, v.post) for x, c in zip(p, v.continuous)),
        max(abs(rel(s, v.sigma_continuous)) for v in sf.values() for s in (v.sigma_pre, v.sigma_post)),
    )
