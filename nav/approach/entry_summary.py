"""Chapter 11's derived numbers: the ratios, differences, extremes and verdicts its prose
quotes, computed from the entry results (``nav.approach.entry_interface``,
``entry_trades``, ``entry_budget``, ``entry_linearization``, ``vinf_evidence``) so that
the chapter only glues them. All values SI (rad, m, s, m/s, m/s^2; ratios and shares
dimensionless); a verdict is a flag or a name, the words are the chapter's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from nav.approach import entry, entry_interface as EI, j2_coast, orientation, solar_pressure
from nav.approach.entry_budget import MARGIN_MECHANIZATIONS, CorridorMargin, CoastBudget
from nav.approach.entry_interface import EntryCase, EntryResults
from nav.approach.entry_linearization import InterfaceLinearization
from nav.approach.entry_trades import EpochReading, Linearization, OrientationSweep, SwitchOnTrade, corridor_merit
from nav.approach.entry_trades import bias_share
from nav.approach.vinf_evidence import VInfEvidence
from nav.data import Assumptions
from nav.data.scenario_data import Physics

SETTER_SHARE = 0.5
"""The IMU part "sets" a gamma_EI total when its share of the variance is at least this."""
SDV_LARGER, SDV_SMALL = 3.0, 1.0 / 3.0
"""The separation-dv gamma_EI term against the approach-navigation one: larger at or above
3 times, small at or below a third."""
SDV_NEGLIGIBLE = 0.3
"""The separation-dv term is negligible below this fraction of the gravity-model total (1-sigma)."""
EVIDENCE_FRACTION = 0.05
"""P's v_inf evidence is its correlations (not its rank alone) when fewer than this share
of the random rank-3 covariances reach P's value."""
TRADE_LEADS_S = (600.0, 10800.0)
"""The switch-on leads the prose quotes (10 min, 3 h): the trade's leads nearest these."""
PROBE_ACCELERATIONS = (1e-7, 1e-6)
"""Constant unmodelled accelerations (m/s^2) shown beside sigma_u and the solar pressure."""


@dataclass(frozen=True)
class J2Offset:
    """The entry error of an onboard gravity model without J2 (``nav.approach.j2_coast``):
    position (m), velocity (m/s), |gamma_EI| (rad) and |periapsis altitude| (m), and
    |gamma_EI| over the approach-navigation gamma_EI 1-sigma per reading of P."""

    position: float
    velocity: float
    gamma_interface: float
    periapsis: float
    over_nav: Mapping[str, float]


def j2_offsets(PH: Physics, coast: Any, readings: Mapping[str, EpochReading]) -> dict[str, J2Offset]:
    """``J2Offset`` for the data's orientation ("def", rotation ``coast.C``) and an
    equatorial approach ("eq")."""
    ma, out = PH.mars, {}
    for tag, C in (("def", coast.C), ("eq", None)):
        o = j2_coast.offset(ma.mu, ma.j2, ma.radius, coast.hyperbola, C)
        nav = {e: abs(o.gamma_interface) / R.results.integrate_gravity["approach_nav_only"].gamma_interface_sigma
               for e, R in readings.items()}
        out[tag] = J2Offset(o.position, o.velocity, abs(o.gamma_interface), abs(o.periapsis), nav)
    return out


@dataclass(frozen=True)
class Trajectory:
    """The nominal trajectory and the gravity effect: |entry flight-path angle| (rad),
    entry-to-vacuum-periapsis altitude gap h_EI - h_p (m), d gamma/dt at the entry
    interface (rad/s, ``entry.flight_path_angle_rate``), Mars rotation rate 2 pi / T (rad/s),
    d gamma_EI / d r_p along hyperbolas of the same v_inf (rad/m, ``entry.periapsis_slope``)
    against the ratio of the approach-navigation 1-sigmas of gamma_EI and periapsis (rad/m)
    and its relative deviation |ratio / slope - 1|, and the IMU-only radial velocity sigma
    with gravity over free space (the Schuler term's effect)."""

    entry_angle: float
    gap: float
    gamma_rate: float
    omega_mars: float
    periapsis_slope: float
    sigma_slope: float
    slope_deviation: float
    radial_velocity_ratio: float


