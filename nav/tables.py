"""Tables for the book: a DataFrame rendered as a real MyST table.

Jupyter Book 1 prints a DataFrame as a monospace dump in the PDF. A chapter
instead displays :func:`myst_table`, whose only rich output is MyST Markdown:
myst-nb parses it into a docutils table, so the HTML gets an HTML table and
the PDF a LaTeX table, both numbered, captioned and referable by ``name``.
"""

from __future__ import annotations

import math
from typing import Callable

import pandas as pd

Formatter = Callable[[object], str]


def fmt_sig(value: object, digits: int = 4) -> str:
    """Format a number to ``digits`` significant digits (plain or e-notation)."""
    if isinstance(value, str):
        return value
    x = float(value)  # type: ignore[arg-type]
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if -3 <= exponent < 6:
        decimals = max(digits - 1 - exponent, 0)
        return f"{x:.{decimals}f}"
    return f"{x:.{digits - 1}e}"


def _cell(text: str) -> str:
    return text.replace("|", r"\|").replace("\n", " ")


class MystTable:
    """Display object whose rich representation is a MyST ``table`` directive."""

    def __init__(self, markdown: str, plain: str) -> None:
        self.markdown = markdown
        self.plain = plain

    def _repr_markdown_(self) -> str:
        return self.markdown

    def __repr__(self) -> str:
        return self.plain


def myst_table(
    df: pd.DataFrame,
    caption: str,
    name: str,
    *,
    formatter: Formatter = fmt_sig,
    index: bool = True,
    index_header: str = "",
    align: str = "right",
    widths: str | None = None,
    label_width: int | None = None,
) -> MystTable:
    """Render ``df`` as a numbered MyST table with ``caption`` and label ``name``.

    Numbers are formatted by ``formatter`` (4 significant digits by default);
    strings pass through. Column names and index labels may contain MyST
    inline markup such as ``{math}`` roles. ``widths`` (e.g. "16 21 21 21 21")
    sets relative column widths, which the PDF honours; ``label_width=N``
    instead gives the label column N % and shares the rest equally, so the
    table still fits when data/ adds a column (a third gyro, say).
    """
    if label_width is not None:
        n = len(df.columns)
        rest = (100 - label_width) / max(n, 1)
        widths = " ".join([str(label_width)] + [f"{rest:.0f}"] * n)
    headers = ([index_header] if index else []) + [str(c) for c in df.columns]
    rows = []
    for label, row in df.iterrows():
        cells = [formatter(v) for v in row.tolist()]
        rows.append(([str(label)] if index else []) + cells)
    aligns = (["left"] if index else []) + [align] * len(df.columns)
    sep = {"left": ":---", "right": "---:", "center": ":---:"}
    lines = [
        "| " + " | ".join(_cell(h) for h in headers) + " |",
        "| " + " | ".join(sep[a] for a in aligns) + " |",
    ]
    lines += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in rows]
    # A backtick fence may not carry backticks in its info string (CommonMark),
    # so a caption with MyST roles ({eq}`...`) needs a colon fence.
    fence = ":::::" if "`" in caption else "````"
    markdown = "\n".join(
        [f"{fence}{{table}} {caption}", f":name: {name}", ":align: center"]
        + ([f":widths: {widths}"] if widths else [])
        + [""]
        + lines
        + [fence]
    )
    return MystTable(markdown, df.to_string())


# ==========================================================================
# Number formatting for MyST (prose glue and table cells)
# ==========================================================================
def sci_parts(value: float, digits: int = 4) -> tuple[str, int]:
    """Mantissa string and exponent of ``value`` to ``digits`` significant digits."""
    x = float(value)
    if x == 0.0:
        return "0", 0
    text = f"{x:.{digits - 1}e}"
    mantissa, exponent = text.split("e")
    return mantissa, int(exponent)


