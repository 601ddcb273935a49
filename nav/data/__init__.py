"""The data and its schema: load and validate the assumptions in ``data/``.

What belongs here: the strict TOML/CSV reading (``schema``, ``toml_lines``,
``matrix_csv``, ``data_errors``), the memo's assumptions (this module's ``load``) and the
approach and entry physics inputs (``scenario_data``), the files of a data directory
(``inventory``). May import ``nav.units`` and ``nav.data`` only: no computation beyond
the SI conversion of a spec.

``data/`` is the single source of every assumption (memo section 2):

====================================  =======================================
``star_tracker.toml``                 star tracker, section 2.1
``gyros.toml``                        one ``[[gyro]]`` table per gyro, 2.1
``accelerometer.toml``                accelerometer, section 2.1
``approach_nav.toml`` + its CSV       approach-nav covariance, eq. (2.3)
``scenario.toml``                     horizon, time grid, Monte Carlo set-up
``velocity_random_walk.toml``         the assumed velocity random walk (a comparison)
====================================  =======================================

Every record is a ``nav.data.lineage.Record``: it knows the file it was read
from (``lineage``, not compared), and the reads of its fields are what the
book's provenance and its dependency records list (``lineage.reading``).

``load()`` returns frozen dataclasses whose derived properties (``Gyro.q1``,
``Accelerometer.c33``, ``ApproachNav.P_si`` ...) are the model parameters in
SI units. Any defect (a missing, misspelt or unknown key, a wrong type, a
value outside its range or beyond the work limits below, a derived parameter
that is not finite) raises ``DataError`` with a one-line message
``<file>:<line>: <field>: <what is wrong>``; several of them, in one file or
in several, raise ``DataErrors``, one such line each. A gyro is named by its
key: ``gyro 'mimu'.arw_sigma_divisor``. The generic strict reading lives in
``nav.data.schema``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from nav import units
from nav.data.lineage import Record, unrecorded
from nav.data.velocity_random_walk import VRW_FILE, VelocityRandomWalk, load_velocity_random_walk  # noqa: F401
from nav.data.schema import ACCELEROMETER_FIELDS, CONVENTION_FIELDS, CSV_NAME_PATTERN, DERIVED_ACCELEROMETER, DERIVED_GYRO, DERIVED_STAR_TRACKER, GYRO_FIELDS, DataErrors, GYRO_KEY_PATTERN, MAX_GRID_POINTS, MAX_GYROS, MAX_HORIZON_H, MAX_MONTE_CARLO_PATHS, MAX_MONTE_CARLO_STEPS, MAX_MONTE_CARLO_WORK, MAX_TRADE_HORIZONS, STAR_TRACKER_FIELDS, VARIANCE_MAX_SI, DataError, _read_toml, _Table, _type_name, check_covariance, check_derived, raise_all, read_matrix_csv, suggestion

__all__ = ["load", "DataError", "DataErrors", "StarTracker", "Gyro", "Accelerometer", "ApproachNav", "Scenario",
           "Assumptions", "VelocityRandomWalk", "DEFAULT_DATA_DIR", "_read_toml", "_Table", "_type_name"]

DEFAULT_DATA_DIR: Path = Path(__file__).resolve().parents[2] / "data"

SYMMETRY_RTOL: float = 1e-9
"""Relative tolerance of the symmetry check of the approach covariance."""

PSD_TOLERANCE: float = 3e-4
"""Accepted negative eigenvalue of the approach covariance's correlation matrix.

