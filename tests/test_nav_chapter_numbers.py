"""The numbers the chapters quote, moved into nav (issue 22, step 2): each against an
independent oracle (a definition redone by hand, a limit, the equation it solves, another
path through nav), never against output captured from the code."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nav import data, report, units
from nav.data import inventory
from nav.memo import baseline, errata, memo_specs, reconstruction
from nav.model import attitude, budget, sigmas
from nav.studies import trade, whatif


@pytest.fixture(scope="module")
def A():
    return data.load()


@pytest.fixture(scope="module")
def R(A):
    return report.horizon_results(A)


def test_term_shares_are_the_budget_rows_and_sum_to_one(A):
    """Oracle: the shares of all terms sum to 1 in each column; ``other_shares`` of a term is
    1 minus its share; the largest share is the brute-force maximum over the columns."""
    B = budget.translation_budget(A, quantity="position")
    rows = [budget.term_shares(B, t) for t in B.terms]
    np.testing.assert_allclose(sum(r.shares for r in rows), 1.0, rtol=1e-12)
    for t, r in zip(B.terms, rows):
        np.testing.assert_allclose(budget.other_shares(B, t).shares, 1.0 - r.shares, atol=1e-12)
        j = max(range(len(B.columns)), key=lambda k: r.shares[k])
        assert (r.largest, r.column_of_largest) == (r.shares[j], B.columns[j])


def test_initial_bias_over_drift_max_is_three_p22_over_q2_t(A):
    """Oracle: eq. (1.1)'s p22 t^2 over q2 t^3 / 3, with p22 of the steady state (1.5)."""
    t, st = A.scenario.horizon_s, A.star_tracker
    hand = [attitude.steady_state(g.q1, g.q2, st.r)[2] * t**2 / (g.q2 * t**3 / 3) for g in A.gyros]
    assert budget.initial_bias_over_drift_max(A) == pytest.approx(max(hand), rel=1e-12)


def test_drift_calibration_crossover_solves_the_equal_terms(A):
    """Oracle: at the crossover the bias-stability and calibration terms are equal,
    q2 t^5/20 = c33 t^4/4 (position, eq. 1.6) and q2 t^3/3 = c33 t^2 (velocity)."""
    acc, x = A.accelerometer, budget.drift_calibration_crossover(A)
    t, u = x.position_s, x.velocity_s
    assert acc.q2 * t**5 / 20 == pytest.approx(acc.c33 * t**4 / 4, rel=1e-12)
    assert acc.q2 * u**3 / 3 == pytest.approx(acc.c33 * u**2, rel=1e-12)
    assert x.position_over_horizon * A.scenario.horizon_s == pytest.approx(t, rel=1e-15)


def test_cubic_crossover_times_equal_the_cubic_term_and_the_constant(A):
    """Oracle: q2 t^3 / 3 = p11(0) + b^2 of eq. (1.1) at each gyro's time."""
    st = A.star_tracker
    for g in A.gyros:
        t = sigmas.cubic_crossover_times(A)[g.key]
        assert g.q2 * t**3 / 3 == pytest.approx(attitude.steady_state(g.q1, g.q2, st.r)[0] + st.b**2, rel=1e-12)


def test_horizon_numbers_against_their_definitions(A, R):
    """Oracle: the definitions redone from the attitude results and the eq. (1.1) terms:
    sigma = sqrt(variance), the spread max / min, shares of terms as term / variance."""
    st, t = A.star_tracker, A.scenario.horizon_s
    sig = report.attitude_sigma_rad(R)
    for g in A.gyros:
        var = float(attitude.variance(t, g.q1, g.q2, st.r, st.b))
        terms = attitude.variance_terms(t, g.q1, g.q2, st.r, st.b)
        assert sig[g.key] == pytest.approx(math.sqrt(var), rel=1e-12)
        share = report.attitude_share(R, attitude.BIAS_STABILITY, attitude.ARW)[g.key]
        assert share == pytest.approx(float(terms[attitude.BIAS_STABILITY] + terms[attitude.ARW]) / var, rel=1e-12)
    assert report.attitude_spread(R) == pytest.approx(max(sig.values()) / min(sig.values()), rel=1e-15)
    assert report.imu_position_ratio(R) > 1.0  # the IMU adds variance to the perfect-IMU propagation
    np.testing.assert_allclose(report.position_share(R, *budget.TRANSLATION_TERMS), 1.0, rtol=1e-12)
    np.testing.assert_allclose(report.velocity_share(R, *budget.TRANSLATION_TERMS), 1.0, rtol=1e-12)


def test_largest_abs_rel_is_the_worst_axis_of_the_reading(A, R):
    """Oracle: |sigma / exact - 1| per axis from the readings' sigmas, by hand."""
    r = R.position_readings["with_imu"]
    hand = max(abs(s / e - 1.0) for s, e in zip(r.sigma[reconstruction.MEMO_FRAME_DIAGONAL],
                                                 r.sigma[reconstruction.EXACT]))
    assert reconstruction.largest_abs_rel(r, reconstruction.MEMO_FRAME_DIAGONAL) == pytest.approx(hand, rel=1e-12)


def test_convention_rel_diff_magnitudes_from_the_two_cases(R):
    """Oracle: |standard / baseline - 1| per axis from the two cases' fields."""
    c = R.conventions
    hand = [abs(s / b - 1.0) for s, b in zip(c.standard.position_m, c.baseline.position_m)]
    assert baseline.largest_rel_diff_magnitude(c, "position_m") == pytest.approx(max(hand), rel=1e-12)


