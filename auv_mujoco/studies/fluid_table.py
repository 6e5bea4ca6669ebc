"""The fluid-vs-Table 1 table of ``docs/mujoco.md``, measured.

    python -m auv_mujoco.studies.fluid_table [--duration 100] [--controllers hybrid,fsmc]
        [--out FILE.md]

Columns: Table 1 (the analytic model, closed forms), MuJoCo ``table1``, MuJoCo
``fluid`` with the default hull, and ``fluid`` with the calibrated hull. Rows:
apparent inertia from a force step, drag at 0.1 and 1 (m/s or rad/s) per axis, the
open-loop max |delta eta| against the analytic engine over 60 s, closed-loop tracking
errors, and the calibration's residual.
"""

from __future__ import annotations

import numpy as np
from tqdm import tqdm

from auv_mujoco.clitools import CommandParser
from auv_mujoco.engines.mujoco_engine import MujocoEngine
from auv_mujoco.io import write_text
from auv_mujoco.metrics import tracking_errors
from auv_mujoco.mujoco.hydrodynamics import FluidHull
from auv_mujoco.params import AUVParams
from auv_mujoco.simulate import simulate
from auv_mujoco.studies.calibration import DEFAULT_SPEEDS, calibrate, hull_residual
from auv_mujoco.studies.comparison import OpenLoopProfile, compare
from auv_mujoco.studies.fluid import AXES, apparent_inertia, decelerating_force, rms, table1_drag

__all__ = ["main", "measure"]

UNITS = {"surge": ("kg", "N", "m/s"), "sway": ("kg", "N", "m/s"), "yaw": ("kg m^2", "N m", "rad/s")}
OPEN_LOOP_S = 60.0
DT = 1e-3


def _engines(hull: FluidHull) -> dict[str, dict]:
    return {"table1": {"hydrodynamics": "table1"},
            "fluid": {"hydrodynamics": "fluid"},
            "fluid, calibrated": {"hydrodynamics": "fluid", "fluid_hull": hull}}


def _fmt(x: float) -> str:
    return f"{x:.4g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.2e}"


def _row(label: str, values) -> str:
    return "| " + label + " | " + " | ".join(_fmt(v) for v in values) + " |"


def _inertia_rows(params, engines) -> tuple[list[str], dict]:
    exact = (params.m_u, params.m_v, params.m_r)
    rows, inertia = [], {}
    for axis, name in enumerate(AXES):
        for label, opts in engines.items():
            inertia[label, axis] = apparent_inertia(MujocoEngine(params, DT, **opts), axis)
        rows.append(_row(f"apparent {name} inertia [{UNITS[name][0]}]",
                         [exact[axis], *(inertia[label, axis] for label in engines)]))
    return rows, inertia


def _drag_rows(params, engines, inertia) -> list[str]:
    rows = []
    for axis, name in enumerate(AXES):
        for speed in (0.1, 1.0):
            values = [table1_drag(params, axis, speed)]
            for label, opts in engines.items():
                e = MujocoEngine(params, DT, **opts)
                values.append(decelerating_force(e, axis, speed, inertia[label, axis]))
            unit, s_unit = UNITS[name][1], UNITS[name][2]
            rows.append(_row(f"{name} drag at {speed:g} {s_unit} [{unit}]", values))
    return rows


def _open_loop_rows(engines) -> list[str]:
    devs = [compare(OpenLoopProfile(), duration=OPEN_LOOP_S, dt=DT, mujoco_options=o)[0]
            for o in engines.values()]
    return [_row(f"open loop {OPEN_LOOP_S:g} s: max abs delta {c} [{u}]",
                 [0.0, *(d[k] for d in devs)])
            for k, (c, u) in enumerate((("x", "m"), ("y", "m"), ("psi", "rad")))]