The memo prints P (eq. 2.3) to 5 significant digits, i.e. each entry carries a
relative rounding error of up to 5e-5; a correlation entry inherits about that
much, and a row of 6 such errors moves an eigenvalue by up to ~6 x 5e-5 = 3e-4.
P as printed has min correlation eigenvalue -1.1e-5 (rounding, well inside);
anything below -3e-4 is not explained by rounding and is rejected.
"""

STAR_TRACKER_FILE = "star_tracker.toml"
GYROS_FILE = "gyros.toml"
ACCELEROMETER_FILE = "accelerometer.toml"
APPROACH_NAV_FILE = "approach_nav.toml"
SCENARIO_FILE = "scenario.toml"

_POSITION_UNITS = {"m": 1.0, "km": units.KM}
_VELOCITY_UNITS = {"m/s": 1.0, "km/s": units.KM}


# --------------------------------------------------------------------------
# dataclasses
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class StarTracker(Record):
    """Orbiter star tracker (memo section 2.1); angles in rad, period in s."""

    name: str
    nea_rad: float
    bias_rad: float
    update_period_s: float

    @property
    def sigma(self) -> float:
        """NEA sigma, per axis (rad)."""
        return self.nea_rad

    @property
    def delta(self) -> float:
        """Sampling period Delta (s)."""
        return self.update_period_s

    @property
    def update_rate_hz(self) -> float:
        """Update rate 1 / Delta (Hz)."""
        return 1.0 / self.delta

    @property
    def b(self) -> float:
        """Bias error b, per axis (rad)."""
        return self.bias_rad

    @property
    def r(self) -> float:
        """Continuous measurement noise r = Delta sigma^2 (rad^2 s), section 1.1."""
        return units.star_tracker_r(self.nea_rad, self.update_period_s)


@dataclass(frozen=True)
class Gyro(Record):
    """One gyro candidate (memo section 2.1). Specs as printed + 1-sigma divisors."""

    key: str
    name: str
    arw_deg_per_sqrt_h: float
    arw_sigma_divisor: float
    bias_stability_deg_per_h: float
    bias_stability_sigma_divisor: float
    bias_stability_interval_h: float
    memo_q1_rad2_per_s: float | None = None
    memo_q2_rad2_per_s3: float | None = None

    @property
    def arw_sigma_deg_per_sqrt_h(self) -> float:
        """1-sigma angle random walk (deg/sqrt(h))."""
        return self.arw_deg_per_sqrt_h / self.arw_sigma_divisor

    @property
    def bias_sigma_deg_per_h(self) -> float:
        """1-sigma bias stability (deg/h over ``bias_stability_interval_h``)."""
        return self.bias_stability_deg_per_h / self.bias_stability_sigma_divisor

    @property
    def bias_stability_interval_s(self) -> float:
        """Bias stability interval T in s (of ``bias_stability_interval_h``)."""
        return self.bias_stability_interval_h * units.HOUR

    @property
    def q1(self) -> float:
        """Angle random walk intensity q1 (rad^2/s)."""
        return units.arw_to_q1(self.arw_sigma_deg_per_sqrt_h)

    @property
    def q2(self) -> float:
        """Bias stability (rate random walk) intensity q2 (rad^2/s^3)."""
        return units.bias_stability_to_q2(self.bias_sigma_deg_per_h, self.bias_stability_interval_s)


@dataclass(frozen=True)
class Accelerometer(Record):
    """Accelerometer (memo section 2.1). Specs as printed + 1-sigma divisors."""

    name: str
    sampling_frequency_hz: float
    velocity_read_noise_m_per_s: float
    velocity_read_noise_sigma_divisor: float
    velocity_random_walk_m2_per_s3: float
    bias_stability_milli_g: float
    bias_stability_sigma_divisor: float
    bias_stability_interval_months: float
    velocity_quantization_m_per_s_per_count: float
    bias_calibration_window_s: float
    memo_q2_m2_per_s5: float | None = None
    memo_bias_micro_g: float | None = None
    convention: str = "standard"
    """Name of the ``convention.<name>`` set of the file that gave the two below."""
    gravity_m_per_s2: float = units.STANDARD_GRAVITY
    """g of milli-g / micro-g (an assumption of data/accelerometer.toml)."""
    month_days: float = units.MONTH / units.DAY
    """Days per month of ``bias_stability_interval_months`` (idem)."""

    @property
    def read_noise_sigma_m_per_s(self) -> float:
        """1-sigma velocity read noise (m/s)."""
        return self.velocity_read_noise_m_per_s / self.velocity_read_noise_sigma_divisor

    @property
    def bias_sigma_milli_g(self) -> float:
        """1-sigma bias stability (milli-g over the interval)."""
        return self.bias_stability_milli_g / self.bias_stability_sigma_divisor

    @property
    def month_s(self) -> float:
        """The data's month in s (``month_days``)."""
        return self.month_days * units.DAY

    @property
    def bias_stability_interval_s(self) -> float:
        """Bias stability interval in s, months of ``month_days`` (the data's convention)."""
        return self.bias_stability_interval_months * (self.month_days * units.DAY)

    @property
    def q0(self) -> float:
        """Position random walk q0 = sigma_v^2 / f_s (m^2/s)."""
        return units.accel_q0(self.read_noise_sigma_m_per_s, self.sampling_frequency_hz)

    @property
    def q1(self) -> float:
        """Velocity random walk q1 (m^2/s^3); zero in the memo."""
        return self.velocity_random_walk_m2_per_s3

    @property
    def q2(self) -> float:
        """Acceleration random walk q2 = (b g)^2 / interval (m^2/s^5) with the data's
        convention (``gravity_m_per_s2``, ``month_days``).

        1.109e-14 for the memo's spec with the standard convention (``q2_standard``);
        1.124e-14, as the memo prints, with its own (``q2_memo_convention``)."""
        return units.accel_q2(self.bias_sigma_milli_g, self.bias_stability_interval_s,
                              gravity=self.gravity_m_per_s2)

    @property
    def q2_standard(self) -> float:
        """q2 with standard gravity g0 = 9.80665 m/s^2 and months of a Julian year."""
        return units.accel_q2(self.bias_sigma_milli_g, self.bias_stability_interval_months * units.MONTH)

    @property
    def q2_memo_convention(self) -> float:
        """q2 with g = 9.8 m/s^2 and 30-day months: 1.1240e-14 m^2/s^5 (as printed)."""
        return units.accel_q2_memo_convention(self.bias_sigma_milli_g, self.bias_stability_interval_months)

    @property
    def c33(self) -> float:
        """Calibrated accel bias covariance c33(0) = (quant/window)^2 (m^2/s^4)."""
        return units.calibration_c33(self.velocity_quantization_m_per_s_per_count, self.bias_calibration_window_s)

    @property
    def bias_calibration_sigma_m_per_s2(self) -> float:
        """sqrt(c33(0)) (m/s^2)."""
        return math.sqrt(self.c33)

    @property
    def bias_calibration_micro_g(self) -> float:
        """sqrt(c33(0)) in micro-g of the data's g (4.589 with g0, 4.592 with 9.8)."""
        return units.to_micro_g(self.bias_calibration_sigma_m_per_s2, self.gravity_m_per_s2)

    @property
    def bias_calibration_micro_g_standard(self) -> float:
        """sqrt(c33(0)) in micro-g of standard gravity g0 (4.589 for the memo's spec)."""
        return units.to_micro_g(self.bias_calibration_sigma_m_per_s2)

    @property
    def bias_calibration_micro_g_memo_convention(self) -> float:
        """sqrt(c33(0)) in micro-g of the memo convention's g = 9.8 m/s^2 (4.592; the memo
        states the one-count value 4.5e-5 m/s^2 loosely as "4.5 micro-g")."""
        return units.to_micro_g(self.bias_calibration_sigma_m_per_s2, units.MEMO_GRAVITY)


