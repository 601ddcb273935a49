"""Entry-interface 1-sigma results: the approach hyperbola with the gravity
gradient, beside the memo's free-space model, for both coast mechanizations.

Assembles ``kepler`` (nominal trajectory), ``gravity`` (G along it),
``lincov`` (9-state propagation), ``orientation`` (P in the trajectory
frame), ``rtn``, ``entry`` and ``mechanization``. ``entry_results`` returns a
frozen dataclass whose ``to_json()`` is the ``entry_interface`` key of
``python -m nav report --json``. Units SI; angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nav.approach import arrival_time, bplane, covariance_epoch, entry, gravity, kepler, lincov, mechanization, orientation, rtn
from nav.data import Assumptions
from nav.data.scenario_data import Physics, check_orientation, mars_turns

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Coast:
    """The nominal coast from separation (t = 0) to the entry interface.

    ``P6``: the approach covariance P in the trajectory frame (inertial) at its
    epoch ``epoch`` ("separation": propagated over the coast; "entry_interface":
    the covariance of the entry state itself, added to the IMU part)."""

    hyperbola: kepler.Hyperbola
    t: FloatArray
    C: FloatArray
    P6: FloatArray
    imu: lincov.ImuNoise
    sigma_u: float
    mu: float
    epoch: str = "separation"

    @property
    def P_frame(self) -> FloatArray:
        """P6 back in P's frame (blockdiag(C, C) P6 blockdiag(C, C)^T; inertial)."""
        B = np.zeros((6, 6))
        B[:3, :3] = B[3:, 3:] = self.C
        return B @ self.P6 @ B.T

    @property
    def initial_P6(self) -> FloatArray:
        """The [dr, dv] covariance at separation: P6, or zero when P is read at the entry interface."""
        return self.P6 if self.epoch == "separation" else np.zeros((6, 6))

    def nav_at_entry_all(self, P9: FloatArray) -> FloatArray:
        """``nav_at_entry`` for a stack (n, 9, 9) of covariances over the coast."""
        return np.array([self.nav_at_entry(P) for P in P9])

    def nav_at_entry(self, P9: FloatArray) -> FloatArray:
        """Add P6 to an entry-interface 9x9 covariance when P is read at the entry interface."""
        if self.epoch == "separation":
            return P9
        out = np.array(P9, dtype=float)
        out[:6, :6] += self.P6
        return out

    @property
    def t_entry(self) -> float:
        """Entry-interface time (s after separation)."""
        return self.hyperbola.t_entry

    def state(self, t: Any) -> tuple[FloatArray, FloatArray]:
        """Nominal (r, v) in the trajectory (perifocal) frame (m, m/s)."""
        return self.hyperbola.state(t)

    @property
    def pole(self) -> FloatArray:
        """The z axis of P's frame (the reference pole of the B-plane) in the trajectory frame."""
        return self.C.T @ np.array([0.0, 0.0, 1.0])

    def gradient(self, t: float) -> FloatArray:
        """G(r(t)) (1/s^2) along the nominal trajectory."""
        return gravity.gradient(self.mu, self.hyperbola.state(t)[0])

    @cached_property
    def gravity(self) -> lincov.LinCov:
        """Linear covariance with the gravity gradient on the grid t."""
        return lincov.propagate(self.t, self.gradient)

    @cached_property
    def free(self) -> lincov.LinCov:
        """The memo's free-space propagation (G = 0) on the grid t."""
        return lincov.propagate(self.t)

    def after(self, t_on: float, free: bool = False) -> lincov.LinCov:
        """Propagation from t_on to the entry interface (with gravity unless ``free``)."""
        grid = self.t[self.t >= t_on - 1e-9 * self.t_entry]
        return lincov.propagate(grid, lincov.free_space if free else self.gradient, t0=float(grid[0]))


def coast_grid(t_entry: float, n: int, leads_s: tuple[float, ...]) -> FloatArray:
    """0, log-spaced in time-to-go from 1 s to t_entry, and every t_entry - lead."""
    tg = np.geomspace(1.0, t_entry, n)
    t = np.concatenate([[0.0, t_entry], t_entry - tg, t_entry - np.asarray(leads_s)])
    return np.unique(np.clip(t, 0.0, t_entry))


