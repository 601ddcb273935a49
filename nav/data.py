"""Load and validate the assumptions of memo EM-3455-00-005 from ``data/``.

``data/`` is the single source of every assumption (memo section 2):

====================================  =======================================
``star_tracker.toml``                 star tracker, section 2.1
``gyros.toml``                        one ``[[gyro]]`` table per gyro, 2.1
``accelerometer.toml``                accelerometer, section 2.1
``approach_nav.toml`` + its CSV       approach-nav covariance, eq. (2.3)
``scenario.toml``                     horizon, time grid, Monte Carlo set-up
====================================  =======================================

``load()`` returns frozen dataclasses whose derived properties (``Gyro.q1``,
``Accelerometer.c33``, ``ApproachNav.P_si`` ...) are the model parameters in
SI units. Any defect raises ``DataError`` with a one-line message
``<file>: <field>: <what is wrong>``.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import units

DEFAULT_DATA_DIR: Path = Path(__file__).resolve().parent.parent / "data"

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


class DataError(ValueError):
    """Invalid or missing assumption data; message ``<file>: <field>: <what>``."""

    def __init__(self, file: str | Path, field: str, what: str) -> None:
        self.file = str(file)
        self.field = field
        self.what = what
        message = f"{self.file}: {field}: {what}"
        super().__init__(" ".join(message.split()))  # always a single line


# --------------------------------------------------------------------------
# dataclasses
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class StarTracker:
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
    def b(self) -> float:
        """Bias error b, per axis (rad)."""
        return self.bias_rad

    @property
    def r(self) -> float:
        """Continuous measurement noise r = Delta sigma^2 (rad^2 s), section 1.1."""
        return units.star_tracker_r(self.nea_rad, self.update_period_s)


@dataclass(frozen=True)
class Gyro:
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
    def q1(self) -> float:
        """Angle random walk intensity q1 (rad^2/s)."""
        return units.arw_to_q1(self.arw_sigma_deg_per_sqrt_h)

    @property
    def q2(self) -> float:
        """Bias stability (rate random walk) intensity q2 (rad^2/s^3)."""
        return units.bias_stability_to_q2(
            self.bias_sigma_deg_per_h, self.bias_stability_interval_h * units.HOUR
        )


@dataclass(frozen=True)
class Accelerometer:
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

    @property
    def read_noise_sigma_m_per_s(self) -> float:
        """1-sigma velocity read noise (m/s)."""
        return self.velocity_read_noise_m_per_s / self.velocity_read_noise_sigma_divisor

    @property
    def bias_sigma_milli_g(self) -> float:
        """1-sigma bias stability (milli-g over the interval)."""
        return self.bias_stability_milli_g / self.bias_stability_sigma_divisor

    @property
    def bias_stability_interval_s(self) -> float:
        """Bias stability interval in s, months of a Julian year (standard)."""
        return self.bias_stability_interval_months * units.MONTH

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
        """Acceleration random walk q2 (m^2/s^5), standard g and Julian months.

        1.109e-14 for the memo's spec; the memo prints 1.124e-14, see
        ``q2_memo_convention``."""
        return units.accel_q2(self.bias_sigma_milli_g, self.bias_stability_interval_s)

    @property
    def q2_memo_convention(self) -> float:
        """q2 with g = 9.8 m/s^2 and 30-day months: 1.1240e-14 m^2/s^5 (as printed)."""
        return units.accel_q2_memo_convention(
            self.bias_sigma_milli_g, self.bias_stability_interval_months
        )

    @property
    def c33(self) -> float:
        """Calibrated accel bias covariance c33(0) = (quant/window)^2 (m^2/s^4)."""
        return units.calibration_c33(
            self.velocity_quantization_m_per_s_per_count, self.bias_calibration_window_s
        )

    @property
    def bias_calibration_sigma_m_per_s2(self) -> float:
        """sqrt(c33(0)) (m/s^2)."""
        return math.sqrt(self.c33)

    @property
    def bias_calibration_micro_g(self) -> float:
        """sqrt(c33(0)) in micro-g of standard gravity (4.589 for the memo)."""
        return units.to_micro_g(self.bias_calibration_sigma_m_per_s2)

    @property
    def bias_calibration_micro_g_memo_convention(self) -> float:
        """sqrt(c33(0)) with the memo's 1 micro-g = 1e-5 m/s^2 (4.5 as printed)."""
        return self.bias_calibration_sigma_m_per_s2 / units.MEMO_MICRO_G


