"""Margin and budget of the corridor figure of merit (3-sigma gamma_EI over the
corridor half-width, ``entry_trades.corridor_merit``).

- ``corridor_margin``: the full case per coast mechanization with margin on the
  inputs (memo comment 2): the bias-stability readings of chapter 9
  (``bias_reading_factors``) and a factor on P.
- ``coast_budget``: the gravity-model coast's gamma_EI budget with the terms P
  leaves out (separation dv, constant accelerations: thruster unbalance, outgassing).
Units SI (rad, m, s).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from nav.approach import mechanization
from nav.data import Assumptions
from nav.approach.entry_interface import Coast, entry_case, switch_on_case
from nav.approach.entry_trades import corridor_merit, separation_dv_case, unmodelled_accel_cases

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class CorridorMargin:
    """The corridor figure of merit (3-sigma gamma_EI / corridor half-width) of the
    full case with margin on the inputs (memo comment 2).

    ``bias_factor``: reading key -> factor on the accelerometer's 1-sigma bias
    stability (q2 x factor^2; c33 is the calibration's and stays); ``p_factor``:
    factor on P's sigmas (P x p_factor^2); ``merit[mechanization][(reading, p)]``
    with p in (1, p_factor); ``baseline[mechanization]`` the unscaled merit."""

    bias_factor: dict[str, float]
    p_factor: float
    merit: dict[str, dict[tuple[str, float], float]]

    def baseline(self, mech: str) -> float:
        """The merit of ``mech`` with the memo reading and P as given."""
        return self.merit[mech][(next(iter(self.bias_factor)), 1.0)]

    def worst(self, mech: str) -> float:
        """The largest merit of ``mech`` over the readings and P factors."""
        return max(self.merit[mech].values())

    def growth(self, mech: str) -> float:
        """worst / baseline of ``mech``."""
        return self.worst(mech) / self.baseline(mech)


MARGIN_MECHANIZATIONS = ("integrate_accelerometers", "gravity_model_coast")
"""The two coast mechanizations of ``corridor_margin`` (keys of its ``merit``)."""


def bias_reading_factors(A: Assumptions) -> dict[str, float]:
    """Factor on the accelerometer's 1-sigma bias stability per reading (chapter 9):
    the memo's (1), Allan's (sqrt of the q2 ratio of ``conventions.accel_readings``),
    the datasheet value read as 1-sigma (the data's divisor)."""
    from nav.memo import conventions

    q2 = {r.key: r.q2_equivalent for r in conventions.accel_readings(A)}
    return {conventions.MEMO: 1.0, conventions.ALLAN: math.sqrt(q2[conventions.ALLAN] / q2[conventions.MEMO]),
            conventions.ONE_SIGMA: float(A.accelerometer.bias_stability_sigma_divisor)}


def corridor_margin(coast: Coast, lead_s: float, half_width: float, bias_factor: dict[str, float],
                    p_factor: float) -> CorridorMargin:
    """``CorridorMargin``: the full case of mechanization A (accelerometers integrated
    from separation) and B (gravity-model coast, accelerometers on ``lead_s`` before
    entry) with q2 x f^2 per reading and P x p^2, under the coast's reading of P."""
    merit: dict[str, dict[tuple[str, float], float]] = {m: {} for m in MARGIN_MECHANIZATIONS}
    after = coast.after(coast.t_entry - lead_s)
    for key, f in bias_factor.items():
        imu = dataclasses.replace(coast.imu, q2=coast.imu.q2 * f * f)
        for p in (1.0, p_factor):
            P0 = coast.initial_P6 * p * p
            at_entry = lambda P9: _add_at_entry(coast, P9, p)  # noqa: E731
            P_a = at_entry(mechanization.integrate_accelerometers(coast.gravity, P0, imu)[-1])
            P_b = at_entry(mechanization.switch_on(coast.gravity, after, P0, imu, coast.sigma_u)[-1])
            for m, P9 in zip(MARGIN_MECHANIZATIONS, (P_a, P_b)):
                merit[m][(key, p)] = 3.0 * entry_case(coast, P9).gamma_interface_sigma / half_width
    return CorridorMargin(dict(bias_factor), float(p_factor), merit)


def _add_at_entry(coast: Coast, P9: FloatArray, p: float) -> FloatArray:
    """``coast.nav_at_entry`` with P x p^2."""
    out = np.array(P9, dtype=float)
    if coast.epoch != "separation":
        out[:6, :6] += coast.P6 * p * p
    return out


@dataclass(frozen=True)
class CoastBudget:
    """The gamma_EI budget of the gravity-model coast (mechanization B, full case)
    with the terms P leaves out: ``terms`` name -> gamma_EI 1-sigma (rad), "P and
    IMU" first, then the separation dv and each constant acceleration (over the
    whole coast without accelerometers: an upper bound, the accelerometers measure
    the last lead); ``merit`` the corridor figure of merit of their sum in
    variance, ``merit_without`` that of "P and IMU" alone."""

    terms: dict[str, float]
    merit: float
    merit_without: float

    def share(self, name: str) -> float:
        """``name``'s share of the total gamma_EI variance."""
        return self.terms[name] ** 2 / sum(s * s for s in self.terms.values())


def coast_budget_shares(budget: CoastBudget) -> dict[str, float]:
    """Each term's share of the total gamma_EI variance of ``budget`` (``CoastBudget.share``;
    dimensionless), in its order ("P and IMU" first)."""
    return {name: budget.share(name) for name in budget.terms}


def coast_budget(coast: Coast, lead_s: float, half_width: float, sigma_dv: float,
                 accels: dict[str, float]) -> CoastBudget:
    """``CoastBudget`` of ``coast`` (its reading of P): the full switch-on case, the
    separation dv ``sigma_dv`` (m/s per axis) and ``accels`` name -> m/s^2 per axis."""
    terms = {"P and IMU": switch_on_case(coast, lead_s).gamma_interface_sigma,
             "separation dv": separation_dv_case(coast, sigma_dv).gamma_interface_sigma}
    for (name, _), case in zip(accels.items(), unmodelled_accel_cases(coast, tuple(accels.values()))):
        terms[name] = case.gamma_interface_sigma
    return CoastBudget(terms, corridor_merit(half_width, *terms.values()),
                       corridor_merit(half_width, terms["P and IMU"]))
