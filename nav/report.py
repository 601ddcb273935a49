"""Results at the scenario horizon (memo section 3) as typed, JSON-able data.

``horizon_results`` gathers the derived parameters, the attitude 1-sigma per
gyro (Figure 3.1), the velocity and position 1-sigma with the IMU (Figures 3.2,
3.3; exact 6x6 propagation and the memo's section 3.2 procedure) and with a
perfect IMU (Figure 3.4) as frozen dataclasses; ``HorizonResults.to_json`` is
the JSON of ``python -m nav report --json`` and ``format_report`` its text table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from nav.model import attitude, budget, translation, vrw
from nav.memo import baseline, reconstruction
from nav import units
from nav.data import Assumptions

AXES = translation.AXES


def _f(x: Any) -> float:
    return float(x)


def _axes(values: Any) -> tuple[float, float, float]:
    return tuple(_f(v) for v in values)  # type: ignore[return-value]


def _json(value: Any) -> Any:
    """JSON-able form of a result: dataclasses by ``to_json``, fields in order."""
    if hasattr(value, "to_json"):
        return value.to_json()
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    return value


class _Json:
    """``to_json``: the dataclass fields in order, ``key`` left out (it is the
    dict key it is stored under)."""

    def to_json(self) -> dict[str, Any]:
        return {f.name: _json(getattr(self, f.name)) for f in fields(self) if f.name != "key"}  # type: ignore[arg-type]


def separation_summary(assumptions: Any) -> TranslationSummary:
    """``translation_summary`` of the approach covariance P at separation (eq. 2.3):
    per memo-frame axis, principal and RSS 1-sigma of its position and velocity blocks."""
    P = assumptions.approach_nav.P_si
    return translation_summary(P[:3, :3], P[3:, 3:])


@dataclass(frozen=True)
class TranslationSummary(_Json):
    """Per-axis (memo frame x, y, z), principal (descending) and RSS 1-sigma of
    position (m) and velocity (m/s)."""

    position_m: tuple[float, float, float]
    velocity_m_per_s: tuple[float, float, float]
    position_principal_m: tuple[float, float, float]
    velocity_principal_m_per_s: tuple[float, float, float]
    position_rss_m: float
    velocity_rss_m_per_s: float

    def to_json(self) -> dict[str, Any]:
        out = super().to_json()
        out["position_m"] = dict(zip(AXES, self.position_m))
        out["velocity_m_per_s"] = dict(zip(AXES, self.velocity_m_per_s))
        out["position_principal_m"] = list(self.position_principal_m)
        out["velocity_principal_m_per_s"] = list(self.velocity_principal_m_per_s)
        return out


def translation_summary(pos_cov: np.ndarray, vel_cov: np.ndarray) -> TranslationSummary:
    """Per-axis, principal and RSS 1-sigma of 3x3 position / velocity covariances."""
    pos = np.sqrt(np.diag(pos_cov))
    vel = np.sqrt(np.diag(vel_cov))
    return TranslationSummary(
        _axes(pos), _axes(vel), _axes(translation.principal_sigmas(pos_cov)),
        _axes(translation.principal_sigmas(vel_cov)), _f(translation.rss(pos)), _f(translation.rss(vel)),
    )


@dataclass(frozen=True)
class StarTrackerParameters(_Json):
    """Star tracker NEA sigma (rad), update period delta (s), r (rad^2 s), bias b (rad)."""

    sigma_rad: float
    delta_s: float
    r_rad2_s: float
    b_rad: float


@dataclass(frozen=True)
class GyroParameters(_Json):
    """A gyro's q1, q2 (SI), filter steady state (eqs. 1.2-1.5) and the memo's prints."""

    key: str
    name: str
    q1_rad2_per_s: float
    q2_rad2_per_s3: float
    p11_rad2: float
    p12_rad2_per_s: float
    p22_rad2_per_s2: float
    memo_q1_rad2_per_s: float | None
    memo_q2_rad2_per_s3: float | None


@dataclass(frozen=True)
class AccelParameters(_Json):
    """The accelerometer's model parameters (SI) and the memo's prints."""

    q0_m2_per_s: float
    q1_m2_per_s3: float
    q2_m2_per_s5: float
    q2_memo_convention_m2_per_s5: float
    memo_q2_m2_per_s5: float | None
    c33_m2_per_s4: float
    bias_calibration_m_per_s2: float
    bias_calibration_micro_g: float
    bias_calibration_micro_g_memo_convention: float
    memo_bias_micro_g: float | None


@dataclass(frozen=True)
class AttitudeResult(_Json):
    """A gyro's attitude 1-sigma (eq. 1.1), its variance terms and their shares."""

    key: str
    name: str
    sigma_rad: float
    sigma_deg: float
    variance_rad2: float
    terms_rad2: dict[str, float]
    shares: dict[str, float]