@dataclass(frozen=True)
class ApproachNav:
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
        return np.array(
            [_POSITION_UNITS[self.position_unit]] * 3
            + [_VELOCITY_UNITS[self.velocity_unit]] * 3
        )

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
class Scenario:
    """Horizon, time grid and Monte Carlo set-up."""

    horizon_h: float
    grid_start_s: float
    grid_points: int
    trade_horizons_h: tuple[float, ...]
    monte_carlo_paths: int
    monte_carlo_steps: int
    monte_carlo_seed: int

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


@dataclass(frozen=True)
class Assumptions:
    """All assumptions of the memo, as loaded from ``data_dir``."""

    star_tracker: StarTracker
    gyros: tuple[Gyro, ...]
    accelerometer: Accelerometer
    approach_nav: ApproachNav
    scenario: Scenario
    data_dir: Path

    def gyro(self, key: str) -> Gyro:
        """The gyro with ``key`` (KeyError if absent)."""
        for g in self.gyros:
            if g.key == key:
                return g
        raise KeyError(key)


# --------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------
def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"string {value!r}"
    if isinstance(value, dict):
        return "table"
    if isinstance(value, list):
        return "array"
    return type(value).__name__


class _Table:
    """A TOML table with the file it came from, for error messages."""

    def __init__(self, file: str, table: dict[str, Any], prefix: str = "") -> None:
        self.file = file
        self.table = table
        self.prefix = prefix

    def error(self, key: str, what: str) -> DataError:
        return DataError(self.file, self.prefix + key, what)

    def _get(self, key: str, optional: bool) -> Any:
        if key not in self.table:
            if optional:
                return None
            raise self.error(key, "missing key")
        return self.table[key]

    def number(self, key: str, check: str = "positive", optional: bool = False) -> float | None:
        """A finite number; ``check`` in {'positive', 'nonnegative', 'any'}."""
        value = self._get(key, optional)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"expected a number, got {_type_name(value)}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(key, f"must be finite, got {value}")
        if check == "positive" and not value > 0:
            raise self.error(key, f"must be > 0, got {value:g}")
        if check == "nonnegative" and not value >= 0:
            raise self.error(key, f"must be >= 0, got {value:g}")
        return value

    def integer(self, key: str, minimum: int) -> int:
        value = self._get(key, False)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {_type_name(value)}")
        if value < minimum:
            raise self.error(key, f"must be >= {minimum}, got {value}")
        return value

    def string(self, key: str) -> str:
        value = self._get(key, False)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {_type_name(value)}")
        if not value.strip():
            raise self.error(key, "must not be empty")
        return value

    def strings(self, key: str, length: int) -> tuple[str, ...]:
        value = self._get(key, False)
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(key, f"expected an array of strings, got {_type_name(value)}")
        if len(value) != length:
            raise self.error(key, f"expected {length} entries, got {len(value)}")
        if len(set(value)) != len(value):
            raise self.error(key, f"duplicate entries in {value}")
        return tuple(value)

    def numbers(self, key: str) -> tuple[float, ...]:
        value = self._get(key, False)
        if not isinstance(value, list) or not value:
            raise self.error(key, f"expected a non-empty array of numbers, got {_type_name(value)}")
        out = []
        for i, v in enumerate(value):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise self.error(f"{key}[{i}]", f"expected a number, got {_type_name(v)}")
            if not (math.isfinite(v) and v > 0):
                raise self.error(f"{key}[{i}]", f"must be finite and > 0, got {v}")
            out.append(float(v))
        return tuple(out)


def _read_toml(data_dir: Path, name: str) -> tuple[str, dict[str, Any]]:
    path = data_dir / name
    file = str(path)
    if not path.is_file():
        raise DataError(file, "(file)", "not found" if not path.exists() else "not a regular file")
    try:
        with path.open("rb") as fh:
            return file, tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise DataError(file, "(syntax)", f"TOML syntax error: {exc}") from None
    except (UnicodeDecodeError, OSError) as exc:
        raise DataError(file, "(file)", f"cannot read: {exc}") from None


