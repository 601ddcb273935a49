"""The numbers the errata chapter quotes, glued under the keys its prose uses.

The chapter makes one call, ``G = errata_glue.publish(C, registry, refuted, changes)``
with the results it computed through ``C.run``: the errata registry of the memo's own
assumptions (``nav.memo.errata.registry``: the entries of ``nav.memo.errata``,
``nav.memo.convention_notes`` and ``nav.memo.reading_notes``, typed, SI), the claims the
book refutes and the changes of data/. Every number and text the prose of
``book/ch6_errata.md`` quotes from them is glued through the chapter helper from the
table :data:`NUMS` (prose key -> where the value lives, display unit, significant
digits), so that the chapter holds no glue call of its own per value. ``G`` holds the
entries by kind for the tables. Nothing here computes: the values are read off the
results (a "|field" is shown as its magnitude).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from nav import data, units
from nav.memo import errata
from nav.memo.entry import Quantity
from . import fmt


def _g(source: str, unit: str, digits: int, **fields: str) -> dict[str, tuple]:
    """key -> (source, field, unit, digits) for each ``key=field``."""
    return {key: (source, field, unit, digits) for key, field in fields.items()}


# A source is an entry key of the registry or a name of ``_sources``; a field a name of
# ``entry.values`` (a Quantity in SI) or an attribute, "|field" its absolute value; the unit
# is the display unit (``fmt``) the SI value is printed in.
NUMS: dict[str, tuple] = {
    **_g("star_tracker_nea", "µrad", 4, st_nea="nea", st_general="printed"),
    **_g("star_tracker_nea", "Hz", 4, st_rate="rate", st_memo_rate="memo_rate"),
    **_g("star_tracker_nea", "s", 4, delta="delta"),
    **_g("star_tracker_nea", "µrad", 1, st_one_digit="nea_one_digit"),
    **_g("star_tracker_nea", "%", 2, st_rel_pct="|rel_diff", st_worst_pct="worst_effect",
        st_nea_only_pct="nea_only_worst"),
    **_g("velocity_block", "", 4, vb_n="literal_shape", vb_first="first", vb_m="vel_shape",
        vb_lit_sig="literal_sigma"),
    **_g("velocity_block", "m/s", 4, vb_vel_sig="vel_sigma"),
    **_g("velocity_formula", "m/s", 4, vf_c22="c22_sigma"),
    **_g("velocity_formula", "", 3, vf_lit="literal_sigma", vf_ratio="ratio"),
    **_g("velocity_formula", "", 1, vu_worst="exact_worst_rel"),
    **_g("figure_3_4", "%", 2, f34_worst_pct="worst_rel"),
    **_g("slip", "deg/h", 4, slip_spec="spec"),
    **_g("slip_gyro", "", 4, slip_div="bias_stability_sigma_divisor"),
    **_g("slip", "rad²/s³", 5, slip_printed="printed_value", slip_computed="computed_value"),
    **_g("slip", "rad²/s³", 6, slip_computed6="computed_value"),
    **_g("slip", "", 3, slip_rel="rel_diff"),
    **_g("slip", "", 4, slip_others="n_others"),
    **_g("intervals", "h", 5, iv_T_min="t_min", iv_T_max="t_max"),
    **_g("iv", "deg/h", 4, iv_spec="sigma_b"),
    **_g("iv", "rad/s", 4, iv_sb="sigma_b"),
    **_g("iv", "rad²/s²", 4, iv_sb2="sigma_b2"),
    **_g("iv", "rad²/s³", errata.DIGITS, iv_q2="printed_value"),
    **_g("iv", "s", 6, iv_T_s="implied_T"),
    **_g("accel_q2", "memo milli-g", 4, aq_spec="spec"),
    **_g("accelerometer", "", 4, aq_div="bias_stability_sigma_divisor"),
    **_g("accelerometer", "m/s", 4, ce_quant="velocity_quantization_m_per_s_per_count",
        ce_sv="read_noise_sigma_m_per_s"),
    **_g("accelerometer", "s", 4, ce_window="bias_calibration_window_s"),
    **_g("accelerometer", "m/s²", 4, ce_g="gravity_m_per_s2"),
    **_g("accelerometer", "m²/s", 4, rn_q0="q0"),
    **_g("accel_q2", "", 4, aq_months="months", aq_hits="n_hits"),
    **_g("accel_q2", "m²/s⁵", 4, aq_printed="printed_value"),
    **_g("accel_q2", "m/s²", 4, aq_g="g"),
    **_g("accel_q2", "day", 4, aq_month="month"),
    **_g("accel_q2", "m²/s⁵", 5, aq_q2="q2", aq_std="q2_standard", aq_mix1="q2_g_std_month", aq_mix2="q2_g0_month"),
    **_g("accel_q2", "m/s²", 6, aq_g0="g0"),
    **_g("accel_q2", "day", 6, aq_std_month="std_month"),
    **_g("accel_q2", "%", 2, aq_std_pct="|std_rel"),
    **_g("calibration_estimator", "memo µg", 3, ce_one="one_count", ce_two="two_residuals",
        ce_single="one_residual", ce_both="endpoints_with_read_noise"),
    **_g("calibration_estimator", "memo µg", 2, ce_read="read"),
    **_g("calibration_estimator", "km", 4, ce_pos_one="one_count_pos_max", ce_pos_two="two_residuals_pos_max",
        ce_pos_both="endpoints_with_read_noise_pos_max"),
    **_g("micro_g", "m/s²", 4, ug_sqrt="sqrt_c33", ug_g="g"),
    **_g("micro_g", "memo µg", 4, ug_printed="printed_value"),
    **_g("micro_g", "memo µg", 3, ug_ug="sqrt_c33"),
    **_g("micro_g", "%", 2, ug_rel_pct="|rel_diff"),
    **_g("p_units", "km²", 5, pu_p11="p11"),
    **_g("p_units", "km²/s²", 5, pu_p44="p44"),
    **_g("p_units", "km", 4, pu_sx="sigma_x"),
    **_g("p_units", "m/s", 4, pu_svx="sigma_vx"),
    **_g("p_indefinite", "", 4, pi_below="n_below", pi_neg="n_negative"),
    **_g("p_indefinite", "", 1, pi_thresh="threshold"),
    **_g("p_indefinite", "", 2, pi_min="min_corr_eig", pi_inflated="min_corr_eig_inflated",
        pi_halfunit="max_variance_half_unit_rel"),
    **_g("star_tracker", "rad²·s", 4, rn_r="r"),
    **_g("r_units", "%", 2, rn_p11_pct="worst_p11_rel"),
    **_g("q0_q1", "", 2, rn_q0_share="q0_share"),
    **_g("q0_q1", "m", 2, rn_q0_sigma="q0_sigma"),
    **_g("q0_q1", "m/s/√h", 2, rn_vrw="vrw"),
    **_g("q0_q1", "m/s", 2, rn_vrw_vel="vrw_vel"),
    **_g("q0_q1", "km", 2, rn_vrw_pos="vrw_pos"),
    **_g("q0_q1", "%", 1, rn_vrw_vel_pct="vrw_vel_rel", rn_vrw_pos_pct="vrw_pos_rel"),
    **_g("symbols", "", 2, rn_ident="rel_diff"),
    **_g("memo_procedure", "%", 2, rn_mp_0="worst_t0"),
    **_g("memo_procedure", "%", 3, rn_mp_h="worst_horizon"),
    **_g("memo_procedure", "%", 2, rn_imu_position_axes_y_pct="imu_position_axes_y_rel",
        rn_imu_position_axes_z_pct="imu_position_axes_z_rel"),
    **_g("memo_procedure", "km", 3, rn_pa0_x="perfect_position_axes_x", rn_pa0_y="perfect_position_axes_y",
        rn_pa0_z="perfect_position_axes_z", rn_ex0_x="perfect_exact_x", rn_ex0_y="perfect_exact_y",
        rn_ex0_z="perfect_exact_z"),
    **_g("same_digits", "s²", 12, rn_ratio="ratio"),
    **_g("same_digits", "rad²/s", 5, rn_q1p="p1"),
    **_g("same_digits", "rad²/s³", 5, rn_q2p="p2"),
    **_g("figure_3_4_achievable", "km", 3, rc34_floor="floor", rc34_perfect="perfect"),
    **_g("figure_3_4_achievable", "deg", 3, rc34_floor_gamma="floor_gamma", rc34_perfect_gamma="perfect_gamma"),
    **_g("figure_3_4_achievable", "%", 2, rc34_excess="rel_diff"),
    **_g("comment_4", "km", 3, rc4_T="pos_T", rc4_T_free="pos_T_free"),
    **_g("comment_4", "", 3, rc4_T_ratio="pos_T_ratio", rc4_N_ratio="pos_N_ratio", rc4_R_ratio="pos_R_ratio",
        rc4_vR_ratio="vel_R_ratio"),
    **_g("comment_4", "", 2, rc4_cycles="cycles"),
}
"""Every number of the errata chapter's prose: key -> (source, field, display unit, digits)."""


