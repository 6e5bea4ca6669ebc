"""Figures in the layout of the paper's Figs. 3-7 (Section 6), FSMC against the hybrid."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from auv_mujoco.figures.catalog import register_figure
from auv_mujoco.figures.style import COLORS, REFERENCE_STYLE, envelope, new_figure
from auv_mujoco.study import Study

__all__ = ["LOG_FLOOR", "error_norm", "paper_pair"]

PAPER_CONTROLLERS = ("fsmc", "hybrid")
LOG_FLOOR = 1e-12  # [m] floor of log-scale error plots (an exact zero has no logarithm)


def paper_pair(study: Study, role: str = "paper", engine: str | None = None):
    """``(engine, [(controller, Result), ...])`` for FSMC and hybrid, or None if absent."""
    engine = engine or study.first_engine(role)
    runs = [(c, study.get(role, engine, c)) for c in PAPER_CONTROLLERS]
    runs = [(c, r) for c, r in runs if r is not None]
    return (engine, runs) if runs else None


def error_norm(result) -> np.ndarray:
    """Planar tracking error ``|e| = |(x_d - x, y_d - y)|`` [m], floored for log axes."""
    return np.maximum(np.hypot(*result.error[:, :2].T), LOG_FLOOR)


def _plot_rows(fig: Figure, axes, runs, series, ylabels, reference=None) -> None:
    for i, ax in enumerate(axes[:, 0]):
        if reference is not None:
            first = runs[0][1]
            ax.plot(first.t, reference(first)[:, i], **REFERENCE_STYLE)
        for name, r in runs:
            ax.plot(*envelope(r.t, series(r)[:, i]), color=COLORS[name], lw=1.0, label=name)
        ax.set_ylabel(ylabels[i])
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].legend(loc="best", fontsize=8)


@register_figure("fig3_xy_tracking")
def xy_tracking(study: Study) -> Figure | None:
    """Fig. 3: x(t) and y(t) against the reference."""
    pair = paper_pair(study)
    if pair is None:
        return None
    engine, runs = pair
    fig, axes = new_figure(2, 1, sharex=True)
    _plot_rows(fig, axes, runs, lambda r: r.eta, ["x [m]", "y [m]"], lambda r: r.eta_d)
    fig.suptitle(f"Fig. 3 analogue: position tracking of x and y ({engine} engine)")
    return fig


@register_figure("fig4_psi")
def psi(study: Study) -> Figure | None:
    """Fig. 4: the (untracked, "underactuated") heading psi(t)."""
    pair = paper_pair(study)
    if pair is None:
        return None
    engine, runs = pair
    fig, axes = new_figure(1, 1)
    _plot_rows(fig, axes, runs, lambda r: r.eta[:, 2:], ["psi [rad]"])
    fig.suptitle(f"Fig. 4 analogue: heading psi ({engine} engine)")
    return fig


@register_figure("fig5_errors")
def tracking_errors(study: Study) -> Figure | None:
    """Fig. 5: e_x(t), e_y(t) with e = eta_d - eta (linear), and |e| on a log axis."""
    pair = paper_pair(study)
    if pair is None:
        return None
    engine, runs = pair
    fig, axes = new_figure(2, 2, width=11.0, sharex=True)
    for i, axis in enumerate("xy"):
        lin, log = axes[i]
        for name, r in runs:
            e = r.error[:, i]
            lin.plot(*envelope(r.t, e), color=COLORS[name], lw=1.0, label=name)
            log.semilogy(*envelope(r.t, np.maximum(np.abs(e), LOG_FLOOR)), color=COLORS[name],
                         lw=1.0, label=name)
        lin.set_ylabel(f"e_{axis} [m]")
        log.set_ylabel(f"|e_{axis}| [m] (floor {LOG_FLOOR:g} m)")
        for ax in (lin, log):
            ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle(f"Fig. 5 analogue: tracking errors e = eta_d - eta ({engine} engine)")
    return fig


@register_figure("fig6_velocities")
def velocities(study: Study) -> Figure | None:
    """Fig. 6: body-frame velocities u, v, r."""
    pair = paper_pair(study)
    if pair is None:
        return None
    engine, runs = pair
    fig, axes = new_figure(3, 1, row_height=2.2, sharex=True)
    _plot_rows(fig, axes, runs, lambda r: r.nu, ["u [m/s]", "v [m/s]", "r [rad/s]"])
    fig.suptitle(f"Fig. 6 analogue: body-frame velocities ({engine} engine)")
    return fig


@register_figure("fig7_noise")
def noise_run(study: Study) -> Figure | None:
    """Fig. 7: tracking under the noise run's disturbance, and the deviation it causes
    from the noise-free run, ``|eta_sigma - eta_0|`` on (x, y) [m]."""
    pair = paper_pair(study, role="noise", engine=study.first_engine("noise"))
    if pair is None:
        return None
    engine, runs = pair
    sigma = runs[0][1].metadata.get("scenario", {}).get("noise_std", float("nan"))
    fig, axes = new_figure(3, 1, row_height=2.3, sharex=True)
    _plot_rows(fig, axes[:2], runs, lambda r: r.eta, ["x [m]", "y [m]"], lambda r: r.eta_d)
    ax = axes[2, 0]
    for name, r in runs:
        clean = study.get("noise-free", engine, name)
        if clean is not None:
            dev = np.maximum(np.hypot(*(r.eta - clean.eta)[:, :2].T), LOG_FLOOR)
            ax.semilogy(*envelope(r.t, dev), color=COLORS[name], lw=1.0, label=name)
    ax.set_ylabel(f"|eta - eta(sigma=0)| [m]\n(floor {LOG_FLOOR:g} m)")
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
    axes[1, 0].set_xlabel("")
    fig.suptitle(f"Fig. 7 analogue: tracking under disturbance sigma = {sigma:g} N "
                 f"({engine} engine)")
    return fig
