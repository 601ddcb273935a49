"""Figures of the book (matplotlib): shared style, output set-up and the memo figures.

Call :func:`setup` once at the top of a chapter: figures are then emitted as
SVG (HTML) and PDF (LaTeX) vector graphics, with deterministic content so
that two builds of the same commit give identical files.
"""

from __future__ import annotations

import os

import matplotlib

# Fixed timestamp for figure metadata (the memo's date, 14 Nov 2000) unless
# the build sets SOURCE_DATE_EPOCH itself: SVG/PDF bytes do not depend on the clock.
MEMO_EPOCH = "974160000"


def setup() -> None:
    """Vector, reproducible figure output for the book's chapters."""
    os.environ.setdefault("SOURCE_DATE_EPOCH", MEMO_EPOCH)
    matplotlib.rcParams.update(
        {
            "svg.hashsalt": "em-3455-00-005",
            "svg.fonttype": "path",
            "pdf.fonttype": 42,
            "figure.figsize": (7.0, 4.2),
            "figure.dpi": 100,
            "axes.grid": True,
            "grid.alpha": 0.35,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "legend.frameon": False,
            "font.size": 10,
        }
    )
    try:
        from matplotlib_inline.backend_inline import set_matplotlib_formats
    except ImportError:  # outside a kernel
        return
    set_matplotlib_formats("svg", "pdf")


# ==========================================================================
# Curves and figures of chapter 3 (memo Figures 3.1-3.4)
# ==========================================================================
from dataclasses import dataclass  # noqa: E402
from typing import Mapping, Sequence  # noqa: E402

import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

HOUR_S = 3600.0
DEG_PER_RAD = 180.0 / np.pi
AXIS_COLORS = ("#1f77b4", "#d62728", "#2ca02c")
RSS_COLOR = "black"
GYRO_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b")


@dataclass(frozen=True)
class TranslationCurves:
    """1-sigma curves of one propagation case over ``t`` (s, t > 0).

    ``position_m`` / ``velocity_m_per_s``: memo-frame x, y, z (shape (n, 3));
    ``*_principal``: principal axes, descending (n, 3); ``*_rss``: RSS of x, y, z (n,).
    """

    t: np.ndarray
    position_m: np.ndarray
    velocity_m_per_s: np.ndarray
    position_principal_m: np.ndarray
    velocity_principal_m_per_s: np.ndarray
    position_rss_m: np.ndarray
    velocity_rss_m_per_s: np.ndarray


def time_grid(assumptions) -> np.ndarray:
    """The scenario's log-spaced grid without t = 0 (log axes), ending at the horizon."""
    t = assumptions.scenario.time_grid_s()
    return t[t > 0]


