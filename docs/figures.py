"""Measure every figure the documentation prints, and keep the documents in step.

    python docs/figures.py                 # measure and print every figure (~30 s)
    python docs/figures.py --group study   # one group: study, readings, crossval, fluid
    python docs/figures.py --write         # also store them in docs/figures.json and
                                           # rewrite the generated tables and sentences

Each figure is measured through the public API, by the same calls as the command the
documents name beside it (``python -m auv_mujoco.run``, ``python -m
auv_mujoco.studies.comparison``, ``python -m auv_mujoco.studies.fluid_table``), and printed
with that command. ``docs/figures.json`` holds the values the documents print, with the
tolerance within which a fresh measurement must agree; ``tests/test_docs.py`` checks the
documents against the file and the file against fresh measurements. The tables sit
between ``<!-- figures:NAME -->`` and ``<!-- /figures:NAME -->`` in the documents; the
sentences are found by rendering them from the stored values.

Timing figures (``benchmarks/``) are not measured here: ``docs/figures.json`` lists each
with the benchmark that prints it and the day it was measured.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FIGURES_JSON = ROOT / "docs" / "figures.json"
GROUPS = ("model", "study", "readings", "crossval", "fluid", "fluid-open-loop", "six_dof")
REL_TOL = 0.02  # default: a fresh measurement within 2 % of the stored value
# Differences at rounding level (the engines' cross-validation, FastGL vs the direct
# sum): any change in the order of floating-point operations moves them; stored to
# within 10 %, and they must stay far below the tolerances the docs state.
ROUNDING_REL_TOL = 0.10

COMMANDS = {
    "model": "python docs/figures.py --group model",
    "study": "python -m auv_mujoco.run (summary table) or python docs/figures.py",
    "readings": "python docs/figures.py --group readings",
    "crossval": "python -m auv_mujoco.studies.comparison",
    "fluid": "python -m auv_mujoco.studies.fluid_table",
}
COMMANDS["fluid-open-loop"] = COMMANDS["fluid"]
COMMANDS["six_dof"] = "python -m auv_mujoco.studies.comparison --vehicle free"
STUDY_RUNS = {  # label -> (controller, options); the paper scenario: 100 s, 1 ms, 0.1 N
    "fsmc": ("fsmc", {}),
    "hybrid": ("hybrid", {}),
    "sat": ("hybrid", {"switching": "sat"}),
    "pd": ("pd", {}),
}


# --- measurements ------------------------------------------------------------------
def _tracking(result) -> list[float]:
    """max |e_x|, max |e_y| [m], RMS |e| [m], HF RMS tau after 5 s [N]: the run summary's
    columns (``auv_mujoco.run.summary``)."""
    from auv_mujoco.metrics import rms_error_norm, steady_metrics

    e = result.error
    return [float(np.abs(e[:, 0]).max()), float(np.abs(e[:, 1]).max()),
            rms_error_norm(result.metrics()), steady_metrics(result)["hf_rms_tau"]]


def measure_model(values: dict) -> None:
    """The model card's numbers, read from the compiled MJCF and the Table 1 split."""
    import mujoco

    from auv_mujoco import AUVParams
    from auv_mujoco.mujoco import load_model, resolve_ids, table1_split
    from auv_mujoco.mujoco.hydrodynamics import configure

    model = load_model()
    configure("table1", model, resolve_ids(model), AUVParams())
    hull = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "hull")
    values["model.hull_volume"] = 4 / 3 * math.pi * float(np.prod(model.geom_size[hull]))
    sway = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, "sway")
    split = table1_split(AUVParams())
    values["model.sway_gear"] = float(np.abs(model.actuator_gear[sway]).max())
    values["model.sway_applied_damping"] = float(-AUVParams().Y_v * split.gear[1]
                                                 - split.damping_xy)


