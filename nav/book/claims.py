"""Sentences that compare computed values, generated from the values (issue 23).

A chapter sentence that says which term is the largest, which lever counts or
whether one error is smaller than another must stay true for every accepted
``data/``: these functions choose the wording from the numbers and print the
numbers beside it (``nav.book.fmt.number``). Each returns a MyST phrase for
``C.text``; none computes physics (the values come from ``nav`` results).
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from nav.model import attitude as att
from nav.model import budget as bud
from . import fmt, labels

TRANSLATION_SOURCES = {
    bud.INITIAL: "the approach-navigation error at separation",
    bud.CALIBRATION: "the accelerometer bias left by the in-flight calibration",
    bud.BIAS_STABILITY: "the accelerometer bias instability",
    bud.READ_NOISE: "the velocity read noise",
    bud.VELOCITY_RANDOM_WALK: "the velocity random walk",
}
"""Prose names of the translation budget terms (``nav.model.budget``)."""

ATTITUDE_SHARE_FOR_BIAS_ONLY = 0.9
"""Chapter 7's threshold: when the bias stability makes more than this share of
every gyro's attitude variance, improving anything else lowers the 1-sigma by at
most 1 - sqrt(0.9) = 5.1 % (the other terms are non-negative)."""


def _pct(share: float, digits: int = 3) -> str:
    return fmt.number(100.0 * share, digits)


def leading_terms(B: Any, words: Mapping[str, str] = TRANSLATION_SOURCES, digits: int = 3) -> str:
    """The largest term of each column of a ``nav.model.budget.Budget`` (a memo-frame
    axis), columns with the same largest term grouped, with its share: "the A on every
    axis (77.5 to 88.1 %)", "the A on x and z (50.2 and 58.8 %) and the B on y (85.8 %)"."""
    groups: dict[str, list[int]] = {}
    for j, column in enumerate(B.columns):
        groups.setdefault(B.largest(column), []).append(j)

    def shares(term: str, cols: list[int]) -> list[float]:
        return [float(B.share[B.terms.index(term), j]) for j in cols]

    if len(groups) == 1:
        (term, cols), = groups.items()
        s = shares(term, cols)
        lo, hi = _pct(min(s), digits), _pct(max(s), digits)
        return f"{words[term]} on every axis ({lo} %)" if lo == hi else f"{words[term]} on every axis ({lo} to {hi} %)"
    return fmt.series(
        f"{words[term]} on {fmt.series(B.columns[j] for j in cols)} ({fmt.series(_pct(s, digits) for s in shares(term, cols))} %)"
        for term, cols in groups.items())


def leads_everywhere(term: str, *budgets: Any) -> bool:
    """True when ``term`` is the largest term in every column of every budget."""
    return all(B.largest(c) == term for B in budgets for c in B.columns)


def crossings(times_s: Sequence[float | None], names: Sequence[str], unit: str = "h", digits: int = 2,
              never: str = "not before the horizon") -> str:
    """When a term overtakes another, per column: "after 4.73 h on x, 12.5 h on y and
    4.59 h on z"; a column without a crossing (None) is named with ``never``."""
    crossed = [f"{fmt.number(fmt.to_unit(t, unit), digits)} {unit} on {n}" for t, n in zip(times_s, names)
               if t is not None]
    missing = [n for t, n in zip(times_s, names) if t is None]
    if not crossed:
        return f"{never} on any axis"
    text = f"after {fmt.series(crossed)}"
    return f"{text}, and {never} on {fmt.series(missing)}" if missing else text


def attitude_levers(A: Any, B: Any, threshold: float = ATTITUDE_SHARE_FOR_BIAS_ONLY) -> str:
    """Chapter 7's attitude conclusion from the budget ``B`` at the horizon (columns
    the gyros of ``A``): by how much improving everything but the bias stability could
    at most lower each gyro's 1-sigma (1 - sqrt(share of q2 t^3/3)), then whether
    the bias stability alone matters (its share above ``threshold`` for every gyro)
    or, for each gyro below it, which other term is the largest and its share."""
    q2 = B.of(att.BIAS_STABILITY)
    gains = fmt.series(f"{fmt.number(100.0 * (1.0 - math.sqrt(float(s))), 2)} % for the {fmt.short_name(g.name)}"
                       for g, s in zip(A.gyros, q2))
    head = ("Improving everything but the bias stability (the star tracker, its update rate, the ARW) "
            f"could lower the attitude 1-sigma at the horizon by at most {gains}")
    if min(q2) > threshold:
        return f"{head}: nothing but the gyro bias stability matters here"
    rest = []
    for j, g in enumerate(A.gyros):
        if q2[j] > threshold:
            continue
        others = [k for k in B.terms if k != att.BIAS_STABILITY]
        k = max(others, key=lambda term: B.share[B.terms.index(term), j])
        rest.append(f"for the {fmt.short_name(g.name)} (bias stability {_pct(q2[j])} %) the "
                    f"{labels.ATTITUDE_TERMS[k]} makes {_pct(B.share[B.terms.index(k), j])} %")
    return (f"{head}. Where the bias stability makes {_pct(threshold, 2)} % of the variance or less, "
            f"another term counts as well: {fmt.series(rest)}")