def trajectory(PH: Physics, reading: EpochReading) -> Trajectory:
    """``Trajectory`` of the data's reading of P."""
    ap, ma, coast, res = PH.approach, PH.mars, reading.coast, reading.results
    g, f = res.integrate_gravity, res.integrate_free
    slope = entry.periapsis_slope(ma.mu, ma.radius + ap.periapsis_altitude, ap.v_inf, ma.radius + ap.entry_altitude)
    nav = g["approach_nav_only"]
    sig = nav.gamma_interface_sigma / nav.periapsis_sigma
    return Trajectory(-res.trajectory["entry_flight_path_angle_rad"], ap.entry_altitude - ap.periapsis_altitude,
                      entry.flight_path_angle_rate(coast.mu, *coast.state(coast.t_entry)),
                      2 * math.pi / ma.rotation_period_s, slope, sig, abs(sig / slope - 1.0),
                      g["imu_only"].sigmas.velocity[0] / f["imu_only"].sigmas.velocity[0])


@dataclass(frozen=True)
class TradePoint:
    """The switch-on trade at one lead (s): the IMU part's gamma_EI and fixed-time gamma
    1-sigma (rad) and the corridor figure of merit of the full case (3 sigma / half-width)."""

    lead: float
    gamma_interface_imu: float
    gamma_fixed_imu: float
    merit_full: float


def trade_points(res: EntryResults, trade: SwitchOnTrade) -> tuple[TradePoint, ...]:
    """``TradePoint`` at the trade's leads nearest :data:`TRADE_LEADS_S`."""
    out = []
    for target in TRADE_LEADS_S:
        i = trade.lead_s.index(min(trade.lead_s, key=lambda L: abs(L - target)))
        out.append(TradePoint(trade.lead_s[i], trade.imu_only[i].gamma_interface_sigma,
                              trade.imu_only[i].gamma_sigma, res.corridor(trade.full[i], True).half_width_ratio))
    return tuple(out)


@dataclass(frozen=True)
class SweepSpread:
    """The orientation sweep of the approach-navigation part: the smallest and largest
    max/min ratio of a component's sigma, gamma_EI and fixed-time gamma 1-sigma extremes
    (rad), their median (rad), and the share of orientations whose 3 sigma of gamma_EI
    exceeds the corridor half-width."""

    ratio_min: float
    ratio_max: float
    gamma_interface_min: float
    gamma_interface_median: float
    gamma_interface_max: float
    gamma_fixed_min: float
    gamma_fixed_max: float
    beyond: float


def sweep_spread(sweep: OrientationSweep, half_width: float) -> SweepSpread:
    """``SweepSpread`` of ``sweep`` against the corridor ``half_width`` (rad)."""
    sp = sweep.spread()
    return SweepSpread(min(sp["max_over_min"]), max(sp["max_over_min"]), float(sweep.gamma_interface.min()),
                       float(np.median(sweep.gamma_interface)), float(sweep.gamma_interface.max()),
                       sp["gamma_min_rad"], sp["gamma_max_rad"], sweep.fraction_beyond(half_width))


@dataclass(frozen=True)
class SignCases:
    """The approach-navigation entry case and inclination (rad) with the data's sign of
    the orbit normal (``this``) and with the other sign (``other``, ``other_sign`` = -data's)."""

    this: EntryCase
    other: EntryCase
    inclination_this: float
    inclination_other: float
    other_sign: int


def sign_cases(A: Assumptions, PH: Physics, reading: EpochReading) -> SignCases:
    """``SignCases``: the other sign's coast built as the data's (``entry_interface.build_coast``)."""
    sign = -PH.approach.normal_sign
    other = EI.build_coast(A, PH, normal_sign=sign)
    return SignCases(reading.results.integrate_gravity["approach_nav_only"], EI.approach_nav_case(other),
                     orientation.inclination(reading.coast.C), orientation.inclination(other.C), sign)