def measure_study(values: dict) -> None:
    """The README's study table and the sentences below it (analytic engine)."""
    from auv_mujoco import AUVParams, simulate
    from auv_mujoco.controllers import ControllerGains
    from auv_mujoco.errors import DivergenceError
    from auv_mujoco.metrics import steady_metrics

    runs = {k: simulate(c, "analytic", **o) for k, (c, o) in STUDY_RUNS.items()}
    for k, r in runs.items():
        values[f"study.{k}"] = _tracking(r)
        values[f"study.{k}.final_error"] = float(np.hypot(*r.error[-1, :2]))
    sign, sat = steady_metrics(runs["hybrid"]), steady_metrics(runs["sat"])
    values["study.tv_ratio"] = [sign["tv_tau_X"] / sat["tv_tau_X"],
                                sign["tv_tau_Y"] / sat["tv_tau_Y"]]
    g, p, h = ControllerGains(), AUVParams(), 1e-3
    jump = (h + g.alpha * h ** (2 - g.mu)) * g.K_s[0] / p.m_u  # one step's move of s
    values["study.half_surface_jump"] = jump / 2
    values["study.boundary_layer"] = g.boundary_layer
    paper = simulate("hybrid", "analytic", hybrid_sign="paper")
    values["study.paper_sign.final_error"] = [float(abs(paper.error[-1, 0])),
                                              float(abs(paper.error[-1, 1]))]
    try:
        simulate("hybrid", "analytic", equivalent="continuous")
        values["study.continuous.diverges_at"] = float("inf")
    except DivergenceError as exc:
        values["study.continuous.diverges_at"] = float(exc.t)


def measure_readings(values: dict) -> None:
    """The measurements that decide each reading of docs/readings.md."""
    from auv_mujoco import AUVParams, simulate
    from auv_mujoco.dynamics import C_matrix, D_matrix
    from auv_mujoco.fractional import FastGL, gl_weights, grunwald_letnikov

    p = AUVParams()
    fsmc = simulate("fsmc", "analytic")
    c_power = [abs(float(n @ C_matrix(p, n) @ n)) for n in fsmc.nu]
    d_power = [abs(float(n @ D_matrix(p, n) @ n)) for n in fsmc.nu]
    values["readings.coriolis_power"] = [max(c_power), max(d_power)]  # [W]
    coast = simulate(lambda t, eta, nu: np.zeros(3), "analytic", duration=30.0,
                     noise_std=0.0, nu0=(1.0, 0.0, 0.0))
    values["readings.coast"] = [float(coast.eta[-1, 0]), float(coast.nu[-1, 0])]
    # Eq. 30: D^1.5 t^2 at t = 1 (exact 2 / Gamma(1.5)), h = 1 ms.
    h = 1e-3
    t = np.arange(0.0, 1.0 + h / 2, h)
    f = t**2
    integer_n = sum((-1) ** j * math.comb(2, j) * f[-1 - j] for j in range(3)) * h**-1.5
    values["readings.gl_t2"] = [2 / math.gamma(1.5), float(grunwald_letnikov(f, 1.5, h)[-1]),
                                float(integer_n)]
    # Eqs. 12-13: d/dt D^1.5 t^2 (exact 1 / Gamma(1.5)) against D^2.5 and 1.5 D^0.5.
    d15 = grunwald_letnikov(f, 1.5, h)
    values["readings.surface_derivative"] = [
        1 / math.gamma(1.5), float((d15[-1] - d15[-2]) / h),
        float(grunwald_letnikov(f, 2.5, h)[-1]), float(1.5 * grunwald_letnikov(f, 0.5, h)[-1])]
    paper = simulate("fsmc", "analytic", equivalent="paper")
    values["readings.paper_equivalent.fsmc"] = [float(np.abs(paper.error[:, 0]).max()),
                                                float(np.abs(paper.error[:, 1]).max())]
    # Eq. 23: how often the hybrid's error is negative (where e^(1/2) is not real).
    hyb = simulate("hybrid", "analytic")
    negative = hyb.error[:, :2] < 0
    values["readings.negative_error"] = [float(hyb.t[np.argmax(negative.any(axis=1))]),
                                         float(negative.any(axis=1).mean())]
    # FastGL (the controllers' operator) against the direct sum, 5000 samples.
    rng = np.random.default_rng(0)
    x = np.cumsum(rng.standard_normal(5000)) * h
    op = FastGL(1.5, h)
    fast = np.array([op.push(v)[0] for v in x])
    direct = np.convolve(gl_weights(1.5, x.size), x)[: x.size] * h**-1.5  # direct sums
    values["readings.fastgl_vs_direct"] = float(np.abs(fast - direct).max()
                                                / np.abs(direct).max())


