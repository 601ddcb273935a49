"""Errata of the memo, and the registry of every entry (errata, conventions, reading notes).

Each rule is a small function that takes the memo's own assumptions
(``nav.memo.memo_specs.memo_assumptions``: its printed specifications, never
data/, so that a what-if can neither create nor remove an entry) and returns an
:class:`~nav.memo.entry.Entry` (or a list of them, one per gyro; the type, its
:class:`~nav.memo.entry.Quantity` values in SI and the templates are described in
``nav.memo.entry``): its kind (:data:`ERRATUM`, :data:`CONVENTION`,
:data:`READING_NOTE`), where the memo says it, the memo's words, the printed and the
recomputed value, and how the latter is computed. The errata are here, the conventions
in ``nav.memo.convention_notes``, the reading notes in ``nav.memo.reading_notes``;
:data:`RULES` assembles them, in the memo's section order, in this one place (nothing
is registered at import). Claims the book's analysis refutes (:data:`REFUTED`) rest on
the book's own assumptions and live in ``nav.approach.refuted_claims``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np

from nav import units
from nav.data import Assumptions, Gyro
from nav.memo import convention_notes as conventions_, memo_specs, reading_notes as notes_
from nav.memo.entry import (CONVENTION, ERRATUM, READING_NOTE, REFUTED, Entry, GyroPrint, checked,  # noqa: F401
                            gyro_prints, quantities, said, short)
from nav.memo.memo_checks import velocity_formula_check, velocity_formula_unprinted_check
from nav.memo.prints import MEMO, round_sig
from nav.memo.quotations import QUOTES
from nav.model import translation

DIGITS = MEMO.printed_digits

Rule = Callable[[Assumptions], "Entry | list[Entry] | None"]


# --- 2.1: printed q2 digits ---------------------------------------------------

def _spec(p: GyroPrint) -> tuple[float, str]:
    """The specification behind a printed gyro q1 (ARW, rad/sqrt(s)) or q2 (bias stability,
    rad/s), undivided, in SI."""
    g = p.gyro
    if p.sym == "q1":
        return g.arw_deg_per_sqrt_h * units.DEG / math.sqrt(units.HOUR), "rad/√s"
    return g.bias_stability_deg_per_h * units.DEG / units.HOUR, "rad/s"


def gyro_digits(A: Assumptions) -> list[Entry]:
    """Erratum: a printed gyro q1 or q2 whose last printed digit disagrees with its spec."""
    prints = gyro_prints(A)
    n_ok = sum(p.check.reproduced for p in prints)
    out = []
    for p in prints:
        c = p.check
        if c.reproduced:
            continue
        out.append(Entry(
            f"gyro_{p.sym}_digits_{p.gyro.key}", ERRATUM, "2.1",
            f"{short(p.gyro.name)}: last digit of the printed ${p.sym[0]}_{p.sym[1]}$", said(p.key),
            f"<value:{c.digits + 1}> {p.unit}, i.e. <value_round:{c.digits}> to the printed <digits> digits",
            "a slip in the last printed digit: the same conversion reproduces the <n_others> other printed "
            "gyro values to all their digits",
            c.printed, c.computed, c.rel_diff,
            quantities(printed=(c.printed, p.unit), value=(c.computed, p.unit), spec=_spec(p),
                       value_round=(round_sig(c.computed, c.digits), p.unit), gyro=p.gyro.key, digits=c.digits,
                       digits_m1=c.digits - 1, n_others=n_ok),
            (p.key,),
        ))
    return out


# --- 3.2: P(3:6,3:6) --------------------------------------------------------------------

def velocity_block(A: Assumptions) -> Entry:
    """Erratum: P(3:6,3:6) is a 4x4 block containing z; the velocity block is P(4:6,4:6).
    The literal block's largest principal sigma mixes km and km/s (unit "mixed")."""
    Pkm, q = A.approach_nav.P_km, QUOTES["velocity_block"]
    a, b = (int(x) for x in re.findall(r"\d+", q.printed)[:2])
    c, d = MEMO.velocity_block_correct_matlab
    literal = Pkm[translation.matlab_slice(a, b), translation.matlab_slice(a, b)]
    vel = A.approach_nav.P_si[translation.matlab_slice(c, d), translation.matlab_slice(c, d)]
    lit_sig = math.sqrt(float(np.linalg.eigvalsh(literal).max()))
    vel_sig = math.sqrt(float(np.linalg.eigvalsh(vel).max()))
    v = quantities(literal_shape=literal.shape[0], vel_shape=vel.shape[0], literal_sigma=(lit_sig, "mixed"),
                   vel_sigma=(vel_sig, "m/s"), first=a, last=b, first_ok=c, last_ok=d)
    return Entry(
        "velocity_block", ERRATUM, "3.2", "index range of the velocity block", said("velocity_block"),
        "$P(<first>{:}<last>,<first>{:}<last>)$ is <literal_shape>×<literal_shape> and contains $z$; "
        "the velocity block is $P(<first_ok>{:}<last_ok>,<first_ok>{:}<last_ok>)$",
        "its largest principal sigma would be <literal_sigma> (mixed units) instead of <vel_sigma> m/s",
        None, vel_sig, None, v, ("velocity_block",),
    )


# --- 1.2 and 3.2: the velocity formula ------------------------------------------------

