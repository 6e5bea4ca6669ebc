"""The 6-DOF vehicle cross-validated: MuJoCo against the analytic model, and the 6-DOF
vehicle against the planar one (docs/six_dof.md).

    python -m auv_mujoco.studies.agreement6 [--duration 30] [--paper-duration 100]

prints three measurements, each the largest difference over a run at 1 ms (RK4, both
engines with Table 1 hydrodynamics):

- open loop, all six forces varying (:class:`OpenLoop6`), a thrust line off the centre
  of gravity: MuJoCo against the analytic model, positions [m] and angles [rad];
- the same in a Gauss–Markov current, for the 6-DOF vehicle and (with the planar
  profile of :mod:`.comparison`) for the planar one;
- the planar reduction: the paper's scenario (hybrid and FSMC) with ``dof=6`` against
  ``dof=3`` on each engine, and how far the 6-DOF run leaves the plane.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.simulate import simulate
from auv_mujoco.studies.comparison import OpenLoopProfile

__all__ = ["CURRENT", "OpenLoop6", "THRUST_OFFSET", "main", "measure"]

THRUST_OFFSET = (0.05, 0.02, -0.1)  # [m]: ahead, to port and below the centre of gravity
CURRENT = {"speed": 0.3, "direction": 0.7, "std": 0.05, "time_constant": 20.0}


@dataclasses.dataclass(frozen=True)
class OpenLoop6:
    """``tau_i = c_i + A_i sin(w_i t + phase_i)`` on (X, Y, Z, K, M, N), body frame
    [N, N, N, N m, N m, N m]: every force and moment varies."""

    offsets: tuple[float, ...] = (60.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    amplitudes: tuple[float, ...] = (40.0, 30.0, 20.0, 3.0, 15.0, 10.0)
    omegas: tuple[float, ...] = (0.3, 0.2, 0.25, 0.5, 0.4, 0.15)
    phases: tuple[float, ...] = (0.0, 1.0, 2.0, 0.0, 0.5, 0.3)

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        return np.array([c + a * math.sin(w * t + p) for c, a, w, p in
                         zip(self.offsets, self.amplitudes, self.omegas, self.phases,
                             strict=True)])


def _engines(controller, **options):
    """(MuJoCo, analytic) Results of one run."""
    return (simulate(controller, "mujoco", **options),
            simulate(controller, "analytic", **options))


def _max_abs(a: np.ndarray) -> float:
    return float(np.abs(a).max())


def measure(duration: float = 30.0, paper_duration: float = 100.0) -> dict[str, list]:
    """The measurements of the module docstring: name -> list of floats.

    ``open loop 6`` / ``current 6``: [max |delta position|, max |delta angle|];
    ``current 3``: [max |delta (x, y)|, max |delta psi|]; ``reduction <controller>``:
    [max |delta (x, y)| MuJoCo, analytic, max |z|, |phi|, |theta| (both engines)].
    """
    out = {}
    open6 = {"duration": duration, "dof": 6, "thrust_offset": THRUST_OFFSET}
    for label, extra in (("open loop 6", {}), ("current 6", {"current": CURRENT})):
        mj, an = _engines(OpenLoop6(), **open6, **extra)
        out[label] = [_max_abs(mj.eta[:, :3] - an.eta[:, :3]),
                      _max_abs(mj.eta[:, 3:] - an.eta[:, 3:])]
    mj, an = _engines(OpenLoopProfile(), duration=duration, current=CURRENT)
    out["current 3"] = [_max_abs(mj.eta[:, :2] - an.eta[:, :2]),
                        _max_abs(mj.eta[:, 2] - an.eta[:, 2])]
    for controller in ("hybrid", "fsmc"):
        row = []
        plane = []
        for engine in ("mujoco", "analytic"):
            r3 = simulate(controller, engine, duration=paper_duration)
            r6 = simulate(controller, engine, duration=paper_duration, dof=6)
            row.append(_max_abs(r6.eta[:, :2] - r3.eta[:, :2]))
            plane.append(np.abs(r6.eta[:, 2:5]).max(axis=0))
        out[f"reduction {controller}"] = row + [float(v) for v in np.max(plane, axis=0)]
    return out


def format_table(values: dict) -> str:
    """The measurements as the Markdown table of docs/six_dof.md."""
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


def main(argv=None) -> None:
    """``python -m auv_mujoco.studies.agreement6 --help``."""
    from auv_mujoco.clitools import CommandParser

    p = CommandParser("python -m auv_mujoco.studies.agreement6",
                      "The 6-DOF vehicle: MuJoCo against the analytic model (open loop, in a "
                      "current) and the planar reduction of the paper's scenario. Prints a "
                      "Markdown table (a minute or two: the first run compiles the loops).")
    p.add_argument("--duration", type=float, default=30.0,
                   help="open-loop runs [s] (default: %(default)s)")
    p.add_argument("--paper-duration", type=float, default=100.0,
                   help="the paper's closed-loop scenario [s] (default: %(default)s)")
    args = p.parse_args(argv)
    print(format_table(measure(args.duration, args.paper_duration)))


if __name__ == "__main__":
    main()
