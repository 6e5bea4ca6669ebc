"""Thruster allocation and the thruster run's cost.

Measured in this one run (the machine may be shared: compare only the ratios printed):

- the cost of one allocation call, the weighted pseudo-inverse path (a feasible wrench)
  and the bounded least squares path (``scipy.optimize.lsq_linear``, a saturating one),
  for the planar vehicle's 4 thrusters and the free vehicle's 8;
- the wall of a short closed loop with ideal forces and with thrusters (both on the
  pure-numpy loop, ``compiled=False``), and their ratio.

Run: ``nice python benchmarks/bench_thrusters.py [--calls N] [--duration S]``.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from auv_mujoco import simulate
from auv_mujoco.actuation.allocation import Allocator
from auv_mujoco.vehicles import FREE, PLANAR


def _per_call(alloc, wrenches) -> tuple[float, set[str]]:
    methods = set()
    t0 = time.perf_counter()
    for w in wrenches:
        methods.add(alloc(w).method)
    return (time.perf_counter() - t0) / len(wrenches), methods


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--duration", type=float, default=2.0)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    rng = np.random.default_rng(0)
    for vehicle, small, large in ((PLANAR, 50.0, 3000.0), (FREE, 30.0, 3000.0)):
        alloc = Allocator.for_layout(vehicle.thrusters, vehicle.slots)
        m = len(vehicle.slots)
        pinv_s, pinv_m = _per_call(alloc, rng.uniform(-small, small, (args.calls, m)))
        lsq_s, lsq_m = _per_call(alloc, rng.uniform(-large, large, (args.calls, m)))
        print(f"{vehicle.name:7s} k={len(vehicle.thrusters)}: pinv {pinv_s * 1e6:8.1f} us/call "
              f"({'/'.join(sorted(pinv_m))}), lsq {lsq_s * 1e6:8.1f} us/call "
              f"({'/'.join(sorted(lsq_m))}), ratio {lsq_s / pinv_s:.1f}x")
    walls = {}
    for actuators in ("ideal", "thrusters"):
        r = simulate("hybrid", duration=args.duration, compiled=False, actuators=actuators)
        walls[actuators] = r.metadata["wall_s"]
        steps = r.metadata["n_steps"]
        print(f"hybrid {args.duration:g} s, {actuators:9s}: {walls[actuators]:.3f} s "
              f"({walls[actuators] / steps * 1e6:.1f} us/step)")
    print(f"thrusters / ideal: {walls['thrusters'] / walls['ideal']:.2f}x")


if __name__ == "__main__":
    main()
