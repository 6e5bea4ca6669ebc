"""Like-for-like runs of the MuJoCo and analytic engines, for each vehicle
(cross-validation: docs/mujoco.md for the planar vehicle, docs/six_dof.md for the free
one).

An open-loop profile is a controller like any other (a callable
``(t, eta, nu) -> tau``), one per vehicle (:data:`OPEN_LOOPS`), so both engines see the
same ``tau`` held over each step and the same disturbance sequence for the same seed
(``simulate`` draws it once).

    python -m auv_mujoco.studies.comparison [--open-loop 60] [--duration 100] [--seed 0]

prints the max |delta eta| table of ``docs/mujoco.md`` (the planar vehicle);

    python -m auv_mujoco.studies.comparison --vehicle free [--open-loop 30] [--duration 100]

the free vehicle's table of ``docs/six_dof.md`` (:func:`free_agreement`), each row the
largest difference over a run at 1 ms (RK4, both engines with Table 1 hydrodynamics):

- open loop, all six forces varying (:class:`OpenLoop6`), a thrust line off the centre
  of gravity: MuJoCo against the analytic model, positions [m] and angles [rad];
- the same in a Gauss–Markov current, for the free vehicle and (with the planar
  profile, :class:`OpenLoopProfile`) for the planar one;
- the planar reduction: the paper's scenario (hybrid and FSMC) on the free vehicle
  against the planar one on each engine, and how far the free run leaves the plane.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.simulate import simulate
from auv_mujoco.vehicles import FREE, PLANAR, VEHICLES, Vehicle, vehicle_of

__all__ = ["CURRENT", "OPEN_LOOPS", "OpenLoop6", "OpenLoopProfile", "THRUST_OFFSET",
           "compare", "format_table", "free_agreement", "main", "position_angle"]

THRUST_OFFSET = (0.05, 0.02, -0.1)  # [m]: ahead, to port and below the centre of gravity
CURRENT = {"speed": 0.3, "direction": 0.7, "std": 0.05, "time_constant": 20.0}


@dataclasses.dataclass(frozen=True)
class OpenLoopProfile:
    """``tau = (A_X sin(w_X t), A_Y cos(w_Y t), A_N sin(w_N t))``, body frame.

    Amplitudes ``A`` [N, N, N m] and angular frequencies ``w`` [rad/s]; the defaults
    are the cross-validation's: (50 sin 0.5t, 30 cos 0.3t, 5 sin 0.7t).
    """

    amplitudes: tuple[float, float, float] = (50.0, 30.0, 5.0)
    omegas: tuple[float, float, float] = (0.5, 0.3, 0.7)

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        (a_x, a_y, a_n), (w_x, w_y, w_n) = self.amplitudes, self.omegas
        return np.array([a_x * math.sin(w_x * t), a_y * math.cos(w_y * t),
                         a_n * math.sin(w_n * t)])


@dataclasses.dataclass(frozen=True)
class OpenLoop6:
    """``tau_i = c_i + A_i sin(w_i t + phase_i)`` on (X, Y, Z, K, M, N), body frame
    [N, N, N, N m, N m, N m]: every force and moment of the free vehicle varies."""

    offsets: tuple[float, ...] = (60.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    amplitudes: tuple[float, ...] = (40.0, 30.0, 20.0, 3.0, 15.0, 10.0)
    omegas: tuple[float, ...] = (0.3, 0.2, 0.25, 0.5, 0.4, 0.15)
    phases: tuple[float, ...] = (0.0, 1.0, 2.0, 0.0, 0.5, 0.3)

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        return np.array([c + a * math.sin(w * t + p) for c, a, w, p in
                         zip(self.offsets, self.amplitudes, self.omegas, self.phases,
                             strict=True)])


# Vehicle name -> its open-loop profile (one force or moment per motor).
OPEN_LOOPS = {PLANAR.name: OpenLoopProfile(), FREE.name: OpenLoop6()}
_POSITIONS = (0, 1, 2)  # slots of x, y, z (the others are angles)


def compare(controller, *, vehicle: Vehicle | str = PLANAR,
            mujoco_options: dict | None = None, **common):
    """Run ``controller`` on both engines with ``vehicle`` and the same ``simulate``
    keywords (``duration``, ``dt``, ``seed``, ``noise_std``, scenario and gain options,
    hence the same disturbance sequence); ``mujoco_options`` go to the MuJoCo engine
    only. Returns ``(max |delta eta| per coordinate (dof,), mujoco Result, analytic
    Result)``."""
    common = {**common, "dof": vehicle_of(vehicle).dof}
    mj = simulate(controller, "mujoco", **common, **(mujoco_options or {}))
    an = simulate(controller, "analytic", **common)
    return np.abs(mj.eta - an.eta).max(axis=0), mj, an


def position_angle(deviation, vehicle: Vehicle | str) -> list[float]:
    """``[max over the positions, max over the angles]`` of a per-coordinate
    ``deviation`` of ``vehicle`` (:func:`compare`'s first value)."""
    vehicle = vehicle_of(vehicle)
    parts = ([d for d, s in zip(deviation, vehicle.slots, strict=True) if s in _POSITIONS],
             [d for d, s in zip(deviation, vehicle.slots, strict=True) if s not in _POSITIONS])
    return [float(max(p)) for p in parts]


def free_agreement(duration: float = 30.0, paper_duration: float = 100.0) -> dict[str, list]:
    """The free vehicle's measurements of the module docstring: name -> list of floats.

    ``open loop 6`` / ``current 6``: [max |delta position|, max |delta angle|];
    ``current 3``: [max |delta (x, y)|, max |delta psi|] (the planar vehicle);
    ``reduction <controller>``: [max |delta (x, y)| MuJoCo, analytic, max |z|, |phi|,
    |theta| (both engines)].
    """
    out = {}
    for label, vehicle, extra in (("open loop 6", FREE, {}),
                                  ("current 6", FREE, {"current": CURRENT}),
                                  ("current 3", PLANAR, {"current": CURRENT})):
        offset = {"thrust_offset": THRUST_OFFSET} if "thrust_offset" in vehicle.scenario \
            else {}
        deviation, _, _ = compare(OPEN_LOOPS[vehicle.name], vehicle=vehicle,
                                  duration=duration, **offset, **extra)
        out[label] = position_angle(deviation, vehicle)
    out_of_plane = [i for i, s in enumerate(FREE.slots) if s in (2, 3, 4)]
    for controller in ("hybrid", "fsmc"):
        row = []
        plane = []
        for engine in ("mujoco", "analytic"):
            r3 = simulate(controller, engine, duration=paper_duration)
            r6 = simulate(controller, engine, duration=paper_duration, dof=FREE.dof)
            row.append(float(np.abs(r6.planar_eta()[:, :2] - r3.eta[:, :2]).max()))
            plane.append(np.abs(r6.eta[:, out_of_plane]).max(axis=0))
        out[f"reduction {controller}"] = row + [float(v) for v in np.max(plane, axis=0)]
    return out


def format_table(values: dict) -> str:
    """:func:`free_agreement`'s measurements as the Markdown table of docs/six_dof.md."""
    def e(v):
        return f"{v:.1e}"
    rows = ["| run (RK4, 1 ms) | compared | max \\|Δ position\\| | max \\|Δ angle\\| |",
            "|---|---|---|---|"]
    labels = {"open loop 6": "open loop, six forces, thrust line off the CG",
              "current 6": "the same in a Gauss–Markov current",
              "current 3": "planar vehicle, open loop in the current"}
    for key, label in labels.items():
        pos, ang = values[key]
        rows.append(f"| {label} | MuJoCo vs analytic | {e(pos)} m | {e(ang)} rad |")
    for controller in ("hybrid", "fsmc"):
        d_mj, d_an, z, phi, theta = values[f"reduction {controller}"]
        rows.append(f"| paper's scenario, {controller}, dof=6 vs dof=3 | MuJoCo; analytic | "
                    f"{e(d_mj)} m; {e(d_an)} m | \\|z\\| {e(z)} m, \\|phi\\| {e(phi)}, "
                    f"\\|theta\\| {e(theta)} rad |")
    return "\n".join(rows)


# Vehicle name -> the default open-loop run of its table [s].
OPEN_LOOP_DURATIONS = {PLANAR.name: 60.0, FREE.name: 30.0}


def main(argv=None) -> None:
    """Print max |delta eta| between the engines (table1, RK4) for a vehicle: the open
    loop and the closed loops of the cross-validation (planar), or :func:`free_agreement`
    (free). ``python -m auv_mujoco.studies.comparison --help``."""

    from auv_mujoco.clitools import CommandParser

    p = CommandParser("python -m auv_mujoco.studies.comparison",
                      "MuJoCo (table1 hydrodynamics) against the analytic engine: the largest "
                      "|delta eta| of an open loop and of closed loops. The table goes to "
                      "stdout, a progress bar to stderr. With --vehicle free: the free "
                      "vehicle in open loop, in a current, and the planar reduction of the "
                      "paper's scenario, as a Markdown table (a minute or two: the first run "
                      "compiles the loops).")
    p.add_argument("--vehicle", choices=tuple(VEHICLES), default=PLANAR.name,
                   help="the vehicle (default %(default)s)")
    p.add_argument("--open-loop", type=float, default=None,
                   help="open-loop run [s] (default 60 planar, 30 free)")
    p.add_argument("--duration", type=float, default=100.0,
                   help="closed-loop run [s] (default 100)")
    p.add_argument("--controllers", default="hybrid,fsmc",
                   help="comma list (default hybrid,fsmc; planar)")
    p.add_argument("--seed", type=int, default=0, help="disturbance seed (default 0; planar)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    open_loop = (OPEN_LOOP_DURATIONS[args.vehicle] if args.open_loop is None
                 else args.open_loop)
    print(TABLES[args.vehicle](args, open_loop))


def _free_table(args, open_loop: float) -> str:
    return format_table(free_agreement(open_loop, args.duration))


def _planar_table(args, open_loop: float) -> str:
    from tqdm import tqdm

    runs = [("open loop", OpenLoopProfile(), open_loop)]
    runs += [(c, c, args.duration) for c in args.controllers.split(",")]
    rows = []
    with tqdm(runs, desc="comparison", unit="run", disable=args.quiet, leave=False) as bar:
        for label, controller, duration in bar:
            bar.set_postfix_str(label)
            dev, _, _ = compare(controller, duration=duration, seed=args.seed)
            rows.append(f"| {label} | {duration:g} | "
                        + " | ".join(f"{d:.2e}" for d in dev) + " |")
    return ("| run | duration [s] | max abs delta x [m] | max abs delta y [m] | "
            "max abs delta psi [rad] |\n|---|---|---|---|---|\n" + "\n".join(rows))


# Vehicle name -> its cross-validation table, printed by main.
TABLES = {PLANAR.name: _planar_table, FREE.name: _free_table}


if __name__ == "__main__":
    main()