def _crossval_runs(cache: dict) -> dict:
    """``python -m auv_mujoco.studies.comparison``'s runs (MuJoCo table1 vs analytic)."""
    if "crossval" not in cache:
        from auv_mujoco.studies.comparison import OpenLoopProfile, compare

        cache["crossval"] = {"open loop": compare(OpenLoopProfile(), duration=60.0, seed=0)}
        for c in ("hybrid", "fsmc"):
            cache["crossval"][c] = compare(c, duration=100.0, seed=0)
    return cache["crossval"]


def measure_crossval(values: dict, cache: dict) -> None:
    for label, (dev, _, _) in _crossval_runs(cache).items():
        values[f"crossval.{label}"] = [float(d) for d in dev]


FLUID_ERRORS = ("max_abs_e_x", "max_abs_e_y", "rms_e_x", "rms_e_y", "max_abs_psi")


def measure_fluid(values: dict, cache: dict) -> None:
    """The fluid-vs-Table 1 table (``auv_mujoco.studies.fluid_table``), its table1 and
    analytic columns taken from the cross-validation's runs (the same runs)."""
    import mujoco

    from auv_mujoco import AUVParams, simulate
    from auv_mujoco.engines.mujoco_engine import MujocoEngine
    from auv_mujoco.metrics import tracking_errors
    from auv_mujoco.studies.calibration import calibrate, hull_residual
    from auv_mujoco.studies.fluid import (
        apparent_inertia,
        decelerating_force,
        fluid_drag,
        rms,
        table1_drag,
    )
    from auv_mujoco.studies.fluid_table import _quadratic_floor

    params, dt = AUVParams(), 1e-3
    cal = calibrate(params)
    engines = {"table1": {"hydrodynamics": "table1"}, "fluid": {"hydrodynamics": "fluid"},
               "calibrated": {"hydrodynamics": "fluid", "fluid_hull": cal.hull}}
    exact = (params.m_u, params.m_v, params.m_r)
    for axis, name in enumerate(("surge", "sway", "yaw")):
        inertia = {k: apparent_inertia(MujocoEngine(params, dt, **o), axis)
                   for k, o in engines.items()}
        values[f"fluid.inertia.{name}"] = [exact[axis], *inertia.values()]
        for speed in (0.1, 1.0):
            values[f"fluid.drag.{name}.{speed:g}"] = [table1_drag(params, axis, speed)] + [
                decelerating_force(MujocoEngine(params, dt, **o), axis, speed, inertia[k])
                for k, o in engines.items()]
    cache["hull"] = cal.hull
    fluid = MujocoEngine(params, dt, hydrodynamics="fluid")
    hull = mujoco.mj_name2id(fluid.model, mujoco.mjtObj.mjOBJ_GEOM, "hull")
    density = float(fluid.model.opt.density)
    values["fluid.virtual_mass"] = [float(x) * density for x in fluid.model.geom_fluid[hull, 6:9]]
    values["fluid.linear_drag"] = [  # [N per m/s], [N m per rad/s]: the slope at rest
        float(fluid_drag(fluid.model, mujoco.MjData(fluid.model), fluid.ids.dof, axis,
                         [1e-6])[0] / 1e-6) for axis in range(3)]
    cross = _crossval_runs(cache)
    for ctrl in ("hybrid", "fsmc"):
        _, mj, an = cross[ctrl]
        runs = [an, mj] + [simulate(ctrl, "mujoco", duration=100.0, dt=dt, **o)
                           for k, o in engines.items() if k != "table1"]
        errs = [tracking_errors(r) for r in runs]
        for key in FLUID_ERRORS:
            values[f"fluid.{ctrl}.{key}"] = [e[key] for e in errs]
    values["fluid.calibration"] = [cal.residual_initial, rms(hull_residual(cal.hull, params)),
                                   _quadratic_floor(params), *cal.hull.semi_axes,
                                   *cal.hull.fluidcoef[:3]]
    values["fluid.calibration.iterations"] = float(cal.iterations)