@dataclass(frozen=True)
class ErrataGlue:
    """The entries by kind (key -> entry), in registry order, for the chapter's tables,
    and where data/ departs from the memo (``nav.memo.memo_specs.data_changes``)."""

    errata: dict[str, Any]
    conventions: dict[str, Any]
    notes: dict[str, Any]
    refuted: dict[str, Any]
    changes: tuple[Any, ...]


def _sources(R: Any, by_key: dict[str, Any]) -> dict[str, Any]:
    """Named places a glued value is read from, besides the entries by key: the parts
    of the registry ``R`` (``nav.memo.errata.Registry``) and the records of its assumptions."""
    A = R.assumptions
    return {**by_key, "slip": R.slip, "slip_gyro": R.slip_gyro, "intervals": R.intervals, "iv": R.interval_example,
            "iv_gyro": R.interval_gyro, "same_digits": R.same_digits, "accelerometer": A.accelerometer,
            "star_tracker": A.star_tracker}


def _value(sources: dict[str, Any], source: str, field: str) -> Any:
    """``field`` of ``sources[source]`` in SI (None when the source is absent)."""
    absolute, field = field.startswith("|"), field.lstrip("|")
    obj = sources[source]
    if obj is None:
        return None
    values = getattr(obj, "values", None)
    value = values[field] if isinstance(values, Mapping) and field in values else getattr(obj, field)
    value = value.value if isinstance(value, Quantity) else value
    return abs(value) if absolute else value