@dataclass(frozen=True)
class HorizonResults:
    """All headline numbers at ``t_s`` (SI). ``to_json()`` gives the CLI's JSON."""

    memo: str
    data_dir: str
    t_s: float
    t_h: float
    star_tracker: StarTrackerParameters
    gyros: dict[str, GyroParameters]
    accelerometer: AccelParameters
    attitude: dict[str, AttitudeResult]
    with_imu: TranslationSummary
    perfect_imu: TranslationSummary
    memo_procedure: TranslationSummary
    memo_procedure_position_rel_diff: tuple[float, float, float]
    position_shares: dict[str, tuple[float, float, float]]
    """Term (``budget.TRANSLATION_TERMS``) -> share per memo-frame axis."""
    velocity_shares: dict[str, tuple[float, float, float]]
    conventions: baseline.ConventionComparison
    """The baseline (data's convention) beside the standard convention (new JSON key)."""
    position_readings: dict[str, reconstruction.PositionReadings]
    """``with_imu`` / ``perfect_imu``: the readings of the memo's procedure for position."""
    assumed_vrw: vrw.AssumedVrw
    """The assumed QA-2000-class velocity random walk (``Assumptions.velocity_random_walk``,
    data/velocity_random_walk.toml)."""
    vrw_effect: vrw.VrwEffect
    """The horizon 1-sigma with that velocity random walk added to the memo's q1."""

    def to_json(self) -> dict[str, Any]:
        """Keys: memo, data_dir, horizon {t_s, t_h}, parameters {star_tracker,
        gyros, accelerometer}, attitude, translation {with_imu, perfect_imu,
        memo_procedure, memo_procedure_position_rel_diff, position_shares,
        velocity_shares} (shares per axis, then per term)."""
        per_axis = lambda sh: {ax: {k: v[i] for k, v in sh.items()} for i, ax in enumerate(AXES)}  # noqa: E731
        return {
            "memo": self.memo,
            "data_dir": self.data_dir,
            "horizon": {"t_s": self.t_s, "t_h": self.t_h},
            "parameters": {"star_tracker": _json(self.star_tracker), "gyros": _json(self.gyros),
                           "accelerometer": _json(self.accelerometer)},
            "attitude": _json(self.attitude),
            "translation": {
                "with_imu": _json(self.with_imu),
                "perfect_imu": _json(self.perfect_imu),
                "memo_procedure": _json(self.memo_procedure),
                "memo_procedure_position_rel_diff": dict(zip(AXES, self.memo_procedure_position_rel_diff)),
                "position_shares": per_axis(self.position_shares),
                "velocity_shares": per_axis(self.velocity_shares),
            },
            "standard_convention": self.conventions.to_json(),
            "position_readings": {case: {name: dict(zip(AXES, map(float, sig))) for name, sig in r.sigma.items()}
                                  for case, r in self.position_readings.items()},
            "assumed_velocity_random_walk": {
                "vrw_m_per_s_per_sqrt_h": self.assumed_vrw.vrw_m_per_s_per_sqrt_h, "source": self.assumed_vrw.source,
                "position_m": dict(zip(AXES, map(float, self.vrw_effect.position_with_vrw_m))),
                "velocity_m_per_s": dict(zip(AXES, map(float, self.vrw_effect.velocity_with_vrw_m_per_s)))},
        }


def attitude_sigma_rad(results: HorizonResults) -> dict[str, float]:
    """Attitude 1-sigma (rad) per gyro key, eq. (1.1) at the results' time."""
    return {k: r.sigma_rad for k, r in results.attitude.items()}


def attitude_spread(results: HorizonResults) -> float:
    """Largest over smallest attitude 1-sigma among the gyros (dimensionless; 1 for one gyro)."""
    v = attitude_sigma_rad(results).values()
    return max(v) / min(v)