def drift_limit(q2_shares: Sequence[float], threshold: float = ATTITUDE_SHARE_FOR_BIAS_ONLY) -> str:
    """Chapter 9's reason for the attitude ratio of the Allan reading (q2 tripled): were the
    drift term q2 t^3/3 all of the variance, the 1-sigma would grow by sqrt(3); its shares of
    the variance at the horizon (``q2_shares``, one per gyro) say how close the ratio comes:
    "close to sqrt(3) = 1.732 ..." when every share is above ``threshold``, else "below"."""
    lo, hi = _pct(min(q2_shares)), _pct(max(q2_shares))
    span = lo if lo == hi else f"{lo} to {hi}"
    root3 = f"{{math}}`\\sqrt 3` = {fmt.number(math.sqrt(3.0), 4)}"
    near = "close to" if min(q2_shares) > threshold else "below"
    return (f"{near} {root3}, the growth of a drift term alone; the drift term makes {span} % of the "
            "attitude variance at the horizon")


def pass_terms_against(c3: Any, names: Mapping[str, str], unit: str = "m/s", digits: int = 3) -> str:
    """Comment 3: how the pass terms (``nav.approach.entry_trades.Comment3Summary``)
    compare with the IMU-only velocity error of the memo's coast (``coast_integrate``):
    "every pass term is smaller than that", or which attitude tilts (per gyro key,
    named by ``names``) are larger, with their values."""
    bound = c3.coast_integrate
    others = [*c3.along.values(), c3.across_misalignment, c3.across_gyro_g]
    larger = [k for k, v in c3.across_attitude.items() if v >= bound]
    if not larger and max(others) < bound:
        return "every pass term is smaller than that"
    if max(others) >= bound:
        return "some pass terms are larger than that"
    tilts = fmt.series(f"the {names[k]} ({fmt.number(c3.across_attitude[k], digits)} {unit})" for k in larger)
    return f"every pass term is smaller than that except the attitude tilt with {tilts}"


def lever(sens: Any, digits: int = 2) -> str:
    """Chapter 8's position lever: the specification with the largest logarithmic
    sensitivity of the worst-axis position 1-sigma (``nav.studies.trade.AccelSensitivity``:
    calibration accuracy, bias stability, approach-navigation sigmas)."""
    el = {"the calibration": sens.calibration, "the bias stability": sens.stability,
          "the approach navigation": sens.approach}
    name = max(el, key=el.get)
    return f"{name[0].upper()}{name[1:]} is the lever (the largest of the three sensitivities, {fmt.number(el[name], digits)})"


def horizon_source(horizon_h: float, memo_h: float, digits: int = 6) -> str:
    """Whose horizon the data's is: "The memo's horizon, 30 h," when ``data/`` keeps it,
    else "The horizon of `data/scenario.toml`, 10 h (the memo's: 30 h),"."""
    h = fmt.number(horizon_h, digits)
    if horizon_h == memo_h:
        return f"The memo's horizon, {h} h,"
    return f"The horizon of `data/scenario.toml`, {h} h (the memo's: {fmt.number(memo_h, digits)} h),"


STRONG_CORRELATION = 0.9
"""|rho| from which chapter 2 calls two errors strongly correlated (assumed wording)."""


def correlation_strength(rho: float) -> str:
    """The end of chapter 2's sentence on the y-z correlation coefficient of P: "shows a
    strong correlation." when |rho| is at least ``STRONG_CORRELATION``, else that it does not."""
    if abs(rho) >= STRONG_CORRELATION:
        return "shows a strong correlation."
    return f"shows no strong correlation (its magnitude is below {fmt.number(STRONG_CORRELATION)})."


def definiteness(eigenvalues: Sequence[float], n_small: int, small_max: float, digits: int = 2) -> str:
    """Chapter 2's sentences on the eigenvalues of P's correlation matrix (ascending):
    how many are near zero, and whether the smallest is negative (P as printed not
    positive semi-definite), zero (singular) or positive (positive definite)."""
    ev = [float(e) for e in eigenvalues]
    lo, hi = ev[0], fmt.number(ev[-1], 3)
    near = (f"In fact the matrix is close to singular. The eigenvalues of its correlation matrix range up to "
            f"{hi}, but {n_small} of the {len(ev)} are no larger than {fmt.number(small_max, digits)}"
            if n_small else f"The eigenvalues of its correlation matrix range up to {hi}")
    if lo < 0:
        return (f"{near}, and the smallest, {fmt.number(lo, digits)}, is negative. As printed, {{math}}`P` is "
                "therefore not quite positive semi-definite: the rounding of its entries is enough to push a "
                "near-zero eigenvalue below zero.")
    if lo == 0:
        return (f"{near}, and the smallest is zero: {{math}}`P` is singular but positive semi-definite (a "
                "component known exactly has a zero row and column).")
    return f"{near}, and the smallest, {fmt.number(lo, digits)}, is positive: {{math}}`P` is positive definite."
