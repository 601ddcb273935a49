"""Computations of the chapters beyond the memo (chapters 5-10).

Everything here is a pure function of the loaded assumptions
(:class:`nav.data.Assumptions`) or of SI numbers; nothing reads or writes files.
Units are SI (m, s, rad) unless a name says otherwise (``_deg``, ``_h``,
``_micro_g`` ...).

Sections
--------
verification   closed forms (eqs. 1.1-1.6) vs Riccati, Van Loan, Monte Carlo;
               the continuous steady state (1.2)-(1.5) vs the sampled filter
errata         every place where the memo's prints disagree with its own specs,
               formulas or each other, computed
budget         the terms of eqs. (1.1) and (1.6) at a time, as tables
trade          30-h errors over grids of the IMU specs and over horizons
conventions    readings of "bias stability" (memo, IEEE Std 952 / Allan)
               and what each does to the 30-h numbers
what-if        in-memory variants of the assumptions (``dataclasses.replace``)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Iterable

import numpy as np
import pandas as pd
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from . import attitude, budget, report, translation, units, verify
from .data import Assumptions, Gyro

FloatArray = NDArray[np.float64]

AXES = ("x", "y", "z")


# ==========================================================================
# What the memo prints and data/ does not hold (quoted, never used as inputs)
# ==========================================================================
@dataclass(frozen=True)
class MemoText:
    """Printed items of memo EM-3455-00-005 that are not assumptions.

    They are quoted by the errata (chapter 6) and compared with what the
    assumptions in ``data/`` and the memo's own formulas give.
    """

    general_nea_rad: float = 300e-6
    """Section 2.3 item 6: "Attitude from a 300 urad Star tracker @ 2 Hz"."""
    general_rate_hz: float = 2.0
    """Section 2.3 item 6: the star tracker rate, 2 Hz."""
    velocity_block_matlab: tuple[int, int] = (3, 6)
    """Section 3.2: "diagonalizing the lower right covariance P(3:6,3:6)"."""
    velocity_block_correct_matlab: tuple[int, int] = (4, 6)
    """The 1-based range of the velocity rows/columns of u = [x y z xdot ydot zdot]."""
    printed_digits: int = 5
    """Significant digits of the printed q1, q2 and of P (eq. 2.3)."""
    section4_numbered_comments: tuple[str, ...] = (
        "all results are 1-sigma, per axis",
        "all results rest on optimal filtering theory and carry zero margin",
        "g-sensitive errors and scale factors would make the results worse",
        "Schuler dynamics would bound horizontal errors, not altitude",
        "in-flight accelerometer calibration to 4.5 micro-g is assumed (Cassini)",
    )
    """Section 4: the numbered comments, paraphrased (one entry each)."""
    section4_unnumbered_sentences: tuple[str, ...] = (
        "scalar covariance formulas were given for attitude and position/velocity",
        "several comments are worth making",
    )
    """Section 4: the two sentences before the numbered list."""


MEMO = MemoText()


def md_value(value: float | int | None, digits: int = 4) -> str:
    """A number as MyST text for prose: integers as such; moderate magnitudes
    (1e-3 to 1e5) to ``digits`` significant digits without trailing zeros;
    others as a ``{math}`` role m x 10^e with trailing zeros of m dropped;
    None or NaN as a dash."""
    if value is None:
        return "—"
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return str(int(value))
    x = float(value)
    if not math.isfinite(x):
        return "—"
    if x == 0 or 1e-3 <= abs(x) < 1e5:
        text = f"{x:.{digits}g}"
        return f"{x:.0f}" if "e" in text else text
    m, e = f"{x:.{digits - 1}e}".split("e")
    if "." in m:
        m = m.rstrip("0").rstrip(".")
    return "{math}`" + m + r"\times 10^{" + str(int(e)) + "}`"


def round_sig(x: float, digits: int) -> float:
    """``x`` rounded to ``digits`` significant digits (as the memo prints)."""
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits - 1}e}")


def rel_diff(value: float, reference: float) -> float:
    """value / reference - 1 (dimensionless)."""
    return value / reference - 1.0


def fmt(x: float, digits: int = 4) -> str:
    """Short text for a number in a table cell or an explanation: ``digits``
    significant digits, trailing zeros dropped (Python's ``g`` format)."""
    return f"{x:.{digits}g}"


# ==========================================================================
# shared helpers
# ==========================================================================
def gyro_params(A: Assumptions, g: Gyro) -> tuple[float, float, float, float]:
    """(q1, q2, r, b) of gyro ``g`` with the star tracker of ``A`` (SI)."""
    st = A.star_tracker
    return g.q1, g.q2, st.r, st.b


def accel_params(A: Assumptions) -> tuple[float, float, float, float]:
    """(q0, q1, q2, c33) of the accelerometer (SI)."""
    a = A.accelerometer
    return a.q0, a.q1, a.q2, a.c33


def axis_C0(P6_si: ArrayLike, axis: int, c33: float) -> FloatArray:
    """C(0) of eq. (1.7) for memo-frame ``axis`` (0, 1, 2) from the 6x6 P (SI).

    c11 = P[i, i], c12 = P[i, i+3], c22 = P[i+3, i+3], c13 = c23 = 0 (the
    accel bias error is uncorrelated with the approach-nav errors)."""
    P = np.asarray(P6_si, dtype=float)
    i = axis
    return translation.initial_covariance(c11=P[i, i], c12=P[i, i + 3], c22=P[i + 3, i + 3], c33=c33)


def nine_state_P0(P6_si: ArrayLike, c33: float) -> FloatArray:
    """9x9 initial covariance of [r(3), v(3), a(3)]: P (eq. 2.3, SI) and c33 I."""
    P9 = np.zeros((9, 9))
    P9[:6, :6] = np.asarray(P6_si, dtype=float)
    P9[6:, 6:] = c33 * np.eye(3)
    return P9


def translation_sigmas(A: Assumptions, t: ArrayLike) -> FloatArray:
    """Per-axis 1-sigma [x, y, z (m), vx, vy, vz (m/s)] at t (s); shape (len(t), 6)."""
    return translation.axis_sigmas(translation.propagate_exact(A.approach_nav.P_si, t, *accel_params(A)))


def attitude_sigma(A: Assumptions, g: Gyro, t: ArrayLike) -> FloatArray:
    """Attitude 1-sigma (rad) of gyro ``g`` at t (s), eq. (1.1)."""
    return attitude.sigma(t, *gyro_params(A, g))


# ==========================================================================
# Chapter 5: verification
# ==========================================================================
@dataclass(frozen=True)
class Comparison:
    """A closed form and an oracle on the same times (variances, SI)."""

    label: str
    t: FloatArray
    closed: FloatArray
    oracle: FloatArray

    @property
    def rel(self) -> FloatArray:
        """closed / oracle - 1."""
        return self.closed / self.oracle - 1.0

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


def steady_state_vs_riccati(A: Assumptions) -> pd.DataFrame:
    """Eqs. (1.2)-(1.5) vs ``solve_continuous_are``: rows gyro keys, columns
    p11, p12, p22 of both and the max relative difference."""
    rows = {}
    for g in A.gyros:
        q1, q2, r, _ = gyro_params(A, g)
        cf = attitude.steady_state(q1, q2, r)
        ri = verify.riccati_steady_state(q1, q2, r)
        rows[g.key] = {
            "p11": cf[0], "p12": cf[1], "p22": cf[2],
            "riccati p11": ri[0], "riccati p12": ri[1], "riccati p22": ri[2],
            "worst rel": max(abs(a / b - 1.0) for a, b in zip(cf, ri)),
        }
    return pd.DataFrame.from_dict(rows, orient="index")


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


# ==========================================================================
# Chapter 6: errata and reading notes
# ==========================================================================
@dataclass(frozen=True)
class Erratum:
    """One disagreement (or checked agreement) in the memo, computed.

    ``printed`` / ``computed`` are table texts; ``printed_value`` /
    ``computed_value`` the numbers behind them (``None`` for a wording item);
    ``rel_diff`` = printed_value / computed_value - 1 where that is meaningful;
    ``values`` holds every number the chapter's paragraph quotes."""

    key: str
    location: str
    subject: str
    printed: str
    computed: str
    rel_diff: float | None
    explanation: str
    printed_value: float | None = None
    computed_value: float | None = None
    values: dict[str, Any] | None = None


def _short(name: str) -> str:
    """'Honeywell MIMU (RLG GG1320)' -> 'Honeywell MIMU'."""
    return name.split(" (")[0].strip()


def _m(latex: str) -> str:
    """A MyST inline math role (table cells are parsed as MyST)."""
    return "{math}`" + latex + "`"


# math roles with backslashes (not allowed inside f-string expressions in 3.11)
_M0 = _m(r"\sigma_b^2")
_M1 = _m(r"\sigma_b^2/q_2")
_M2 = _m(r"q_2 = \sigma_b^2/T")
_M3 = _m(r"\sqrt{c_{33}(0)}")
_M4 = _m(r"\Delta")
_M5 = _m(r"\sigma_x")
_M6 = _m(r"\sqrt{c_{33}(0) + q_2 t}")
_M7 = _m(r"r = \Delta\sigma^2")
_M8 = _m(r"1/\Delta")
_M9 = _m(r"q_0 = \sigma_v^2/f_s")
_M10 = _m(r"\sqrt{12}")
_M11 = _m(r"\sigma_b")
_M12 = _m(r"\tau = T")
_M13 = _m(r"q_2 = 3\sigma_b^2/T")
_M14 = _m(r"q_2 = \sigma_a^2/T")
_M15 = _m(r"\sigma_a")
_M16 = _m(r"q_2 = 3\sigma_a^2/T")


def _micro_g(a_m_per_s2: float) -> float:
    return units.to_micro_g(a_m_per_s2)


def errata(A: Assumptions) -> list[Erratum]:
    """Every place where the memo's printed values, indices, units or wording
    disagree with its own specs, formulas or each other (section order).

    Printed values are the ``memo_*`` fields of data/ and :data:`MEMO`; the
    computed ones follow from the specs in data/ through ``nav``. Entries whose
    printed value is absent from data/ are left out."""
    out: list[Erratum] = []
    st, acc = A.star_tracker, A.accelerometer
    digits = MEMO.printed_digits

    # --- 2.1: gyro bias stability needs an interval -----------------------
    for g in A.gyros:
        if g.memo_q2_rad2_per_s3 is None:
            continue
        sb = g.bias_sigma_deg_per_h * units.DEG / units.HOUR  # rad/s
        implied_T = sb**2 / g.memo_q2_rad2_per_s3
        out.append(Erratum(
            key=f"gyro_q2_interval_{g.key}",
            location="2.1",
            subject=f"{_short(g.name)}: {_m('q_2')} in rad²/s³ from a bias stability in deg/h",
            printed=f"{_m('q_2')} = {fmt(g.memo_q2_rad2_per_s3, digits)} rad²/s³ from {fmt(g.bias_sigma_deg_per_h)} deg/h",
            computed=f"{_M0} = {fmt(sb**2)} rad²/s²; {_M1} = {fmt(implied_T)} s",
            rel_diff=None,
            explanation=(f"{_M2} with an unstated {_m('T')} = "
                         f"{fmt(implied_T / units.HOUR, 3)} h: deg/h read as deg/h/√h"),
            printed_value=g.memo_q2_rad2_per_s3,
            computed_value=sb**2,
            values={"sigma_b_rad_per_s": sb, "sigma_b2": sb**2, "implied_T_s": implied_T,
                    "implied_T_h": implied_T / units.HOUR, "interval_h": g.bias_stability_interval_h},
        ))
    # --- 2.1: printed q2 digits -------------------------------------------
    for g in A.gyros:
        if g.memo_q2_rad2_per_s3 is None:
            continue
        q2 = g.q2
        if round_sig(q2, digits) == round_sig(g.memo_q2_rad2_per_s3, digits):
            continue
        out.append(Erratum(
            key=f"gyro_q2_digits_{g.key}",
            location="2.1",
            subject=f"{_short(g.name)}: printed {_m('q_2')}",
            printed=f"{fmt(g.memo_q2_rad2_per_s3, digits)} rad²/s³",
            computed=f"{fmt(q2, digits)} rad²/s³",
            rel_diff=rel_diff(g.memo_q2_rad2_per_s3, q2),
            explanation=(f"agrees to {digits - 1} digits; the {digits}th is a slip "
                         "(the same formula reproduces the other gyro prints)"),
            printed_value=g.memo_q2_rad2_per_s3,
            computed_value=q2,
            values={
                "q2": q2, "q2_4": round_sig(q2, digits - 1),
                "memo_4": round_sig(g.memo_q2_rad2_per_s3, digits - 1),
                # q2 scales with DEG^2: effect of a rounded pi or a rounded radian
                "pi_rounded_rel": (units.PI_ROUNDED / math.pi) ** 2 - 1.0,
                "deg_per_rad_rounded": units.DEG_PER_RAD_ROUNDED,
                "rad_rounded_rel": (1.0 / (units.DEG_PER_RAD_ROUNDED * units.DEG)) ** 2 - 1.0,
            },
        ))
    for g in A.gyros:
        if g.memo_q1_rad2_per_s is None or round_sig(g.q1, digits) == round_sig(g.memo_q1_rad2_per_s, digits):
            continue
        out.append(Erratum(
            key=f"gyro_q1_digits_{g.key}", location="2.1", subject=f"{_short(g.name)}: printed {_m('q_1')}",
            printed=f"{fmt(g.memo_q1_rad2_per_s, digits)} rad²/s", computed=f"{fmt(g.q1, digits)} rad²/s",
            rel_diff=rel_diff(g.memo_q1_rad2_per_s, g.q1), explanation="printed q1 differs from its spec",
            printed_value=g.memo_q1_rad2_per_s, computed_value=g.q1, values={"q1": g.q1},
        ))
    # --- 2.1: accelerometer q2 --------------------------------------------
    if acc.memo_q2_m2_per_s5 is not None:
        q2_memo_conv = acc.q2_memo_convention
        q2_g0_30d = units.accel_q2(acc.bias_sigma_milli_g, acc.bias_stability_interval_months * units.MEMO_MONTH)
        q2_98_jul = units.accel_q2(acc.bias_sigma_milli_g, acc.bias_stability_interval_s, gravity=units.MEMO_GRAVITY)
        out.append(Erratum(
            key="accel_q2",
            location="2.1",
            subject=f"accelerometer {_m('q_2')} from the bias stability",
            printed=f"{fmt(acc.memo_q2_m2_per_s5)} m²/s⁵",
            computed=f"{fmt(acc.q2)} m²/s⁵ ({_m('g_0')}, {fmt(units.JULIAN_YEAR / units.DAY, 5)}-day year)",
            rel_diff=rel_diff(acc.memo_q2_m2_per_s5, acc.q2),
            explanation=(f"reproduced ({fmt(q2_memo_conv, digits)}) with {_m('g')} = {fmt(units.MEMO_GRAVITY)} m/s² "
                         f"and {fmt(units.MEMO_MONTH / units.DAY)}-day months"),
            printed_value=acc.memo_q2_m2_per_s5,
            computed_value=acc.q2,
            values={"q2": acc.q2, "q2_memo_convention": q2_memo_conv, "q2_g0_30day": q2_g0_30d,
                    "q2_98_julian": q2_98_jul, "g0": units.STANDARD_GRAVITY, "g_memo": units.MEMO_GRAVITY,
                    "year_days": units.JULIAN_YEAR / units.DAY, "month_days": units.MEMO_MONTH / units.DAY,
                    "months": acc.bias_stability_interval_months,
                    "memo_year_days": acc.bias_stability_interval_months * units.MEMO_MONTH / units.DAY,
                    "sigma_milli_g": acc.bias_sigma_milli_g},
        ))
    # --- 2.1 vs 2.3 item 2 / 4 item 5: micro-g ----------------------------
    if acc.memo_bias_micro_g is not None:
        a_cal = acc.bias_calibration_sigma_m_per_s2
        ug = acc.bias_calibration_micro_g
        implied_g = a_cal / (acc.memo_bias_micro_g * 1e-6)
        out.append(Erratum(
            key="micro_g",
            location="2.1; 2.3, 4",
            subject=f"calibrated accel bias {_m('c_{33}(0)')} in micro-g",
            printed=f"{fmt(acc.memo_bias_micro_g)} micro-g",
            computed=f"{_M3} = {fmt(a_cal)} m/s² = {fmt(ug)} µg",
            rel_diff=rel_diff(acc.memo_bias_micro_g, ug),
            explanation=f"the memo's 1 µg = {fmt(units.MEMO_MICRO_G)} m/s², i.e. {_m('g')} = {fmt(implied_g)} m/s²",
            printed_value=acc.memo_bias_micro_g,
            computed_value=ug,
            values={"c33": acc.c33, "sqrt_c33": a_cal, "micro_g": ug, "implied_g": implied_g,
                    "quantization": acc.velocity_quantization_m_per_s_per_count,
                    "window_s": acc.bias_calibration_window_s},
        ))
    # --- 2.1 vs 2.3 item 6: star tracker NEA ------------------------------
    nea = st.nea_rad
    alt = replace(A, star_tracker=replace(st, nea_rad=MEMO.general_nea_rad))
    alt_both = replace(A, star_tracker=replace(st, nea_rad=MEMO.general_nea_rad, bias_rad=MEMO.general_nea_rad))
    t_h = A.scenario.horizon_s
    eff = {}
    for g in A.gyros:
        base = float(attitude_sigma(A, g, t_h))
        eff[g.key] = {
            "base_rad": base,
            "nea_only_rel": float(attitude_sigma(alt, alt.gyro(g.key), t_h)) / base - 1.0,
            "nea_and_bias_rel": float(attitude_sigma(alt_both, alt_both.gyro(g.key), t_h)) / base - 1.0,
        }
    worst_eff = max(abs(v["nea_and_bias_rel"]) for v in eff.values())
    out.append(Erratum(
        key="star_tracker_nea",
        location="2.1; 2.3",
        subject="star tracker NEA",
        printed=f"{fmt(MEMO.general_nea_rad / units.MICRO_RAD)} µrad @ {fmt(MEMO.general_rate_hz)} Hz (2.3)",
        computed=f"{fmt(nea / units.MICRO_RAD)} µrad, {_M4} = {fmt(st.delta)} s (2.1)",
        rel_diff=rel_diff(MEMO.general_nea_rad, nea),
        explanation=(f"2.3 rounds the 2.1 value; the {fmt(t_h / units.HOUR)}-h attitude 1-sigma moves by at most "
                     f"{fmt(100 * worst_eff, 2)} %"),
        printed_value=MEMO.general_nea_rad,
        computed_value=nea,
        values={"nea_urad": nea / units.MICRO_RAD, "general_urad": MEMO.general_nea_rad / units.MICRO_RAD,
                "rate_hz": 1.0 / st.delta, "memo_rate_hz": MEMO.general_rate_hz,
                "third_of_mrad_urad": 1e-3 / 3 / units.MICRO_RAD, "effect": eff, "worst_effect": worst_eff},
    ))
    # --- 2.2: units of P ----------------------------------------------------
    Pkm = A.approach_nav.P_km
    out.append(Erratum(
        key="p_units",
        location="2.2",
        subject=f"units of the entries of {_m('P')} (2.3)",
        printed=f"“position errors in km”; {_m('P(1,1)')} = {fmt(Pkm[0, 0], digits)}",
        computed=f"{_m('P(1,1)')} in km², {_M5} = {fmt(math.sqrt(Pkm[0, 0]))} km",
        rel_diff=rel_diff(Pkm[0, 0], math.sqrt(Pkm[0, 0])),
        explanation=f"{_m('u')} is in km and km/s; {_m('P')} in km², km²/s, km²/s²",
        printed_value=Pkm[0, 0],
        computed_value=math.sqrt(Pkm[0, 0]),
        values={"p11_km2": Pkm[0, 0], "sigma_x_km": math.sqrt(Pkm[0, 0]),
                "sigma_vx_km_s": math.sqrt(Pkm[3, 3]), "p44_km2_s2": Pkm[3, 3]},
    ))
    # --- 2.2: P indefinite ----------------------------------------------------
    ind = indefiniteness(Pkm, digits)
    out.append(Erratum(
        key="p_indefinite",
        location="2.2",
        subject=f"printed {_m('P')} is not positive semi-definite",
        printed=f"{_m('P')} of (2.3)",
        computed=f"min eigenvalue of its correlation matrix {fmt(ind['min_corr_eig'], 2)}",
        rel_diff=None,
        explanation=(f"{digits}-digit rounding: raising each variance by half a unit of its last digit gives "
                     f"{fmt(ind['min_corr_eig_inflated'], 2)}"),
        printed_value=None,
        computed_value=ind["min_corr_eig"],
        values=ind,
    ))
    # --- 3.2: P(3:6,3:6) ----------------------------------------------------
    a, b_ = MEMO.velocity_block_matlab
    literal = Pkm[translation.matlab_slice(a, b_), translation.matlab_slice(a, b_)]
    c, d = MEMO.velocity_block_correct_matlab
    vel = Pkm[translation.matlab_slice(c, d), translation.matlab_slice(c, d)]
    lit_sig = math.sqrt(float(np.linalg.eigvalsh(literal).max()))
    vel_sig = math.sqrt(float(np.linalg.eigvalsh(vel).max()))
    out.append(Erratum(
        key="velocity_block",
        location="3.2",
        subject="index range of the velocity block",
        printed=f"{_m(f'P({a}{{:}}{b_},{a}{{:}}{b_})')}: {literal.shape[0]}×{literal.shape[1]}, contains {_m('z')}",
        computed=f"{_m(f'P({c}{{:}}{d},{c}{{:}}{d})')}: {vel.shape[0]}×{vel.shape[1]}",
        rel_diff=None,
        explanation=(f"largest principal sigma {fmt(lit_sig)} (mixed units) instead of "
                     f"{fmt(vel_sig * units.KM)} m/s"),
        printed_value=lit_sig,
        computed_value=vel_sig,
        values={"literal_shape": literal.shape[0], "vel_shape": vel.shape[0], "literal_sigma": lit_sig,
                "vel_sigma_km_s": vel_sig, "vel_sigma_m_s": vel_sig * units.KM,
                "first": a, "last": b_, "first_ok": c, "last_ok": d},
    ))
    # --- 3.2: velocity propagated with (1.6) ------------------------------
    vf = velocity_formula_check(A)
    out.append(Erratum(
        key="velocity_formula",
        location="1.2, 3.2",
        subject="velocity propagated with the scalar formula (1.6)",
        printed=f"(1.6), the position formula {_m('c_{11}(t)')}",
        computed=f"{_m('c_{22}(t)')} (not printed): {fmt(vf['c22_sigma'])} m/s on the first principal axis",
        rel_diff=None,
        explanation=f"(1.6) with the velocity variance as {_m('c_{11}(0)')} gives {fmt(vf['literal_sigma'], 3)} (mixed units)",
        printed_value=vf["literal_sigma"],
        computed_value=vf["c22_sigma"],
        values=vf,
    ))
    # --- 3.3: Figure 3.4 wording ------------------------------------------
    f34 = figure_3_4_wording(A)
    out.append(Erratum(
        key="figure_3_4",
        location="3.3",
        subject="what Figure 3.4 shows",
        printed="text: “due solely to the initial velocity error”",
        computed=(f"caption: initial position and velocity; at {fmt(f34['t_h'])} h the two differ by up to "
                  f"{fmt(100 * f34['worst_rel'], 2)} %"),
        rel_diff=f34["worst_signed_rel"],
        explanation="the caption describes the computation; the text drops the initial position error",
        printed_value=None,
        computed_value=f34["worst_rel"],
        values=f34,
    ))
    # --- 2.3 item 2 vs 2.1: 4.5 micro-g bias vs bias stability ------------
    bb = bias_at_horizon(A)
    out.append(Erratum(
        key="accel_bias_vs_stability",
        location="2.3; 2.1",
        subject="accelerometer bias (2.3) vs its bias stability (2.1)",
        printed=f"bias {fmt(acc.memo_bias_micro_g or bb['cal_micro_g'])} micro-g; stability {fmt(acc.bias_sigma_milli_g * 1e3)} µg / {fmt(acc.bias_stability_interval_months)} months",
        computed=f"bias at {fmt(bb['t_h'])} h: {_M6} = {fmt(bb['total_micro_g'])} µg",
        rel_diff=rel_diff(bb["cal_micro_g"], bb["total_micro_g"]),
        explanation=(f"{fmt(acc.memo_bias_micro_g or bb['cal_micro_g'])} µg holds at separation only; "
                     "the bias then random-walks"),
        printed_value=acc.memo_bias_micro_g,
        computed_value=bb["total_micro_g"],
        values=bb,
    ))
    # --- 4: number of comments --------------------------------------------
    out.append(Erratum(
        key="section4_count",
        location="4",
        subject="number of comments in section 4",
        printed=f"{len(MEMO.section4_numbered_comments)} numbered comments",
        computed=(f"{len(MEMO.section4_numbered_comments)} numbered + "
                  f"{len(MEMO.section4_unnumbered_sentences)} lead-in sentences"),
        rel_diff=None,
        explanation=(f"numbered comments plus the summary sentence make "
                     f"{len(MEMO.section4_numbered_comments) + 1}"),
        printed_value=float(len(MEMO.section4_numbered_comments)),
        computed_value=float(len(MEMO.section4_numbered_comments)),
        values={"numbered": len(MEMO.section4_numbered_comments),
                "unnumbered": len(MEMO.section4_unnumbered_sentences),
                "with_summary": len(MEMO.section4_numbered_comments) + 1},
    ))
    return out


def indefiniteness(P: ArrayLike, digits: int = 5) -> dict[str, float]:
    """How far a printed covariance is from positive semi-definite.

    ``min_corr_eig``: min eigenvalue of D^-1/2 P D^-1/2; ``half_unit``: half a
    unit in the last printed digit of each entry (``digits`` significant);
    ``min_corr_eig_inflated``: the same after adding that half unit to each
    variance (a change within the rounding); ``max_entry_change_half_units``:
    the largest entry change of the rank-one nearest-PSD correction, in half
    units of the entry's last digit."""
    P = np.asarray(P, dtype=float)
    d = np.sqrt(np.diag(P))
    R = P / np.outer(d, d)
    w, V = np.linalg.eigh(R)
    exponent = np.floor(np.log10(np.abs(np.where(P == 0, 1.0, P))))
    half = 0.5 * 10.0 ** (exponent - (digits - 1))
    Pi = P + np.diag(np.diag(half))
    di = np.sqrt(np.diag(Pi))
    w_inf = np.linalg.eigvalsh(Pi / np.outer(di, di))
    corr_fix = -w[0] * np.outer(V[:, 0], V[:, 0]) * np.outer(d, d)
    return {
        "min_corr_eig": float(w[0]),
        "min_eig": float(np.linalg.eigvalsh(P)[0]),
        "n_negative": int(np.sum(w < 0)),
        "min_corr_eig_inflated": float(w_inf[0]),
        "max_entry_change_half_units": float(np.max(np.abs(corr_fix) / half)),
        "max_variance_half_unit_rel": float(np.max(np.diag(half) / np.diag(P))),
    }


def velocity_formula_check(A: Assumptions, t_s: float | None = None) -> dict[str, float]:
    """Section 3.2 says each principal velocity variance D_k was propagated
    with eq. (1.6). Along the first principal axis at t_s: the velocity sigma
    from c22(t) (m/s) vs eq. (1.6) read literally with c11 := D_1 (a number
    whose units mix m^2/s^2 and m^2)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    q0, q1, q2, c33 = accel_params(A)
    D, _ = translation.velocity_principal_axes(A.approach_nav.P_si)
    C_vel = translation.initial_covariance(c22=D[0], c33=c33)
    c22 = float(translation.velocity_variance(t, C_vel, q1, q2))
    C_lit = translation.initial_covariance(c11=D[0], c33=c33)
    lit = float(translation.position_variance(t, C_lit, q0, q1, q2))
    return {"t_s": t, "t_h": t / units.HOUR, "D1": float(D[0]), "c22_sigma": math.sqrt(c22),
            "literal_sigma": math.sqrt(lit), "ratio": math.sqrt(lit / c22)}


def figure_3_4_wording(A: Assumptions, t_s: float | None = None) -> dict[str, Any]:
    """Perfect-IMU position sigma at t_s (m) from the initial position and
    velocity errors (the caption) vs from the initial velocity only (the text,
    sqrt(P_vv) t), per memo-frame axis."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    P = A.approach_nav.P_si
    both = translation.axis_sigmas(translation.propagate_perfect_imu(P, [t]))[0, :3]
    vel_only = np.sqrt(np.diag(P)[3:]) * t
    rel = vel_only / both - 1.0
    k = int(np.argmax(np.abs(rel)))
    return {"t_s": t, "t_h": t / units.HOUR, "both_m": both, "velocity_only_m": vel_only, "rel": rel,
            "worst_axis": AXES[k], "worst_rel": float(abs(rel[k])), "worst_signed_rel": float(rel[k])}


def bias_at_horizon(A: Assumptions, t_s: float | None = None) -> dict[str, float]:
    """Accel bias error 1-sigma at separation (sqrt c33) and at t_s
    (sqrt(c33 + q2 t)), and the drift part sqrt(q2 t), in micro-g (g0)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc = A.accelerometer
    return {"t_s": t, "t_h": t / units.HOUR,
            "cal_micro_g": _micro_g(math.sqrt(acc.c33)),
            "drift_micro_g": _micro_g(math.sqrt(acc.q2 * t)),
            "total_micro_g": _micro_g(math.sqrt(acc.c33 + acc.q2 * t)),
            "stability_micro_g": acc.bias_sigma_milli_g * 1e3}


def reading_notes(A: Assumptions) -> list[Erratum]:
    """Checks where the memo is consistent although it may look otherwise."""
    out: list[Erratum] = []
    st, acc = A.star_tracker, A.accelerometer
    digits = MEMO.printed_digits
    t_h = A.scenario.horizon_s
    # r = Delta sigma^2
    sf = sampled_filter_comparison(A)
    worst_p11 = max(abs(v.post[0] / v.continuous[0] - 1.0) for v in sf.values())
    out.append(Erratum(
        key="r_units", location="1.1", subject=f"{_M7} in rad²·s",
        printed=f"{_m('r')} = {fmt(st.r)} rad²·s",
        computed=f"sampled-filter {_m('p_{11}')} within {fmt(100 * worst_p11, 2)} % of (1.3)",
        rel_diff=worst_p11,
        explanation="the spectral density of a sampled white noise; units consistent",
        printed_value=st.r, computed_value=st.r, values={"worst_p11_rel": worst_p11},
    ))
    # 2 Hz
    out.append(Erratum(
        key="rate", location="2.1; 2.3", subject="star tracker rate",
        printed=f"{fmt(MEMO.general_rate_hz)} Hz (2.3)", computed=f"{_M8} = {fmt(1.0 / st.delta)} Hz (2.1)",
        rel_diff=rel_diff(MEMO.general_rate_hz, 1.0 / st.delta), explanation="consistent",
        printed_value=MEMO.general_rate_hz, computed_value=1.0 / st.delta,
    ))
    # printed q1 / q2 that agree
    for g in A.gyros:
        for sym, memo, val, unit in (("q1", g.memo_q1_rad2_per_s, g.q1, "rad²/s"),
                                     ("q2", g.memo_q2_rad2_per_s3, g.q2, "rad²/s³")):
            if memo is None or round_sig(val, digits) != round_sig(memo, digits):
                continue
            out.append(Erratum(
                key=f"{sym}_{g.key}", location="2.1", subject=f"{_short(g.name)}: printed {_m(sym[0] + '_' + sym[1])}",
                printed=f"{fmt(memo, digits)} {unit}", computed=f"{fmt(val, digits + 1)} {unit}",
                rel_diff=rel_diff(memo, val), explanation=f"agrees to the {digits} printed digits",
                printed_value=memo, computed_value=val,
            ))
    # coincidence of digits
    pairs = [(g1, g2) for g1 in A.gyros for g2 in A.gyros
             if g1.memo_q1_rad2_per_s is not None and g2.memo_q2_rad2_per_s3 is not None
             and g1.key != g2.key
             and math.isclose(g1.memo_q1_rad2_per_s / g2.memo_q2_rad2_per_s3,
                              10.0 ** round(math.log10(g1.memo_q1_rad2_per_s / g2.memo_q2_rad2_per_s3)),
                              rel_tol=1e-9)]
    for g1, g2 in pairs:
        ratio = g1.q1 / g2.q2
        out.append(Erratum(
            key=f"digits_{g1.key}_{g2.key}", location="2.1",
            subject=f"same digits: {_short(g1.name)} {_m('q_1')}, {_short(g2.name)} {_m('q_2')}",
            printed=f"{fmt(g1.memo_q1_rad2_per_s, digits)} and {fmt(g2.memo_q2_rad2_per_s3, digits)}",
            computed=f"{_m('q_1/q_2')} = {fmt(ratio, 12)} s²",
            rel_diff=rel_diff(ratio, 10.0 ** round(math.log10(ratio))),
            explanation="an exact power of ten, not a copying error",
            printed_value=g1.memo_q1_rad2_per_s, computed_value=g1.q1, values={"ratio": ratio},
        ))
    # q0 and q1 = 0
    q0, q1, q2, c33 = accel_params(A)
    terms = budget.translation_terms(A.approach_nav.P_si, t_h, q0, q1, q2, c33, "position")
    total = sum(terms.values())
    q0_share = float(np.max(terms[budget.READ_NOISE] / total))
    vel_var = translation_sigmas(A, [t_h])[0, 3:] ** 2
    read_share = float(np.max(acc.read_noise_sigma_m_per_s**2 / vel_var))
    out.append(Erratum(
        key="q0_q1", location="2.1",
        subject=f"read noise as position random walk {_m('q_0')}, velocity random walk {_m('q_1')} = 0",
        printed=f"{_M9} = {fmt(q0)} m²/s, {_m('q_1')} = {fmt(q1)}",
        computed=f"share of {_m('q_0 t')} in the position variance ≤ {fmt(q0_share, 2)}",
        rel_diff=None,
        explanation="white velocity read noise integrates to a position random walk; consistent",
        printed_value=q0, computed_value=q0,
        values={"q0_share": q0_share, "read_share_velocity": read_share,
                "q0_sigma_m": math.sqrt(q0 * t_h)},
    ))
    # symbol reuse q1, q2
    ident = symbol_parallel_identity(A)
    out.append(Erratum(
        key="symbols", location="1.1, 1.2", subject=f"{_m('q_1')}, {_m('q_2')} for gyro and accelerometer",
        printed=f"gyro {_m('q_1')} rad²/s, {_m('q_2')} rad²/s³; accel {_m('q_1')} m²/s³, {_m('q_2')} m²/s⁵",
        computed=f"(1.1) − {_m('b^2')} = {_m('c_{22}(t)')} with angle ↔ velocity, to {fmt(ident, 2)}",
        rel_diff=ident,
        explanation="a deliberate parallel: angle ↔ velocity, rate bias ↔ accel bias",
        printed_value=None, computed_value=ident,
    ))
    # memo procedure for position
    mp = memo_procedure_difference(A)
    out.append(Erratum(
        key="memo_procedure", location="3.2", subject="principal-axis procedure for position",
        printed="scalar propagation along the velocity principal axes",
        computed=(f"position sigma off by ≤ {fmt(100 * mp['worst_horizon'], 2)} % at {fmt(mp['t_h'])} h, "
                  f"{fmt(100 * mp['worst_t0'], 2)} % at t = 0"),
        rel_diff=mp["worst_horizon"],
        explanation="exact for velocity; drops principal-frame cross terms of position",
        printed_value=None, computed_value=mp["worst_horizon"], values=mp,
    ))
    # calibration from quantization
    cq = calibration_quantization(A)
    out.append(Erratum(
        key="quantization", location="2.1", subject=f"{_m('c_{33}(0)')} from one count in the calibration window",
        printed=f"{_m('c_{33}(0)')} = ({fmt(acc.velocity_quantization_m_per_s_per_count)}/{fmt(acc.bias_calibration_window_s)})² m²/s⁴",
        computed=f"uniform quantization, count/{_M10}: {fmt(cq['uniform_micro_g'])} µg",
        rel_diff=rel_diff(cq["memo_micro_g"], cq["uniform_micro_g"]),
        explanation="one full count taken as 1-sigma: conservative",
        printed_value=acc.c33, computed_value=cq["uniform_c33"], values=cq,
    ))
    return out


def symbol_parallel_identity(A: Assumptions, t: ArrayLike | None = None) -> float:
    """max |((1.1) - b^2) / c22(t) - 1| over t with c22 := p11, c23 := p12,
    c33 := p22 and the gyro's q1, q2 in ``translation.velocity_variance``: the
    attitude model is the velocity level of the translation model."""
    t = A.scenario.time_grid_s() if t is None else np.asarray(t, dtype=float)
    worst = 0.0
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        p11, p12, p22 = attitude.steady_state(q1, q2, r)
        C = translation.initial_covariance(c22=p11, c23=p12, c33=p22)
        v = translation.velocity_variance(t, C, q1, q2)
        worst = max(worst, float(np.max(np.abs((attitude.variance(t, q1, q2, r, b) - b**2) / v - 1.0))))
    return worst


def memo_procedure_difference(A: Assumptions) -> dict[str, float]:
    """Largest |memo-procedure / exact - 1| of the memo-frame position sigmas
    at t = 0 and at the horizon (section 3.2 procedure vs ``propagate_exact``)."""
    t = np.array([0.0, A.scenario.horizon_s])
    P = A.approach_nav.P_si
    imu = accel_params(A)
    exact = translation.axis_sigmas(translation.propagate_exact(P, t, *imu))[:, :3]
    memo = np.sqrt(translation.propagate_memo(P, t, *imu).position_var)
    rel = np.abs(memo / exact - 1.0)
    return {"worst_t0": float(rel[0].max()), "worst_horizon": float(rel[1].max()),
            "t_h": A.scenario.horizon_h}


def calibration_quantization(A: Assumptions) -> dict[str, float]:
    """c33(0) = (count / window)^2 takes a full count as the 1-sigma velocity
    error; a uniform quantization error has sigma count/sqrt(12)."""
    acc = A.accelerometer
    q, w = acc.velocity_quantization_m_per_s_per_count, acc.bias_calibration_window_s
    uni = (q / math.sqrt(12.0) / w) ** 2
    return {"memo_micro_g": _micro_g(math.sqrt(acc.c33)), "uniform_micro_g": _micro_g(math.sqrt(uni)),
            "uniform_c33": uni, "factor": math.sqrt(12.0)}


def _pct(x: float) -> str:
    """A relative difference as a signed percentage for a narrow table cell:
    2 significant digits from 0.01 % to 100 %, whole numbers above, and
    "<0.01" below (the Computed column gives those values); typographic minus."""
    p = 100.0 * x
    if p == 0:
        return "0"
    sign = "−" if p < 0 else "+"
    a = abs(p)
    if a >= 100:
        return f"{sign}{a:.0f}"
    if a >= 0.01:
        return f"{sign}{a:.2g}"
    return "<0.01"


def errata_frame(entries: Iterable[Erratum]) -> pd.DataFrame:
    """Table of errata: location, subject, printed, computed, rel. diff., explanation."""
    rows = []
    for e in entries:
        rows.append({
            "§": e.location, "Item": e.subject, "Printed": e.printed, "Computed": e.computed,
            "Rel. diff. (%)": "—" if e.rel_diff is None else _pct(e.rel_diff),
            "Explanation": e.explanation,
        })
    return pd.DataFrame(rows)


def errata_impact(A: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """1-sigma at t_s with the data as loaded vs with the memo's printed
    values (printed gyro q1, q2 and accel q2; 300 urad star tracker).

    Rows: attitude per gyro (deg), position/velocity per axis (km, m/s)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    st, acc = A.star_tracker, A.accelerometer
    rows = []
    for g in A.gyros:
        q1, q2, r, b = gyro_params(A, g)
        base = float(attitude.sigma(t, q1, q2, r, b))
        mq1 = g.memo_q1_rad2_per_s if g.memo_q1_rad2_per_s is not None else q1
        mq2 = g.memo_q2_rad2_per_s3 if g.memo_q2_rad2_per_s3 is not None else q2
        printed = float(attitude.sigma(t, mq1, mq2, r, b))
        r300 = units.star_tracker_r(MEMO.general_nea_rad, st.delta)
        s300 = float(attitude.sigma(t, q1, q2, r300, MEMO.general_nea_rad))
        rows.append({"quantity": f"attitude, {g.name}", "unit": "deg", "data": base / units.DEG,
                     "memo prints": printed / units.DEG, "300 µrad tracker": s300 / units.DEG})
    P = A.approach_nav.P_si
    q2m = acc.memo_q2_m2_per_s5 if acc.memo_q2_m2_per_s5 is not None else acc.q2
    base = translation.axis_sigmas(translation.propagate_exact(P, [t], acc.q0, acc.q1, acc.q2, acc.c33))[0]
    memo = translation.axis_sigmas(translation.propagate_exact(P, [t], acc.q0, acc.q1, q2m, acc.c33))[0]
    for i, ax in enumerate(AXES):
        rows.append({"quantity": f"position {ax}", "unit": "km", "data": base[i] / units.KM,
                     "memo prints": memo[i] / units.KM, "300 µrad tracker": base[i] / units.KM})
    for i, ax in enumerate(AXES):
        rows.append({"quantity": f"velocity {ax}", "unit": "m/s", "data": base[3 + i],
                     "memo prints": memo[3 + i], "300 µrad tracker": base[3 + i]})
    return pd.DataFrame(rows).set_index("quantity")


# ==========================================================================
# Chapter 7: error budget
# ==========================================================================
ATTITUDE_TERM_LABELS = {
    "q2 t^3/3": "bias stability {math}`q_2 t^3/3`",
    "p22 t^2": "initial bias {math}`p_{22} t^2`",
    "q1 t": "ARW {math}`q_1 t`",
    "2 p12 t": "cross term {math}`2 p_{12} t`",
    "p11": "initial angle {math}`p_{11}`",
    "b^2": "tracker bias {math}`b^2`",
}
"""Table labels (MyST) of the terms of eq. (1.1), largest-first order at 30 h."""

ATTITUDE_TERM_PLAIN = {
    "q2 t^3/3": r"bias stability $q_2 t^3/3$",
    "p22 t^2": r"initial bias $p_{22} t^2$",
    "q1 t": r"ARW $q_1 t$",
    "2 p12 t": r"cross term $2 p_{12} t$",
    "p11": r"initial angle $p_{11}$",
    "b^2": r"tracker bias $b^2$",
}
"""Figure labels (matplotlib mathtext) of the terms of eq. (1.1)."""

TRANSLATION_TERM_LABELS = {
    budget.INITIAL: "initial navigation error",
    budget.BIAS_STABILITY: "bias stability {math}`q_2 t^5/20`",
    budget.CALIBRATION: "calibration {math}`c_{33} t^4/4`",
    budget.READ_NOISE: "read noise {math}`q_0 t`",
    budget.VELOCITY_RANDOM_WALK: "velocity random walk {math}`q_1 t^3/3`",
}
TRANSLATION_TERM_PLAIN = {
    budget.INITIAL: "initial navigation error",
    budget.BIAS_STABILITY: r"bias stability $q_2 t^5/20$",
    budget.CALIBRATION: r"calibration $c_{33} t^4/4$",
    budget.READ_NOISE: r"read noise $q_0 t$",
    budget.VELOCITY_RANDOM_WALK: r"velocity random walk $q_1 t^3/3$",
}
VELOCITY_TERM_LABELS = {
    budget.INITIAL: "initial navigation error",
    budget.BIAS_STABILITY: "bias stability {math}`q_2 t^3/3`",
    budget.CALIBRATION: "calibration {math}`c_{33} t^2`",
    budget.READ_NOISE: "read noise (none)",
    budget.VELOCITY_RANDOM_WALK: "velocity random walk {math}`q_1 t`",
}


def attitude_budget_frame(A: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """Rows = terms of eq. (1.1); per gyro the variance term (rad^2) and share."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    cols = {}
    for g in A.gyros:
        terms = attitude.variance_terms(t, *gyro_params(A, g))
        total = sum(float(v) for v in terms.values())
        cols[(g.key, "variance")] = {k: float(v) for k, v in terms.items()}
        cols[(g.key, "share")] = {k: float(v) / total for k, v in terms.items()}
    return pd.DataFrame(cols)


def translation_budget_frame(A: Assumptions, t_s: float | None = None, quantity: str = "position") -> pd.DataFrame:
    """Rows = terms, columns = (axis, 'variance'|'share') at t_s (m^2 or m^2/s^2)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    terms = budget.translation_terms(A.approach_nav.P_si, t, *accel_params(A), quantity=quantity)
    total = sum(terms.values())[0]
    cols = {}
    for i, ax in enumerate(AXES):
        cols[(ax, "variance")] = {k: float(v[0, i]) for k, v in terms.items()}
        cols[(ax, "share")] = {k: float(v[0, i] / total[i]) for k, v in terms.items()}
    return pd.DataFrame(cols)


def crossover_time(t: ArrayLike, a: ArrayLike, b: ArrayLike) -> float | None:
    """First time at which series ``a`` overtakes ``b`` (linear interpolation
    in log t), or None."""
    t = np.asarray(t, dtype=float)
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    idx = np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0]
    if idx.size == 0:
        return None
    i = int(idx[0])
    lt0, lt1 = math.log(t[i]), math.log(t[i + 1])
    frac = -d[i] / (d[i + 1] - d[i])
    return math.exp(lt0 + frac * (lt1 - lt0))


# ==========================================================================
# Chapter 8: trade study
# ==========================================================================
@dataclass(frozen=True)
class Grid:
    """A 2-D grid of a 1-sigma result over two specs (``z[i, j]`` at y[i], x[j])."""

    x: FloatArray
    y: FloatArray
    z: FloatArray


def spec_range(values: Iterable[float], decades_out: float = 1.0, n: int = 61) -> FloatArray:
    """Log-spaced grid from min(values)/10^decades_out to max(values)*10^decades_out."""
    v = [x for x in values if x > 0]
    return np.geomspace(min(v) / 10**decades_out, max(v) * 10**decades_out, n)


def attitude_trade(
    arw_deg_per_sqrt_h: ArrayLike,
    bias_deg_per_h: ArrayLike,
    interval_s: float,
    r: float,
    b: float,
    t_s: float,
) -> Grid:
    """Attitude 1-sigma (rad) at t_s over 1-sigma ARW (x, deg/sqrt(h)) and
    bias stability (y, deg/h over ``interval_s``), memo reading q2 = sigma^2/T,
    eqs. (1.1)-(1.5)."""
    x = np.asarray(arw_deg_per_sqrt_h, dtype=float)
    y = np.asarray(bias_deg_per_h, dtype=float)
    z = np.empty((y.size, x.size))
    for i, bs in enumerate(y):
        q2 = units.bias_stability_to_q2(float(bs), interval_s)
        for j, arw in enumerate(x):
            z[i, j] = float(attitude.sigma(t_s, units.arw_to_q1(float(arw)), q2, r, b))
    return Grid(x, y, z)


def position_trade(
    A: Assumptions,
    cal_micro_g: ArrayLike,
    stability_micro_g: ArrayLike,
    t_s: float | None = None,
) -> Grid:
    """Worst memo-frame axis position 1-sigma (m) at t_s over the calibration
    accuracy sqrt(c33(0)) (x, micro-g of g0) and the 1-sigma bias stability
    (y, micro-g over the data's interval; q2 = sigma^2/interval). Full 6x6
    approach covariance, eq. (1.6) per axis."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc = A.accelerometer
    x = np.asarray(cal_micro_g, dtype=float)
    y = np.asarray(stability_micro_g, dtype=float)
    z = np.empty((y.size, x.size))
    P = A.approach_nav.P_si
    for i, s in enumerate(y):
        q2 = units.micro_g(float(s)) ** 2 / acc.bias_stability_interval_s
        for j, c in enumerate(x):
            c33 = units.micro_g(float(c)) ** 2
            var = sum(budget.translation_terms(P, t, acc.q0, acc.q1, q2, c33, "position").values())[0]
            z[i, j] = float(np.sqrt(var.max()))
    return Grid(x, y, z)


def horizon_trade(A: Assumptions, horizons_h: Iterable[float] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(attitude, translation) 1-sigma at each horizon (h).

    attitude: rows = horizons, columns = gyro keys (deg).
    translation: rows = horizons, columns position x, y, z (km), velocity x, y, z (m/s)."""
    hs = list(A.scenario.trade_horizons_h if horizons_h is None else horizons_h)
    att, tr = {}, {}
    for h in hs:
        res = report.horizon_results(A, h * units.HOUR)
        att[h] = {g.key: res["attitude"][g.key]["sigma_deg"] for g in A.gyros}
        w = res["translation"]["with_imu"]
        row = {f"position {ax}": w["position_m"][ax] / units.KM for ax in AXES}
        row.update({f"velocity {ax}": w["velocity_m_per_s"][ax] for ax in AXES})
        tr[h] = row
    return pd.DataFrame.from_dict(att, orient="index"), pd.DataFrame.from_dict(tr, orient="index")


def growth_exponent(t1: float, s1: float, t2: float, s2: float) -> float:
    """Local power law of a 1-sigma between two times: log(s2/s1) / log(t2/t1)."""
    return math.log(s2 / s1) / math.log(t2 / t1)


# ==========================================================================
# Chapter 9: conventions for "bias stability"
# ==========================================================================
FLICKER_FACTOR = math.sqrt(2.0 * math.log(2.0) / math.pi)
"""Allan deviation floor of flicker rate noise per unit bias instability B,
sqrt(2 ln 2 / pi) = 0.6643 (IEEE Std 952-1997, Annex C)."""

ARW_FACTOR = math.sqrt(units.HOUR)
"""1 deg/sqrt(h) = (1/60) deg/sqrt(s): the factor sqrt(3600 s/h) = 60."""


def allan_arw(tau: ArrayLike, q1: float) -> FloatArray:
    """Allan variance of white rate noise (ARW) with intensity q1: q1 / tau."""
    return q1 / np.asarray(tau, dtype=float)


def allan_rrw(tau: ArrayLike, q2: float) -> FloatArray:
    """Allan variance of a rate random walk with intensity q2 = K^2: q2 tau / 3."""
    return q2 * np.asarray(tau, dtype=float) / 3.0


def allan_flicker(tau: ArrayLike, B: float) -> FloatArray:
    """Allan variance of flicker rate noise, bias instability B: (2 ln2/pi) B^2."""
    return FLICKER_FACTOR**2 * B**2 * np.ones_like(np.asarray(tau, dtype=float))


def allan_gauss_markov(tau: ArrayLike, sigma: float, T: float) -> FloatArray:
    """Allan variance of a first-order Gauss-Markov rate, variance sigma^2,
    correlation time T:  (2 sigma^2 T^2 / tau^2) (tau/T - 3/2 + 2 e^{-tau/T}
    - e^{-2 tau/T}/2), from the autocorrelation sigma^2 e^{-|s|/T}."""
    u = np.asarray(tau, dtype=float) / T
    return 2.0 * sigma**2 / u**2 * (u - 1.5 + 2.0 * np.exp(-u) - 0.5 * np.exp(-2.0 * u))


def allan_from_autocorrelation(tau: float, acf, n: int = 4001) -> float:
    """Allan variance of a stationary rate with autocorrelation ``acf(s)``, by
    quadrature: sigma_A^2(tau) = int_0^{2 tau} k(s) R(s) ds (``_allan_kernel``).
    An independent numerical oracle for the closed forms above."""
    s = np.linspace(0.0, 2.0 * tau, n)
    return float(np.trapezoid(_allan_kernel(s, tau) * acf(s), s))


def _allan_kernel(s: FloatArray, tau: float) -> FloatArray:
    """Kernel k(s) of sigma_A^2 = E[ybar1^2] - E[ybar1 ybar2] for adjacent
    tau-averages ybar1, ybar2 of a stationary rate with autocorrelation R:
    E[ybar1^2] = (2/tau^2) int_0^tau (tau - s) R(s) ds and
    E[ybar1 ybar2] = (1/tau^2) int_0^{2 tau} (tau - |s - tau|) R(s) ds."""
    a = np.where(s < tau, 2.0 * (tau - s), 0.0)
    c = np.clip(tau - np.abs(s - tau), 0.0, None)
    return (a - c) / tau**2


def propagate_stepped(F: ArrayLike, Qc: ArrayLike, P0: ArrayLike, t: ArrayLike, max_step: float) -> FloatArray:
    """Covariance at times t (s) of dx/dt = F x + w (intensity Qc) from P0,
    stepped with exact Van Loan transitions of at most ``max_step`` s.

    ``verify.van_loan`` evaluates one matrix exponential over the whole
    interval, whose Phi^-1 block grows as e^{t/T} for a stable mode of time
    constant T (it overflows for t/T of several hundred); stepping keeps every
    exponential bounded. Shape (len(t), n, n)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    P = np.asarray(P0, dtype=float).copy()
    out = np.empty((t.size,) + P.shape)
    now = 0.0
    cache: dict[float, tuple[FloatArray, FloatArray]] = {}
    for i, ti in enumerate(t):
        span = ti - now
        if span < 0:
            raise ValueError("times must be non-decreasing")
        n = max(1, int(math.ceil(span / max_step))) if span > 0 else 0
        if n:
            dt = span / n
            key = round(dt, 12)
            if key not in cache:
                cache[key] = verify.discretize(F, Qc, dt)
            Phi, Qd = cache[key]
            for _ in range(n):
                P = Phi @ P @ Phi.T + Qd
            P = 0.5 * (P + P.T)
        out[i] = P
        now = ti
    return out


def gauss_markov_attitude_variance(
    t: ArrayLike, q1: float, sigma_b: float, T: float, r: float, b: float
) -> FloatArray:
    """Attitude variance (rad^2) at t (s) if the gyro bias is a first-order
    Gauss-Markov process (steady-state sigma_b rad/s, correlation time T s)
    calibrated by the star tracker filter up to separation.

    Model d[e, beta]/dt = [[0, 1], [0, -1/T]] [e, beta] + w, Qc = diag(q1,
    2 sigma_b^2 / T); filter steady state from ``solve_continuous_are``,
    propagation by Van Loan steps of at most T (``propagate_stepped``); plus b^2."""
    F = np.array([[0.0, 1.0], [0.0, -1.0 / T]])
    Qc = np.diag([q1, 2.0 * sigma_b**2 / T])
    C = np.array([[1.0, 0.0]])
    P0 = scipy.linalg.solve_continuous_are(F.T, C.T, Qc, np.array([[r]]))
    return propagate_stepped(F, Qc, 0.5 * (P0 + P0.T), t, max_step=T)[:, 0, 0] + b**2


@dataclass(frozen=True)
class Reading:
    """One reading of a bias-stability spec and its 1-sigma at the horizon."""

    key: str
    label: str
    q2_equivalent: float | None
    sigma: float


def gyro_readings(A: Assumptions, g: Gyro, t_s: float | None = None) -> list[Reading]:
    """30-h attitude 1-sigma (rad) of gyro ``g`` under each reading of its
    ARW and bias-stability specs (sigma_b = spec / divisor, T = the data's
    interval):

    memo     rate random walk q2 = sigma_b^2 / T (the memo's print)
    allan    sigma_b is the Allan deviation of a rate random walk at tau = T:
             q2 = 3 sigma_b^2 / T
    gm       first-order Gauss-Markov bias, sigma_b, correlation time T,
             calibrated before separation (``gauss_markov_attitude_variance``)
    cal      random constant bias, calibrated before separation (q2 = 0)
    uncal    random constant bias sigma_b left uncalibrated (q2 = 0, p22 = sigma_b^2)
    one_sigma  the datasheet values read as 1-sigma (no divisor)
    arw_h    ARW converted as if it were in deg/h (q1 / 60^2)"""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    q1, q2, r, b = gyro_params(A, g)
    T = g.bias_stability_interval_h * units.HOUR
    sb = g.bias_sigma_deg_per_h * units.DEG / units.HOUR
    s = lambda v: float(np.sqrt(v))  # noqa: E731
    out = [Reading("memo", f"memo: rate random walk, {_M2}", q2,
                   s(attitude.variance(t, q1, q2, r, b)))]
    q2a = 3.0 * sb**2 / T
    out.append(Reading("allan", f"Allan deviation {_M11} at {_M12} of a rate random walk, "
                                f"{_M13}", q2a,
                       s(attitude.variance(t, q1, q2a, r, b))))
    out.append(Reading("gm", f"Gauss–Markov bias, {_M11}, correlation time {_m('T')}, calibrated", None,
                       s(gauss_markov_attitude_variance([t], q1, sb, T, r, b)[0])))
    out.append(Reading("cal", "random constant bias, calibrated before separation", 0.0,
                       s(attitude.variance(t, q1, 0.0, r, b))))
    p11 = attitude.steady_state(q1, 0.0, r)[0]
    out.append(Reading("uncal", f"random constant bias {_M11}, left uncalibrated", 0.0,
                       s(attitude.variance(t, q1, 0.0, r, b, p0=(p11, 0.0, sb**2)))))
    g1 = replace(g, arw_sigma_divisor=1.0, bias_stability_sigma_divisor=1.0)
    out.append(Reading("one_sigma", "datasheet values read as 1-sigma (no divisor)", g1.q2,
                       s(attitude.variance(t, g1.q1, g1.q2, r, b))))
    out.append(Reading("arw_h", f"ARW converted as if in deg/h ({_m('q_1')} / {fmt(ARW_FACTOR)}²)", q2,
                       s(attitude.variance(t, q1 / ARW_FACTOR**2, q2, r, b))))
    return out


def accel_readings(A: Assumptions, t_s: float | None = None) -> tuple[list[str], list[str], FloatArray, list[float | None]]:
    """Per-axis position 1-sigma (m) at t_s under readings of the accel bias
    stability (sigma_a = spec / divisor over T = the data's interval):
    memo (q2 = sigma_a^2/T, g0, Julian year), print (the memo's printed q2),
    allan (3 sigma_a^2/T), gm (Gauss-Markov, T, bias error starting at c33(0)),
    cal (constant, calibrated: q2 = 0), uncal (constant sigma_a, not calibrated:
    c33 := sigma_a^2, q2 = 0). Returns (keys, labels, sigmas (n, 3), q2s)."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc = A.accelerometer
    P = A.approach_nav.P_si
    q0, q1, q2, c33 = accel_params(A)
    T = acc.bias_stability_interval_s
    sa = units.milli_g(acc.bias_sigma_milli_g)
    keys, labels, rows, q2s = [], [], [], []

    def add(key, label, q2x, c33x):
        keys.append(key)
        labels.append(label)
        rows.append(translation.axis_sigmas(translation.propagate_exact(P, [t], q0, q1, q2x, c33x))[0, :3])
        q2s.append(q2x)

    add("memo", f"memo: random walk, {_M14}", q2, c33)
    if acc.memo_q2_m2_per_s5 is not None:
        add("print", f"the memo's printed {_m('q_2')}", acc.memo_q2_m2_per_s5, c33)
    add("allan", f"Allan deviation {_M15} at {_M12}, {_M16}",
        3.0 * sa**2 / T, c33)
    # Gauss-Markov bias error, 9-state Van Loan
    F1 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0 / T]])
    Q1 = np.diag([q0, q1, 2.0 * sa**2 / T])
    F, Qc = np.kron(F1, np.eye(3)), np.kron(Q1, np.eye(3))
    gm = propagate_stepped(F, Qc, nine_state_P0(P, c33), [t], max_step=T)[0]
    keys.append("gm")
    labels.append(f"Gauss–Markov bias, {_M15}, correlation time {_m('T')}")
    rows.append(np.sqrt(np.diag(gm)[:3]))
    q2s.append(None)
    add("cal", f"random constant bias, calibrated ({_m('c_{33}(0)')} only)", 0.0, c33)
    add("uncal", f"random constant bias {_M15}, not calibrated", 0.0, sa**2)
    return keys, labels, np.array(rows), q2s


# ==========================================================================
# Chapter 10: what-if
# ==========================================================================
def with_gyro(A: Assumptions, gyro: Gyro) -> Assumptions:
    """A copy of ``A`` with ``gyro`` appended to the gyros (in memory)."""
    return replace(A, gyros=tuple(A.gyros) + (gyro,))


def with_accelerometer(A: Assumptions, **changes: Any) -> Assumptions:
    """A copy of ``A`` whose accelerometer has the given fields replaced."""
    return replace(A, accelerometer=replace(A.accelerometer, **changes))


def horizon_frame(A: Assumptions, t_s: float | None = None) -> pd.DataFrame:
    """The 1-sigma errors at t_s (default the horizon) as one column of rows:
    attitude per gyro (deg), position per axis and RSS (km), velocity per
    axis and RSS (m/s). Index = quantity label, columns 'unit', 'value'."""
    res = report.horizon_results(A, t_s)
    rows = []
    for key, a in res["attitude"].items():
        rows.append((f"attitude, {a['name']}", "deg", a["sigma_deg"]))
    w = res["translation"]["with_imu"]
    for ax in AXES:
        rows.append((f"position {ax}", "km", w["position_m"][ax] / units.KM))
    rows.append(("position RSS", "km", w["position_rss_m"] / units.KM))
    for ax in AXES:
        rows.append((f"velocity {ax}", "m/s", w["velocity_m_per_s"][ax]))
    rows.append(("velocity RSS", "m/s", w["velocity_rss_m_per_s"]))
    df = pd.DataFrame(rows, columns=["quantity", "unit", "value"]).set_index("quantity")
    return df


def compare_horizon(base: Assumptions, variants: dict[str, Assumptions], t_s: float | None = None) -> pd.DataFrame:
    """``horizon_frame`` of the baseline and of each variant side by side.

    Rows present in any of them, in their natural order (a row new in a
    variant follows the row it follows there); missing entries are NaN."""
    frames = {"baseline": horizon_frame(base, t_s)}
    frames.update({k: horizon_frame(v, t_s) for k, v in variants.items()})
    order: list[str] = list(frames["baseline"].index)
    for f in list(frames.values())[1:]:
        prev = None
        for label in f.index:
            if label not in order:
                order.insert(order.index(prev) + 1 if prev is not None else 0, label)
            prev = label
    unit = {}
    for f in frames.values():
        for label, u in f["unit"].items():
            unit.setdefault(label, u)
    df = pd.DataFrame({k: f["value"].reindex(order) for k, f in frames.items()}, index=order)
    df.insert(0, "unit", [unit[label] for label in order])
    return df


# ==========================================================================
# Presentation helper for wide text tables (LaTeX column widths)
# ==========================================================================
def with_latex_columns(table: Any, widths: Iterable[float], longtable: bool = True) -> Any:
    """A ``nav.tables.myst_table`` result whose LaTeX rendering has ragged-right
    paragraph columns of the given relative ``widths`` (one per column,
    including the index column if shown) and, optionally, breaks across pages
    (``longtable``). The HTML rendering is unchanged.

    Prepends a Sphinx ``tabularcolumns`` directive to the table's MyST."""
    from .tables import MystTable

    w = [float(x) for x in widths]
    total = sum(w)
    spec = "".join(
        r">{\raggedright\arraybackslash}\Y{" + f"{x / total * 0.97:.3f}" + "}" for x in w
    )
    md = table.markdown
    if longtable:
        lines = md.split("\n")
        for i, line in enumerate(lines):
            if line.startswith(":name:"):
                lines.insert(i + 1, ":class: longtable")
                break
        md = "\n".join(lines)
    md = "```{tabularcolumns} " + spec + "\n```\n\n" + md
    return MystTable(md, table.plain)