def steady_state_sigma_rad(results: HorizonResults) -> dict[str, float]:
    """Per gyro key, sqrt(p11(0)) of the filter steady state, eq. (1.3) (rad)."""
    return {k: math.sqrt(g.p11_rad2) for k, g in results.gyros.items()}


def printed_q2_rel_diff(results: HorizonResults) -> dict[str, float]:
    """Per gyro key with a printed q2: |q2 / printed q2 - 1| (dimensionless)."""
    return {k: abs(g.q2_rad2_per_s3 / g.memo_q2_rad2_per_s3 - 1.0)
            for k, g in results.gyros.items() if g.memo_q2_rad2_per_s3}


def memo_procedure_velocity_rel_diff(results: HorizonResults) -> float:
    """Largest |memo procedure / exact - 1| of the per-axis velocity 1-sigma (section 3.2; dimensionless)."""
    return max(abs(m / w - 1) for m, w in zip(results.memo_procedure.velocity_m_per_s,
                                               results.with_imu.velocity_m_per_s))


def memo_procedure_position_rel_diff_max(results: HorizonResults) -> float:
    """Largest |memo procedure / exact - 1| of the per-axis position 1-sigma (section 3.2; dimensionless)."""
    return max(map(abs, results.memo_procedure_position_rel_diff))


def printed_accel_q2_rel_diff(results: HorizonResults) -> float:
    """|accel q2 / printed q2 - 1| (dimensionless)."""
    a = results.accelerometer
    return abs(a.q2_m2_per_s5 / a.memo_q2_m2_per_s5 - 1.0)


def attitude_share(results: HorizonResults, *terms: str) -> dict[str, float]:
    """Per gyro key, the summed share of the given terms of eq. (1.1) in the attitude variance."""
    return {k: sum(r.shares[t] for t in terms) for k, r in results.attitude.items()}


def position_share(results: HorizonResults, *terms: str) -> tuple[float, float, float]:
    """Per memo-frame axis, the summed share of the given budget terms in the position variance (eq. 1.6)."""
    return tuple(sum(results.position_shares[t][i] for t in terms) for i in range(3))  # type: ignore[return-value]


def velocity_share(results: HorizonResults, *terms: str) -> tuple[float, float, float]:
    """Per memo-frame axis, the summed share of the given budget terms in the velocity variance (c22)."""
    return tuple(sum(results.velocity_shares[t][i] for t in terms) for i in range(3))  # type: ignore[return-value]


def imu_position_ratio(results: HorizonResults) -> float:
    """RSS position 1-sigma with the IMU errors over that of a perfect IMU (Figures 3.3, 3.4; dimensionless)."""
    return results.with_imu.position_rss_m / results.perfect_imu.position_rss_m


def largest_axis_position_m(summary: TranslationSummary) -> float:
    """The largest per-axis (memo frame) position 1-sigma of ``summary`` (m)."""
    return max(summary.position_m)


def _gyro(g: Any, st: Any, t: float) -> tuple[GyroParameters, AttitudeResult]:
    p11, p12, p22 = attitude.steady_state(g.q1, g.q2, st.r)
    params = GyroParameters(g.key, g.name, g.q1, g.q2, p11, p12, p22, g.memo_q1_rad2_per_s, g.memo_q2_rad2_per_s3)
    terms = attitude.variance_terms(t, g.q1, g.q2, st.r, st.b)
    var = _f(attitude.variance(t, g.q1, g.q2, st.r, st.b))
    res = AttitudeResult(g.key, g.name, math.sqrt(var), math.sqrt(var) / units.DEG, var,
                         {k: _f(v) for k, v in terms.items()}, {k: _f(v) / var for k, v in terms.items()})
    return params, res


def _accel(acc: Any) -> AccelParameters:
    return AccelParameters(
        acc.q0, acc.q1, acc.q2, acc.q2_memo_convention, acc.memo_q2_m2_per_s5, acc.c33,
        acc.bias_calibration_sigma_m_per_s2, acc.bias_calibration_micro_g,
        acc.bias_calibration_micro_g_memo_convention, acc.memo_bias_micro_g,
    )