@dataclass(frozen=True)
class MonteCarloSpread:
    """The two-body Monte Carlo's sample/linear sigma ratios: the largest |z| of the small
    scale, the largest linearization error |full/small - 1|, the full-size extremes."""

    z_max: float
    error_max: float
    ratio_min: float
    ratio_max: float


def monte_carlo_spread(lin: Linearization) -> MonteCarloSpread:
    """``MonteCarloSpread`` of ``lin``."""
    return MonteCarloSpread(float(np.max(np.abs(lin.z_small))), float(np.max(np.abs(lin.crn - 1))),
                            float(lin.full.min()), float(lin.full.max()))


@dataclass(frozen=True)
class InterfaceSpread:
    """The interface linearization check: per quantity |full/small - 1| (``crn_error``),
    the largest |small - 1| in standard errors, and the quantities (but gamma_EI) whose
    linearization error is within three standard errors (``linear``, in check order)."""

    crn_error: Mapping[str, float]
    z_max: float
    linear: tuple[str, ...]


def interface_spread(ilin: InterfaceLinearization) -> InterfaceSpread:
    """``InterfaceSpread`` of ``ilin``."""
    err = {q: abs(ilin.crn[q] - 1.0) for q in ilin.small}
    return InterfaceSpread(err, max(abs(x - 1.0) for x in ilin.small.values()) / ilin.ratio_se,
                           tuple(q for q in ilin.small if q != "gamma_EI" and err[q] < 3 * ilin.ratio_se))


@dataclass(frozen=True)
class DragPass:
    """Comment 3 per gyro key: the attitude at the entry interface (rad) and its
    across-track dv (m/s), and the growth of the attitude 1-sigma by the transfer alignment
    at separation and at entry (ratio - 1); the gyro-independent pass terms (m/s): the pass
    dv, scale factor, g^2 nonlinearity, misalignment; and the calibrated bias's share of the
    IMU-only gamma_EI variance (``entry_trades.bias_share``)."""

    attitude_entry: Mapping[str, float]
    dv_attitude: Mapping[str, float]
    growth_separation: Mapping[str, float]
    growth_entry: Mapping[str, float]
    delta_v: float
    dv_scale_factor: float
    dv_nonlinearity: float
    dv_misalignment: float
    bias_share: float


def drag_pass(c3: Mapping[str, Any], coast: Any) -> DragPass:
    """``DragPass`` of the comment-3 results ``c3`` (``entry_trades.comment3``)."""
    first = next(iter(c3.values()))["aeropass"]
    return DragPass({k: d["alignment_entry"].sigma_aligned for k, d in c3.items()},
                    {k: d["aeropass"].across["attitude"] for k, d in c3.items()},
                    {k: d["alignment_separation"].growth - 1 for k, d in c3.items()},
                    {k: d["alignment_entry"].growth - 1 for k, d in c3.items()},
                    first.delta_v, first.along["scale factor"], first.along["g^2 nonlinearity"],
                    first.across["misalignment"], bias_share(coast))


@dataclass(frozen=True)
class Pressure:
    """Solar radiation pressure (``nav.approach.solar_pressure``) over the assumed
    area-to-mass range (m^2/kg): its extremes (m/s^2), sigma_u over the largest, and the
    constant accelerations the prose probes (m/s^2: sigma_u, the largest, :data:`PROBE_ACCELERATIONS`)."""

    area_to_mass_min: float
    area_to_mass_max: float
    acceleration_min: float
    acceleration_max: float
    sigma_u_share: float
    probes: tuple[float, ...]


def pressure(PH: Physics, coast: Any) -> Pressure:
    """``Pressure`` of the data's solar-pressure assumptions and the coast's sigma_u."""
    srp = PH.approach.solar_pressure
    a = solar_pressure.acceleration(srp.solar_constant, srp.sun_distance_au, srp.reflectivity, srp.area_to_mass)
    hi = float(a.max())
    return Pressure(min(srp.area_to_mass), max(srp.area_to_mass), float(a.min()), hi, coast.sigma_u / hi,
                    (coast.sigma_u, hi, *PROBE_ACCELERATIONS))


