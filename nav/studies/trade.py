"""Trade study: the horizon 1-sigma over grids of the IMU specifications and
over horizons, its sensitivity (elasticity) to each specification, and its
growth exponents (chapters 4 and 8)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable, Iterable

import numpy as np
from numpy.typing import ArrayLike

from nav.model import attitude, budget, translation
from nav import report, units
from nav.data import Assumptions
from nav.model.translation import FloatArray


@dataclass(frozen=True)
class Grid:
    """A 2-D grid of a 1-sigma result over two specs (``z[i, j]`` at y[i], x[j])."""

    x: FloatArray
    """The first spec (columns)."""
    y: FloatArray
    """The second spec (rows)."""
    z: FloatArray
    """The 1-sigma (SI)."""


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
    accuracy sqrt(c33(0)) (x, micro-g of the data's g) and the 1-sigma bias stability
    (y, micro-g over the data's interval; q2 = sigma^2/interval). Full 6x6
    approach covariance, eq. (1.6) per axis."""
    t = A.scenario.horizon_s if t_s is None else float(t_s)
    acc = A.accelerometer
    x = np.asarray(cal_micro_g, dtype=float)
    y = np.asarray(stability_micro_g, dtype=float)
    z = np.empty((y.size, x.size))
    P = A.approach_nav.P_si
    for i, s in enumerate(y):
        q2 = units.micro_g(float(s), acc.gravity_m_per_s2) ** 2 / acc.bias_stability_interval_s
        for j, c in enumerate(x):
            c33 = units.micro_g(float(c), acc.gravity_m_per_s2) ** 2
            var = sum(budget.translation_terms(P, t, acc.q0, acc.q1, q2, c33, "position").values())[0]
            z[i, j] = float(np.sqrt(var.max()))
    return Grid(x, y, z)




def gyro_intervals_h(A: Assumptions) -> list[float]:
    """The distinct bias-stability intervals (h) of the gyros, ascending."""
    return sorted({g.bias_stability_interval_h for g in A.gyros})


def gyro_intervals_s(A: Assumptions) -> list[float]:
    """``gyro_intervals_h`` in s."""
    return [h * units.HOUR for h in gyro_intervals_h(A)]


def gyro_spec_ranges(A: Assumptions) -> tuple[FloatArray, FloatArray]:
    """``spec_range`` of the gyros' 1-sigma ARW (deg/sqrt(h)) and bias stability (deg/h)."""
    return (spec_range([g.arw_sigma_deg_per_sqrt_h for g in A.gyros]),
            spec_range([g.bias_sigma_deg_per_h for g in A.gyros]))


def elasticity(f: Callable[[float], float], x: float, k: float = 1.001) -> float:
    """d ln f / d ln x at x by a central difference in ln x:
    (ln f(x k) - ln f(x / k)) / (2 ln k); error O((ln k)^2)."""
    return (math.log(f(x * k)) - math.log(f(x / k))) / (2.0 * math.log(k))


def attitude_sigma_of_specs(A: Assumptions, arw: float, bias: float, interval_s: float) -> float:
    """Horizon attitude 1-sigma (rad) for an ARW (deg/sqrt(h), 1-sigma) and a
    bias stability (deg/h over ``interval_s``, 1-sigma), memo reading."""
    st = A.star_tracker
    return float(attitude.sigma(A.scenario.horizon_s, units.arw_to_q1(arw),
                                units.bias_stability_to_q2(bias, interval_s), st.r, st.b))


@dataclass(frozen=True)
class GyroSensitivity:
    """Elasticities of one gyro's horizon attitude 1-sigma to its ARW and bias stability."""

    key: str
    arw: float
    bias: float


ARW_ELASTICITY_MATTERS = 0.1
"""The ARW of a gyro "matters" for its horizon attitude 1-sigma when the elasticity
d ln sigma / d ln ARW is at least this (below it the error depends on the bias stability alone)."""


@dataclass(frozen=True)
class SensitivitySpans:
    """Over the gyros: the largest ARW elasticity, the smallest and the largest bias
    elasticity (dimensionless), and whether the ARW matters for some gyro (largest ARW
    elasticity at least :data:`ARW_ELASTICITY_MATTERS`)."""

    arw_max: float
    bias_min: float
    bias_max: float
    arw_matters: bool


def sensitivity_spans(el: dict[str, GyroSensitivity]) -> SensitivitySpans:
    """``SensitivitySpans`` of ``gyro_sensitivities``."""
    arw_max = max(e.arw for e in el.values())
    return SensitivitySpans(arw_max, min(e.bias for e in el.values()), max(e.bias for e in el.values()),
                            not arw_max < ARW_ELASTICITY_MATTERS)


