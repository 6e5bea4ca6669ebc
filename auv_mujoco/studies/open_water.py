"""Open water: the free vehicle's laws on a reference in depth, in still water and in
currents, with and without the disturbance observer, against a practitioner's PID.

    python -m auv_mujoco.studies.open_water [--duration 20] [--t-from 5] [--engine analytic]

prints, for the hybrid law and the PID (each alone and with ``observer="disturbance"``)
on the helix, the RMS of the 3-D position error over ``t >= t_from`` in still water, in
a constant 0.2 m/s current and in a Gauss–Markov one (std 0.05 m/s, 30 s), and whether
each run meets the aim of holding against a current: an RMS of at most twice its
still-water RMS plus 1 mm, with its margin (the aim's bound minus the RMS). These are
the figures of ``docs/six_dof.md``'s section on the observer.
"""

from __future__ import annotations

import argparse
import dataclasses
import math

import numpy as np

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.reference import make_reference
from auv_mujoco.simulate import simulate

__all__ = ["LAWS", "WATERS", "Row", "format_table", "main", "measure", "rms_3d"]

REFERENCE = "helix"
LAWS = ("hybrid", "pid")
WATERS = {"still": None,
          "0.2 m/s": {"speed": 0.2},
          "Gauss-Markov": {"speed": 0.2, "std": 0.05, "time_constant": 30.0}}
AIM_FACTOR, AIM_FLOOR = 2.0, 1e-3  # the aim: RMS <= 2 x still water's + 1 mm


@dataclasses.dataclass(frozen=True)
class Row:
    """One law (with or without the observer): its RMS [m] in each of :data:`WATERS`,
    in order, and each current run's margin to the aim [m] (>= 0: met)."""

    law: str
    observer: bool
    rms: tuple[float, ...]

    @property
    def margins(self) -> tuple[float, ...]:
        bound = AIM_FACTOR * self.rms[0] + AIM_FLOOR
        return tuple(bound - r for r in self.rms[1:])


def rms_3d(result, t_from: float) -> float:
    """RMS over ``t >= t_from`` of the distance between the vehicle and the helix [m]."""
    e = make_reference(REFERENCE).sample_xyz(result.t) - result.eta[:, :3]
    keep = result.t >= t_from
    return math.sqrt(float(np.mean(np.sum(e[keep] ** 2, axis=1))))


def measure(duration: float = 20.0, t_from: float = 5.0, engine: str = "analytic",
            progress=None) -> list[Row]:
    """Every law of :data:`LAWS`, without and with the observer, in every water."""
    rows = []
    for law in LAWS:
        for observer in (False, True):
            gains = ControllerGains(observer="disturbance") if observer else None
            values = []
            for current in WATERS.values():
                r = simulate(law, engine, duration=duration, vehicle="free",
                             reference=REFERENCE, current=current, gains=gains)
                values.append(rms_3d(r, t_from))
                if progress is not None:
                    progress()
            rows.append(Row(law, observer, tuple(values)))
    return rows


def format_table(rows: list[Row]) -> list[str]:
    head = f"{'law':22s}" + "".join(f"{w:>14s}" for w in WATERS) + "   aim in the currents"
    lines = [head, "-" * len(head)]
    for row in rows:
        name = row.law + (" + observer" if row.observer else "")
        cells = "".join(f"{v * 1e3:11.3f} mm" for v in row.rms)
        verdict = ", ".join(("met" if m >= 0 else "missed") + f" by {abs(m) * 1e3:.3g} mm"
                            for m in row.margins)
        lines.append(f"{name:22s}{cells}   {verdict}")
    return lines


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="seconds per run")
    parser.add_argument("--t-from", type=float, default=5.0,
                        help="RMS over t >= this [s] (after the transient)")
    parser.add_argument("--engine", default="analytic", choices=("analytic", "mujoco"))
    args = parser.parse_args(argv)
    from tqdm import tqdm

    total = len(LAWS) * 2 * len(WATERS)
    with tqdm(total=total, desc="open water", unit="run") as bar:
        rows = measure(args.duration, args.t_from, args.engine, progress=bar.update)
    print(f"RMS of the 3-D error on the {REFERENCE}, {args.duration:g} s on the "
          f"{args.engine} engine, over t >= {args.t_from:g} s; aim: at most "
          f"{AIM_FACTOR:g} x still water + {AIM_FLOOR * 1e3:g} mm")
    for line in format_table(rows):
        print(line)


if __name__ == "__main__":
    main()