def sci_md(value: object, digits: int = 4) -> str:
    """``value`` as MyST Markdown: plain for moderate magnitudes, else a
    ``{math}`` role m x 10^e. Strings pass through unchanged."""
    if isinstance(value, str):
        return value
    x = float(value)  # type: ignore[arg-type]
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return "0"
    exponent = math.floor(math.log10(abs(x)))
    if -3 <= exponent < 5:
        return fmt_sig(x, digits)
    mantissa, exponent = sci_parts(x, digits)
    # braces: LaTeX must not break the line at the \times
    return f"{{math}}`{{{mantissa}\\times 10^{{{exponent}}}}}`"


def sci_latex(value: float, digits: int = 4) -> str:
    """``value`` as a LaTeX math fragment m\\times 10^{e} (or plain)."""
    x = float(value)
    exponent = math.floor(math.log10(abs(x))) if x != 0.0 else 0
    if -3 <= exponent < 5:
        return fmt_sig(x, digits)
    mantissa, exponent = sci_parts(x, digits)
    return f"{mantissa}\\times 10^{{{exponent}}}"


class MystMarkdown:
    """Display object whose rich representation is MyST Markdown (a block)."""

    def __init__(self, markdown: str, plain: str = "") -> None:
        self.markdown = markdown
        self.plain = plain or markdown

    def _repr_markdown_(self) -> str:
        return self.markdown

    def __repr__(self) -> str:
        return self.plain


def math_block(latex: str, label: str) -> MystMarkdown:
    """A numbered, referable display equation (MyST ``{math}`` directive)."""
    fence = "```"
    return MystMarkdown(f"{fence}{{math}}\n:label: {label}\n\n{latex}\n{fence}", latex)


def memo_e(value: float, digits: int = 5) -> str:
    """``value`` in the memo's e-notation as LaTeX math, e.g. -5.0078\\mathrm{e}{-2}."""
    mantissa, exponent = sci_parts(value, digits)
    if exponent == 0:
        return mantissa
    return f"{mantissa}\\mathrm{{e}}{{{exponent}}}"


def covariance_bmatrix(P: "object", symbol: str = "P", digits: int = 5) -> str:
    """LaTeX ``symbol = \\begin{bmatrix} .. \\end{bmatrix}`` of a square matrix."""
    rows = [" & ".join(memo_e(v, digits) for v in row) for row in P]  # type: ignore[attr-defined]
    body = " \\\\\n".join(rows)
    return f"{symbol} = \\begin{{bmatrix}}\n{body}\n\\end{{bmatrix}}"


# ==========================================================================
# Tables of the memo chapters
# ==========================================================================
AXES = ("x", "y", "z")
KM = 1000.0
DEG_PER_RAD = 180.0 / math.pi
TRANSLATION_ROWS = AXES + ("principal 1", "principal 2", "principal 3", "RSS")
"""Row labels of the position / velocity tables (memo frame, principal axes, RSS)."""

CASES = (
    ("with_imu", "with IMU"),
    ("memo_procedure", "memo procedure"),
    ("perfect_imu", "perfect IMU"),
)
"""Keys of ``horizon_results()["translation"]`` and their column titles."""


def short_name(name: str) -> str:
    """'Honeywell MIMU (RLG GG1320)' -> 'Honeywell MIMU'."""
    return name.split(" (")[0].strip()


def _translation_column(case: dict, quantity: str, scale: float) -> list[float]:
    if quantity == "position":
        axes, principal, total = case["position_m"], case["position_principal_m"], case["position_rss_m"]
    else:
        axes = case["velocity_m_per_s"]
        principal = case["velocity_principal_m_per_s"]
        total = case["velocity_rss_m_per_s"]
    values = [axes[a] for a in AXES] + list(principal) + [total]
    return [v / scale for v in values]


def attitude_table(results: dict) -> pd.DataFrame:
    """Attitude 1-sigma per axis at the horizon, one row per gyro (rad, deg)."""
    rows = {
        r["name"]: {"1-sigma (rad)": r["sigma_rad"], "1-sigma (deg)": r["sigma_deg"]}
        for r in results["attitude"].values()
    }
    return pd.DataFrame.from_dict(rows, orient="index")