# --------------------------------------------------------------------------
# section loaders
# --------------------------------------------------------------------------
def _load_star_tracker(data_dir: Path) -> StarTracker:
    t = _Table(*_read_toml(data_dir, STAR_TRACKER_FILE))
    return StarTracker(
        name=t.string("name"),
        nea_rad=t.number("nea_rad", "nonnegative"),
        bias_rad=t.number("bias_rad", "nonnegative"),
        update_period_s=t.number("update_period_s", "positive"),
    )


def _load_gyros(data_dir: Path) -> tuple[Gyro, ...]:
    file, doc = _read_toml(data_dir, GYROS_FILE)
    top = _Table(file, doc)
    tables = top._get("gyro", False)
    if not isinstance(tables, list) or not all(isinstance(x, dict) for x in tables):
        raise top.error("gyro", "expected an array of [[gyro]] tables")
    if not tables:
        raise top.error("gyro", "no [[gyro]] table")
    gyros: list[Gyro] = []
    seen: dict[str, int] = {}
    for i, table in enumerate(tables):
        t = _Table(file, table, prefix=f"gyro[{i}].")
        key = t.string("key")
        if key in seen:
            raise t.error("key", f"duplicate gyro key {key!r} (also gyro[{seen[key]}])")
        seen[key] = i
        gyros.append(
            Gyro(
                key=key,
                name=t.string("name"),
                arw_deg_per_sqrt_h=t.number("arw_deg_per_sqrt_h", "nonnegative"),
                arw_sigma_divisor=t.number("arw_sigma_divisor", "positive"),
                bias_stability_deg_per_h=t.number("bias_stability_deg_per_h", "nonnegative"),
                bias_stability_sigma_divisor=t.number("bias_stability_sigma_divisor", "positive"),
                bias_stability_interval_h=t.number("bias_stability_interval_h", "positive"),
                memo_q1_rad2_per_s=t.number("memo_q1_rad2_per_s", "positive", optional=True),
                memo_q2_rad2_per_s3=t.number("memo_q2_rad2_per_s3", "positive", optional=True),
            )
        )
    return tuple(gyros)


def _load_accelerometer(data_dir: Path) -> Accelerometer:
    t = _Table(*_read_toml(data_dir, ACCELEROMETER_FILE))
    return Accelerometer(
        name=t.string("name"),
        sampling_frequency_hz=t.number("sampling_frequency_hz", "positive"),
        velocity_read_noise_m_per_s=t.number("velocity_read_noise_m_per_s", "nonnegative"),
        velocity_read_noise_sigma_divisor=t.number("velocity_read_noise_sigma_divisor", "positive"),
        velocity_random_walk_m2_per_s3=t.number("velocity_random_walk_m2_per_s3", "nonnegative"),
        bias_stability_milli_g=t.number("bias_stability_milli_g", "nonnegative"),
        bias_stability_sigma_divisor=t.number("bias_stability_sigma_divisor", "positive"),
        bias_stability_interval_months=t.number("bias_stability_interval_months", "positive"),
        velocity_quantization_m_per_s_per_count=t.number(
            "velocity_quantization_m_per_s_per_count", "nonnegative"
        ),
        bias_calibration_window_s=t.number("bias_calibration_window_s", "positive"),
        memo_q2_m2_per_s5=t.number("memo_q2_m2_per_s5", "positive", optional=True),
        memo_bias_micro_g=t.number("memo_bias_micro_g", "positive", optional=True),
    )