def horizon_results(assumptions: Assumptions, t_s: float | None = None) -> HorizonResults:
    """All headline numbers at t_s (default: the scenario horizon), SI units:
    derived parameters, attitude per gyro (Figure 3.1), position/velocity with
    the IMU (exact 6x6 and the memo's section 3.2 procedure, Figures 3.2-3.3)
    and with a perfect IMU (Figure 3.4), and the variance shares per axis."""
    a = assumptions
    t = a.scenario.horizon_s if t_s is None else float(t_s)
    st = a.star_tracker
    per_gyro = {g.key: _gyro(g, st, t) for g in a.gyros}
    P = a.approach_nav.P_si
    acc = a.accelerometer
    imu = (acc.q0, acc.q1, acc.q2, acc.c33)
    exact = translation.propagate_exact(P, [t], *imu)[0]
    perfect = translation.propagate_perfect_imu(P, [t])[0]
    memo = translation.propagate_memo(P, [t], *imu)
    P_, V_ = translation.POSITION, translation.VELOCITY
    with_imu = translation_summary(exact[P_, P_], exact[V_, V_])
    memo_sum = translation_summary(memo.position_cov[0], memo.velocity_cov[0])
    shares = {q: budget.translation_shares(P, t, *imu, quantity=q) for q in ("position", "velocity")}
    assumed = a.velocity_random_walk
    if assumed is None:
        raise ValueError("horizon_results: the assumptions carry no velocity_random_walk (nav.data.load reads it)")
    return HorizonResults(
        "EM-3455-00-005", str(a.data_dir), t, t / units.HOUR,
        StarTrackerParameters(st.sigma, st.delta, st.r, st.b),
        {k: v[0] for k, v in per_gyro.items()}, _accel(acc), {k: v[1] for k, v in per_gyro.items()},
        with_imu, translation_summary(perfect[P_, P_], perfect[V_, V_]), memo_sum,
        tuple(m / w - 1.0 for m, w in zip(memo_sum.position_m, with_imu.position_m)),  # type: ignore[arg-type]
        {k: _axes(v[0]) for k, v in shares["position"].items()},
        {k: _axes(v[0]) for k, v in shares["velocity"].items()},
        baseline.convention_comparison(a, t),
        {"with_imu": reconstruction.position_readings(P, t, *imu),
         "perfect_imu": reconstruction.position_readings(P, t, 0.0, 0.0, 0.0, 0.0)},
        assumed, vrw.vrw_effect(P, t, *imu, q1_added=assumed.q1),
    )


def format_report(horizon: HorizonResults) -> str:
    """Fixed-width text table of ``horizon_results``."""
    results = horizon.to_json()
    h = results["horizon"]
    lines = [
        f"Memo {results['memo']}: IMU propagation errors, 1-sigma per axis",
        f"t = {h['t_s']:.0f} s = {h['t_h']:g} h after separation (last star tracker update)",
        "",
        "Derived parameters",
    ]
    st = results["parameters"]["star_tracker"]
    lines.append(f"  star tracker   r = {st['r_rad2_s']:.4e} rad^2 s   b = {st['b_rad']:.4e} rad")
    for key, g in results["parameters"]["gyros"].items():
        lines.append(
            f"  gyro {key:<9} q1 = {g['q1_rad2_per_s']:.4e} rad^2/s   q2 = {g['q2_rad2_per_s3']:.4e} rad^2/s^3"
            f"   p11 = {g['p11_rad2']:.4e}  p12 = {g['p12_rad2_per_s']:.4e}  p22 = {g['p22_rad2_per_s2']:.4e}"
        )
    return "\n".join(lines + _format_rest(results))


def _format_rest(results: dict[str, Any]) -> list[str]:
    """Accelerometer, attitude and translation parts of ``format_report``."""
    ac = results["parameters"]["accelerometer"]
    sc = results["standard_convention"]
    lines = [
        f"  accel          q0 = {ac['q0_m2_per_s']:.4e} m^2/s   q1 = {ac['q1_m2_per_s3']:.4e} m^2/s^3",
        f"                 q2 = {ac['q2_m2_per_s5']:.4e} m^2/s^5 ({_convention_label(sc['conventions']['baseline'])})",
        f"                      {sc['q2_m2_per_s5']['standard']:.4e} m^2/s^5 ({_convention_label(sc['conventions']['standard'])})",
        f"                 c33 = {ac['c33_m2_per_s4']:.4e} m^2/s^4 = ({ac['bias_calibration_micro_g']:.3f} micro-g)^2"
        f"   [memo: \"{ac['memo_bias_micro_g']:g} micro-g\"]",
        "",
        "Attitude (Figure 3.1)",
        f"  {'gyro':<10}{'sigma [rad]':>14}{'sigma [deg]':>14}   largest term",
    ]
    for key, r in results["attitude"].items():
        top = max(r["shares"], key=r["shares"].get)
        lines.append(
            f"  {key:<10}{r['sigma_rad']:>14.4e}{r['sigma_deg']:>14.4f}   {top} ({100 * r['shares'][top]:.1f} %)"
        )
    lines += _translation_lines(results["translation"])
    return lines + _convention_lines(sc) + _reading_lines(results["position_readings"])