def gyro_sensitivities(A: Assumptions) -> dict[str, GyroSensitivity]:
    """Per gyro key, d ln sigma / d ln spec at the data gyro (``elasticity``)."""
    out = {}
    for g in A.gyros:
        a0, b0, T = g.arw_sigma_deg_per_sqrt_h, g.bias_sigma_deg_per_h, g.bias_stability_interval_h * units.HOUR
        out[g.key] = GyroSensitivity(
            g.key, elasticity(lambda a: attitude_sigma_of_specs(A, a, b0, T), a0),
            elasticity(lambda b: attitude_sigma_of_specs(A, a0, b, T), b0))
    return out


def arw_matching_bias_term(A: Assumptions, key: str) -> float:
    """ARW (deg/sqrt(h)) at which q1 t equals the bias-stability term q2 t^3/3
    of gyro ``key`` at the horizon: q1 = q2 t^2 / 3."""
    g, t = A.gyro(key), A.scenario.horizon_s
    return math.sqrt(g.q2 * t**2 / 3.0) / units.DEG * math.sqrt(units.HOUR)


@dataclass(frozen=True)
class ArwMatch:
    """The ARW (deg/sqrt(h), 1-sigma) at which q1 t equals a gyro's bias-stability term
    at the horizon (``arw_matching_bias_term``) and its ratio to the gyro's own ARW."""

    arw_deg_per_sqrt_h: float
    over_actual: float


def arw_matching_bias_terms(A: Assumptions) -> dict[str, ArwMatch]:
    """``ArwMatch`` per gyro key."""
    out = {}
    for g in A.gyros:
        arw = arw_matching_bias_term(A, g.key)
        out[g.key] = ArwMatch(arw, arw / g.arw_sigma_deg_per_sqrt_h)
    return out


def bias_sigma_elasticity(A: Assumptions, key: str) -> float:
    """d ln sigma / d ln sigma_b of gyro ``key`` at the horizon (q2 scales as sigma_b^2)."""
    g, st, t = A.gyro(key), A.star_tracker, A.scenario.horizon_s
    return elasticity(lambda s: float(attitude.sigma(t, g.q1, g.q2 * s**2, st.r, st.b)), 1.0)


def bias_sigma_elasticities(A: Assumptions) -> dict[str, float]:
    """``bias_sigma_elasticity`` per gyro key."""
    return {g.key: bias_sigma_elasticity(A, g.key) for g in A.gyros}


def position_rss(A: Assumptions, c33: float | None = None) -> float:
    """RSS position 1-sigma (m) at the horizon, with ``c33`` (m^2/s^4) if given."""
    a, t = A.accelerometer, A.scenario.horizon_s
    Pt = translation.propagate_exact(A.approach_nav.P_si, [t], a.q0, a.q1, a.q2, a.c33 if c33 is None else c33)[0]
    return float(translation.rss(translation.axis_sigmas(Pt)[translation.POSITION]))


def c33_elasticity(A: Assumptions) -> float:
    """d ln (RSS position sigma) / d ln sqrt(c33(0)) at the horizon."""
    c33 = A.accelerometer.c33
    return elasticity(lambda s: position_rss(A, c33 * s**2), 1.0)


@dataclass(frozen=True)
class AccelSensitivity:
    """Worst-axis position 1-sigma (m) at the horizon of the memo accelerometer,
    its elasticities to the calibration accuracy and the bias stability, the
    floor of a perfect accelerometer and the value with a doubled window;
    ``approach``: its elasticity to the approach-navigation sigmas (P scaled by
    k^2 at k = 1)."""

    sigma: float
    calibration: float
    stability: float
    floor: float
    doubled_window: float
    approach: float
    doubled_window_s: float
    """The doubled calibration window (s)."""


@dataclass(frozen=True)
class AccelSpecs:
    """The data's accelerometer specs of ``position_trade`` (micro-g of g0): the calibration
    accuracy sqrt(c33(0)) and the 1-sigma bias stability, and their ``spec_range`` grids."""

    calibration_micro_g: float
    stability_micro_g: float
    calibration_range: FloatArray
    stability_range: FloatArray