def _read_covariance_csv(path: Path, labels: tuple[str, ...]) -> np.ndarray:
    """Header row of state labels, then a 6x6 numeric block; '#' lines are comments."""
    file = str(path)
    if not path.is_file():
        raise DataError(file, "(file)", "not found" if not path.exists() else "not a regular file")
    try:
        text = path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError) as exc:
        raise DataError(file, "(file)", f"cannot read: {exc}") from None
    rows = [
        (lineno, [cell.strip() for cell in line.split(",")])
        for lineno, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    n = len(labels)
    if not rows:
        raise DataError(file, "(file)", "empty: expected a header row and a 6x6 matrix")
    lineno, header = rows[0]
    if tuple(header) != labels:
        raise DataError(
            file, "header", f"line {lineno}: expected {','.join(labels)}, got {','.join(header)}"
        )
    body = rows[1:]
    if len(body) != n:
        raise DataError(file, "P", f"expected {n} rows of numbers (a {n}x{n} matrix), got {len(body)}")
    P = np.empty((n, n))
    for i, (lineno, cells) in enumerate(body):
        if len(cells) != n:
            raise DataError(
                file, f"P[{labels[i]},:]", f"line {lineno}: expected {n} columns, got {len(cells)}"
            )
        for j, cell in enumerate(cells):
            field = f"P[{labels[i]},{labels[j]}]"
            where = f"(row {i + 1}, column {j + 1}, line {lineno})"
            try:
                value = float(cell)
            except ValueError:
                raise DataError(file, field, f"not a number: {cell!r} {where}") from None
            if not math.isfinite(value):
                raise DataError(file, field, f"must be finite, got {cell!r} {where}")
            P[i, j] = value
    _check_covariance(file, P, labels)
    return P


def _check_covariance(file: str, P: np.ndarray, labels: tuple[str, ...]) -> None:
    n = len(labels)
    for i in range(n):
        if not P[i, i] > 0:
            raise DataError(file, f"P[{labels[i]},{labels[i]}]", f"variance must be > 0, got {P[i, i]:g}")
    for i in range(n):
        for j in range(i + 1, n):
            a, b = P[i, j], P[j, i]
            if abs(a - b) > SYMMETRY_RTOL * max(abs(a), abs(b)):
                raise DataError(
                    file,
                    f"P[{labels[i]},{labels[j]}]",
                    f"not symmetric: {a:.6g} vs P[{labels[j]},{labels[i]}] = {b:.6g}",
                )
    d = np.sqrt(np.diag(P))
    min_eig = float(np.linalg.eigvalsh(P / np.outer(d, d)).min())
    if min_eig < -PSD_TOLERANCE:
        raise DataError(
            file,
            "P",
            f"not positive semi-definite: min eigenvalue of the correlation matrix "
            f"{min_eig:.3g} < -PSD_TOLERANCE = {-PSD_TOLERANCE:g}",
        )


def _load_approach_nav(data_dir: Path) -> ApproachNav:
    t = _Table(*_read_toml(data_dir, APPROACH_NAV_FILE))
    frame = t.string("frame")
    state = t.strings("state", 6)
    position_unit = t.string("position_unit")
    if position_unit not in _POSITION_UNITS:
        raise t.error("position_unit", f"expected one of {sorted(_POSITION_UNITS)}, got {position_unit!r}")
    velocity_unit = t.string("velocity_unit")
    if velocity_unit not in _VELOCITY_UNITS:
        raise t.error("velocity_unit", f"expected one of {sorted(_VELOCITY_UNITS)}, got {velocity_unit!r}")
    covariance_file = t.string("covariance_file")
    P = _read_covariance_csv(data_dir / covariance_file, state)
    return ApproachNav(
        frame=frame,
        state=state,
        position_unit=position_unit,
        velocity_unit=velocity_unit,
        covariance_file=covariance_file,
        covariance=tuple(tuple(float(x) for x in row) for row in P),
    )


def _load_scenario(data_dir: Path) -> Scenario:
    t = _Table(*_read_toml(data_dir, SCENARIO_FILE))
    horizon_h = t.number("horizon_h", "positive")
    grid_start_s = t.number("grid_start_s", "positive")
    if not grid_start_s < horizon_h * units.HOUR:
        raise t.error("grid_start_s", f"must be < the horizon ({horizon_h * units.HOUR:g} s), got {grid_start_s:g}")
    return Scenario(
        horizon_h=horizon_h,
        grid_start_s=grid_start_s,
        grid_points=t.integer("grid_points", 2),
        trade_horizons_h=t.numbers("trade_horizons_h"),
        monte_carlo_paths=t.integer("monte_carlo_paths", 2),
        monte_carlo_steps=t.integer("monte_carlo_steps", 1),
        monte_carlo_seed=t.integer("monte_carlo_seed", 0),
    )


def load(data_dir: str | Path = DEFAULT_DATA_DIR) -> Assumptions:
    """Load and validate every assumption file in ``data_dir``.

    Raises ``DataError`` (one line: ``<file>: <field>: <what is wrong>``).
    """
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        what = "directory not found" if not data_dir.exists() else "not a directory"
        raise DataError(data_dir, "(directory)", what)
    return Assumptions(
        star_tracker=_load_star_tracker(data_dir),
        gyros=_load_gyros(data_dir),
        accelerometer=_load_accelerometer(data_dir),
        approach_nav=_load_approach_nav(data_dir),
        scenario=_load_scenario(data_dir),
        data_dir=data_dir,
    )