def _closed_loop_rows(controllers, duration, engines) -> list[str]:
    rows = []
    for ctrl in controllers:
        runs = [simulate(ctrl, "analytic", duration=duration, dt=DT)]
        runs += [simulate(ctrl, "mujoco", duration=duration, dt=DT, **o) for o in
                 engines.values()]
        errs = [tracking_errors(r) for r in runs]
        for key in ("max_abs_e_x", "max_abs_e_y", "rms_e_x", "rms_e_y", "max_abs_psi"):
            unit = "rad" if key.endswith("psi") else "m"
            rows.append(_row(f"{ctrl} {duration:g} s: {key} [{unit}]",
                             [e[key] for e in errs]))
    return rows


PHASES = ("calibration", "apparent inertia", "drag", "open loop", "closed loops")


def measure(controllers=("hybrid", "fsmc"), duration: float = 100.0, progress=None) -> str:
    """Run every measurement; return the Markdown table and calibration summary.
    ``progress(phase)`` is called as each of :data:`PHASES` starts."""
    step = progress or (lambda phase: None)
    params = AUVParams()
    step(PHASES[0])
    cal = calibrate(params)
    engines = _engines(cal.hull)
    head = ["| quantity | Table 1 (analytic) | MuJoCo table1 | MuJoCo fluid | "
            "fluid, calibrated |", "|---|---|---|---|---|"]
    step(PHASES[1])
    inertia_rows, inertia = _inertia_rows(params, engines)
    step(PHASES[2])
    body = inertia_rows + _drag_rows(params, engines, inertia)
    step(PHASES[3])
    body += _open_loop_rows(engines)
    step(PHASES[4])
    body += _closed_loop_rows(controllers, duration, engines)
    floor = rms(hull_residual(cal.hull, params))
    a, b, c = cal.hull.semi_axes
    blunt, slender, angular = cal.hull.fluidcoef[:3]
    notes = [
        "", f"Calibration (speeds {DEFAULT_SPEEDS[0]:g}..{DEFAULT_SPEEDS[-1]:g}, "
        f"{len(DEFAULT_SPEEDS)} points per axis, {cal.iterations} iterations): RMS scaled "
        f"drag residual {cal.residual_initial:.4g} (default hull) -> {floor:.4g} "
        f"(calibrated). Fitted semi-axes ({a:.4g}, {b:.4g}, {c:.4g}) m; fluidcoef blunt "
        f"{blunt:.4g}, slender {slender:.4g}, angular {angular:.4g} (Kutta, Magnus kept "
        f"at {cal.hull.fluidcoef[3]:g}, {cal.hull.fluidcoef[4]:g}).",
        f"Best possible with drag proportional to s|s| only: {_quadratic_floor(params):.4g}.",
    ]
    return "\n".join(head + body + notes) + "\n"


def _quadratic_floor(params: AUVParams) -> float:
    """RMS scaled residual of the best pure s|s| fit per axis (no linear term)."""
    s = np.asarray(DEFAULT_SPEEDS)
    parts = []
    for axis in range(3):
        y = np.array([table1_drag(params, axis, v) for v in s])
        k = (s**2 @ y) / (s**2 @ s**2)
        parts.append((k * s**2 - y) / table1_drag(params, axis, s[-1]))
    return rms(np.concatenate(parts))


def main(argv=None) -> None:
    p = CommandParser("python -m auv_mujoco.studies.fluid_table",
                      "MuJoCo's fluid model (default and calibrated hull) against Table 1: "
                      "inertia, drag, open and closed loops. The table goes to stdout, a "
                      "progress bar to stderr.")
    p.add_argument("--duration", type=float, default=100.0,
                   help="closed-loop run [s] (default 100)")
    p.add_argument("--controllers", default="hybrid,fsmc",
                   help="comma list (default hybrid,fsmc)")
    p.add_argument("--out", default=None, help="also write the table to this file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    with tqdm(total=len(PHASES), desc="fluid table", unit="phase", disable=args.quiet,
              leave=False) as bar:
        def progress(phase):
            if bar.n or phase != PHASES[0]:
                bar.update(1)
            bar.set_postfix_str(phase)

        text = measure(tuple(args.controllers.split(",")), args.duration, progress)
        bar.update(1)
    print(text, end="")
    if args.out:
        write_text(args.out, text)


if __name__ == "__main__":
    main()
