"""Fit MuJoCo's fluid hull to Table 1's damping curves by least squares.

Unknowns: the hull's semi-axes (a, b, c) [m] and the drag coefficients of
``fluidcoef`` (blunt, slender, angular) [-]. The Kutta and Magnus lift coefficients do
not act on pure surge, sway or yaw motion, so the damping curves cannot identify them:
they keep MuJoCo's defaults. The residual is :func:`~auv_mujoco.studies.fluid.drag_residual`
(fluid minus Table 1 drag per axis over a speed grid, each axis scaled by its Table 1
drag at the top speed), minimised by a projected Levenberg–Marquardt iteration on the
logarithms of the six unknowns (which keeps them positive), within box bounds that keep
the hull a plausible vehicle. Every evaluation compiles the hull with MuJoCo's compiler
and measures MuJoCo's own fluid forces.

The fluid-vs-Table 1 table of ``docs/mujoco.md``, calibration included, is printed by
``python -m auv_mujoco.studies.fluid_table``.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from auv_mujoco.mujoco.hydrodynamics import FluidHull, configure_fluid
from auv_mujoco.mujoco.model import VEHICLE_MODEL, load_model, resolve_ids
from auv_mujoco.params import AUVParams
from auv_mujoco.studies.fluid import drag_residual, rms

__all__ = ["DEFAULT_SPEEDS", "Calibration", "CalibrationSettings", "calibrate", "hull_residual"]

DEFAULT_SPEEDS = tuple(np.linspace(0.05, 1.0, 20))  # [m/s] surge/sway, [rad/s] yaw


@dataclasses.dataclass(frozen=True)
class CalibrationSettings:
    """Least-squares settings: box bounds on semi-axes [m] and drag coefficients [-],
    iteration limit, relative-step tolerance, finite-difference step (log units)."""

    semi_axis_bounds: tuple[float, float] = (0.05, 2.0)
    coefficient_bounds: tuple[float, float] = (1e-4, 10.0)
    max_iterations: int = 60
    tolerance: float = 1e-8
    fd_step: float = 1e-6
    initial_damping: float = 1e-2


@dataclasses.dataclass(frozen=True)
class Calibration:
    """Result: the initial and fitted hulls, their RMS residuals [-], iterations."""

    initial: FluidHull
    hull: FluidHull
    residual_initial: float
    residual: float
    iterations: int


def hull_residual(hull: FluidHull, params: AUVParams | None = None,
                  speeds=DEFAULT_SPEEDS) -> np.ndarray:
    """Scaled fluid-minus-Table 1 drag of ``hull`` (compiled from ``models/auv.xml``)."""
    params = AUVParams() if params is None else params
    model = load_model(VEHICLE_MODEL, hull_size=hull.semi_axes, hull_fluidcoef=hull.fluidcoef)
    ids = resolve_ids(model, VEHICLE_MODEL)
    configure_fluid(model, ids, params)
    return drag_residual(model, mujoco.MjData(model), ids.dof, params, speeds)


def _to_hull(x: np.ndarray, base: FluidHull) -> FluidHull:
    p = np.exp(x)
    return FluidHull(semi_axes=tuple(p[:3]), fluidcoef=(*p[3:6], *base.fluidcoef[3:]))


def _bounds(settings: CalibrationSettings) -> tuple[np.ndarray, np.ndarray]:
    lo = np.log([settings.semi_axis_bounds[0]] * 3 + [settings.coefficient_bounds[0]] * 3)
    hi = np.log([settings.semi_axis_bounds[1]] * 3 + [settings.coefficient_bounds[1]] * 3)
    return lo, hi


def _jacobian(fun, x, r, step):
    J = np.empty((r.size, x.size))
    for j in range(x.size):
        dx = np.zeros_like(x)
        dx[j] = step
        J[:, j] = (fun(x + dx) - r) / step
    return J


def _levenberg_marquardt(fun, x, lo, hi, settings: CalibrationSettings):
    """Projected LM: minimise |fun(x)|^2 within [lo, hi]; returns (x, r, iterations)."""
    r, lam, iterations = fun(x), settings.initial_damping, 0
    while iterations < settings.max_iterations:
        iterations += 1
        J = _jacobian(fun, x, r, settings.fd_step)
        A, g = J.T @ J, J.T @ r
        while lam < 1e12:
            x_new = np.clip(x - np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), g),
                            lo, hi)
            r_new = fun(x_new)
            if r_new @ r_new < r @ r:
                break
            lam *= 4.0
        else:
            break  # no descent step left: converged to the bound of precision
        step = np.max(np.abs(x_new - x))
        x, r, lam = x_new, r_new, lam / 3.0
        if step < settings.tolerance:
            break
    return x, r, iterations


def calibrate(params: AUVParams | None = None, initial: FluidHull | None = None,
              speeds=DEFAULT_SPEEDS,
              settings: CalibrationSettings | None = None) -> Calibration:
    """Fit semi-axes and (blunt, slender, angular) drag coefficients to Table 1."""
    params = AUVParams() if params is None else params
    initial = FluidHull() if initial is None else initial
    settings = CalibrationSettings() if settings is None else settings
    lo, hi = _bounds(settings)

    def fun(x):
        return hull_residual(_to_hull(np.clip(x, lo, hi), initial), params, speeds)

    x0 = np.clip(np.log([*initial.semi_axes, *initial.fluidcoef[:3]]), lo, hi)
    r0 = rms(fun(x0))
    x, r, iterations = _levenberg_marquardt(fun, x0, lo, hi, settings)
    return Calibration(initial=initial, hull=_to_hull(x, initial), residual_initial=r0,
                       residual=rms(r), iterations=iterations)
