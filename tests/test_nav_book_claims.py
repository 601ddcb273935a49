"""The sentences that compare values (nav.book.claims), worded from the values.

Oracles: budgets written out by hand (the largest term of each column read off
the numbers), the identity 1 - sqrt(share) for what the other terms can take
off a 1-sigma, and for the lever of chapter 8 the identity that the logarithmic
sensitivity of a 1-sigma to a term's own sigma is that term's share of the
variance (each term of eq. 1.6 is proportional to its specification squared).
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from nav import data
from nav.book import claims, fmt
from nav.model import attitude as att
from nav.model import budget as bud
from nav.studies import trade

ROOT = Path(__file__).resolve().parents[1]


def _budget(rows: dict[str, list[float]], columns=("x", "y", "z")) -> bud.Budget:
    return bud.Budget(tuple(rows), tuple(columns), np.array(list(rows.values()), dtype=float))


def test_leading_terms_one_leader_gives_its_span():
    B = _budget({bud.INITIAL: [1, 2, 1], bud.CALIBRATION: [9, 6, 3]})  # shares 0.9, 0.75, 0.75
    assert claims.leading_terms(B) == (f"{claims.TRANSLATION_SOURCES[bud.CALIBRATION]} on every axis "
                                       "(75 to 90 %)")
    assert claims.leads_everywhere(bud.CALIBRATION, B) and not claims.leads_everywhere(bud.INITIAL, B)


def test_leading_terms_groups_the_axes_of_each_leader():
    B = _budget({bud.INITIAL: [1, 3, 1], bud.CALIBRATION: [3, 1, 4]})  # x 0.75 cal, y 0.75 init, z 0.8 cal
    cal, init = claims.TRANSLATION_SOURCES[bud.CALIBRATION], claims.TRANSLATION_SOURCES[bud.INITIAL]
    assert claims.leading_terms(B) == f"{cal} on x and z (75 and 80 %) and {init} on y (75 %)"
    assert not claims.leads_everywhere(bud.CALIBRATION, B, B)


def test_crossings_names_the_axes_without_a_crossing():
    h = 3600.0
    assert claims.crossings((4.5 * h, 12 * h, 4.4 * h), "xyz") == "after 4.5 h on x, 12 h on y and 4.4 h on z"
    assert claims.crossings((4.5 * h, None, 4.4 * h), "xyz") == ("after 4.5 h on x and 4.4 h on z, "
                                                                  "and not before the horizon on y")
    assert claims.crossings((None, None, None), "xyz") == "not before the horizon on any axis"


def _gyros(*keys):
    return SimpleNamespace(gyros=[SimpleNamespace(key=k, name=f"Gyro {k.upper()} (model)") for k in keys])


def test_attitude_levers_bound_is_one_minus_the_root_of_the_bias_share():
    terms = dict.fromkeys(att.TERMS, [0.0, 0.0])
    terms = {**terms, att.BIAS_STABILITY: [0.96, 0.64], att.INITIAL_BIAS: [0.03, 0.36], att.ARW: [0.01, 0.0]}
    B = _budget(terms, ("a", "b"))
    text = claims.attitude_levers(_gyros("a", "b"), B)
    gain_a, gain_b = 1 - math.sqrt(0.96), 1 - math.sqrt(0.64)  # 2.02 %, 20 %
    assert f"{fmt.number(100 * gain_a, 2)} % for the Gyro A and {fmt.number(100 * gain_b, 2)} % for the Gyro B" in text
    assert "nothing but the gyro bias stability" not in text  # b is below 90 %
    assert "for the Gyro B (bias stability 64 %) the initial bias" in text and "makes 36 %" in text
    assert "Gyro A (bias" not in text  # a is above the threshold: not listed among the exceptions
    only = claims.attitude_levers(_gyros("a"), _budget({k: v[:1] for k, v in terms.items()}, ("a",)))
    assert only.endswith("nothing but the gyro bias stability matters here")


def test_pass_terms_against_the_coast_error():
    c3 = SimpleNamespace(coast_integrate=401.0, along={"scale factor": 0.19, "g^2": 0.02}, across_misalignment=0.09,
                         across_gyro_g=0.0, across_attitude={"a": 52.5, "b": 9.44})
    assert claims.pass_terms_against(c3, {"a": "A", "b": "B"}) == "every pass term is smaller than that"
    c3.across_attitude["c"] = 3072.5
    assert claims.pass_terms_against(c3, {"a": "A", "b": "B", "c": "C"}) == (
        "every pass term is smaller than that except the attitude tilt with the C (3072 m/s)")


def test_horizon_source_says_whose_horizon():
    assert claims.horizon_source(30.0, 30.0) == "The memo's horizon, 30 h,"
    assert claims.horizon_source(10.0, 30.0) == "The horizon of `data/scenario.toml`, 10 h (the memo's: 30 h),"


def _p_times_4(tmp: Path) -> Path:
    d = tmp / "data"
    shutil.copytree(ROOT / "data", d)
    p = d / "approach_nav_covariance.csv"
    out = []
    for line in p.read_text(encoding="utf-8").splitlines():
        try:
            out.append(",".join(repr(4.0 * float(c)) for c in line.split(",")))
        except ValueError:
            out.append(line)
    p.write_text("\n".join(out) + "\n", encoding="utf-8")
    s = d / "scenario.toml"
    s.write_text(s.read_text(encoding="utf-8").replace("horizon_h = 30.0", "horizon_h = 10.0", 1), encoding="utf-8")
    return d


@pytest.mark.parametrize("edited", [False, True], ids=["data", "P x 4, 10 h"])
def test_lever_sensitivities_are_the_shares_of_the_worst_axis(tmp_path, edited):
    A = data.load(_p_times_4(tmp_path) if edited else ROOT / "data")
    sens = trade.accel_sensitivity(A)
    B = bud.translation_budget(A, quantity="position")
    worst = int(np.argmax(B.total))
    assert sens.sigma == pytest.approx(math.sqrt(B.total[worst]), rel=1e-12)
    for el, term in ((sens.calibration, bud.CALIBRATION), (sens.stability, bud.BIAS_STABILITY),
                     (sens.approach, bud.INITIAL)):
        assert el == pytest.approx(B.share[B.terms.index(term), worst], rel=1e-5), term
    words = claims.lever(sens)
    assert words.startswith("The approach navigation" if edited else "The calibration")


def test_definiteness_follows_the_sign_of_the_smallest_eigenvalue():
    """Oracle: the sign of the smallest eigenvalue, by hand for three spectra."""
    neg = claims.definiteness([-1.1e-5, 1e-4, 1.0, 4.38], 2, 1e-4)
    assert "is negative" in neg and "not quite positive semi-definite" in neg and "2 of the 4" in neg
    zero = claims.definiteness([0.0, 1e-4, 1.0, 4.38], 2, 1e-4)
    assert "smallest is zero" in zero and "singular but positive semi-definite" in zero
    pos = claims.definiteness([0.5, 1.0, 1.5], 0, float("nan"))
    assert "is positive" in pos and "close to singular" not in pos
    assert claims.correlation_strength(0.987) == "shows a strong correlation."
    assert claims.correlation_strength(-0.95) == "shows a strong correlation."
    assert claims.correlation_strength(0.3).startswith("shows no strong correlation")


def test_drift_limit_words_the_share_of_the_drift_term():
    """Written out by hand: above the 90 % threshold for every gyro the ratio is "close to" sqrt(3)
    = 1.732, otherwise "below" it; the shares are printed as the span of the gyros."""
    close = claims.drift_limit([0.978, 0.996])
    assert close.startswith("close to {math}`\\sqrt 3` = 1.732") and "makes 97.8 to 99.6 %" in close
    below = claims.drift_limit([0.5, 0.99])
    assert below.startswith("below {math}`\\sqrt 3` = 1.732") and "makes 50 to 99 %" in below
    assert claims.drift_limit([0.9]).startswith("below") and "makes 90 %" in claims.drift_limit([0.9])


def test_allan_ratio_lies_between_one_and_the_drift_limit():
    """Oracle: tripling q2 triples the drift term q2 t^3/3 and raises the steady-state terms by
    less (they grow sublinearly in q2), the others unchanged: 1 <= ratio <= sqrt(3) for every
    gyro, nearer sqrt(3) the larger the drift share (chapter 9's claim)."""
    from nav.memo import conventions

    A = data.load(ROOT / "data")
    ratios = conventions.reading_summary(A).gyro_ratio[conventions.ALLAN]
    shares = bud.attitude_budget(A).of(att.BIAS_STABILITY)
    for r, s in zip(ratios, shares):
        assert 1.0 <= r <= math.sqrt(3.0) + 1e-12
        assert r >= math.sqrt(1.0 + 2.0 * s) - 1e-12  # at least the drift term's own growth
