"""The length of the in-flight accelerometer bias calibration window: a trade
between quantization and bias drift (issue 20; our model, not the memo's).

The memo (section 2.1) calibrates the bias from one velocity count q over
T = 60 s, c33(0) = (q/T)^2. A longer window divides the quantization by a
larger T, but the bias walks during the window (the memo's acceleration
random walk q2, section 2.1), and the bias estimated as the mean over the
window differs from the bias at the window's end, which is what c33(0) is,
by (1/T) int_0^T (b(T) - b(t)) dt, of variance q2 T / 3. Our model of the
calibrated-bias variance, eq. (W1):

    sigma^2(T) = (k q / T)^2 + q2 T / 3,

k = sigma_dv / q of the estimator (``nav.model.calibration.COUNT_FACTORS``: 1 for
the memo's one count, 1/sqrt(6) for two uniform quantization residuals).
Setting d sigma^2 / dT = 0 gives the optimum window, eq. (W2):

    T* = (6 k^2 q^2 / q2)^(1/3),   sigma^2(T*) = 3 (k q / T*)^2,

where the drift term is twice the quantization term. Read noise, velocity
random walk and g-sensitivity are left out. SI units: q m/s, T s,
q2 m^2/s^5, sigma m/s^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from nav import units
from nav.model.calibration import COUNT_FACTORS, ONE_COUNT, TWO_RESIDUALS
from nav.data import Accelerometer

FloatArray = NDArray[np.float64]

TRADE_ESTIMATORS: tuple[str, ...] = (ONE_COUNT, TWO_RESIDUALS)
"""The estimators of the trade, the memo's first (keys of ``COUNT_FACTORS``)."""

GRID_MARGIN: float = 10.0
"""The default window grid reaches this factor beyond the memo window and the optima (a plotting range)."""

GRID_POINTS: int = 241
"""Points of the default window grid (log-spaced)."""


def variance(window_s: ArrayLike, quantization_m_per_s: float, q2: float, k: float = 1.0) -> FloatArray:
    """sigma^2(T) = (k q / T)^2 + q2 T / 3 (m^2/s^4), eq. (W1), at each window T (s)."""
    T = np.asarray(window_s, dtype=float)
    if np.any(T <= 0):
        raise ValueError("calibration windows must be > 0 s")
    return (k * quantization_m_per_s / T) ** 2 + q2 * T / 3.0


def quantization_variance(window_s: ArrayLike, quantization_m_per_s: float, k: float = 1.0) -> FloatArray:
    """The quantization term (k q / T)^2 of eq. (W1) alone (m^2/s^4)."""
    return variance(window_s, quantization_m_per_s, 0.0, k)


def optimum_window_s(quantization_m_per_s: float, q2: float, k: float = 1.0) -> float:
    """T* = (6 k^2 q^2 / q2)^(1/3) (s), eq. (W2); infinite without drift (q2 = 0)."""
    if q2 < 0:
        raise ValueError(f"q2 must be >= 0, got {q2!r}")
    if q2 == 0:
        return math.inf
    return (6.0 * k**2 * quantization_m_per_s**2 / q2) ** (1.0 / 3.0)


def optimum_sigma(quantization_m_per_s: float, q2: float, k: float = 1.0) -> float:
    """sigma(T*) = sqrt(3) k q / T* (m/s^2), eq. (W2); 0 without drift."""
    return math.sqrt(3.0) * k * quantization_m_per_s / optimum_window_s(quantization_m_per_s, q2, k)


def sigma_ratio(window_s: float, quantization_m_per_s: float, q2: float, k_num: float, k_den: float) -> float:
    """sigma(T; k_num) / sigma(T; k_den) at one window: the gain of an estimator at a fixed window."""
    num = variance(window_s, quantization_m_per_s, q2, k_num)
    return float(np.sqrt(num / variance(window_s, quantization_m_per_s, q2, k_den)))