def build_coast(A: Assumptions, phys: Physics, normal_sign: int | None = None, epoch: str | None = None) -> Coast:
    """Nominal trajectory, grid, default orientation and P in the trajectory frame
    (``normal_sign``, ``epoch`` override ``approach.toml``'s orbit-normal sign and
    epoch of P). At the entry interface P is Mars-fixed: converted to inertial
    (``covariance_epoch.rotating_to_inertial``) and oriented with the entry velocity."""
    check_orientation(A, phys)
    m, ap = phys.mars, phys.approach
    hyp = kepler.approach(m.mu, m.radius + ap.periapsis_altitude, ap.v_inf,
                          m.radius + ap.entry_altitude, ap.coast_s)
    leads = ap.trade_leads_s + (ap.switch_on_lead_s,)
    t = coast_grid(ap.coast_s, ap.grid_points, leads)
    P = A.approach_nav.P_si
    sign = ap.normal_sign if normal_sign is None else normal_sign
    epoch = ap.covariance_epoch if epoch is None else epoch
    if epoch == "entry_interface":
        P = covariance_epoch.rotating_to_inertial(P, np.array([0.0, 0.0, 2.0 * math.pi / m.rotation_period_s]))
    elif epoch != "separation":
        raise ValueError(f"epoch must be 'separation' or 'entry_interface', got {epoch!r}")
    t_epoch = 0.0 if epoch == "separation" else hyp.t_entry
    C = orientation.default(P, hyp.state(t_epoch)[1], ap.velocity_axis, ap.normal_axis, sign)
    acc = A.accelerometer
    imu = lincov.ImuNoise(acc.q0, acc.q1, acc.q2, acc.c33)
    return Coast(hyp, t, C, orientation.to_trajectory_frame(P, C), imu, ap.unmodelled_accel, m.mu, epoch)


@dataclass(frozen=True)
class EntryCase:
    """Entry-interface 1-sigma of one case (SI; angles rad).

    ``sigmas``: RTN (radial, transverse, cross-track) at the fixed nominal
    entry time; ``velocity_frame``: the same along velocity / in-plane normal /
    cross-track. ``gamma_interface_sigma``: the entry flight-path angle where
    the osculating conic crosses the entry-interface radius (gamma_EI, the
    figure of merit of the corridor); ``periapsis_sigma``: vacuum periapsis
    altitude (m); ``b_plane``: B.R, B.T and the linearized time of flight to
    periapsis. ``gamma_sigma``: the angle of the state at the fixed nominal
    entry time (mostly arrival-time error); ``arrival_time_sigma`` (s) and
    ``shape_gamma_sigma``, ``shape_sigmas``: its split at the plane through the
    nominal entry point normal to the velocity (``arrival_time.path_normal``).
    """

    sigmas: rtn.RtnSigmas
    gamma_sigma: float
    periapsis_sigma: float
    gamma_interface_sigma: float
    velocity_frame: rtn.RtnSigmas
    b_plane: bplane.BPlaneSigmas
    arrival_time_sigma: float
    shape_gamma_sigma: float
    shape_sigmas: rtn.RtnSigmas

    @property
    def shape_share(self) -> float:
        """(shape_gamma_sigma / gamma_sigma)^2: the share of the fixed-time angle's
        variance left when its arrival-time part is removed."""
        return (self.shape_gamma_sigma / self.gamma_sigma) ** 2

    def to_json(self) -> dict[str, Any]:
        return {**self.sigmas.to_json(), "flight_path_angle_rad": self.gamma_sigma,
                "flight_path_angle_deg": math.degrees(self.gamma_sigma),
                "periapsis_altitude_m": self.periapsis_sigma,
                "flight_path_angle_at_interface_radius_rad": self.gamma_interface_sigma,
                "flight_path_angle_at_interface_radius_deg": math.degrees(self.gamma_interface_sigma),
                "velocity_frame": self.velocity_frame.to_json(), "b_plane": self.b_plane.to_json(),
                "arrival_time_s": self.arrival_time_sigma,
                "flight_path_angle_fixed_time_shape_rad": self.shape_gamma_sigma,
                "shape_at_path_normal_plane": self.shape_sigmas.to_json()}


