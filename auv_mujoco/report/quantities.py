"""The report's derived quantities, each a pure function of saved metrics or trajectories.

Overshoot and undershoot (the paper's Fig. 5 numbers) are read from ``metrics.json``:
with ``e = eta_d - eta`` on axis i,

- **undershoot** ``= max(0, max_t e_i) = max(0, e_i_max)``: how far the vehicle falls
  *short* of the reference (it lags behind; e > 0 while eta_d increases, as it does
  over the paper's first 157 s);
- **overshoot** ``= max(0, -min_t e_i) = max(0, -e_i_min)``: how far it goes *past*
  the reference (e < 0).

This reading matches the paper's pattern for the hybrid in y (overshoot 0, undershoot
0.74): a vehicle that starts at rest behind a moving reference can only lag at first.

The chattering, error-norm and run-difference measures the report uses are those of
:mod:`auv_mujoco.metrics` (``steady_metrics``, ``rms_error_norm``, ``deviation``).
"""

from __future__ import annotations

__all__ = ["PAPER_FIG5", "overshoot_undershoot"]

# Fig. 5 as reported in Section 6: (quantity, axis) -> (FSMC, hybrid) [m].
PAPER_FIG5: dict[tuple[str, str], tuple[float, float]] = {
    ("overshoot", "x"): (0.027, 0.016),
    ("undershoot", "x"): (0.013, 0.0025),
    ("overshoot", "y"): (1.5, 0.0),
    ("undershoot", "y"): (3.46, 0.74),
}


def overshoot_undershoot(metrics: dict) -> dict[tuple[str, str], float]:
    """``(quantity, axis) -> value`` [m] from a run's ``metrics.json`` (module docstring)."""
    out = {}
    for axis in "xy":
        out[("overshoot", axis)] = max(0.0, -metrics[f"e_{axis}_min"])
        out[("undershoot", axis)] = max(0.0, metrics[f"e_{axis}_max"])
    return out