@dataclass(frozen=True)
class ApproachNav(Record):
    """Approach-navigation covariance at separation, eqs. (2.1)-(2.3)."""

    frame: str
    state: tuple[str, ...]
    position_unit: str
    velocity_unit: str
    covariance_file: str
    covariance: tuple[tuple[float, ...], ...]
    """P in the file's units (``position_unit``, ``velocity_unit``)."""

    @property
    def labels(self) -> tuple[str, ...]:
        """State labels, e.g. ('x', 'y', 'z', 'xdot', 'ydot', 'zdot')."""
        return self.state

    def _scale(self) -> np.ndarray:
        return np.array([_POSITION_UNITS[self.position_unit]] * 3 + [_VELOCITY_UNITS[self.velocity_unit]] * 3)

    @property
    def P_si(self) -> np.ndarray:
        """6x6 covariance in m^2, m^2/s, m^2/s^2 (a fresh array)."""
        s = self._scale()
        return np.array(self.covariance) * np.outer(s, s)

    @property
    def P_km(self) -> np.ndarray:
        """6x6 covariance in km^2, km^2/s, km^2/s^2 (units of eq. 2.3)."""
        s = self._scale() / units.KM
        return np.array(self.covariance) * np.outer(s, s)


@dataclass(frozen=True)
class Scenario(Record):
    """Horizon, time grid and Monte Carlo set-up."""

    horizon_h: float
    grid_start_s: float
    grid_points: int
    trade_horizons_h: tuple[float, ...]
    monte_carlo_paths: int
    monte_carlo_steps: int
    monte_carlo_seed: int
    attitude_small_angle_limit_rad: float
    """Largest attitude 1-sigma for which the small-angle attitude model (1.1) is
    taken as valid (rad); beyond it the book flags the result."""

    @property
    def horizon_s(self) -> float:
        """Horizon (s after separation)."""
        return self.horizon_h * units.HOUR

    def time_grid_s(self, horizon_s: float | None = None) -> np.ndarray:
        """t = 0 followed by ``grid_points`` log-spaced times from
        ``grid_start_s`` to the horizon (s)."""
        end = self.horizon_s if horizon_s is None else horizon_s
        return np.concatenate(([0.0], np.geomspace(self.grid_start_s, end, self.grid_points)))

    def monte_carlo_times_s(self) -> np.ndarray:
        """``monte_carlo_steps`` equally spaced times ending at the horizon (s)."""
        return np.linspace(0.0, self.horizon_s, self.monte_carlo_steps + 1)[1:]

    @property
    def monte_carlo_step_s(self) -> float:
        """The Monte Carlo time step (s): the first of ``monte_carlo_times_s``."""
        return float(self.monte_carlo_times_s()[0])