def accel_spec_ranges(A: Assumptions) -> AccelSpecs:
    """``AccelSpecs`` of the loaded accelerometer."""
    acc = A.accelerometer
    cal0, stab0 = acc.bias_calibration_micro_g, units.to_micro_g(units.milli_g(acc.bias_sigma_milli_g))
    return AccelSpecs(cal0, stab0, spec_range([cal0]), spec_range([stab0]))


def accel_sensitivity(A: Assumptions) -> AccelSensitivity:
    """``position_trade`` around the data's accelerometer (micro-g of g0)."""
    acc = A.accelerometer
    cal0 = acc.bias_calibration_micro_g
    stab0 = units.to_micro_g(units.milli_g(acc.bias_sigma_milli_g))
    at = lambda c, s, B=A: float(position_trade(B, [c], [s]).z[0, 0])  # noqa: E731
    wide = replace(A, accelerometer=replace(acc, bias_calibration_window_s=2 * acc.bias_calibration_window_s))
    lo_c, lo_s = spec_range([cal0])[0], spec_range([stab0])[0]
    nav = A.approach_nav
    scaled = lambda k: replace(A, approach_nav=replace(nav, covariance=tuple(  # noqa: E731
        tuple(k * k * c for c in row) for row in nav.covariance)))
    return AccelSensitivity(
        at(cal0, stab0), elasticity(lambda c: at(c, stab0), cal0), elasticity(lambda s: at(cal0, s), stab0),
        at(lo_c * 1e-6, lo_s * 1e-6), at(wide.accelerometer.bias_calibration_micro_g, stab0, wide),
        elasticity(lambda k: at(cal0, stab0, scaled(k)), 1.0), wide.accelerometer.bias_calibration_window_s)


@dataclass(frozen=True)
class HorizonTrade:
    """1-sigma at each horizon (s): attitude per gyro key (rad), position and
    velocity per memo-frame axis (m, m/s); arrays (len(t_s),) and (len(t_s), 3)."""

    t_s: FloatArray
    attitude: dict[str, FloatArray]
    position: FloatArray
    velocity: FloatArray



@dataclass(frozen=True)
class GrowthToLast:
    """Largest ratio of the last horizon's 1-sigma to that at a horizon ``t_s``: attitude
    over the gyros, position over the memo-frame axes (dimensionless); None if ``t_s`` is
    not one of the horizons."""

    attitude: float | None
    position: float | None


def growth_to_last(ht: HorizonTrade, t_s: float) -> GrowthToLast:
    """``GrowthToLast`` of ``ht`` from the horizon ``t_s`` (s)."""
    hit = np.nonzero(np.isclose(ht.t_s, t_s, rtol=1e-12, atol=0.0))[0]
    if hit.size == 0:
        return GrowthToLast(None, None)
    i = int(hit[0])
    return GrowthToLast(max(float(v[-1] / v[i]) for v in ht.attitude.values()),
                        float(np.max(ht.position[-1] / ht.position[i])))


def horizon_trade(A: Assumptions, horizons_h: Iterable[float] | None = None) -> HorizonTrade:
    """``report.horizon_results`` at each horizon (h; default data/scenario.toml's)."""
    hs = list(A.scenario.trade_horizons_h if horizons_h is None else horizons_h)
    res = [report.horizon_results(A, h * units.HOUR) for h in hs]
    return HorizonTrade(
        np.array([h * units.HOUR for h in hs]),
        {g.key: np.array([r.attitude[g.key].sigma_rad for r in res]) for g in A.gyros},
        np.array([r.with_imu.position_m for r in res]),
        np.array([r.with_imu.velocity_m_per_s for r in res]),
    )


def growth_exponent(t1: float, s1: float, t2: float, s2: float) -> float:
    """Local power law of a 1-sigma between two times: log(s2/s1) / log(t2/t1)."""
    return math.log(s2 / s1) / math.log(t2 / t1)


@dataclass(frozen=True)
class GrowthExponents:
    """Growth exponents between the first and the last trade horizon:
    attitude per gyro key, position and velocity per memo-frame axis."""

    attitude: dict[str, float]
    position: FloatArray
    velocity: FloatArray


def growth_exponents(ht: HorizonTrade) -> GrowthExponents:
    """``growth_exponent`` of each 1-sigma of ``ht`` between its first and last horizon."""
    t0, t1 = float(ht.t_s[0]), float(ht.t_s[-1])
    ex = lambda s: np.log(s[-1] / s[0]) / math.log(t1 / t0)  # noqa: E731
    return GrowthExponents({k: float(ex(v)) for k, v in ht.attitude.items()}, ex(ht.position), ex(ht.velocity))