def _convention_label(c: dict[str, Any]) -> str:
    return f"{c['name']}: g = {c['gravity_m_per_s2']:g} m/s^2, {c['month_days']:g}-day months"


def _convention_lines(sc: dict[str, Any]) -> list[str]:
    """Baseline beside the standard convention, per axis, with the difference."""
    lines = ["", f"Baseline ({_convention_label(sc['conventions']['baseline'])}) vs standard convention "
             f"({_convention_label(sc['conventions']['standard'])}), with IMU",
             f"  {'quantity':<24}{'x':>12}{'y':>12}{'z':>12}"]
    for key, label, scale, f in (("position_m", "position [km]", units.KM, ".3f"),
                                 ("velocity_m_per_s", "velocity [m/s]", 1.0, ".4f")):
        for case in ("baseline", "standard"):
            lines.append(f"  {label + ' ' + case:<24}" + "".join(f"{sc[key][case][a] / scale:>12{f}}" for a in AXES))
        lines.append(f"  {label + ' diff [%]':<24}" + "".join(f"{100 * sc[key]['rel_diff'][a]:>12.3f}" for a in AXES))
    return lines


def _reading_lines(readings: dict[str, Any]) -> list[str]:
    """Position [km] under each reading of the memo's procedure (reconstructions)."""
    lines = ["", "Position [km] by reading of the memo's procedure (velocity_axes, position_axes: reconstructions)"]
    for case, r in readings.items():
        for name, sig in r.items():
            lines.append(f"  {case + ' ' + name:<32}" + "".join(f"{sig[a] / units.KM:>10.2f}" for a in AXES))
    return lines


def _translation_lines(tr: dict[str, Any]) -> list[str]:
    """Per-axis and principal position / velocity rows of the three propagation cases."""
    lines = [
        "",
        "Position [km] and velocity [m/s] (Figures 3.2-3.4), memo frame x, y, z",
        f"  {'case':<16}{'x':>10}{'y':>10}{'z':>10}{'RSS':>10}  |{'vx':>8}{'vy':>8}{'vz':>8}{'RSS':>8}",
    ]
    for label, key in (("with IMU", "with_imu"), ("memo procedure", "memo_procedure"), ("perfect IMU", "perfect_imu")):
        c = tr[key]
        p = [c["position_m"][a] / units.KM for a in AXES]
        v = [c["velocity_m_per_s"][a] for a in AXES]
        lines.append(
            f"  {label:<16}" + "".join(f"{x:>10.2f}" for x in p) + f"{c['position_rss_m'] / units.KM:>10.2f}  |"
            + "".join(f"{x:>8.3f}" for x in v) + f"{c['velocity_rss_m_per_s']:>8.3f}"
        )
    lines.append("  principal axes (descending):")
    for label, key in (("with IMU", "with_imu"), ("memo procedure", "memo_procedure"), ("perfect IMU", "perfect_imu")):
        c = tr[key]
        lines.append(
            f"  {label:<16}" + "".join(f"{x / units.KM:>10.2f}" for x in c["position_principal_m"]) + f"{'':>10}  |"
            + "".join(f"{x:>8.3f}" for x in c["velocity_principal_m_per_s"])
        )
    lines += ["", "Position variance shares with IMU (per axis)"]
    terms = list(next(iter(tr["position_shares"].values())))
    w = [len(k) + 2 for k in terms]
    lines.append("  " + f"{'axis':<6}" + "".join(f"{k:>{n}}" for k, n in zip(terms, w)))
    for ax, s in tr["position_shares"].items():
        lines.append("  " + f"{ax:<6}" + "".join(f"{100 * s[k]:>{n - 1}.2f}%" for k, n in zip(terms, w)))
    return lines