def measure_fluid_open_loop(values: dict, cache: dict) -> None:
    """The fluid table's open-loop rows (60 s of the open-loop profile: the pure loop,
    a callable controller is not compiled; the costliest rows)."""
    from auv_mujoco import simulate
    from auv_mujoco.studies.calibration import calibrate
    from auv_mujoco.studies.comparison import OpenLoopProfile

    hull = cache.get("hull") or calibrate().hull
    cross = _crossval_runs(cache)
    analytic = cross["open loop"][2]
    fluid = [simulate(OpenLoopProfile(), "mujoco", duration=60.0, hydrodynamics="fluid", **o)
             for o in ({}, {"fluid_hull": hull})]
    for k, coord in enumerate(("x", "y", "psi")):
        values[f"fluid.open_loop.{coord}"] = [0.0, float(cross["open loop"][0][k])] + [
            float(np.abs(r.eta[:, k] - analytic.eta[:, k]).max()) for r in fluid]


def measure_six_dof(values: dict) -> None:
    """The 6-DOF cross-validation and planar reduction (``auv_mujoco.studies.comparison
    --vehicle free``)."""
    from auv_mujoco.studies.comparison import free_agreement as agreement

    for label, row in agreement().items():
        values[f"six_dof.{label}"] = [float(x) for x in row]


def measure(groups=GROUPS, progress=None) -> dict:
    """Every figure of ``groups``: name -> float or list of floats."""
    values, cache = {}, {}
    steps = {"model": lambda: measure_model(values),
             "study": lambda: measure_study(values),
             "readings": lambda: measure_readings(values),
             "crossval": lambda: measure_crossval(values, cache),
             "fluid": lambda: measure_fluid(values, cache),
             "fluid-open-loop": lambda: measure_fluid_open_loop(values, cache),
             "six_dof": lambda: measure_six_dof(values)}
    for g in groups:
        start = time.perf_counter()
        steps[g]()
        if progress:
            progress(g, time.perf_counter() - start)
    return values


def group_of(name: str) -> str:
    return "fluid-open-loop" if name.startswith("fluid.open_loop") else name.split(".", 1)[0]


def tolerance_of(name: str) -> float:
    """Relative tolerance of figure ``name`` (see ``REL_TOL``, ``ROUNDING_REL_TOL``)."""
    if group_of(name) in ("crossval", "six_dof") or name == "readings.fastgl_vs_direct":
        return ROUNDING_REL_TOL
    if name == "readings.coriolis_power":
        return math.inf  # checked as "rounding level": see tests/test_docs.py
    return REL_TOL


# --- formatting ----------------------------------------------------------------------
def length(v: float, small: str = "µm") -> str:
    """A length [m] in m (>= 0.1), cm, mm (>= 1 mm) or, below, ``small`` (µm or mm)."""
    if v >= 0.1:
        return f"{v:.2f} m"
    if v >= 0.01:
        return f"{v * 100:.1f} cm"
    if v >= 1e-3 or small == "mm":
        return f"{v * 1e3:.1f} mm" if v >= 1e-3 else f"{v * 1e3:.2f} mm"
    return f"{v * 1e6:.0f} µm"


