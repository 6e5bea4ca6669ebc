"""Figures beyond the paper's: control signals, analytic vs MuJoCo, the baselines."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from auv_mujoco.figures.catalog import register_figure
from auv_mujoco.figures.paper import LOG_FLOOR, error_norm
from auv_mujoco.figures.style import AXIS_COLORS, COLORS, envelope, new_figure
from auv_mujoco.metrics import STEADY_FROM_S, rms_error_norm
from auv_mujoco.study import Study

__all__ = ["ZOOM_WINDOW_S", "control_runs"]

ZOOM_WINDOW_S = 0.2  # [s] width of the zoomed control-signal window (chattering is per step)
_ENGINE_STYLES = {"analytic": "-", "mujoco": "--", "mujoco-fluid": ":"}
_SHORT = {"fsmc": "FSMC", "hybrid": "hybrid", "pd": "PD", "hybrid-sat": "hybrid-sat"}


def control_runs(study: Study) -> list[tuple[str, object]]:
    """``(name, Result)`` for each paper-role controller plus the boundary-layer hybrid."""
    engine = study.first_engine()
    runs = [(c, study.get("paper", engine, c)) for c in study.controllers()]
    sat = study.get("boundary-layer", study.first_engine("boundary-layer"), "hybrid")
    if sat is not None:
        runs.append(("hybrid-sat", sat))
    return [(n, r) for n, r in runs if r is not None]


def _clip_start_spike(ax, results, column: int, t_steady: float) -> None:
    """Limit the y range to the signals after ``t_steady`` and say how far the start-up
    spike (RL-type surface, docs/readings.md) goes beyond it."""
    late = np.concatenate([r.tau[r.t >= t_steady, column] for r in results])
    peak = max(float(np.abs(r.tau[:, column]).max()) for r in results)
    lo, hi = float(late.min()), float(late.max())
    pad = 0.15 * max(hi - lo, 1.0)
    if peak > max(abs(lo), abs(hi)) + pad:
        ax.set_ylim(lo - pad, hi + pad)
        ax.text(0.99, 0.02, f"start-up peak {peak:.3g} N (clipped)", transform=ax.transAxes,
                ha="right", va="bottom", fontsize=7)


@register_figure("control_signals")
def control_signals(study: Study) -> Figure | None:
    """tau_X and tau_Y over the whole run (min/max envelope) and in a short window
    where the per-step sign switching (chattering) is visible sample by sample."""
    runs = control_runs(study)
    if not runs:
        return None
    fig, axes = new_figure(2, 2, width=11.0)
    t_end = runs[0][1].t[-1]
    t0 = 0.5 * t_end
    t_steady = min(STEADY_FROM_S, t0)
    for i, name in enumerate(("tau_X [N]", "tau_Y [N]")):
        full, zoom = axes[i]
        for label, r in runs:
            full.plot(*envelope(r.t, r.tau[:, i]), color=COLORS[label], lw=0.8, label=label)
            keep = (r.t >= t0) & (r.t <= t0 + ZOOM_WINDOW_S)
            zoom.plot(r.t[keep], r.tau[keep, i], color=COLORS[label], lw=0.8,
                      marker=".", ms=2, label=label)
        _clip_start_spike(full, [r for _, r in runs], i, t_steady)
        full.set_ylabel(name)
        zoom.set_ylabel(name)
        for ax in (full, zoom):
            ax.grid(alpha=0.3)
    axes[1, 0].set_xlabel("t [s]")
    axes[1, 1].set_xlabel(f"t [s] (window of {ZOOM_WINDOW_S:g} s)")
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle("Control signals (body frame): whole run and a zoomed window")
    return fig


@register_figure("engines_overlay")
def engines_overlay(study: Study) -> Figure | None:
    """Per controller: x and y on every engine (colour: the axis, line style: the engine),
    and each engine's distance from the analytic trajectory ``|eta_engine -
    eta_analytic|`` on (x, y) [m] on a log axis, floored at :data:`LOG_FLOOR` (stated on
    the axis: engines that agree to rounding touch it)."""
    engines = study.engines()
    controllers = study.controllers()
    if "analytic" not in engines or len(engines) < 2 or not controllers:
        return None
    fig, axes = new_figure(2, len(controllers), width=4.0 * len(controllers) + 1.0)
    for j, c in enumerate(controllers):
        ref = study.get("paper", "analytic", c)
        top, bottom = axes[0, j], axes[1, j]
        for engine in engines:
            r = study.get("paper", engine, c)
            if r is None:
                continue
            ls = _ENGINE_STYLES.get(engine, "-.")
            for i, axis in enumerate("xy"):
                top.plot(*envelope(r.t, r.eta[:, i]), ls=ls, color=AXIS_COLORS[axis],
                         lw=1.0, label=f"{axis} {engine}")
            if engine != "analytic" and ref is not None and r.t.shape == ref.t.shape:
                diff = np.maximum(np.hypot(*(r.eta - ref.eta)[:, :2].T), LOG_FLOOR)
                bottom.semilogy(*envelope(r.t, diff), ls=ls, color=COLORS.get(engine),
                                lw=1.0, label=engine)
                if diff.max() <= LOG_FLOOR:
                    bottom.text(0.02, 0.9, f"{engine}: below {LOG_FLOOR:g} m throughout",
                                transform=bottom.transAxes, fontsize=7, va="top")
        top.set_title(c)
        top.set_ylabel("x, y [m]")
        bottom.set_ylabel(f"|eta - eta_analytic| [m]\n(floor {LOG_FLOOR:g} m)")
        bottom.set_xlabel("t [s]")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
        for ax in (top, bottom):
            if ax.get_lines():
                ax.legend(loc="best", fontsize=7)
    others = ", ".join(e for e in engines if e != "analytic")
    fig.suptitle(f"Analytic model against {others} (paper scenario)")
    return fig


@register_figure("baselines")
def baselines(study: Study) -> Figure | None:
    """FSMC vs hybrid vs PD (and the boundary-layer hybrid): tracking error against
    chattering, one point per controller, and the error norm |e| over time."""
    engine = study.first_engine()
    runs = [(c, study.get("paper", engine, c)) for c in study.controllers()]
    runs = [(c, r) for c, r in runs if r is not None]
    if not runs:
        return None
    fig, axes = new_figure(1, 2, width=11.0, row_height=3.8)
    trade, err = axes[0]
    points = [(c, study.metrics_of("paper", engine, c), study.steady_of("paper", engine, c))
              for c, _ in runs]
    sat_engine = study.first_engine("boundary-layer")
    if study.get("boundary-layer", sat_engine, "hybrid") is not None:
        points.append(("hybrid-sat", study.metrics_of("boundary-layer", sat_engine, "hybrid"),
                       study.steady_of("boundary-layer", sat_engine, "hybrid")))
    for name, m, q in points:
        x, y = max(q["hf_rms_tau"], LOG_FLOOR), max(rms_error_norm(m), LOG_FLOOR)
        trade.loglog([x], [y], "o", ms=9, color=COLORS[name], label=name)
        trade.annotate(name, (x, y), textcoords="offset points", xytext=(6, 6), fontsize=8)
    trade.set_xlabel("HF RMS tau after the transient [N] (chattering)")
    trade.set_ylabel("RMS |e| [m] (tracking)")
    trade.margins(0.3)
    for c, r in runs:
        err.semilogy(*envelope(r.t, error_norm(r)), color=COLORS[c], lw=1.0, label=c)
    err.set_xlabel("t [s]")
    err.set_ylabel(f"|e| [m] (floor {LOG_FLOOR:g} m)")
    for ax in (trade, err):
        ax.grid(alpha=0.3, which="both")
    err.legend(loc="best", fontsize=8)
    names = " vs ".join(_SHORT.get(n, n) for n, _, _ in points)
    fig.suptitle(f"{names} ({engine} engine, paper scenario): tracking against chattering")
    return fig