def translation_table(results: dict, quantity: str) -> pd.DataFrame:
    """Position (km) or velocity (m/s) 1-sigma at the horizon.

    Rows: memo-frame axes x, y, z, the principal axes (descending) and the RSS
    of x, y, z. Columns: exact propagation with the IMU, the memo's section 3.2
    procedure, and the perfect-IMU case (Figure 3.4).
    """
    if quantity not in ("position", "velocity"):
        raise ValueError(f"quantity must be 'position' or 'velocity', got {quantity!r}")
    scale, unit = (KM, "km") if quantity == "position" else (1.0, "m/s")
    tr = results["translation"]
    data = {
        f"{title} ({unit})": _translation_column(tr[key], quantity, scale) for key, title in CASES
    }
    return pd.DataFrame(data, index=list(TRANSLATION_ROWS))


def position_table(results: dict) -> pd.DataFrame:
    """``translation_table`` for position (km)."""
    return translation_table(results, "position")


def velocity_table(results: dict) -> pd.DataFrame:
    """``translation_table`` for velocity (m/s)."""
    return translation_table(results, "velocity")


def horizon_summary_table(results: dict) -> pd.DataFrame:
    """The headline 1-sigma errors at the horizon, exact propagation with the IMU.

    Rows: attitude per gyro (rad and deg), position x, y, z, RSS (km),
    velocity x, y, z, RSS (m/s). Columns: '1-sigma', 'unit'.
    """
    rows: list[tuple[str, float, str]] = []
    for r in results["attitude"].values():
        label = f"Attitude, per axis, {short_name(r['name'])}"
        rows.append((label, r["sigma_rad"], "rad"))
        rows.append((label, r["sigma_deg"], "deg"))
    w = results["translation"]["with_imu"]
    for a in AXES:
        rows.append((f"Position, {a}", w["position_m"][a] / KM, "km"))
    rows.append(("Position, RSS", w["position_rss_m"] / KM, "km"))
    for a in AXES:
        rows.append((f"Velocity, {a}", w["velocity_m_per_s"][a], "m/s"))
    rows.append(("Velocity, RSS", w["velocity_rss_m_per_s"], "m/s"))
    return pd.DataFrame(
        {"1-sigma": [v for _, v, _ in rows], "unit": [u for _, _, u in rows]},
        index=[label for label, _, _ in rows],
    )


def steady_state_table(results: dict) -> pd.DataFrame:
    """Filter steady state at separation per gyro, eqs. (1.2)-(1.5).

    Rows are quantities (MyST math labels with units), columns the gyros'
    short names; values are floats.
    """
    r = results["parameters"]["star_tracker"]["r_rad2_s"]
    cols = {}
    for g in results["parameters"]["gyros"].values():
        ell = math.sqrt(g["q1_rad2_per_s"] + 2.0 * g["p12_rad2_per_s"])
        cols[short_name(g["name"])] = [
            r,
            g["q1_rad2_per_s"],
            g["q2_rad2_per_s3"],
            ell,
            g["p11_rad2"],
            g["p12_rad2_per_s"],
            g["p22_rad2_per_s2"],
            math.sqrt(g["p11_rad2"]) / 1e-6,
            math.sqrt(g["p22_rad2_per_s2"]) * DEG_PER_RAD * 3600.0,
        ]
    index = [
        r"{math}`r` ({math}`\mathrm{rad^2\,s}`)",
        r"{math}`q_1` ({math}`\mathrm{rad^2/s}`)",
        r"{math}`q_2` ({math}`\mathrm{rad^2/s^3}`)",
        r"{math}`\ell` ({math}`\mathrm{rad/\sqrt{s}}`)",
        r"{math}`p_{11}(0)` ({math}`\mathrm{rad^2}`)",
        r"{math}`p_{12}(0)` ({math}`\mathrm{rad^2/s}`)",
        r"{math}`p_{22}(0)` ({math}`\mathrm{rad^2/s^2}`)",
        r"{math}`\sqrt{p_{11}(0)}` ({math}`\mu\mathrm{rad}`)",
        r"{math}`\sqrt{p_{22}(0)}` (deg/h)",
    ]
    return pd.DataFrame(cols, index=index)