def entry_case(coast: Coast, P9: FloatArray) -> EntryCase:
    """Map a 9x9 entry-interface covariance to RTN, velocity-frame, gamma, periapsis,
    B-plane and arrival-time sigmas."""
    r, v = coast.state(coast.t_entry)
    P6 = P9[:6, :6]
    g_gamma = entry.flight_path_angle_gradient(r, v)
    g_rp = entry.periapsis_radius_gradient(coast.mu, r, v)
    g_ei = entry.interface_flight_path_angle_gradient(coast.mu, float(np.linalg.norm(r)), r, v)
    a = kepler.two_body_rhs(coast.mu)(coast.t_entry, np.concatenate([r, v]))[3:]
    sp = arrival_time.split(P6, r, v, a, arrival_time.path_normal(r, v))
    return EntryCase(rtn.sigmas(P6, r, v), float(entry.sigma(g_gamma, P6)), float(entry.sigma(g_rp, P6)),
                     float(entry.sigma(g_ei, P6)), rtn.velocity_sigmas(P6, r, v),
                     bplane.sigmas(coast.mu, r, v, coast.pole, P6), sp.timing_sigma,
                     float(entry.sigma(g_gamma, sp.shape_covariance)), sp.shape_sigmas)


def approach_nav_case(coast: Coast, lc: lincov.LinCov | None = None) -> EntryCase:
    """The approach-navigation part alone (P propagated, no IMU terms; gravity
    unless ``lc`` is given)."""
    lc = coast.gravity if lc is None else lc
    return entry_case(coast, coast.nav_at_entry(lc.covariance(lincov.initial_covariance(coast.initial_P6, 0.0))[-1]))


def _cases(coast: Coast, lc: lincov.LinCov) -> dict[str, EntryCase]:
    zero = np.zeros((6, 6))
    imu = coast.imu
    return {
        "imu_only": entry_case(coast, mechanization.integrate_accelerometers(lc, zero, imu)[-1]),
        "approach_nav_only": approach_nav_case(coast, lc),
        "full": entry_case(coast, coast.nav_at_entry(
            mechanization.integrate_accelerometers(lc, coast.initial_P6, imu)[-1])),
    }


def switch_on_case(coast: Coast, lead_s: float, with_nav: bool = True, free: bool = False) -> EntryCase:
    """Mechanization B with the accelerometers on ``lead_s`` before entry
    (``free``: the memo's free-space model instead of gravity)."""
    P6 = coast.initial_P6 if with_nav else np.zeros((6, 6))
    t_on = coast.t_entry - lead_s
    before = coast.free if free else coast.gravity
    P = mechanization.switch_on(before, coast.after(t_on, free), P6, coast.imu, coast.sigma_u)[-1]
    return entry_case(coast, coast.nav_at_entry(P) if with_nav else P)


@dataclass(frozen=True)
class EntryResults:
    """Entry-interface results (SI): both mechanizations, free space and gravity."""

    trajectory: dict[str, float]
    integrate_free: dict[str, EntryCase]
    integrate_gravity: dict[str, EntryCase]
    switch_on_lead_s: float
    switch_on: dict[str, EntryCase]
    switch_on_free: dict[str, EntryCase]
    floor: EntryCase
    corridor_width_rad: float

    def to_json(self) -> dict[str, Any]:
        """The ``entry_interface`` key of ``python -m nav report --json``."""
        cases = lambda d: {k: c.to_json() for k, c in d.items()}  # noqa: E731
        return {
            "trajectory": self.trajectory,
            "integrate_accelerometers": {"free_space": cases(self.integrate_free),
                                         "gravity": cases(self.integrate_gravity)},
            "gravity_model_coast": {"switch_on_lead_s": self.switch_on_lead_s,
                                    "free_space": cases(self.switch_on_free),
                                    "gravity": cases(self.switch_on),
                                    "no_accelerometer_floor": self.floor.to_json()},
            "corridor": self.corridor_json(),
        }

    @property
    def corridor_half_width_rad(self) -> float:
        """Half the corridor width (rad): the corridor is the nominal gamma_EI plus or minus it."""
        return self.corridor_width_rad / 2

    def corridor(self, case: EntryCase, interface: bool = False) -> entry.CorridorComparison:
        """``case``'s entry-angle sigma (fixed time, or at the interface radius) vs the corridor."""
        return entry.CorridorComparison(case.gamma_interface_sigma if interface else case.gamma_sigma,
                                        self.corridor_width_rad)

    def corridor_json(self) -> dict[str, Any]:
        """``corridor_ratios`` (the ``corridor`` key of the JSON)."""
        return corridor_ratios(self)

    def all_cases(self) -> dict[str, EntryCase]:
        """Every case, keyed "<mechanization>/<model>/<case>"."""
        groups = {"integrate_accelerometers/free_space": self.integrate_free,
                  "integrate_accelerometers/gravity": self.integrate_gravity,
                  "gravity_model_coast/free_space": self.switch_on_free,
                  "gravity_model_coast/gravity": {**self.switch_on, "no_accelerometer_floor": self.floor}}
        return {f"{g}/{k}": c for g, d in groups.items() for k, c in d.items()}

    def figures_of_merit(self) -> dict[str, float]:
        """``figures_of_merit`` of these results."""
        return figures_of_merit(self)