def _texts(R: Any, s: dict[str, Any]) -> dict[str, str]:
    """The texts (names, index ranges) the prose quotes."""
    vb, dig = s["velocity_block"].values, R.same_digits
    rng = "P({0}:{1},{0}:{1})"
    name = lambda g: fmt.short_name(g.name) if g else fmt.DASH  # noqa: E731
    return {"vb_lit": rng.format(vb["first"], vb["last"]), "vb_ok": rng.format(vb["first_ok"], vb["last_ok"]),
            "f34_axis": s["figure_3_4"].values["worst_axis"], "slip_name": name(R.slip_gyro),
            "iv_name": fmt.short_name(R.interval_gyro.name),
            "rn_q1_name": name(R.same_digits_gyro_q1) if dig else fmt.DASH,
            "rn_q2_name": name(R.same_digits_gyro_q2) if dig else fmt.DASH}


def publish(C: Any, registry: Any, refuted: list[Any], changes: tuple[Any, ...]) -> ErrataGlue:
    """Glue every number and text of :data:`NUMS` and the counts through ``C``: the
    entries of ``registry`` (``nav.memo.errata.registry`` of the memo's own assumptions),
    the ``refuted`` claims (``nav.approach.refuted_claims``) and the ``changes`` of data/
    (``nav.memo.memo_specs.data_changes``)."""
    A, every = registry.assumptions, registry.entries
    by_key = {e.key: e for e in [*every, *refuted]}
    g = ErrataGlue(*({e.key: e for e in every if e.kind == k}
                     for k in (errata.ERRATUM, errata.CONVENTION, errata.READING_NOTE)),
                   {e.key: e for e in refuted}, tuple(changes))
    s = _sources(registry, by_key)
    C.num("horizon_h", A.scenario.horizon_s, "h", 3)
    C.nums({"n_errata": len(g.errata), "n_conventions": len(g.conventions), "n_notes": len(g.notes),
            "n_refuted": len(g.refuted), "n_changes": len(g.changes),
            "digits": errata.DIGITS, "digits_m1": errata.DIGITS - 1})
    C.num("hour_s", units.HOUR, "s")
    C.num("pi_tol", data.PSD_TOLERANCE)
    for key, (source, field, unit, digits) in NUMS.items():
        C.num(key, _value(s, source, field), unit, digits)
    for key, text in _texts(registry, s).items():
        C.text(key, text)
    return g