def velocity_formula(A: Assumptions) -> Entry:
    """Erratum: section 1.2 announces c22(t) but prints only c11(t), and section 3.2
    propagates velocity with the position formula (1.6): one slip, stated twice."""
    c, x = velocity_formula_check(A), velocity_formula_unprinted_check(A)
    check = quantities(t=(c.t_s, "s"), D1=(c.d1, "m²/s²"), c22_sigma=(c.c22_sigma, "m/s"),
                       literal_sigma=(c.literal_sigma, "mixed"), ratio=(c.ratio, "mixed"),
                       exact_worst_rel=(x.worst_rel, "1"), exact_sigma_max=(x.sigma_max, "m/s"))
    return checked(
        "velocity_formula", ERRATUM, "1.2; 3.2", "the velocity formula: announced, not printed, (1.6) cited",
        ("position_velocity_formula", "velocity_formula"),
        "$c_{22}(t) = c_{22} + 2c_{23}t + c_{33}t^2 + q_1 t + q_2 t^3/3$ (ours; the exact 6×6 velocity to "
        "<exact_worst_rel:2>): <c22_sigma> m/s on the first principal axis at the horizon",
        "(1.6) is the position formula $c_{11}(t)$; with the velocity variance as $c_{11}(0)$ it gives "
        "<literal_sigma:3> (mixed units); the memo names $c_{22}(t)$, uses it, and prints only (1.6)",
        check, "c22_sigma",
    )


RULES: tuple[Rule, ...] = (
    gyro_digits,                    # 2.1
    notes_.micro_g,                 # 2.1; 2.3, 4
    notes_.star_tracker_nea,        # 2.1; 2.3
    notes_.p_units,                 # 2.2
    notes_.p_indefinite,            # 2.2
    velocity_block,                 # 3.2
    velocity_formula,               # 1.2; 3.2
    notes_.figure_3_4,              # 3.3
    conventions_.gyro_q2_interval,  # 2.1
    conventions_.accel_q2,          # 2.1
    conventions_.calibration_estimator,  # 2.1
    notes_.r_units,                 # 1.1
    notes_.rate,                    # 2.1; 2.3
    notes_.printed_gyro_values,     # 2.1
    notes_.same_digits,             # 2.1
    notes_.q0_q1,                   # 2.1
    notes_.symbols,                 # 1.1, 1.2
    notes_.memo_procedure,          # 3.2, 3.3
)
"""Every rule of the registry, in the memo's section order (the order of the tables):
the errata of this module, the conventions (``nav.memo.convention_notes``) and the
reading notes (``nav.memo.reading_notes``)."""


def entries(A: Assumptions, kind: str | None = None) -> list[Entry]:
    """Every entry of :data:`RULES` (of ``kind`` if given), in that order, computed from
    the memo's own assumptions of ``A`` (module docstring)."""
    M = memo_specs.memo_assumptions(A)
    out: list[Entry] = []
    for rule in RULES:
        got = rule(M)
        out.extend([] if got is None else got if isinstance(got, list) else [got])
    return [e for e in out if kind is None or e.kind == kind]


def by_key(entries_: list[Entry]) -> dict[str, Entry]:
    """Entries by their key."""
    return {e.key: e for e in entries_}


def errata(A: Assumptions) -> list[Entry]:
    """The entries of kind erratum (section order)."""
    return entries(A, ERRATUM)


def reading_notes(A: Assumptions) -> list[Entry]:
    """The entries of kind reading note (section order)."""
    return entries(A, READING_NOTE)


@dataclass(frozen=True)
class Registry:
    """The registry of a set of assumptions as the errata chapter quotes it.

    ``assumptions``: those given (the chapter gives the memo's own,
    ``memo_specs.memo_assumptions``); ``entries``: every entry of :data:`RULES`, in that
    order (``entries``); besides them, the entries and records the chapter's prose quotes:
    ``slip``, the first printed gyro q2 whose last digit slips (``gyro_digits``), and its
    gyro; ``intervals``, the intervals implied by the printed gyro q2
    (``convention_notes.implied_intervals``), with their example entry and its gyro;
    ``same_digits``, the first gyro q1 and q2 printed with the same digits
    (``reading_notes.same_digits``), with its q1 and q2 gyros. Each is None without one."""

    assumptions: Assumptions
    entries: tuple[Entry, ...]
    slip: Entry | None
    slip_gyro: Gyro | None
    intervals: conventions_.ImpliedIntervals | None
    interval_example: Entry | None
    interval_gyro: Gyro | None
    same_digits: Entry | None
    same_digits_gyro_q1: Gyro | None
    same_digits_gyro_q2: Gyro | None


def registry(A: Assumptions) -> Registry:
    """``Registry`` of ``A`` (module docstring; the values of its entries are SI ``Quantity``)."""
    first = lambda items: items[0] if items else None  # noqa: E731
    gyro = lambda entry, name: A.gyro(entry.values[name]) if entry else None  # noqa: E731
    slip = first([e for e in gyro_digits(A) if e.key.startswith("gyro_q2_digits_")])
    intervals = conventions_.implied_intervals(A)
    example = intervals.example if intervals else None
    digits = first(notes_.same_digits(A))
    return Registry(A, tuple(entries(A)), slip, gyro(slip, "gyro"), intervals, example, gyro(example, "gyro"),
                    digits, gyro(digits, "gyro_q1"), gyro(digits, "gyro_q2"))