def figures_of_merit(results: EntryResults) -> dict[str, float]:
    """The corridor figure of merit per case ("<mechanization>/<model>/<case>"):
    3-sigma gamma_EI at the interface radius / corridor half-width (dimensionless)."""
    return {k: results.corridor(c, True).half_width_ratio for k, c in results.all_cases().items()}


def corridor_ratios(results: EntryResults) -> dict[str, Any]:
    """Corridor width (rad, deg; the corridor is the nominal gamma_EI +/- width/2) and the
    3-sigma ratios to it (dimensionless). ``three_sigma_over_width_full`` (kept) is the full
    case (A, gravity) over the full width; the approach-navigation part under the
    gravity-model coast (B) is a delivery dispersion of the true state."""
    full, nav = results.integrate_gravity["full"], results.integrate_gravity["approach_nav_only"]
    ratio = lambda case, interface=False: results.corridor(case, interface).half_width_ratio  # noqa: E731
    return {"width_rad": results.corridor_width_rad, "width_deg": math.degrees(results.corridor_width_rad),
            "three_sigma_over_width_full": results.corridor(full).ratio,
            "three_sigma_full_case_over_full_width": results.corridor(full).ratio,
            "three_sigma_full_case_over_half_width": ratio(full),
            "three_sigma_full_case_interface_over_half_width": ratio(full, True),
            "delivery_three_sigma_approach_nav_over_half_width": ratio(nav),
            "delivery_three_sigma_approach_nav_interface_over_half_width": ratio(nav, True),
            "three_sigma_gamma_interface_over_half_width": figures_of_merit(results)}


def trajectory_summary(coast: Coast, phys: Physics) -> dict[str, float]:
    """Separation radius, entry speed and angle, Schuler phase, J2 ratio, Mars turns."""
    h, m = coast.hyperbola, phys.mars
    r, v = h.state(np.array([0.0, h.t_entry]))
    dense = np.linspace(0.0, h.t_entry, 20001)
    ph = gravity.accumulated_phase(m.mu, dense, h.radius(dense))
    r_e = float(np.linalg.norm(r[1]))
    return {
        "separation_radius_m": float(np.linalg.norm(r[0])), "entry_radius_m": r_e,
        "entry_speed_m_per_s": float(np.linalg.norm(v[1])),
        "entry_flight_path_angle_rad": float(kepler.flight_path_angle(r[1], v[1])),
        "eccentricity": h.e, "entry_to_periapsis_s": h.t_periapsis - h.t_entry,
        "schuler_period_separation_s": float(gravity.schuler_period(m.mu, np.linalg.norm(r[0]))),
        "schuler_period_entry_s": float(gravity.schuler_period(m.mu, r_e)),
        "schuler_phase_cycles": ph.cycles, "schuler_phase_share_last_hour": ph.share_after(h.t_entry - 3600.0),
        "j2_gradient_ratio_entry": gravity.j2_gradient_ratio(m.mu, m.j2, m.radius, r_e),
        "mars_turns_during_coast": mars_turns(m, h.t_entry),
    }


def entry_results(A: Assumptions, phys: Physics, coast: Coast | None = None) -> EntryResults:
    """All entry-interface 1-sigma values of the default scenario."""
    c = build_coast(A, phys) if coast is None else coast
    lead = phys.approach.switch_on_lead_s
    return EntryResults(
        trajectory=trajectory_summary(c, phys),
        integrate_free=_cases(c, c.free),
        integrate_gravity=_cases(c, c.gravity),
        switch_on_lead_s=lead,
        switch_on={"imu_only": switch_on_case(c, lead, with_nav=False), "full": switch_on_case(c, lead)},
        switch_on_free={"imu_only": switch_on_case(c, lead, with_nav=False, free=True),
                        "full": switch_on_case(c, lead, free=True)},
        floor=entry_case(c, c.nav_at_entry(mechanization.gravity_model_floor(c.gravity, c.initial_P6, c.sigma_u)[-1])),
        corridor_width_rad=phys.approach.corridor_width_rad,
    )