def attitude_curves(assumptions, t: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Attitude 1-sigma (rad) per gyro name over t (s), eq. (1.1)."""
    from . import attitude

    t = time_grid(assumptions) if t is None else np.asarray(t, dtype=float)
    st = assumptions.star_tracker
    return {g.name: attitude.sigma(t, g.q1, g.q2, st.r, st.b) for g in assumptions.gyros}


def translation_curves(assumptions, t: np.ndarray | None = None, perfect_imu: bool = False) -> TranslationCurves:
    """Exact 6x6 propagation of the approach covariance (Figures 3.2-3.4)."""
    from . import translation

    t = time_grid(assumptions) if t is None else np.asarray(t, dtype=float)
    P = assumptions.approach_nav.P_si
    if perfect_imu:
        Pt = translation.propagate_perfect_imu(P, t)
    else:
        a = assumptions.accelerometer
        Pt = translation.propagate_exact(P, t, a.q0, a.q1, a.q2, a.c33)
    sig = translation.axis_sigmas(Pt)
    pos, vel = sig[:, translation.POSITION], sig[:, translation.VELOCITY]
    return TranslationCurves(
        t=t,
        position_m=pos,
        velocity_m_per_s=vel,
        position_principal_m=translation.principal_sigmas(Pt[:, translation.POSITION, translation.POSITION]),
        velocity_principal_m_per_s=translation.principal_sigmas(Pt[:, translation.VELOCITY, translation.VELOCITY]),
        position_rss_m=translation.rss(pos),
        velocity_rss_m_per_s=translation.rss(vel),
    )


def _sig4(x: float) -> str:
    from .tables import fmt_sig

    return fmt_sig(x, 4)


def _time_axes(ax, t_s: np.ndarray, horizon_s: float) -> None:
    """Log time axis in hours (bottom) with seconds on top; horizon line."""
    t_h = np.asarray(t_s) / HOUR_S
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(t_h[0], t_h[-1] * 1.6)
    ax.set_xlabel("time since separation (h)")
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    top = ax.secondary_xaxis("top", functions=(lambda h: h * HOUR_S, lambda s: s / HOUR_S))
    top.set_xscale("log")
    top.set_xlabel("time since separation (s)")
    ax.axvline(horizon_s / HOUR_S, color="0.45", lw=0.8, ls=":", zorder=1)


def _mark(ax, t_s: float, y: float, text: str, color: str, dy: float = 0.0) -> None:
    """Mark (t, y) with a dot and a label to its left."""
    x = t_s / HOUR_S
    ax.plot([x], [y], marker="o", ms=5, color=color, zorder=5, clip_on=False)
    ax.annotate(
        text,
        xy=(x, y),
        xytext=(-9, dy),
        textcoords="offset points",
        ha="right",
        va="center",
        fontsize=8.5,
        color=color,
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8},
    )


def _headroom(ax, factor: float = 2.5) -> None:
    """Extend the log y axis upward so the horizon labels stay clear of the frame."""
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * factor)


def _horizon_label(ax, horizon_s: float) -> None:
    """Label the dotted horizon line at the bottom of the axes."""
    ax.annotate(
        f"horizon {_hours(horizon_s)}",
        xy=(horizon_s / HOUR_S, 0.0),
        xycoords=("data", "axes fraction"),
        xytext=(-3, 4),
        textcoords="offset points",
        rotation=90,
        ha="right",
        va="bottom",
        fontsize=8,
        color="0.35",
    )


def _hours(horizon_s: float) -> str:
    return f"{horizon_s / HOUR_S:g} h"


def attitude_figure(
    t_s: np.ndarray, sigmas_rad: Mapping[str, np.ndarray], horizon_s: float
) -> Figure:
    """Figure 3.1: per-axis attitude 1-sigma (deg, rad on the right) per gyro."""
    fig = Figure()
    ax = fig.add_subplot()
    _time_axes(ax, t_s, horizon_s)
    t_h = np.asarray(t_s) / HOUR_S
    for i, (name, sig) in enumerate(sigmas_rad.items()):
        color = GYRO_COLORS[i % len(GYRO_COLORS)]
        deg = np.asarray(sig) * DEG_PER_RAD
        ax.plot(t_h, deg, color=color, lw=1.8, label=name)
        _mark(ax, horizon_s, deg[-1], f"{_sig4(deg[-1])} deg = {_sig4(sig[-1])} rad at {_hours(horizon_s)}", color)
    _headroom(ax)
    _horizon_label(ax, horizon_s)
    ax.set_ylabel("attitude error, 1-sigma per axis (deg)")
    right = ax.secondary_yaxis("right", functions=(lambda d: d / DEG_PER_RAD, lambda r: r * DEG_PER_RAD))
    right.set_yscale("log")
    right.set_ylabel("(rad)")
    ax.legend(loc="upper left")
    fig.tight_layout()
    return fig


def translation_figure(
    t_s: np.ndarray,
    axes: np.ndarray,
    total: np.ndarray,
    principal: np.ndarray | None,
    horizon_s: float,
    quantity: str,
    unit: str,
    scale: float = 1.0,
    reference: tuple[str, np.ndarray] | None = None,
) -> Figure:
    """Figures 3.2-3.4: memo-frame x, y, z and RSS 1-sigma (optionally principal
    axes, dashed, and a grey reference curve), divided by ``scale`` to ``unit``."""
    fig = Figure()
    ax = fig.add_subplot()
    _time_axes(ax, t_s, horizon_s)
    t_h = np.asarray(t_s) / HOUR_S
    axes = np.asarray(axes) / scale
    total = np.asarray(total) / scale
    when = _hours(horizon_s)
    ax.plot(t_h, total, color=RSS_COLOR, lw=2.0, zorder=4, label=f"RSS of x, y, z: {_sig4(total[-1])} {unit} at {when}")
    ax.plot([t_h[-1]], [total[-1]], marker="o", ms=5, color=RSS_COLOR, zorder=5, clip_on=False)
    if reference is not None:
        label, curve = reference
        curve = np.asarray(curve) / scale
        ax.plot(t_h, curve, color="0.6", lw=2.2, label=f"{label}: {_sig4(curve[-1])} {unit} at {when}")
        ax.plot([t_h[-1]], [curve[-1]], marker="o", ms=5, color="0.45", zorder=5, clip_on=False)
    for k, name in enumerate(("x", "y", "z")):
        ax.plot(t_h, axes[:, k], color=AXIS_COLORS[k], lw=1.3,
                label=f"{name} (memo frame): {_sig4(axes[-1, k])} {unit}")
    if principal is not None:
        principal = np.asarray(principal) / scale
        for k in range(principal.shape[1]):
            ax.plot(t_h, principal[:, k], color="0.35", lw=0.8, ls="--",
                    label="principal axes" if k == 0 else None)
    _headroom(ax)
    _horizon_label(ax, horizon_s)
    ax.set_ylabel(f"{quantity} error, 1-sigma ({unit})")
    ax.legend(loc="upper left", fontsize=8.5)
    fig.tight_layout()
    return fig
