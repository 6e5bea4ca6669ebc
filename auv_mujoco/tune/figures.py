"""Figures of a study (PNG, each written whole or not at all).

- ``front.png``: every 2-D projection of the objectives (log-log): all complete trials,
  the Pareto set, the paper's gains (a star) and the four baselines (a projection with
  no positive value to draw, as in a study whose trials all failed, says so instead);
- ``hypervolume.png``: the hypervolume of the front over trials (Optuna's own
  hypervolume, the measure of its ``plot_hypervolume_history``), on the study's log10
  values with the reference point half a decade beyond the worst complete trial on each
  objective.

Both are drawn in the package's figure style (:mod:`auv_mujoco.figures.style`: the Agg
canvas, never ``pyplot``, whose global style Optuna's own plot would change; constrained
layout, so no title or label is cut off) and carry no date or version in their metadata.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from auv_mujoco.figures.style import COLORS, new_figure
from auv_mujoco.io import atomic_path
from auv_mujoco.tune.objectives import LABELS

__all__ = ["hypervolume_history", "hypervolume_reference", "write_figures"]

MARKERS = {"FSMC": "s", "hybrid (paper's sign)": "*", "hybrid, boundary layer": "D", "PD": "^"}


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None})  # same bytes each time
    return path


def _finite(rows, a, b):
    return [r for r in rows if math.isfinite(r.get(a, math.nan)) and r.get(a, 0) > 0
            and math.isfinite(r.get(b, math.nan)) and r.get(b, 0) > 0]


def front_figure(trials, front, base: dict, names, paper_label: str):
    pairs = list(itertools.combinations(names, 2))
    fig, axes = new_figure(1, len(pairs), width=5.0 * len(pairs), row_height=3.8)
    axes = axes[0]
    for ax, (a, b) in zip(axes, pairs, strict=True):
        rows = _finite(trials, a, b)
        drawn = len(rows)
        ax.scatter([r[a] for r in rows], [r[b] for r in rows], s=8, c="0.75",
                   label="trials")
        rows = sorted(_finite(front, a, b), key=lambda r: r[a])
        ax.scatter([r[a] for r in rows], [r[b] for r in rows], s=16, c=COLORS["hybrid"],
                   label="Pareto set")
        for label, values in base.items():
            if "failure" in values or not _finite([values], a, b):
                continue
            drawn += 1
            star = label == paper_label
            ax.scatter([values[a]], [values[b]], marker=MARKERS.get(label, "o"),
                       s=220 if star else 60, edgecolors="k", zorder=5,
                       label=label + (" = paper's gains" if star else ""))
        if drawn:
            ax.set_xscale("log")
            ax.set_yscale("log")
        else:  # nothing to draw on a log scale: every trial failed or measured <= 0
            ax.text(0.5, 0.5, "no complete trial or baseline\nwith positive values",
                    ha="center", va="center", transform=ax.transAxes, color="0.4")
        ax.set_xlabel(LABELS[a])
        ax.set_ylabel(LABELS[b])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Pareto front (2-D projections), all objectives minimised")
    return fig


def hypervolume_reference(study) -> list[float] | None:
    """Half a decade beyond the worst complete trial on each (log10) objective."""
    values = [t.values for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE"]
    if not values:
        return None
    return [max(v[i] for v in values) + 0.5 for i in range(len(values[0]))]


def hypervolume_history(study, reference) -> tuple[list[int], list[float]]:
    """Trial numbers of the complete trials, in order, and the hypervolume (Optuna's
    ``compute_hypervolume``) of the front of the complete trials up to each."""
    from optuna._hypervolume import compute_hypervolume

    ref = np.asarray(reference, dtype=float)
    trials = sorted((t for t in study.get_trials(deepcopy=False)
                     if t.state.name == "COMPLETE"), key=lambda t: t.number)
    numbers, history, seen, volume = [], [], [], 0.0
    for trial in trials:
        point = np.asarray(trial.values, dtype=float)
        old = np.asarray(seen).reshape(-1, ref.size)
        seen.append(point)
        if np.all(point <= ref) and not np.any(np.all(old <= point, axis=1)):
            inside = np.asarray(seen)
            volume = float(compute_hypervolume(inside[np.all(inside <= ref, axis=1)], ref))
        numbers.append(trial.number)
        history.append(volume)
    return numbers, history


def hypervolume_figure(study, reference):
    numbers, history = hypervolume_history(study, reference)
    fig, axes = new_figure(1, 1, width=7.0, row_height=3.6)
    ax = axes[0, 0]
    ax.step(numbers, history, where="post", color=COLORS["hybrid"], marker="o", markersize=2)
    ax.set_xlabel("trial")
    ax.set_ylabel(f"hypervolume [decade$^{{{len(reference)}}}$]")
    ax.grid(True, alpha=0.3)
    ax.set_title("Hypervolume of the front (log10 objectives)\nreference point "
                 + ", ".join(f"{r:.2f}" for r in reference), fontsize=10)
    return fig


def write_figures(study, trials, front, base, names, paper_label, directory) -> list[Path]:
    """Write ``front.png`` and ``hypervolume.png`` into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = [_save(front_figure(trials, front, base, names, paper_label),
                   directory / "front.png")]
    reference = hypervolume_reference(study)
    if reference is None:
        return paths
    paths.append(_save(hypervolume_figure(study, reference), directory / "hypervolume.png"))
    return paths