def _mm(v: float) -> str:
    return length(v, small="mm")


def force(v: float) -> str:
    return f"{v:.0f} N" if v >= 100 else f"{v:.2g} N"


def sci(v: float, digits: int = 2) -> str:
    """``1.2e-14``: scientific notation with ``digits`` significant digits."""
    mantissa, exponent = f"{v:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def g4(v: float) -> str:
    """The fluid table's number format (``auv_mujoco.studies.fluid_table``)."""
    return f"{v:.4g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}"


def thousands(v: float) -> str:
    return f"{v / 1e3:.1f}e3"


# --- the generated tables ------------------------------------------------------------
def table_study(v: dict) -> str:
    phi = v["study.boundary_layer"]
    rows = [("FSMC", "fsmc"), ("hybrid (paper's `sign`)", "hybrid"),
            (f"hybrid, boundary layer `sat(s/{phi:g} m/s)`", "sat"),
            ("PD (the hybrid's `u_h` alone)", "pd")]
    out = ["| | max \\|e_x\\| | max \\|e_y\\| | RMS \\|e\\| | HF RMS tau after 5 s "
           "(chattering) |", "|---|---|---|---|---|"]
    for label, key in rows:
        ex, ey, rms, hf = v[f"study.{key}"]
        out.append(f"| {label} | {_mm(ex)} | {_mm(ey)} | {_mm(rms)} | {force(hf)} |")
    return "\n".join(out)


def table_crossval(v: dict) -> str:
    out = ["| run (RK4, 1 ms) | max \\|Δx\\| | max \\|Δy\\| | tolerance |", "|---|---|---|---|"]
    for label, key, tol in (("open loop, 60 s", "open loop", "1e-9"),
                            ("hybrid closed loop, 100 s", "hybrid", "1e-6"),
                            ("FSMC closed loop, 100 s", "fsmc", "1e-6")):
        dx, dy, _ = v[f"crossval.{key}"]
        out.append(f"| {label} | {sci(dx)} m | {sci(dy)} m | {tol} |")
    return "\n".join(out)


def table_crossval_detail(v: dict) -> str:
    out = ["| run | duration [s] | max abs delta x [m] | max abs delta y [m] | "
           "max abs delta psi [rad] |", "|---|---|---|---|---|"]
    for label, key, duration in (
            ("open loop `tau = (50 sin 0.5t, 30 cos 0.3t, 5 sin 0.7t)`", "open loop", 60),
            ("hybrid", "hybrid", 100), ("fsmc", "fsmc", 100)):
        out.append(f"| {label} | {duration} | "
                   + " | ".join(sci(d, 3) for d in v[f"crossval.{key}"]) + " |")
    return "\n".join(out)


def table_fluid(v: dict) -> str:
    out = ["| quantity | Table 1 (analytic) | MuJoCo table1 | MuJoCo fluid | "
           "fluid, calibrated |", "|---|---|---|---|---|"]

    def row(label, key):
        out.append(f"| {label} | " + " | ".join(g4(x) for x in v[key]) + " |")

    units = {"surge": ("kg", "N", "m/s"), "sway": ("kg", "N", "m/s"),
             "yaw": ("kg m^2", "N m", "rad/s")}
    for name, (mass, _, _) in units.items():
        row(f"apparent {name} inertia [{mass}]", f"fluid.inertia.{name}")
    for name, (_, f, s) in units.items():
        for speed in (0.1, 1.0):
            row(f"{name} drag at {speed:g} {s} [{f}]", f"fluid.drag.{name}.{speed:g}")
    for coord, unit in (("x", "m"), ("y", "m"), ("psi", "rad")):
        row(f"open loop 60 s: max abs delta {coord} [{unit}]", f"fluid.open_loop.{coord}")
    for ctrl in ("hybrid", "fsmc"):
        for key in FLUID_ERRORS:
            unit = "rad" if key.endswith("psi") else "m"
            row(f"{ctrl} 100 s: {key} [{unit}]", f"fluid.{ctrl}.{key}")
    return "\n".join(out)