def window_gain(window_s: float, quantization_m_per_s: float, q2: float, k: float = 1.0) -> float:
    """sigma(T) / sigma(T*) of one estimator: the gain of moving from window T to the optimum."""
    return float(np.sqrt(variance(window_s, quantization_m_per_s, q2, k))) / optimum_sigma(
        quantization_m_per_s, q2, k)


def window_grid(windows_s: ArrayLike, margin: float = GRID_MARGIN, points: int = GRID_POINTS) -> FloatArray:
    """``points`` log-spaced windows (s) from min(windows)/margin to max(windows)*margin."""
    w = np.asarray(windows_s, dtype=float)
    return np.geomspace(w.min() / margin, w.max() * margin, points)


@dataclass(frozen=True)
class WindowTrade:
    """One estimator's trade curve sigma(T) (m/s^2) over ``windows_s`` (s), its
    optimum, and its value at the memo's window (eqs. W1, W2)."""

    estimator: str
    k: float
    quantization_m_per_s: float
    q2: float
    windows_s: FloatArray
    sigma_m_per_s2: FloatArray
    optimum_window_s: float
    optimum_sigma_m_per_s2: float
    memo_window_s: float
    memo_sigma_m_per_s2: float

    @property
    def window_gain(self) -> float:
        """sigma(memo window) / sigma(T*)."""
        return self.memo_sigma_m_per_s2 / self.optimum_sigma_m_per_s2

    @property
    def optimum_c33_m2_per_s4(self) -> float:
        """c33(0) = sigma^2(T*) (m^2/s^4)."""
        return self.optimum_sigma_m_per_s2**2

    @property
    def drift_sigma_m_per_s2(self) -> FloatArray:
        """The drift term sqrt(q2 T / 3) alone over ``windows_s`` (m/s^2)."""
        return np.sqrt(variance(self.windows_s, 0.0, self.q2))

    @property
    def memo_drift_sigma_m_per_s2(self) -> float:
        """The drift term sqrt(q2 T / 3) alone at the memo's window (m/s^2)."""
        return float(np.sqrt(variance(self.memo_window_s, 0.0, self.q2)))


def window_trade(estimator: str, quantization_m_per_s: float, q2: float, memo_window_s: float,
                 windows_s: ArrayLike) -> WindowTrade:
    """The trade of ``estimator`` (a key of ``COUNT_FACTORS``) over ``windows_s``."""
    k, q = COUNT_FACTORS[estimator], quantization_m_per_s
    T = np.asarray(windows_s, dtype=float)
    return WindowTrade(estimator, k, q, q2, T, np.sqrt(variance(T, q, q2, k)), optimum_window_s(q, q2, k),
                       optimum_sigma(q, q2, k), memo_window_s,
                       float(np.sqrt(variance(memo_window_s, q, q2, k))))


@dataclass(frozen=True)
class CalibrationWindow:
    """The trade of every estimator of ``TRADE_ESTIMATORS`` (the memo's first)
    and the gains; ``gravity_m_per_s2`` the data's g of micro-g."""

    trades: dict[str, WindowTrade]
    gravity_m_per_s2: float

    @property
    def memo(self) -> WindowTrade:
        """The memo's one-count estimator."""
        return self.trades[ONE_COUNT]

    @property
    def best(self) -> WindowTrade:
        """The estimator with the smallest optimum sigma."""
        return min(self.trades.values(), key=lambda w: w.optimum_sigma_m_per_s2)

    def estimator_gain(self, estimator: str) -> float:
        """sigma(memo estimator) / sigma(estimator), both at the memo's window."""
        return self.memo.memo_sigma_m_per_s2 / self.trades[estimator].memo_sigma_m_per_s2

    def optimum_estimator_gain(self, estimator: str) -> float:
        """sigma*(memo estimator) / sigma*(estimator), each at its own optimum (= (k_memo/k)^(1/3))."""
        return self.memo.optimum_sigma_m_per_s2 / self.trades[estimator].optimum_sigma_m_per_s2

    def total_gain(self, estimator: str) -> float:
        """sigma(memo estimator, memo window) / sigma*(estimator): estimator gain x window gain."""
        return self.memo.memo_sigma_m_per_s2 / self.trades[estimator].optimum_sigma_m_per_s2

    def micro_g(self, sigma_m_per_s2: ArrayLike) -> FloatArray:
        """A sigma (m/s^2) in micro-g of the data's g."""
        return units.to_micro_g(np.asarray(sigma_m_per_s2, dtype=float), self.gravity_m_per_s2)


