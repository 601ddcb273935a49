"""Everything the capture chapter needs, in one frozen dataclass: ``capture_results(A, phys, cap)``.

* the nominal guided pass (no dispersions, perfect navigation), rotating
  atmosphere (production) and non-rotating (the comparison), with its bank,
  altitude and speed profiles;
* the open-loop constant-bank passes of the spec's check values, both atmospheres;
* the Monte Carlo of every case (``nav.capture.montecarlo``), with a top-up run
  for the cases whose standard errors miss the targets of ``capture.toml``;
* the attribution of the clean-up Delta-v: one error source on at a time;
* a sample of guided trajectories of the best case (altitude vs speed).

The best case: the highest capture probability, ties (within the larger of
the two standard errors) broken by the lower 99th-percentile Delta-v.
``to_json()`` is the ``capture`` key of ``python -m nav report --json``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from nav.capture import batch, cases, inputs, montecarlo as mc, onboard
from nav.capture.atmosphere import Dispersion

FloatArray = NDArray[np.float64]
G0 = 9.80665
CHECK_BANKS_DEG: tuple[float, ...] = (0.0, 45.0, 60.0, 75.0)
"""Constant banks of the spec's check values (capture_spec.md, Vehicle)."""
SOURCES = {"approach_navigation": mc.Sources(True, False, False), "imu": mc.Sources(False, True, False),
           "atmosphere": mc.Sources(False, False, True)}


@dataclass(frozen=True)
class NominalPass:
    """The guided pass of the nominal entry: outcome and profiles (SI; bank in rad)."""

    rotating: bool
    category: int
    exit_time: float
    exit_speed: float
    exit_apoapsis_altitude: float
    peak_deceleration: float
    inclination_error: float
    delta_v: float
    time: FloatArray
    bank: FloatArray
    altitude: FloatArray
    speed: FloatArray

    @property
    def final_bank(self) -> float:
        """|bank| flown at the last guidance step before the exit (rad)."""
        b = self.bank[np.isfinite(self.bank)]
        return float(abs(b[-1]))

    def to_json(self) -> dict[str, Any]:
        return {"rotating": self.rotating, "category": self.category, "exit_time_s": self.exit_time,
                "exit_speed_m_per_s": self.exit_speed, "exit_apoapsis_altitude_m": self.exit_apoapsis_altitude,
                "peak_deceleration_g": self.peak_deceleration / G0, "inclination_error_rad": self.inclination_error,
                "delta_v_m_per_s": self.delta_v, "final_bank_deg": math.degrees(self.final_bank)}


def nominal_pass(S: cases.EntrySetup, cap: inputs.Capture, rotating: bool) -> NominalPass:
    y = S.y_nominal[None]
    o = batch.fly_guided(S, cap, y, y, onboard.ImuErrors.perfect(1), Dispersion.mean(1), rotating, record=True)
    t, ys, bank = o.result.history
    r = np.linalg.norm(ys[:, 0, :3], axis=1)
    return NominalPass(rotating, int(o.category[0]), float(o.result.t_end[0]),
                       float(np.linalg.norm(o.result.y_end[0, 3:])), float(o.conic.r_apo[0] - S.radius),
                       float(o.peak_accel[0]), float(o.inclination_error[0]), float(o.delta_v[0]),
                       t, bank[:, 0], r - S.radius, np.linalg.norm(ys[:, 0, 3:], axis=1))


def constant_bank_apoapses(S: cases.EntrySetup, cap: inputs.Capture) -> dict[str, dict[float, float]]:
    """Exit apoapsis altitude (m; NaN if no capture) of the constant-bank passes, per atmosphere."""
    banks = np.radians(CHECK_BANKS_DEG)
    y = np.tile(S.y_nominal, (len(banks), 1))
    out = {}
    for name, rot in (("rotating", True), ("non_rotating", False)):
        o = batch.fly_constant(S, cap, y, banks, Dispersion.mean(len(banks)), rot)
        ha = np.where(o.category == batch.CAPTURED, o.conic.r_apo - S.radius, np.nan)
        out[name] = {b: float(h) for b, h in zip(CHECK_BANKS_DEG, ha)}
    return out


def _needed(cs: mc.CaseStats, m: inputs.MonteCarlo) -> int:
    """Samples the case needs for the capture-probability and Delta-v p99 targets."""
    p = cs.capture.value
    n_p = p * (1.0 - p) / m.capture_se_target**2
    rel = cs.delta_v_p99.se / cs.delta_v_p99.value if cs.delta_v_p99.value > 0 else 0.0
    n_dv = cs.n * (rel / m.delta_v_p99_rel_se_target) ** 2 if np.isfinite(rel) else 0.0
    return int(min(m.max_samples_per_case, math.ceil(max(n_p, n_dv, cs.n))))