def table_calibration(v: dict) -> str:
    r0, r1, floor, a, b, c, blunt, slender, angular = v["fluid.calibration"]
    return (f"Calibration (speeds 0.05..1, 20 points per axis, "
            f"{v['fluid.calibration.iterations']:.0f} iterations): RMS scaled drag residual "
            f"{r0:.4g} (default hull) -> {r1:.4g} (calibrated); the best any drag "
            f"proportional to s\\|s\\| can reach is {floor:.4g}. Fitted semi-axes "
            f"({a:.4g}, {b:.4g}, {c:.4g}) m; fluidcoef blunt {blunt:.4g}, slender "
            f"{slender:.4g}, angular {angular:.4g} (Kutta and Magnus lift kept at 1, 1).")


def table_six_dof(v: dict) -> str:
    from auv_mujoco.studies.comparison import format_table

    return format_table({k.removeprefix("six_dof."): v[k] for k in list(v)
                         if k.startswith("six_dof.")})


def table_out_of_plane(v: dict) -> str:
    """The 6-DOF vehicle's out-of-plane parameters: code defaults and their rules (not
    measured: the table is the code's, so it cannot drift from it)."""
    from auv_mujoco.params import OUT_OF_PLANE, AUVParams

    p = AUVParams()
    out = ["| parameter | value | unit | source or assumption |", "|---|---|---|---|"]
    for name, (unit, rule) in OUT_OF_PLANE.items():
        out.append(f"| `{name}` | {getattr(p, name):g} | {unit} | {rule} |")
    return "\n".join(out)


TABLES = {  # block name -> (document, renderer)
    "study": ("README.md", table_study),
    "crossval": ("README.md", table_crossval),
    "crossval-detail": ("docs/mujoco.md", table_crossval_detail),
    "fluid": ("docs/mujoco.md", table_fluid),
    "calibration": ("docs/mujoco.md", table_calibration),
    "six-dof": ("docs/six_dof.md", table_six_dof),
    "out-of-plane": ("docs/six_dof.md", table_out_of_plane),
}


# --- the generated sentences ---------------------------------------------------------
def _range_cm(a: float, b: float) -> str:
    lo, hi = sorted((a * 100, b * 100))
    return f"{lo:.1f} cm" if f"{lo:.1f}" == f"{hi:.1f}" else f"{lo:.1f}–{hi:.1f} cm"


