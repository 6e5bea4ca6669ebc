"""Figures of a study (PNG, each written whole or not at all).

- ``front.png``: every 2-D projection of the objectives (log-log): all complete trials,
  the Pareto set, the paper's gains (a star) and the four baselines;
- ``hypervolume.png``: the hypervolume of the front over trials (Optuna's
  ``plot_hypervolume_history``), on the study's log10 values with the reference point
  half a decade beyond the worst complete trial on each objective.
"""

from __future__ import annotations

import itertools
import math
import warnings
from pathlib import Path

from auv_mujoco.io import atomic_path
from auv_mujoco.tune.objectives import LABELS

__all__ = ["hypervolume_reference", "write_figures"]

MARKERS = {"FSMC": "s", "hybrid (paper's sign)": "*", "hybrid, boundary layer": "D", "PD": "^"}


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    return path


def _finite(rows, a, b):
    return [r for r in rows if math.isfinite(r.get(a, math.nan)) and r.get(a, 0) > 0
            and math.isfinite(r.get(b, math.nan)) and r.get(b, 0) > 0]


def front_figure(trials, front, base: dict, names, paper_label: str):
    from matplotlib.figure import Figure

    pairs = list(itertools.combinations(names, 2))
    fig = Figure(figsize=(5.0 * len(pairs), 4.4), layout="constrained")
    axes = fig.subplots(1, len(pairs), squeeze=False)[0]
    for ax, (a, b) in zip(axes, pairs, strict=True):
        rows = _finite(trials, a, b)
        ax.scatter([r[a] for r in rows], [r[b] for r in rows], s=8, c="0.75",
                   label="trials")
        rows = sorted(_finite(front, a, b), key=lambda r: r[a])
        ax.scatter([r[a] for r in rows], [r[b] for r in rows], s=16, c="tab:blue",
                   label="Pareto set")
        for label, values in base.items():
            if "failure" in values or not (values[a] > 0 and values[b] > 0):
                continue
            star = label == paper_label
            ax.scatter([values[a]], [values[b]], marker=MARKERS.get(label, "o"),
                       s=220 if star else 60, edgecolors="k", zorder=5,
                       label=label + (" = paper's gains" if star else ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(LABELS[a])
        ax.set_ylabel(LABELS[b])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Pareto front (2-D projections), all objectives minimised")
    return fig


def hypervolume_reference(study) -> list[float] | None:
    values = [t.values for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE"]
    if not values:
        return None
    return [max(v[i] for v in values) + 0.5 for i in range(len(values[0]))]


def write_figures(study, trials, front, base, names, paper_label, directory) -> list[Path]:
    """Write ``front.png`` and ``hypervolume.png`` into ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = [_save(front_figure(trials, front, base, names, paper_label),
                   directory / "front.png")]
    reference = hypervolume_reference(study)
    if reference is None:
        return paths
    import matplotlib.pyplot as plt
    import optuna

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        ax = optuna.visualization.matplotlib.plot_hypervolume_history(study, reference)
    ax.set_title("Hypervolume of the front (log10 objectives), reference "
                 + ", ".join(f"{r:.2f}" for r in reference))
    fig = ax.figure
    fig.set_size_inches(7.0, 4.2)
    fig.tight_layout()
    try:
        paths.append(_save(fig, directory / "hypervolume.png"))
    finally:
        plt.close(fig)
    return paths