def calibration_window(acc: Accelerometer, windows_s: ArrayLike | None = None) -> CalibrationWindow:
    """The window trade of the loaded accelerometer (q, q2, memo window of ``data/``),
    over ``windows_s`` or ``window_grid`` of the memo window and the optima."""
    q, q2, T0 = acc.velocity_quantization_m_per_s_per_count, acc.q2, acc.bias_calibration_window_s
    if windows_s is None:
        windows_s = window_grid([T0, *(optimum_window_s(q, q2, COUNT_FACTORS[e]) for e in TRADE_ESTIMATORS)])
    trades = {e: window_trade(e, q, q2, T0, windows_s) for e in TRADE_ESTIMATORS}
    return CalibrationWindow(trades, acc.gravity_m_per_s2)


def read_noise_factor(quantization_m_per_s: float, read_noise_m_per_s: float) -> float:
    """k of the two-residual estimator with the read noise of its two endpoint
    readings, eq. (W3): k^2 = 1/6 + 2 (sigma_v / q)^2 (the velocity change is the
    difference of two independent readings; sigma_v m/s, q m/s)."""
    return math.sqrt(1.0 / 6.0 + 2.0 * (read_noise_m_per_s / quantization_m_per_s) ** 2)


@dataclass(frozen=True)
class ReadNoiseOptimum:
    """The optimum window (s) and its sigma (m/s^2) of eq. (W1) with the k of (W3)."""

    k: float
    window_s: float
    sigma_m_per_s2: float


def read_noise_optimum(acc: Accelerometer) -> ReadNoiseOptimum:
    """Eq. (W2) with the read-noise k of eq. (W3), for the loaded accelerometer."""
    q = acc.velocity_quantization_m_per_s_per_count
    k = read_noise_factor(q, acc.read_noise_sigma_m_per_s)
    return ReadNoiseOptimum(k, optimum_window_s(q, acc.q2, k), optimum_sigma(q, acc.q2, k))


@dataclass(frozen=True)
class EstimatorNumbers:
    """One estimator of a ``CalibrationWindow``: its optimum sigma and its sigma at the
    memo's window in micro-g of the data's g, and its gains over the memo's estimator
    (``CalibrationWindow.estimator_gain``, ``optimum_estimator_gain``, ``total_gain``;
    dimensionless)."""

    optimum_micro_g: float
    memo_micro_g: float
    estimator_gain: float
    optimum_estimator_gain: float
    total_gain: float


@dataclass(frozen=True)
class WindowNumbers:
    """What chapter 4 quotes of a window trade: ``EstimatorNumbers`` per estimator, the
    bias-drift term sqrt(q2 T / 3) of eq. (W1) at the memo's window and the sigma of the
    read-noise optimum (``read_noise_optimum``), both in micro-g of the data's g."""

    estimators: dict[str, EstimatorNumbers]
    memo_drift_micro_g: float
    read_noise_micro_g: float


def window_numbers(cw: CalibrationWindow, read_noise: ReadNoiseOptimum) -> WindowNumbers:
    """``WindowNumbers`` of ``cw`` and of the read-noise optimum ``read_noise``."""
    ug = lambda sigma: float(cw.micro_g(sigma))  # noqa: E731
    estimators = {key: EstimatorNumbers(ug(w.optimum_sigma_m_per_s2), ug(w.memo_sigma_m_per_s2),
                                        cw.estimator_gain(key), cw.optimum_estimator_gain(key), cw.total_gain(key))
                  for key, w in cw.trades.items()}
    return WindowNumbers(estimators, ug(cw.memo.memo_drift_sigma_m_per_s2), ug(read_noise.sigma_m_per_s2))