SENTENCES = {  # name -> (document, renderer)
    "c-volume": ("models/README.md", lambda v: (
        f"displacing {v['model.hull_volume']:.3f} m^3")),
    "c-gear": ("models/README.md", lambda v: (
        f"**sway gear `s_v = m_u / m_v = {v['model.sway_gear']:.5f}`**")),
    "c-damping": ("models/README.md", lambda v: (
        f"sway's `s_v * 100 - 70 = {v['model.sway_applied_damping']:.2f}` applied")),
    "m-gear": ("docs/mujoco.md", lambda v: (
        f"**sway motor's gear is `s_v = m_u / m_v = 215/265 = {v['model.sway_gear']:.5f}`**")),
    "final-errors": ("README.md", lambda v: (
        f"ending {length(v['study.fsmc.final_error'])} off against the hybrid's "
        f"{length(v['study.hybrid.final_error'])}")),
    "surface-jump": ("README.md", lambda v: (
        f"(~{v['study.half_surface_jump']:.2f} m/s at the paper's gains)")),
    "tv-ratio": ("README.md", lambda v: (
        "(total variation of X and Y after 5 s ÷ "
        f"{thousands(v['study.tv_ratio'][0])} and {thousands(v['study.tv_ratio'][1])})")),
    "paper-sign": ("README.md", lambda v: (
        "keeps a steady offset of "
        f"{_range_cm(*v['study.paper_sign.final_error'])} (x, y at 100 s)")),
    "continuous": ("README.md", lambda v: (
        f"diverges within {v['study.continuous.diverges_at'] * 1e3:.0f} ms at h = 1 ms")),
    "fastgl": ("README.md", lambda v: (
        f"equal to the direct sum to {sci(v['readings.fastgl_vs_direct'], 1)} of its largest "
        "value")),
    "r-coriolis": ("docs/readings.md", lambda v: (
        f"at most {sci(v['readings.coriolis_power'][0], 1)} W, against damping powers of up "
        f"to {v['readings.coriolis_power'][1]:.2f} W")),
    "r-coast": ("docs/readings.md", lambda v: (
        f"comes to rest {v['readings.coast'][0]:.2f} m from where it started (u = "
        f"{sci(v['readings.coast'][1], 1)} m/s after 30 s)")),
    "r-gl": ("docs/readings.md", lambda v: (
        f"exact value 2/Γ(1.5) = {v['readings.gl_t2'][0]:.4f}; the generalized weights give "
        f"{v['readings.gl_t2'][1]:.4f}, the weights of binom(2, j) give "
        f"{v['readings.gl_t2'][2]:.4f}")),
    "r-derivative": ("docs/readings.md", lambda v: (
        f"exact 1/Γ(1.5) = {v['readings.surface_derivative'][0]:.4f}; the difference "
        f"quotient of the GL sequence gives {v['readings.surface_derivative'][1]:.4f}, "
        f"D^2.5 e gives {v['readings.surface_derivative'][2]:.4f}, and the printed "
        f"mu D^0.5 e gives {v['readings.surface_derivative'][3]:.4f}")),
    "r-paper-equivalent": ("docs/readings.md", lambda v: (
        f"max |e_x| = {_mm(v['readings.paper_equivalent.fsmc'][0])}, max |e_y| = "
        f"{_mm(v['readings.paper_equivalent.fsmc'][1])}")),
    "r-continuous": ("docs/readings.md", lambda v: (
        f"diverges at t = {v['study.continuous.diverges_at'] * 1e3:.0f} ms")),
    "r-sign": ("docs/readings.md", lambda v: (
        f"settles {_mm(v['study.paper_sign.final_error'][0])} and "
        f"{_mm(v['study.paper_sign.final_error'][1])} off in x and y; with `+` the hybrid "
        f"ends {length(v['study.hybrid.final_error'])} off")),
    "r-sqrt": ("docs/readings.md", lambda v: (
        f"first negative at t = {v['readings.negative_error'][0]:.2f} s, and negative in x "
        f"or y on {v['readings.negative_error'][1]:.0%} of the samples")),
    "m-virtual-mass": ("docs/mujoco.md", lambda v: (
        f"gives the hull a sway virtual mass of {v['fluid.virtual_mass'][1]:.0f} kg")),
    "m-viscous": ("docs/mujoco.md", lambda v: (
        f"Its viscous drag at water's viscosity is ~{max(v['fluid.linear_drag'][:2]):.1g} N "
        "per m/s")),
    "m-fluid-hybrid": ("docs/mujoco.md", lambda v: (
        f"max |e_y| {v['fluid.hybrid.max_abs_e_y'][2]:.2f} m, RMS "
        f"{v['fluid.hybrid.rms_e_y'][2]:.2f} m, with |psi| reaching "
        f"{v['fluid.hybrid.max_abs_psi'][2]:.2f} rad ({v['fluid.hybrid.max_abs_psi'][0]:.2f} "
        "rad with Table 1)")),
}


def render_blocks(values: dict) -> dict[str, tuple[str, str]]:
    return {name: (doc, fn(values)) for name, (doc, fn) in TABLES.items()}


