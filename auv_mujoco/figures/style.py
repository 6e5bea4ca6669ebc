"""Shared look of the figures: colours, decimation for plotting, whole-or-nothing saving.

Figures are built on :class:`matplotlib.figure.Figure` with the Agg canvas, never through
``pyplot``, so no global backend state is touched and nothing opens a window.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from auv_mujoco.errors import ConfigError
from auv_mujoco.io import atomic_path

__all__ = ["AXIS_COLORS", "COLORS", "DEFAULT_FORMATS", "FORMATS", "REFERENCE_STYLE",
           "SVG_HASHSALT", "check_formats", "envelope", "new_figure", "save_figure"]

FORMATS = ("png", "svg")
# What the main job writes unless asked (--figure-format): the report shows the PNG; the
# SVG of the default study's ten figures costs as much again to draw (about 4.5 CPU-s).
DEFAULT_FORMATS = ("png",)
COLORS = {"fsmc": "#d62728", "hybrid": "#1f77b4", "pd": "#2ca02c", "hybrid-sat": "#9467bd",
          "analytic": "#1f77b4", "mujoco": "#ff7f0e", "mujoco-fluid": "#8c564b"}
AXIS_COLORS = {"x": "#1f77b4", "y": "#d62728"}  # x and y of one run, told apart by colour
REFERENCE_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.0, "label": "reference"}
_DPI = 110
SVG_HASHSALT = "auv_mujoco"  # fixed salt of the SVG element ids: reproducible files
# Metadata that would change the bytes from one run (or matplotlib release) to the next.
_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}


def new_figure(rows: int, cols: int, *, width: float = 9.0, row_height: float = 2.6,
               sharex: bool | str = False) -> tuple[Figure, np.ndarray]:
    """A figure of ``rows x cols`` axes (always a 2-D array) on the Agg canvas."""
    fig = Figure(figsize=(width, row_height * rows + 0.6), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, sharex=sharex, squeeze=False)
    return fig, axes


def envelope(t: np.ndarray, y: np.ndarray, buckets: int = 600) -> tuple[np.ndarray, np.ndarray]:
    """Decimate ``y(t)`` for plotting, keeping each bucket's minimum and maximum.

    A plain stride would hide chattering (a sign switch every step looks like a smooth
    curve when every 50th sample is kept); the min/max envelope draws the band it fills.
    Returns at most ``2 * buckets`` points; short signals are returned unchanged.
    """
    n = t.shape[0]
    if n <= 2 * buckets:
        return t, y
    edges = np.linspace(0, n, buckets + 1).astype(int)
    starts = edges[:-1]
    lo = np.minimum.reduceat(y, starts)
    hi = np.maximum.reduceat(y, starts)
    tt = np.repeat(t[starts], 2)
    yy = np.empty(2 * buckets)
    yy[0::2], yy[1::2] = lo, hi
    return tt, yy


def save_figure(fig: Figure, directory, name: str,
                formats: tuple[str, ...] = FORMATS) -> list[Path]:
    """Write ``name.<format>`` under ``directory`` for each of ``formats`` (some of
    :data:`FORMATS`, in that order: PNG and SVG by default), each whole or not at all.

    The same figure gives the same bytes on every call: no date or matplotlib version
    in the files' metadata, and the SVG's element ids hashed with a fixed salt
    (:data:`SVG_HASHSALT`) instead of a random one.
    """
    formats = check_formats("formats", formats)
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = d / f"{name}.{fmt}"
        with atomic_path(path) as tmp, matplotlib.rc_context({"svg.hashsalt": SVG_HASHSALT}):
            fig.savefig(tmp, format=fmt, metadata=_METADATA[fmt])
        paths.append(path)
    return paths


def check_formats(field: str, formats) -> tuple[str, ...]:
    """``formats`` as a tuple of distinct :data:`FORMATS` in their order; a ConfigError
    naming ``field`` for anything else (an empty choice, an unknown or repeated one)."""
    if isinstance(formats, str):
        formats = (formats,)
    try:
        chosen = tuple(formats)
    except TypeError:
        chosen = None
    if (not chosen or any(f not in FORMATS for f in chosen)
            or len(set(chosen)) != len(chosen)):
        raise ConfigError(field, formats, "one or more of " + ", ".join(FORMATS)
                          + ", each once")
    return tuple(f for f in FORMATS if f in chosen)