def test_two_whatifs_match_the_variants_built_by_hand(A):
    """Oracle: the variants built with ``dataclasses.replace`` and their horizon results
    computed directly (``report.horizon_results``): a third gyro twice better, a window
    halved, and the ratios of the quoted 1-sigmas."""
    from dataclasses import replace

    W = whatif.two_whatifs(A, 2.0)
    assert W.shorter_window_s == A.accelerometer.bias_calibration_window_s / 2
    assert W.gyro.bias_sigma_deg_per_h == pytest.approx(A.gyros[-1].bias_sigma_deg_per_h / 2, rel=1e-15)
    assert len(W.with_gyro.gyros) == len(A.gyros) + 1
    halved = replace(A, accelerometer=replace(A.accelerometer, bias_calibration_window_s=W.shorter_window_s))
    pos = report.horizon_results(halved).with_imu.position_rss_m
    assert W.position_shorter_window == pytest.approx(pos, rel=1e-12)
    assert W.position_ratio == pytest.approx(pos / report.horizon_results(A).with_imu.position_rss_m, rel=1e-12)
    att = report.horizon_results(W.with_gyro).attitude[W.gyro.key].sigma_rad
    assert W.attitude_ratio == pytest.approx(att / W.attitude_base, rel=1e-12)


def test_growth_to_last_is_none_off_the_horizons_and_one_at_the_last(A):
    """Oracle: from the last horizon the growth to the last is 1; off the horizons there
    is no ratio."""
    ht = trade.horizon_trade(A, [10.0, 30.0])
    at_last = trade.growth_to_last(ht, 30.0 * units.HOUR)
    assert at_last.attitude == pytest.approx(1.0) and at_last.position == pytest.approx(1.0)
    off = trade.growth_to_last(ht, 20.0 * units.HOUR)
    assert off.attitude is None and off.position is None


def test_sensitivity_spans_and_the_arw_threshold():
    """Oracle: hand-made elasticities on either side of the threshold."""
    el = {"a": trade.GyroSensitivity("a", 0.05, 0.9), "b": trade.GyroSensitivity("b", 0.02, 0.99)}
    sp = trade.sensitivity_spans(el)
    assert (sp.arw_max, sp.bias_min, sp.bias_max, sp.arw_matters) == (0.05, 0.9, 0.99, False)
    el["c"] = trade.GyroSensitivity("c", trade.ARW_ELASTICITY_MATTERS, 0.5)
    assert trade.sensitivity_spans(el).arw_matters


def test_arw_matching_bias_terms_equal_q1_t_and_q2_t3_over_3(A):
    """Oracle: the matched ARW's q1 (``units.arw_to_q1``) times t equals q2 t^3 / 3."""
    t = A.scenario.horizon_s
    for g in A.gyros:
        m = trade.arw_matching_bias_terms(A)[g.key]
        assert units.arw_to_q1(m.arw_deg_per_sqrt_h) * t == pytest.approx(g.q2 * t**3 / 3, rel=1e-12)
        assert m.over_actual * g.arw_sigma_deg_per_sqrt_h == pytest.approx(m.arw_deg_per_sqrt_h, rel=1e-15)


def test_accel_spec_ranges_span_a_decade_around_the_specs(A):
    """Oracle: ``spec_range`` is log-spaced a decade below and above the spec."""
    s = trade.accel_spec_ranges(A)
    assert s.calibration_micro_g == A.accelerometer.bias_calibration_micro_g
    for spec, grid in ((s.calibration_micro_g, s.calibration_range), (s.stability_micro_g, s.stability_range)):
        assert grid[0] == pytest.approx(spec / 10, rel=1e-12) and grid[-1] == pytest.approx(spec * 10, rel=1e-12)


def test_file_count_counts_the_files_by_hand(tmp_path):
    """Oracle: a directory made here, two TOML files and one CSV."""
    for name in ("a.toml", "b.toml", "c.csv"):
        (tmp_path / name).write_text("")
    assert (inventory.file_count(tmp_path, "*.toml"), inventory.file_count(tmp_path, "*.csv")) == (2, 1)


def test_data_conversions_are_the_si_of_the_spec(A):
    """Oracle: the specs of data/ converted by hand (1 h = 3600 s, 1 day = 86400 s)."""
    st, acc, sc = A.star_tracker, A.accelerometer, A.scenario
    assert st.update_rate_hz * st.update_period_s == pytest.approx(1.0, rel=1e-15)
    assert acc.month_s == pytest.approx(acc.month_days * 86400.0, rel=1e-15)
    assert [g.bias_stability_interval_s for g in A.gyros] == pytest.approx(
        [g.bias_stability_interval_h * 3600.0 for g in A.gyros], rel=1e-15)
    assert sc.monte_carlo_step_s * sc.monte_carlo_steps == pytest.approx(sc.horizon_s, rel=1e-12)


def test_registry_holds_the_entries_and_the_gyros_they_name(A):
    """Oracle: the registry's entries are ``errata.entries`` of the same assumptions, and each
    gyro it resolves is the one its entry names."""
    M = memo_specs.memo_assumptions(A)
    reg = errata.registry(M)
    assert [e.key for e in reg.entries] == [e.key for e in errata.entries(M)]
    for entry, gyro, name in ((reg.slip, reg.slip_gyro, "gyro"), (reg.interval_example, reg.interval_gyro, "gyro"),
                              (reg.same_digits, reg.same_digits_gyro_q1, "gyro_q1"),
                              (reg.same_digits, reg.same_digits_gyro_q2, "gyro_q2")):
        assert (entry is None and gyro is None) or gyro.key == entry.values[name]
    assert reg.slip is None or reg.slip.key.startswith("gyro_q2_digits_")
