"""Figures of a sweep, from its summary rows (PNG, each written whole or not at all).

- ``error_distribution.png``: ``max(|e_x|, |e_y|)`` [m] over the steady-state window,
  one box per controller (runs that did not diverge), with the success tolerance.
- ``chattering_distribution.png``: control total variation ``tv_tau_X + tv_tau_Y``
  [N/s] and the share of control power above 5 Hz, one box per controller.
- ``success_vs_noise.png``: success rate versus disturbance sigma [N], per controller, with
  the metric window in the title and a footnote where success rises with sigma (see
  ``notes.md`` of :func:`auv_mujoco.sweep.summary.write_summary`).
- ``success_vs_param_error.png``: success rate versus the largest relative parameter
  error ``max_i |delta_i|`` of the plant (Eq. 8), per controller.

Success rates are taken per ``noise_level`` / ``perturb_level`` (the values of a grid,
or quantile bins of random draws: :func:`auv_mujoco.sweep.summary.levels`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from auv_mujoco.io import atomic_path
from auv_mujoco.metrics import HF_CUTOFF_HZ

__all__ = ["FIGURES", "rising_with_noise", "write_figures"]

FIG_SIZE = (6.4, 4.0)
DPI = 110


def _new_figure(ncols: int = 1):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(FIG_SIZE[0] * ncols, FIG_SIZE[1]), dpi=DPI, layout="constrained")
    return fig, fig.subplots(1, ncols, squeeze=False)[0]


def _by_controller(rows, column, keep=lambda r: True):
    names = sorted({r["controller"] for r in rows})
    data = [[r[column] for r in rows if r["controller"] == n and keep(r)
             and math.isfinite(r[column])] for n in names]
    return names, data


def _boxes(ax, names, data, ylabel: str, log: bool):
    ax.boxplot([d if d else [math.nan] for d in data], tick_labels=names)
    ax.set_ylabel(ylabel)
    if log and any(v > 0 for d in data for v in d):
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)


def error_distribution(rows, tolerance: float):
    fig, (ax,) = _new_figure()
    names, data = _by_controller(rows, "max_abs_e", lambda r: r["outcome"] == "ok")
    _boxes(ax, names, data, "max(|e_x|, |e_y|) after t_from [m]", log=True)
    ax.axhline(tolerance, color="tab:red", ls="--", label=f"tolerance {tolerance:g} m")
    ax.legend()
    ax.set_title("Tracking error per controller")
    return fig


def chattering_distribution(rows, tolerance: float):
    fig, (ax_tv, ax_hf) = _new_figure(2)
    tv = [dict(r, tv_xy=r["tv_tau_X"] + r["tv_tau_Y"]) for r in rows]
    keep = lambda r: r["outcome"] == "ok"  # noqa: E731
    _boxes(ax_tv, *_by_controller(tv, "tv_xy", keep), "TV(tau_X) + TV(tau_Y) [N/s]", log=True)
    _boxes(ax_hf, *_by_controller(rows, "hf_power_fraction", keep),
           f"control power share above {HF_CUTOFF_HZ:g} Hz", log=False)
    fig.suptitle("Chattering per controller")
    return fig


def _success_curve(rows, column: str, xlabel: str, log_x: bool):
    fig, (ax,) = _new_figure()
    styles = ("o-", "s--", "^:", "D-.", "v-")  # coinciding curves stay distinguishable
    for i, name in enumerate(sorted({r["controller"] for r in rows})):
        mine = [r for r in rows if r["controller"] == name]
        level = np.array([r[column] for r in mine], float)
        ok = np.array([r["success"] for r in mine], float)
        centres = np.unique(level)
        ax.plot(centres, [ok[level == c].mean() for c in centres], styles[i % len(styles)],
                label=name, markersize=8 - 1.5 * (i % len(styles)), alpha=0.85)
    if log_x and all(r[column] > 0 for r in rows):
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


def rising_with_noise(rows) -> list[str]:
    """Controllers whose success rate at the largest sigma exceeds that at the smallest."""
    out = []
    for name in sorted({r["controller"] for r in rows}):
        mine = [r for r in rows if r["controller"] == name]
        levels = sorted({r["noise_level"] for r in mine})
        rate = {lv: np.mean([r["success"] for r in mine if r["noise_level"] == lv])
                for lv in levels}
        if len(levels) > 1 and rate[levels[-1]] > rate[levels[0]]:
            out.append(name)
    return out


def success_vs_noise(rows, tolerance: float):
    fig = _success_curve(rows, "noise_level", "disturbance sigma [N]", log_x=True)
    t_from = ", ".join(f"{t:g}" for t in sorted({r["t_from"] for r in rows}))
    fig.axes[0].set_title(f"Success (max |e| <= {tolerance:g} m for t >= {t_from} s, "
                          "no divergence)")
    rising = rising_with_noise(rows)
    if rising:
        ax = fig.axes[0]
        ax.set_xlabel(ax.get_xlabel() + f"\nSuccess rises with sigma for {', '.join(rising)}: "
                      "at small sigma the error drifts (sign(s) switching, no\nlow-frequency "
                      "restoring term) and noise dithers the switching; see notes.md.",
                      fontsize=8)
    return fig


def success_vs_param_error(rows, tolerance: float):
    fig = _success_curve(rows, "perturb_level", "plant parameter error max |delta_i|",
                         log_x=False)
    fig.axes[0].set_title(f"Success (max |e| <= {tolerance:g} m) vs Eq. 8 uncertainty")
    return fig


FIGURES = {
    "error_distribution": error_distribution,
    "chattering_distribution": chattering_distribution,
    "success_vs_noise": success_vs_noise,
    "success_vs_param_error": success_vs_param_error,
}


def write_figures(rows: list[dict], directory, tolerance: float) -> list[Path]:
    """Draw every figure of :data:`FIGURES` into ``directory``; returns the paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    if not rows:
        return paths
    for name, draw in FIGURES.items():
        fig = draw(rows, tolerance)
        path = directory / f"{name}.png"
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format="png")
        paths.append(path)
    return paths