@dataclass(frozen=True)
class Assumptions(Record):
    """All assumptions of the memo, as loaded from ``data_dir`` (a container: no file of its own)."""

    star_tracker: StarTracker
    gyros: tuple[Gyro, ...]
    accelerometer: Accelerometer
    approach_nav: ApproachNav
    scenario: Scenario
    data_dir: Path
    velocity_random_walk: VelocityRandomWalk | None = None
    """``velocity_random_walk.toml`` (``load`` reads it; None in assumptions built in code)."""

    def gyro(self, key: str) -> Gyro:
        """The gyro with ``key`` (KeyError if absent)."""
        for g in self.gyros:
            if g.key == key:
                return g
        raise KeyError(key)


# --------------------------------------------------------------------------
# section loaders
# --------------------------------------------------------------------------
def _load_star_tracker(data_dir: Path) -> StarTracker:
    with _Table(*_read_toml(data_dir, STAR_TRACKER_FILE)) as t:
        st = StarTracker(name=t.string("name"), **t.fields(STAR_TRACKER_FIELDS), lineage=t.lineage())
    check_derived(t.file, st, DERIVED_STAR_TRACKER)
    return st


def _load_gyro(t: _Table) -> Gyro:
    with t:
        g = Gyro(
            key=t.string("key", pattern=GYRO_KEY_PATTERN),
            name=t.string("name"),
            **t.fields(GYRO_FIELDS),
            memo_q1_rad2_per_s=t.number("memo_q1_rad2_per_s", "positive", optional=True),
            memo_q2_rad2_per_s3=t.number("memo_q2_rad2_per_s3", "positive", optional=True),
            lineage=t.lineage(),
        )
    t.derived(g, DERIVED_GYRO)
    return g


