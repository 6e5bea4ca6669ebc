"""Like-for-like runs of the MuJoCo and analytic engines (cross-validation, docs/mujoco.md).

The open-loop profile is a controller like any other (a callable
``(t, eta, nu) -> tau``), so both engines see the same ``tau`` held over each step and
the same disturbance sequence for the same seed (``simulate`` draws it once).

    python -m auv_mujoco.studies.comparison [--open-loop 60] [--duration 100] [--seed 0]

prints the max |delta eta| table of ``docs/mujoco.md``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.simulate import simulate

__all__ = ["OpenLoopProfile", "compare", "main"]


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


def compare(controller, *, mujoco_options: dict | None = None, **common):
    """Run ``controller`` on both engines with the same ``simulate`` keywords
    (``duration``, ``dt``, ``seed``, ``noise_std``, scenario and gain options, hence the
    same disturbance sequence); ``mujoco_options`` go to the MuJoCo engine only.
    Returns ``(max |delta eta| per coordinate (3,), mujoco Result, analytic Result)``."""
    mj = simulate(controller, "mujoco", **common, **(mujoco_options or {}))
    an = simulate(controller, "analytic", **common)
    return np.abs(mj.eta - an.eta).max(axis=0), mj, an


def main(argv=None) -> None:
    """Print max |delta eta| between the engines (table1, RK4): the open loop and the
    closed loops of the cross-validation. ``python -m auv_mujoco.studies.comparison --help``."""
    from tqdm import tqdm

    from auv_mujoco.clitools import CommandParser

    p = CommandParser("python -m auv_mujoco.studies.comparison",
                      "MuJoCo (table1 hydrodynamics) against the analytic engine: the largest "
                      "|delta eta| of an open loop and of closed loops. The table goes to "
                      "stdout, a progress bar to stderr.")
    p.add_argument("--open-loop", type=float, default=60.0,
                   help="open-loop run [s] (default 60)")
    p.add_argument("--duration", type=float, default=100.0,
                   help="closed-loop run [s] (default 100)")
    p.add_argument("--controllers", default="hybrid,fsmc",
                   help="comma list (default hybrid,fsmc)")
    p.add_argument("--seed", type=int, default=0, help="disturbance seed (default 0)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)
    runs = [("open loop", OpenLoopProfile(), args.open_loop)]
    runs += [(c, c, args.duration) for c in args.controllers.split(",")]
    rows = []
    with tqdm(runs, desc="comparison", unit="run", disable=args.quiet, leave=False) as bar:
        for label, controller, duration in bar:
            bar.set_postfix_str(label)
            dev, _, _ = compare(controller, duration=duration, seed=args.seed)
            rows.append(f"| {label} | {duration:g} | "
                        + " | ".join(f"{d:.2e}" for d in dev) + " |")
    print("| run | duration [s] | max abs delta x [m] | max abs delta y [m] | "
          "max abs delta psi [rad] |\n|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