# --------------------------------------------------------------------------
# hardware tables (chapter 2): functions of the loaded assumptions
# --------------------------------------------------------------------------
MEMO_COLUMNS = ("datasheet", "divisor", "1-sigma", "parameter", "computed", "memo")
NOT_PRINTED = "(formula only)"
NOT_GIVEN = "—"
HARDWARE_DIGITS = 5
"""Significant digits of derived parameters in the hardware tables (the memo prints 5)."""


def spec_md(value: float, unit: str = "") -> str:
    """A datasheet value as written in ``data/`` (shortest form) with its unit."""
    text = f"{float(value):g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{{math}}`{mantissa}\\times 10^{{{int(exponent)}}}`"
    return f"{text} {unit}".strip()


def _sigma_md(value: float, digits: int = 4) -> str:
    """A 1-sigma spec value: plain decimals down to 1e-4 (narrow table cells),
    else as ``sci_md``."""
    x = float(value)
    if x != 0.0 and 1e-4 <= abs(x) < 1e-3:
        exponent = math.floor(math.log10(abs(x)))
        return f"{x:.{digits - 1 - exponent}f}"
    return sci_md(x, digits)


def _derived(value: object) -> str:
    if isinstance(value, str):
        return value
    return sci_md(value, HARDWARE_DIGITS)


def _row(datasheet: str, divisor: object, sigma: str, parameter: str, ours: object, memo: object) -> list:
    div = divisor if isinstance(divisor, str) else f"{float(divisor):g}"  # type: ignore[arg-type]
    return [datasheet, div, sigma, parameter, _derived(ours), _derived(memo)]


def _hardware_frame(rows: dict) -> pd.DataFrame:
    """One column per specification item, one row per field of MEMO_COLUMNS."""
    return pd.DataFrame.from_dict(rows, orient="index", columns=list(MEMO_COLUMNS)).T


SQRT_H = r"{math}`\mathrm{deg}/\sqrt{\mathrm{h}}`"


def star_tracker_table(assumptions: "object") -> pd.DataFrame:
    """Star tracker specs and the parameters r, b of eq. (1.1) (memo section 2.1)."""
    st = assumptions.star_tracker  # type: ignore[attr-defined]
    rows = {
        "NEA": [spec_md(st.nea_rad, "rad"), "1", spec_md(st.sigma, "rad"),
                r"{math}`\sigma` (rad)", spec_md(st.sigma), spec_md(st.nea_rad)],
        "Bias": [spec_md(st.bias_rad, "rad"), "1", spec_md(st.b, "rad"),
                 r"{math}`b` (rad)", spec_md(st.b), spec_md(st.bias_rad)],
        "Update period": [spec_md(st.update_period_s, "s"), NOT_GIVEN, NOT_GIVEN,
                          r"{math}`\Delta` (s)", spec_md(st.delta), spec_md(st.update_period_s)],
        "Noise intensity": _row(NOT_GIVEN, NOT_GIVEN, NOT_GIVEN,
                                r"{math}`r=\Delta\sigma^2` ({math}`\mathrm{rad^2\,s}`)", st.r, NOT_PRINTED),
    }
    return _hardware_frame(rows)


def gyro_table(assumptions: "object") -> pd.DataFrame:
    """Gyro specs and q1, q2 per gyro (memo section 2.1)."""
    rows = {}
    for g in assumptions.gyros:  # type: ignore[attr-defined]
        name = short_name(g.name)
        memo_q1 = NOT_GIVEN if g.memo_q1_rad2_per_s is None else g.memo_q1_rad2_per_s
        memo_q2 = NOT_GIVEN if g.memo_q2_rad2_per_s3 is None else g.memo_q2_rad2_per_s3
        rows[f"{name} ARW"] = _row(
            spec_md(g.arw_deg_per_sqrt_h, SQRT_H), g.arw_sigma_divisor,
            f"{_sigma_md(g.arw_sigma_deg_per_sqrt_h)} {SQRT_H}",
            r"{math}`q_1` ({math}`\mathrm{rad^2/s}`)", g.q1, memo_q1)
        rows[f"{name} bias stability (over {g.bias_stability_interval_h:g} h)"] = _row(
            spec_md(g.bias_stability_deg_per_h, "deg/h"), g.bias_stability_sigma_divisor,
            f"{_sigma_md(g.bias_sigma_deg_per_h)} deg/h",
            r"{math}`q_2` ({math}`\mathrm{rad^2/s^3}`)", g.q2, memo_q2)
    return _hardware_frame(rows)