def _load_gyros(data_dir: Path) -> tuple[Gyro, ...]:
    """Every [[gyro]] table, every error of the file at once."""
    with _Table(*_read_toml(data_dir, GYROS_FILE)) as top:
        tables = top.array_of_tables("gyro")
        if len(tables) > MAX_GYROS:
            raise top.error("gyro", f"at most {MAX_GYROS} [[gyro]] tables (a limit of the work a data file "
                                    f"may ask for: each adds Monte Carlo runs), got {len(tables)}")
        gyros = [_load_gyro(t) for t in tables]
        for i, (g, t) in enumerate(zip(gyros, tables)):
            for other, o in zip(gyros[:i], tables[:i]):
                for attr in ("key", "name"):
                    if getattr(g, attr) is not None and getattr(g, attr) == getattr(other, attr):
                        t.fail(attr, f"duplicate gyro {attr} {getattr(g, attr)!r} "
                                     f"(also {o.prefix.rstrip('.')}, line {o.line(attr)})")
    return tuple(gyros)


def _load_convention(top: _Table) -> tuple[str, float, float, list[_Table]]:
    """(name, g, month days, [its table]) of the set ``convention.<baseline_convention>``;
    every ``convention.*`` set is checked."""
    name = top.string("baseline_convention")
    conventions = top.table_of("convention")
    with conventions:
        values, tables = {}, {}
        for key in conventions.table:
            with conventions.table_of(key) as c:
                values[key] = (c.string("source"), *c.fields(CONVENTION_FIELDS).values())
                tables[key] = c
    if name is None:  # reported
        return name, math.nan, math.nan, []
    if name not in values:
        raise top.error("baseline_convention", f"no convention.{name} set: expected one of "
                                               f"{sorted(values)}{suggestion(name, values)}")
    return name, values[name][1], values[name][2], [tables[name]]


def _load_accelerometer(data_dir: Path) -> Accelerometer:
    with _Table(*_read_toml(data_dir, ACCELEROMETER_FILE)) as t:
        convention, gravity, month_days, chosen = _load_convention(t)
        acc = Accelerometer(
            name=t.string("name"),
            **t.fields(ACCELEROMETER_FIELDS),
            memo_q2_m2_per_s5=t.number("memo_q2_m2_per_s5", "positive", optional=True),
            memo_bias_micro_g=t.number("memo_bias_micro_g", "positive", optional=True),
            convention=convention, gravity_m_per_s2=gravity, month_days=month_days,
            lineage=t.lineage(*chosen),
        )
    check_derived(t.file, acc, DERIVED_ACCELEROMETER)
    return acc


_STATE = ("x", "y", "z", "xdot", "ydot", "zdot")


def _read_covariance_csv(path: Path, labels: tuple[str, ...]) -> np.ndarray:
    """Header row of state labels, then a 6x6 numeric block; '#' lines are comments."""
    P = read_matrix_csv(path, labels)
    check_covariance(str(path), P, labels, SYMMETRY_RTOL, PSD_TOLERANCE)
    return P