def run_cases(S, cap) -> tuple[dict[str, mc.CaseStats], dict[str, batch.Outcome]]:
    """The first run of every case, then one top-up run of those that need more samples."""
    m = cap.monte_carlo
    runs = [(c, mc.Sources()) for c in mc.all_cases(S)]
    outs = dict(zip([c.key for c, _ in runs], mc.fly_cases(S, cap, runs, m.samples_per_case, m.seed)))
    extra = {c.key: _needed(mc.case_stats(c, outs[c.key]), m) - m.samples_per_case for c, _ in runs}
    top = [(c, on) for c, on in runs if extra[c.key] > 0]
    if top:
        more = mc.fly_cases(S, cap, top, [extra[c.key] for c, _ in top], m.seed + 1)
        for (c, _), o in zip(top, more):
            outs[c.key] = mc.merge(outs[c.key], o)
    return {c.key: mc.case_stats(c, outs[c.key]) for c, _ in runs}, outs


def attribution(S, cap) -> dict[str, dict[str, mc.CaseStats]]:
    """Per case, the CaseStats with one source on: approach navigation (per reading of P), IMU (per
    gyro and mechanization), atmosphere (one run): every distinct run flown once, in one batch."""
    m, all_ = cap.monte_carlo, mc.all_cases(S)
    first = all_[0]
    distinct = {("approach_navigation", c.epoch): mc.Case(first.gyro, first.mechanization, c.epoch) for c in all_}
    distinct |= {("imu", c.gyro, c.mechanization): mc.Case(c.gyro, c.mechanization, first.epoch) for c in all_}
    distinct[("atmosphere",)] = first
    keys = list(distinct)
    outs = mc.fly_cases(S, cap, [(distinct[k], SOURCES[k[0]]) for k in keys], m.attribution_samples, m.seed + 2)
    st = {k: mc.case_stats(distinct[k], o) for k, o in zip(keys, outs)}
    return {c.key: {"approach_navigation": st[("approach_navigation", c.epoch)],
                    "imu": st[("imu", c.gyro, c.mechanization)], "atmosphere": st[("atmosphere",)]} for c in all_}


def best_case(stats_: dict[str, mc.CaseStats]) -> str:
    top = max(s.capture.value for s in stats_.values())
    near = [k for k, s in stats_.items() if top - s.capture.value <= max(s.capture.se, 1e-12) * 2.0]
    return min(near, key=lambda k: stats_[k].delta_v_p99.value)


def dominant_source(att: dict[str, mc.CaseStats]) -> str:
    """The source that alone does the most harm: the lowest capture probability, then (ties) the
    largest mean clean-up Delta-v of its captured samples."""
    def harm(name: str) -> tuple[float, float]:
        s = att[name]
        dv = s.delta_v_mean.value
        return -s.capture.value, dv if np.isfinite(dv) else math.inf
    return max(att, key=harm)


@dataclass(frozen=True)
class Trajectories:
    """Recorded guided passes of one case: time (m,), altitude, speed and bank (m, k) (m, m/s, rad)."""

    case: str
    time: FloatArray
    altitude: FloatArray
    speed: FloatArray
    bank: FloatArray


def trajectories(S, cap, key: str) -> Trajectories:
    c = next(c for c in mc.all_cases(S) if c.key == key)
    k = cap.monte_carlo.trajectory_samples
    d = mc.draw(cap, k, cap.monte_carlo.seed + 3)
    y_t, y_o, imu, disp = mc.case_inputs(S, c, d)
    o = batch.fly_guided(S, cap, y_t, y_o, imu, disp, record=True)
    t, ys, bank = o.result.history
    r = np.linalg.norm(ys[..., :3], axis=-1)
    alive = np.isfinite(bank)
    alt = np.where(alive, r - S.radius, np.nan)
    return Trajectories(key, t, alt, np.where(alive, np.linalg.norm(ys[..., 3:], axis=-1), np.nan), bank)


