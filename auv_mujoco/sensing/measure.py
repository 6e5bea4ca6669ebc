"""What measured errors do to the paper's laws: tracking and chattering against the
exact state (docs/sensors.md).

``python -m auv_mujoco.sensing.measure [--duration S]`` runs each law on the paper's
path (analytic engine, the paper's gains and disturbance) on the exact state and with
position sensors, and prints per run the RMS tracking error over the second half
[m], the RMS of the (X, Y) control above 5 Hz over the same window [N]
(:func:`~auv_mujoco.metrics.hf_rms`) or the time and variable of a divergence.
"""

from __future__ import annotations

import argparse

import numpy as np

from auv_mujoco.errors import DivergenceError
from auv_mujoco.metrics import hf_rms

__all__ = ["CASES", "LAWS", "main", "measure"]

CASES = {
    "exact state": None,
    "0.05 m at 2 Hz": {"position": {"std": 0.05, "rate": 2.0}},
    "held at 2 Hz, no noise": {"position": {"rate": 2.0}},
    "0.05 m every step": {"position": {"std": 0.05}},
    "1 mm every step": {"position": {"std": 0.001}},
    "1 mm at 2 Hz": {"position": {"std": 0.001, "rate": 2.0}},
}
LAWS = {"hybrid": ("hybrid", {}), "hybrid, Eq. 13 as printed": ("hybrid", {"equivalent": "paper"}),
        "fsmc": ("fsmc", {}), "pd": ("pd", {})}


def measure(duration: float = 10.0, cases=CASES, laws=LAWS) -> list[dict]:
    """One row per (law, case): ``rms_e`` (the planar error norm's RMS [m]) and
    ``hf_rms_tau`` [N] over ``t >= duration / 2``, or ``diverged`` (the error's text)."""
    from auv_mujoco import simulate

    rows = []
    for law, (controller, options) in laws.items():
        for case, sensors in cases.items():
            row = {"law": law, "case": case}
            try:
                r = simulate(controller, duration=duration, sensors=sensors, **options)
            except DivergenceError as exc:
                row["diverged"] = f"t={exc.t:g} s, {exc.variable}"
                rows.append(row)
                continue
            keep = r.t >= duration / 2
            e = r.error[keep, :2]
            row["rms_e"] = float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))
            row["hf_rms_tau"] = hf_rms(r.t[keep], r.planar_tau()[keep])
            rows.append(row)
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m auv_mujoco.sensing.measure",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=10.0, help="[s] per run")
    args = parser.parse_args(argv)
    print(f"{'law':28s} {'sensors':24s} {'RMS error [m]':>14s} {'HF RMS tau [N]':>15s}")
    for row in measure(args.duration):
        if "diverged" in row:
            print(f"{row['law']:28s} {row['case']:24s} diverged at {row['diverged']}")
        else:
            print(f"{row['law']:28s} {row['case']:24s} {row['rms_e']:14.4g} "
                  f"{row['hf_rms_tau']:15.4g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