def render_sentences(values: dict) -> dict[str, tuple[str, str]]:
    return {name: (doc, fn(values)) for name, (doc, fn) in SENTENCES.items()}


def block_pattern(name: str) -> re.Pattern:
    n = re.escape(name)
    return re.compile(rf"(<!-- figures:{n} -->)\n?(.*?)\n?(<!-- /figures:{n} -->)", re.S)


def find_sentence(text: str, sentence: str) -> tuple[int, int] | None:
    """Where ``sentence`` occurs in ``text``, any run of white space matching any other
    (the documents wrap lines anywhere); None if it does not."""
    pattern = r"\s+".join(re.escape(word) for word in sentence.split())
    m = re.search(pattern, text)
    return None if m is None else m.span()


def read_block(text: str, name: str) -> str | None:
    m = block_pattern(name).search(text)
    return None if m is None else m.group(2)


# --- the stored file -----------------------------------------------------------------
def load() -> dict:
    return json.loads(FIGURES_JSON.read_text(encoding="utf-8"))


def _stored_entry(name: str, value) -> dict:
    return {"value": value, "rel_tol": tolerance_of(name), "command": COMMANDS[group_of(name)]}


def write(values: dict) -> list[str]:
    """Store ``values`` (merged into docs/figures.json) and rewrite the documents' tables
    and sentences; returns what changed or could not be found."""
    data = load() if FIGURES_JSON.exists() else {"figures": {}, "timings": []}
    old = {k: e["value"] for k, e in data["figures"].items()}
    new = {**old, **values}
    notes = []
    docs: dict[str, str] = {}

    def doc(path):
        if path not in docs:
            docs[path] = (ROOT / path).read_text(encoding="utf-8")
        return docs[path]

    for name, (path, text) in render_blocks(new).items():
        pattern = block_pattern(name)
        if not pattern.search(doc(path)):
            notes.append(f"{path}: no block {name}")
            continue
        docs[path] = pattern.sub(lambda m, t=text: f"{m.group(1)}\n{t}\n{m.group(3)}",
                                 doc(path))
    old_sentences = render_sentences(old) if old else {}
    for name, (path, text) in render_sentences(new).items():
        if find_sentence(doc(path), text):
            continue
        before = old_sentences.get(name, (path, None))[1]
        span = find_sentence(doc(path), before) if before is not None else None
        if span is not None:
            docs[path] = doc(path)[: span[0]] + text + doc(path)[span[1]:]
            notes.append(f"{path}: {before!r} -> {text!r}")
        else:
            notes.append(f"{path}: sentence {name} not found; write it: {text!r}")
    for path, text in docs.items():
        (ROOT / path).write_text(text, encoding="utf-8")
    data["figures"] = {k: _stored_entry(k, new[k]) for k in sorted(new)}
    FIGURES_JSON.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n",
                            encoding="utf-8")
    return notes


def _show(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(f"{x:.6g}" for x in value) + "]"
    return f"{value:.6g}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--group", default=",".join(GROUPS), help="comma list of " + ", ".join(GROUPS))
    p.add_argument("--write", action="store_true",
                   help="store in docs/figures.json and rewrite the documents")
    p.add_argument("--render", action="store_true",
                   help="only rewrite the documents from docs/figures.json (no runs)")
    args = p.parse_args(argv)
    if args.render:
        for note in write({}):
            print(note)
        return 0
    groups = [g for g in args.group.split(",") if g]
    unknown = sorted(set(groups) - set(GROUPS))
    if unknown:
        p.error(f"unknown group {unknown[0]!r}: choose from {', '.join(GROUPS)}")
    values = measure(groups, progress=lambda g, s: print(f"# {g}: {s:.1f} s", file=sys.stderr))
    for name in sorted(values):
        print(f"{name:40s} {_show(values[name]):60s} {COMMANDS[group_of(name)]}")
    if args.write:
        for note in write(values):
            print(note)
    return 0


if __name__ == "__main__":
    sys.exit(main())