@dataclass(frozen=True)
class ReadingSummary:
    """One reading of the epoch of P: v_inf sigma median over the sweep (m/s) and the
    share of sweep orientations below the separation reading's default; the gravity-model
    coast (switch-on) figure of merit with the separation dv term added in variance; the
    IMU part's share of its gamma_EI variance (``imu_sets`` when at least :data:`SETTER_SHARE`);
    whether its 3-sigma gamma_EI stays in the corridor; the separation-dv gamma_EI term over
    the approach-navigation one (``sdv_ratio``); the sweep's spread; and the largest term of
    the gravity-model coast budget (``entry_budget.coast_budget``)."""

    v_inf_median: float
    v_inf_below_separation: float
    merit_with_separation_dv: float
    imu_share: float
    imu_sets: bool
    in_corridor: bool
    sdv_ratio: float
    sweep: SweepSpread
    budget_top: str

    @property
    def sdv_larger(self) -> bool:
        """The separation-dv term is at least :data:`SDV_LARGER` times the approach-navigation one."""
        return self.sdv_ratio >= SDV_LARGER

    @property
    def sdv_small(self) -> bool:
        """The separation-dv term is at most :data:`SDV_SMALL` of the approach-navigation one."""
        return self.sdv_ratio <= SDV_SMALL


@dataclass(frozen=True)
class SwitchOnSetter:
    """The gamma_EI variance of the gravity-model coast's (switch-on) full case: the IMU
    part's share (dimensionless) and whether it sets the total (at least :data:`SETTER_SHARE`)."""

    imu_share: float
    imu_sets: bool


def switch_on_setter(results: EntryResults) -> SwitchOnSetter:
    """``SwitchOnSetter`` of the entry results: (sigma_IMU-only / sigma_full)^2 of gamma_EI."""
    b = results.switch_on
    share = (b["imu_only"].gamma_interface_sigma / b["full"].gamma_interface_sigma) ** 2
    return SwitchOnSetter(share, not share < SETTER_SHARE)


def reading_summary(R: EpochReading, separation: EpochReading, half_width: float, sdv: EntryCase,
                    budget: CoastBudget) -> ReadingSummary:
    """``ReadingSummary`` of reading ``R`` (``separation``: the separation reading; ``sdv``:
    the separation-dv case; ``budget``: R's coast budget)."""
    b, setter = R.results.switch_on, switch_on_setter(R.results)
    nav = R.results.integrate_gravity["approach_nav_only"].gamma_interface_sigma
    merit_b = R.results.figures_of_merit()["gravity_model_coast/gravity/full"]
    return ReadingSummary(float(np.median(R.v_inf_sweep)), R.v_inf_fraction_below(separation.v_inf_default),
                          corridor_merit(half_width, b["full"].gamma_interface_sigma, sdv.gamma_interface_sigma),
                          setter.imu_share, setter.imu_sets, not merit_b > 1, sdv.gamma_interface_sigma / nav,
                          sweep_spread(R.sweep, half_width), max(budget.terms, key=budget.terms.get))


@dataclass(frozen=True)
class ReadingComparison:
    """The two readings of P side by side: the IMU part's share of the gravity-model coast's
    gamma_EI variance rises from the separation to the entry-interface reading; the
    separation-dv term is negligible (below :data:`SDV_NEGLIGIBLE` of the total, 1-sigma)
    under the entry-interface reading; the approach-navigation gamma_EI 1-sigma at
    separation over that at the entry interface; and P's correlation eigenvalues 3 and 4
    over the largest."""

    imu_share_rises: bool
    sdv_negligible_at_entry: bool
    nav_fall: float
    eig3_rel: float
    eig4_rel: float


