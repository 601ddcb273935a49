"""Results at the scenario horizon (memo section 3) as plain, JSON-able data.

``horizon_results`` gathers the derived parameters, the attitude 1-sigma per
gyro (Figure 3.1), the velocity and position 1-sigma with the IMU (Figures 3.2,
3.3; exact 6x6 propagation and the memo's section 3.2 procedure) and with a
perfect IMU (Figure 3.4); ``format_report`` renders them as a text table.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import attitude, budget, translation, units
from .data import Assumptions

AXES = ("x", "y", "z")


def _f(x: Any) -> float:
    return float(x)


def _axes(values: np.ndarray) -> dict[str, float]:
    return {a: _f(v) for a, v in zip(AXES, values)}


def _translation_summary(pos_cov: np.ndarray, vel_cov: np.ndarray) -> dict[str, Any]:
    """Per-axis, principal and RSS 1-sigma of 3x3 position / velocity covariances."""
    pos = np.sqrt(np.diag(pos_cov))
    vel = np.sqrt(np.diag(vel_cov))
    return {
        "position_m": _axes(pos),
        "velocity_m_per_s": _axes(vel),
        "position_principal_m": [_f(v) for v in translation.principal_sigmas(pos_cov)],
        "velocity_principal_m_per_s": [_f(v) for v in translation.principal_sigmas(vel_cov)],
        "position_rss_m": _f(translation.rss(pos)),
        "velocity_rss_m_per_s": _f(translation.rss(vel)),
    }


def horizon_results(assumptions: Assumptions, t_s: float | None = None) -> dict[str, Any]:
    """All headline numbers at t_s (default: the scenario horizon), SI units.

    Keys: horizon {t_s, t_h}; parameters {star_tracker, gyros, accelerometer};
    attitude {gyro key: {name, sigma_rad, sigma_deg, variance_rad2, terms_rad2,
    shares}}; translation {with_imu, perfect_imu, memo_procedure: {position_m
    {x,y,z}, velocity_m_per_s, position_principal_m, velocity_principal_m_per_s,
    position_rss_m, velocity_rss_m_per_s}, memo_procedure_position_rel_diff,
    position_shares, velocity_shares}.
    """
    a = assumptions
    t = a.scenario.horizon_s if t_s is None else float(t_s)
    st, acc = a.star_tracker, a.accelerometer

    gyro_params: dict[str, Any] = {}
    att: dict[str, Any] = {}
    for g in a.gyros:
        p11, p12, p22 = attitude.steady_state(g.q1, g.q2, st.r)
        gyro_params[g.key] = {
            "name": g.name,
            "q1_rad2_per_s": g.q1,
            "q2_rad2_per_s3": g.q2,
            "p11_rad2": p11,
            "p12_rad2_per_s": p12,
            "p22_rad2_per_s2": p22,
            "memo_q1_rad2_per_s": g.memo_q1_rad2_per_s,
            "memo_q2_rad2_per_s3": g.memo_q2_rad2_per_s3,
        }
        terms = attitude.variance_terms(t, g.q1, g.q2, st.r, st.b)
        var = _f(attitude.variance(t, g.q1, g.q2, st.r, st.b))
        att[g.key] = {
            "name": g.name,
            "sigma_rad": math.sqrt(var),
            "sigma_deg": math.sqrt(var) / units.DEG,
            "variance_rad2": var,
            "terms_rad2": {k: _f(v) for k, v in terms.items()},
            "shares": {k: _f(v) / var for k, v in terms.items()},
        }

    P = a.approach_nav.P_si
    imu = (acc.q0, acc.q1, acc.q2, acc.c33)
    exact = translation.propagate_exact(P, [t], *imu)[0]
    perfect = translation.propagate_perfect_imu(P, [t])[0]
    memo = translation.propagate_memo(P, [t], *imu)
    P_, V_ = translation.POSITION, translation.VELOCITY
    with_imu = _translation_summary(exact[P_, P_], exact[V_, V_])
    memo_sum = _translation_summary(memo.position_cov[0], memo.velocity_cov[0])
    rel = {
        ax: memo_sum["position_m"][ax] / with_imu["position_m"][ax] - 1.0 for ax in AXES
    }
    shares_pos = budget.translation_shares(P, t, *imu, quantity="position")
    shares_vel = budget.translation_shares(P, t, *imu, quantity="velocity")

    return {
        "memo": "EM-3455-00-005",
        "data_dir": str(a.data_dir),
        "horizon": {"t_s": t, "t_h": t / units.HOUR},
        "parameters": {
            "star_tracker": {
                "sigma_rad": st.sigma,
                "delta_s": st.delta,
                "r_rad2_s": st.r,
                "b_rad": st.b,
            },
            "gyros": gyro_params,
            "accelerometer": {
                "q0_m2_per_s": acc.q0,
                "q1_m2_per_s3": acc.q1,
                "q2_m2_per_s5": acc.q2,
                "q2_memo_convention_m2_per_s5": acc.q2_memo_convention,
                "memo_q2_m2_per_s5": acc.memo_q2_m2_per_s5,
                "c33_m2_per_s4": acc.c33,
                "bias_calibration_m_per_s2": acc.bias_calibration_sigma_m_per_s2,
                "bias_calibration_micro_g": acc.bias_calibration_micro_g,
                "bias_calibration_micro_g_memo_convention": acc.bias_calibration_micro_g_memo_convention,
                "memo_bias_micro_g": acc.memo_bias_micro_g,
            },
        },
        "attitude": att,
        "translation": {
            "with_imu": with_imu,
            "perfect_imu": _translation_summary(perfect[P_, P_], perfect[V_, V_]),
            "memo_procedure": memo_sum,
            "memo_procedure_position_rel_diff": rel,
            "position_shares": {
                ax: {k: _f(v[0, i]) for k, v in shares_pos.items()} for i, ax in enumerate(AXES)
            },
            "velocity_shares": {
                ax: {k: _f(v[0, i]) for k, v in shares_vel.items()} for i, ax in enumerate(AXES)
            },
        },
    }


def format_report(results: dict[str, Any]) -> str:
    """Fixed-width text table of ``horizon_results``."""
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
    ac = results["parameters"]["accelerometer"]
    lines += [
        f"  accel          q0 = {ac['q0_m2_per_s']:.4e} m^2/s   q1 = {ac['q1_m2_per_s3']:.4e} m^2/s^3",
        f"                 q2 = {ac['q2_m2_per_s5']:.4e} m^2/s^5 (g0, Julian year)"
        f"   memo convention {ac['q2_memo_convention_m2_per_s5']:.4e} (g = 9.8, 30-day months)",
        f"                 c33 = {ac['c33_m2_per_s4']:.4e} m^2/s^4 = ({ac['bias_calibration_micro_g']:.3f} micro-g)^2"
        f"   [memo: {ac['bias_calibration_micro_g_memo_convention']:.1f} micro-g]",
        "",
        "Attitude (Figure 3.1)",
        f"  {'gyro':<10}{'sigma [rad]':>14}{'sigma [deg]':>14}   largest term",
    ]
    for key, r in results["attitude"].items():
        top = max(r["shares"], key=r["shares"].get)
        lines.append(
            f"  {key:<10}{r['sigma_rad']:>14.4e}{r['sigma_deg']:>14.4f}   {top} ({100 * r['shares'][top]:.1f} %)"
        )
    tr = results["translation"]
    lines += [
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
    return "\n".join(lines)