def _check_variance_bounds(file: str, P_si: np.ndarray, labels: tuple[str, ...]) -> None:
    for i, label in enumerate(labels):
        limit = VARIANCE_MAX_SI[i // 3]
        if P_si[i, i] > limit:
            raise DataError(file, f"P[{label},{label}]", f"variance {P_si[i, i]:.3g} in SI units must be "
                                                         f"<= {limit:g} (a sanity bound, nav/data/schema.py)")


def _load_approach_nav(data_dir: Path) -> ApproachNav:
    with _Table(*_read_toml(data_dir, APPROACH_NAV_FILE)) as t:
        frame = t.string("frame")
        state = t.strings("state", 6)
        if state is not None and state != _STATE:
            t.fail("state", f"the model's state order is fixed: expected {list(_STATE)}, got {list(state)}")
        position_unit = t.string("position_unit", choices=_POSITION_UNITS)
        velocity_unit = t.string("velocity_unit", choices=_VELOCITY_UNITS)
        covariance_file = t.string("covariance_file", pattern=CSV_NAME_PATTERN)
    P = _read_covariance_csv(data_dir / covariance_file, state)
    nav = ApproachNav(frame=frame, state=state, position_unit=position_unit, velocity_unit=velocity_unit,
                      covariance_file=covariance_file, covariance=tuple(tuple(float(x) for x in row) for row in P),
                      lineage=t.lineage(files={"covariance": (data_dir / covariance_file).resolve()}))
    _check_variance_bounds(str(data_dir / covariance_file), nav.P_si, state)
    return nav


def _load_scenario(data_dir: Path) -> Scenario:
    with _Table(*_read_toml(data_dir, SCENARIO_FILE)) as t:
        horizon_h = t.number("horizon_h", "positive", maximum=MAX_HORIZON_H)
        grid_start_s = t.number("grid_start_s", "positive", minimum=1e-9)
        if None not in (horizon_h, grid_start_s) and not grid_start_s < horizon_h * units.HOUR:
            t.fail("grid_start_s", f"must be < the horizon ({horizon_h * units.HOUR:g} s), got {grid_start_s:g}")
        sc = Scenario(
            horizon_h=horizon_h,
            grid_start_s=grid_start_s,
            grid_points=t.integer("grid_points", 2, MAX_GRID_POINTS),
            trade_horizons_h=t.numbers("trade_horizons_h", MAX_HORIZON_H, MAX_TRADE_HORIZONS, increasing=True),
            monte_carlo_paths=t.integer("monte_carlo_paths", 2, MAX_MONTE_CARLO_PATHS),
            monte_carlo_steps=t.integer("monte_carlo_steps", 1, MAX_MONTE_CARLO_STEPS),
            monte_carlo_seed=t.integer("monte_carlo_seed", 0),
            attitude_small_angle_limit_rad=t.number("attitude_small_angle_limit_rad", "positive", maximum=1.0),
            lineage=t.lineage(),
        )
    work = sc.monte_carlo_paths * sc.monte_carlo_steps
    if work > MAX_MONTE_CARLO_WORK:
        raise t.error("monte_carlo_paths", f"monte_carlo_paths x monte_carlo_steps = {work:.3g} must be <= "
                                           f"{MAX_MONTE_CARLO_WORK:.3g} (a limit of the work a data file may ask for)")
    return sc


def load(data_dir: str | Path = DEFAULT_DATA_DIR) -> Assumptions:
    """Load and validate every assumption file in ``data_dir``.

    Raises ``DataError`` (one line: ``<file>:<line>: <field>: <what is wrong>``),
    ``DataErrors`` (one such line per error) when there are several.
    """
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        what = "directory not found" if not data_dir.exists() else "not a directory"
        raise DataError(data_dir, "(directory)", what)
    loaders = {"star_tracker": _load_star_tracker, "gyros": _load_gyros, "accelerometer": _load_accelerometer,
               "approach_nav": _load_approach_nav, "scenario": _load_scenario,
               "velocity_random_walk": load_velocity_random_walk}
    parts, errors = {}, []
    for name, loader in loaders.items():  # every file is read: all their errors at once
        try:
            with unrecorded():  # validating a record is not reading it (nav.data.lineage)
                parts[name] = loader(data_dir)
        except DataError as exc:
            errors.extend(exc.errors)
    raise_all(errors)
    return Assumptions(**parts, data_dir=data_dir)