def reading_comparison(readings: Mapping[str, EpochReading], sdv: EntryCase) -> ReadingComparison:
    """``ReadingComparison`` of the "separation" and "entry_interface" readings."""
    sep, ei = readings["separation"].results, readings["entry_interface"].results
    sh = [(r.switch_on["imu_only"].gamma_interface_sigma / r.switch_on["full"].gamma_interface_sigma) ** 2
          for r in (sep, ei)]
    ev = readings["separation"].structure.correlation_eigenvalues
    return ReadingComparison(sh[1] > sh[0],
                             not sdv.gamma_interface_sigma > SDV_NEGLIGIBLE * ei.switch_on["full"].gamma_interface_sigma,
                             sep.integrate_gravity["approach_nav_only"].gamma_interface_sigma
                             / ei.integrate_gravity["approach_nav_only"].gamma_interface_sigma,
                             ev[2] / ev[0], ev[3] / ev[0])


@dataclass(frozen=True)
class MonteCarloRange:
    """A case of the per-sample entry Monte Carlo (``entry_trades.entry_monte_carlo``): the
    magnitudes (rad) of its nominal gamma_EI and of the low and high ends of its Gaussian
    3-sigma range (the angles are negative: the prose writes the sign)."""

    nominal: float
    low: float
    high: float


def monte_carlo_range(case: Any) -> MonteCarloRange:
    """``MonteCarloRange`` of one case of ``entry_monte_carlo``."""
    return MonteCarloRange(-case.gamma_nominal, -case.gamma_low, -case.gamma_high)


@dataclass(frozen=True)
class MarginVerdict:
    """The corridor margin (memo comment 2, ``entry_budget.corridor_margin``) of one
    mechanization: figures of merit with the baseline, the Allan reading of the bias
    stability, the datasheet value as 1-sigma, the factor on P, and the worst; the verdict
    ("outside": every margin leaves the corridor at 3 sigma, "inside": none does, "across")
    and the margin that moves it most ("P" or "bias")."""

    baseline: float
    allan: float
    one_sigma: float
    p_factor: float
    worst: float
    verdict: str
    driver: str


@dataclass(frozen=True)
class Margin:
    """``MarginVerdict`` per mechanization (``MARGIN_MECHANIZATIONS`` order) and the factors
    on the accelerometer's 1-sigma of the two bias readings and on P's sigmas."""

    mechanizations: tuple[MarginVerdict, ...]
    factor_allan: float
    factor_one_sigma: float
    factor_p: float


def margin(mg: CorridorMargin, factors: Mapping[str, float]) -> Margin:
    """``Margin`` of ``mg`` (``factors``: ``entry_budget.bias_reading_factors``, baseline first)."""
    rk = list(factors)
    out = []
    for m in MARGIN_MECHANIZATIONS:
        merit = mg.merit[m]
        allan, one, p = merit[(rk[1], 1.0)], merit[(rk[2], 1.0)], merit[(rk[0], mg.p_factor)]
        verdict = "outside" if min(merit.values()) > 1 else "inside" if mg.worst(m) <= 1 else "across"
        out.append(MarginVerdict(mg.baseline(m), allan, one, p, mg.worst(m), verdict, "P" if p > one else "bias"))
    return Margin(tuple(out), factors[rk[1]], factors[rk[2]], mg.p_factor)


def mechanization_margin(mg: CorridorMargin, factors: Mapping[str, float], mechanization: str) -> MarginVerdict:
    """The ``MarginVerdict`` of one mechanization (a key of ``MARGIN_MECHANIZATIONS``) of ``margin``."""
    return margin(mg, factors).mechanizations[MARGIN_MECHANIZATIONS.index(mechanization)]


@dataclass(frozen=True)
class EvidenceSpread:
    """The v_inf evidence (``vinf_evidence.v_inf_evidence``): the random rank-3 covariances'
    ratios to their own generic value (min, median, max) and whether P's correlations decide
    (fewer than :data:`EVIDENCE_FRACTION` of them reach P's value)."""

    ratio_min: float
    ratio_median: float
    ratio_max: float
    correlations_decide: bool


def evidence_spread(ev: VInfEvidence) -> EvidenceSpread:
    """``EvidenceSpread`` of ``ev``."""
    r = ev.random_ratios
    return EvidenceSpread(float(r.min()), float(np.median(r)), float(r.max()),
                          ev.fraction_at_or_below_p < EVIDENCE_FRACTION)