@dataclass(frozen=True)
class CaptureResults:
    """The capture chapter's results (SI; see the module docstring). ``samples``: per case the
    captured samples' apoapsis-altitude errors (m) and clean-up Delta-v (m/s), for histograms."""

    entry_speed: float
    entry_flight_path_angle: float
    gyro_names: dict[str, str]
    nominal: NominalPass
    nominal_non_rotating: NominalPass
    constant_bank: dict[str, dict[float, float]]
    cases: dict[str, mc.CaseStats]
    samples: dict[str, tuple[FloatArray, FloatArray]]
    attribution: dict[str, dict[str, mc.CaseStats]]
    best: str
    trajectories: Trajectories
    seed: int
    samples_per_case: int
    run_time_s: float
    split_entry_interface: str = ("under the entry-interface reading, all of P is delivery: delta displaces the "
                                  "true entry state and the onboard state does not know it (knowledge error "
                                  "-delta); the IMU coast part is knowledge only")

    @property
    def rotation_effect(self) -> dict[str, float]:
        """Rotating minus non-rotating: guided final bank (rad), exit apoapsis altitude (m), and
        the constant-bank exit apoapsis at 45 deg (m)."""
        r, n = self.nominal, self.nominal_non_rotating
        cb = self.constant_bank
        return {"final_bank_rad": r.final_bank - n.final_bank,
                "exit_apoapsis_m": r.exit_apoapsis_altitude - n.exit_apoapsis_altitude,
                "constant_bank_45deg_apoapsis_m": cb["rotating"][45.0] - cb["non_rotating"][45.0]}

    @property
    def worst_apoapsis_tail(self) -> tuple[str, float]:
        """(case, se / value) of the 99th percentile of |apoapsis error| with the largest relative
        standard error (1): where the tail of the apoapsis distribution is least determined."""
        rel = {k: s.apoapsis_p99_abs.se / s.apoapsis_p99_abs.value for k, s in self.cases.items()
               if math.isfinite(s.apoapsis_p99_abs.value) and s.apoapsis_p99_abs.value > 0}
        key = max(rel, key=rel.get)
        return key, rel[key]

    def dominant(self, key: str) -> str:
        return dominant_source(self.attribution[key])

    def to_json(self) -> dict[str, Any]:
        """The ``capture`` key of ``python -m nav report --json`` (NaN, e.g. the apoapsis of a
        pass that does not capture, as null)."""
        cb = {k: {f"{b:g}": v for b, v in d.items()} for k, d in self.constant_bank.items()}
        return _finite({
            "entry": {"speed_m_per_s": self.entry_speed, "flight_path_angle_deg": math.degrees(self.entry_flight_path_angle)},
            "nominal": self.nominal.to_json(), "nominal_non_rotating": self.nominal_non_rotating.to_json(),
            "rotation_effect": self.rotation_effect, "constant_bank_apoapsis_altitude_m": cb,
            "cases": {k: s.to_json() for k, s in self.cases.items()},
            "attribution": {k: {src: s.to_json() for src, s in d.items()} for k, d in self.attribution.items()},
            "dominant_source": {k: self.dominant(k) for k in self.cases},
            "best_case": self.best, "seed": self.seed, "samples_per_case_first_run": self.samples_per_case,
            "split_entry_interface": self.split_entry_interface, "run_time_s": self.run_time_s,
        })


def _finite(x: Any) -> Any:
    """x with every non-finite float replaced by None (strict JSON)."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


@dataclass(frozen=True)
class Magnitudes:
    """Sizes the capture chapter quotes: the entry flight-path angle below the local horizontal
    (-gamma_E > 0, rad: the pass enters descending) and the size of the planet's rotation
    effect on the exit apoapsis altitude of the 45-deg constant-bank pass
    (|``CaptureResults.rotation_effect``|, m)."""

    entry_depression_angle: float
    rotation_constant_bank_apoapsis: float


def magnitudes(res: CaptureResults) -> Magnitudes:
    """``Magnitudes`` of the capture results."""
    return Magnitudes(-res.entry_flight_path_angle, abs(res.rotation_effect["constant_bank_45deg_apoapsis_m"]))


def capture_results(A, phys, cap: inputs.Capture | None = None) -> CaptureResults:
    """All capture results of the loaded assumptions (nav.data ``A``, nav.data.scenario_data ``phys``)."""
    t0 = time.perf_counter()
    cap = inputs.load(A.data_dir) if cap is None else cap
    S = cases.entry_setup(A, phys)
    stats_, outs = run_cases(S, cap)
    best = best_case(stats_)
    samples = {k: (o.apoapsis_error[o.category == batch.CAPTURED], o.delta_v[o.category == batch.CAPTURED])
               for k, o in outs.items()}
    return CaptureResults(
        entry_speed=S.speed, entry_flight_path_angle=S.flight_path_angle, gyro_names=S.gyro_names,
        nominal=nominal_pass(S, cap, True), nominal_non_rotating=nominal_pass(S, cap, False),
        constant_bank=constant_bank_apoapses(S, cap), cases=stats_, samples=samples,
        attribution=attribution(S, cap), best=best, trajectories=trajectories(S, cap, best),
        seed=cap.monte_carlo.seed, samples_per_case=cap.monte_carlo.samples_per_case,
        run_time_s=time.perf_counter() - t0)
