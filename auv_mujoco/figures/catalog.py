"""The figure catalogue: each figure is a builder ``study -> Figure | None`` under a name."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from matplotlib.figure import Figure

from auv_mujoco.figures.style import FORMATS, check_formats, save_figure
from auv_mujoco.study import Study

__all__ = ["FIGURES", "make_figures", "register_figure"]

FigureBuilder = Callable[[Study], Figure | None]
FIGURES: dict[str, FigureBuilder] = {}


def register_figure(name: str):
    """Decorator adding a builder to :data:`FIGURES`; a builder returns None when the
    study lacks the runs it needs (e.g. no noise run)."""

    def deco(fn: FigureBuilder) -> FigureBuilder:
        FIGURES[name] = fn
        return fn

    return deco


def make_figures(study: Study, directory, *, names=None, progress=None,
                 formats: tuple[str, ...] = FORMATS) -> dict[str, list[Path]]:
    """Build and save every figure the study supports, in each of ``formats`` (PNG and
    SVG by default); returns ``name -> [paths]`` (PNG first).

    ``progress`` is an optional callable ``(name) -> None`` called after each figure.
    """
    formats = check_formats("formats", formats)  # before the first figure is drawn
    out: dict[str, list[Path]] = {}
    for name in names or FIGURES:
        fig = FIGURES[name](study)
        if fig is not None:
            out[name] = save_figure(fig, directory, name, formats)
        if progress is not None:
            progress(name)
    return out
