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

import dataclasses
import math

import numpy as np

from auv_mujoco.clitools import CommandParser, number
from auv_mujoco.controllers import ControllerGains
from auv_mujoco.errors import AUVError, ConfigError
from auv_mujoco.reference import make_reference
from auv_mujoco.simulate import simulate
from auv_mujoco.validation import check_positive

__all__ = ["LAWS", "MIN_WINDOW_SAMPLES", "WATERS", "Row", "check_window", "format_table", "main",
           "measure", "rms_3d"]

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


MIN_WINDOW_SAMPLES = 100  # an RMS over fewer samples than this is not reported


def rms_3d(result, t_from: float) -> float:
    """RMS over ``t >= t_from`` of the distance between the vehicle and the helix [m]."""
    e = make_reference(REFERENCE).sample_xyz(result.t) - result.eta[:, :3]
    keep = result.t >= t_from
    if not keep.any():
        raise ConfigError("t_from", t_from, f"a time within the run (0 to {result.t[-1]:g} s)")
    return math.sqrt(float(np.mean(np.sum(e[keep] ** 2, axis=1))))


def check_window(duration: float, t_from: float, dt: float = 1e-3) -> None:
    """``t_from`` in [0, duration) leaving at least :data:`MIN_WINDOW_SAMPLES` samples,
    else a ConfigError naming ``t_from`` (a duration of its own is checked by the run)."""
    check_positive("duration", duration)
    last = duration - MIN_WINDOW_SAMPLES * dt
    if not (isinstance(t_from, (int, float)) and math.isfinite(t_from)
            and 0.0 <= t_from <= last):
        raise ConfigError("t_from", t_from, f"a time from 0 to {max(last, 0.0):g} s "
                          f"(at least {MIN_WINDOW_SAMPLES} samples of the {duration:g} s run "
                          "after it)" if last >= 0 else
                          f"a run longer than {MIN_WINDOW_SAMPLES * dt:g} s for any window")


def measure(duration: float = 20.0, t_from: float = 5.0, engine: str = "analytic",
            progress=None) -> list[Row]:
    """Every law of :data:`LAWS`, without and with the observer, in every water; the
    window is checked before the first run (:func:`check_window`)."""
    check_window(duration, t_from)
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
    parser = CommandParser("python -m auv_mujoco.studies.open_water", __doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=number("float", 0.0, strict=True), default=20.0,
                        help="seconds per run (default 20)")
    parser.add_argument("--t-from", type=number("float", 0.0), default=5.0,
                        help="RMS over t >= this [s], after the transient (default 5)")
    parser.add_argument("--engine", default="analytic", choices=("analytic", "mujoco"))
    args = parser.parse_args(argv)
    from tqdm import tqdm

    try:
        check_window(args.duration, args.t_from)
    except ConfigError as exc:
        option = "--t-from" if exc.field == "t_from" else "--duration"
        parser.exit(2, f"error: {option}={exc.value!r} is invalid: expected {exc.expected}\n")
    total = len(LAWS) * 2 * len(WATERS)
    try:
        with tqdm(total=total, desc="open water", unit="run") as bar:
            rows = measure(args.duration, args.t_from, args.engine, progress=bar.update)
    except AUVError as exc:
        parser.exit(2 if isinstance(exc, ConfigError) else 1, f"error: {exc}\n")
    print(f"RMS of the 3-D error on the {REFERENCE}, {args.duration:g} s on the "
          f"{args.engine} engine, over t >= {args.t_from:g} s; aim: at most "
          f"{AIM_FACTOR:g} x still water + {AIM_FLOOR * 1e3:g} mm")
    for line in format_table(rows):
        print(line)


if __name__ == "__main__":
    main()