def accelerometer_table(assumptions: "object") -> pd.DataFrame:
    """Accelerometer specs and q0, q1, q2, c33(0) (memo section 2.1)."""
    a = assumptions.accelerometer  # type: ignore[attr-defined]
    memo_q2 = NOT_GIVEN if a.memo_q2_m2_per_s5 is None else a.memo_q2_m2_per_s5
    rows = {
        "Sampling frequency": [spec_md(a.sampling_frequency_hz, "Hz"), NOT_GIVEN, NOT_GIVEN,
                               r"{math}`f_s` (Hz)", spec_md(a.sampling_frequency_hz),
                               spec_md(a.sampling_frequency_hz)],
        "Velocity read noise": _row(
            spec_md(a.velocity_read_noise_m_per_s, "m/s"), a.velocity_read_noise_sigma_divisor,
            f"{_sigma_md(a.read_noise_sigma_m_per_s)} m/s",
            r"{math}`q_0=\sigma_v^2/f_s` ({math}`\mathrm{m^2/s}`)", a.q0, NOT_PRINTED),
        "Velocity random walk": [NOT_GIVEN, NOT_GIVEN, NOT_GIVEN,
                                 r"{math}`q_1` ({math}`\mathrm{m^2/s^3}`)",
                                 spec_md(a.q1), spec_md(a.velocity_random_walk_m2_per_s3)],
        f"Bias stability (over {a.bias_stability_interval_months:g} months)": _row(
            spec_md(a.bias_stability_milli_g, "milli-g"), a.bias_stability_sigma_divisor,
            f"{_sigma_md(a.bias_sigma_milli_g)} milli-g",
            r"{math}`q_2` ({math}`\mathrm{m^2/s^5}`)", a.q2, memo_q2),
        f"Velocity quantization ({a.bias_calibration_window_s:g} s calibration)": _row(
            spec_md(a.velocity_quantization_m_per_s_per_count, "m/s/count"), NOT_GIVEN,
            NOT_GIVEN,
            r"{math}`c_{33}(0)` ({math}`\mathrm{m^2/s^4}`)", a.c33, NOT_PRINTED),
    }
    return _hardware_frame(rows)


def approach_sigma_table(assumptions: "object") -> pd.DataFrame:
    """1-sigma of the approach covariance at separation (eq. 2.3): memo-frame
    axes, principal axes of each block (descending) and RSS; km and m/s."""
    import numpy as np

    P = assumptions.approach_nav.P_si  # type: ignore[attr-defined]
    rr, vv = P[:3, :3], P[3:, 3:]
    pos = np.sqrt(np.diag(rr))
    vel = np.sqrt(np.diag(vv))
    ppos = np.sqrt(np.clip(np.linalg.eigvalsh(rr)[::-1], 0.0, None))
    pvel = np.sqrt(np.clip(np.linalg.eigvalsh(vv)[::-1], 0.0, None))
    position = list(pos) + list(ppos) + [float(np.sqrt(np.sum(pos**2)))]
    velocity = list(vel) + list(pvel) + [float(np.sqrt(np.sum(vel**2)))]
    return pd.DataFrame(
        {"position (km)": [p / KM for p in position], "velocity (m/s)": velocity},
        index=list(TRANSLATION_ROWS),
    )


def md_number(value: float, digits: int = 4) -> MystMarkdown:
    """A number for inline glue (``{glue:md}`key:myst```): plain or m x 10^e."""
    return MystMarkdown(sci_md(float(value), digits), fmt_sig(float(value), digits))
