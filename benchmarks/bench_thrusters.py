"""Thruster allocation and the thruster run's cost.

Measured in this one run (the machine may be shared: compare only the ratios printed):

- the cost of one allocation call (the median over the calls), for the planar
  vehicle's 4 thrusters and the free vehicle's 8: the weighted pseudo-inverse path (a
  feasible wrench) through
  ``Allocator.solve_into`` (the closed loop's call, into held buffers) and through
  ``Allocator.__call__`` (a fresh ``Allocation``); the bounded path (a saturating
  wrench: DAQP, two stages); and scipy's ``lsq_linear`` (``bvls``, the previous bounded
  solver) on the same saturating wrenches;
- the wall of a short closed loop of the hybrid law with ideal forces and with
  thrusters, both on the pure-numpy loop (``compiled=False``), their ratio, and the
  ideal run on the compiled loop for context.

Run: ``nice python benchmarks/bench_thrusters.py [--calls N] [--duration S]``.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from scipy.optimize import lsq_linear

from auv_mujoco import simulate
from auv_mujoco.actuation.allocation import Allocator
from auv_mujoco.vehicles import FREE, PLANAR


def _per_call(call, wrenches) -> float:
    """The median cost of one call [s] (the median: a shared machine's preemptions
    inflate the mean by whole time slices)."""
    times = np.empty(len(wrenches))
    for i, w in enumerate(wrenches):
        t0 = time.perf_counter()
        call(w)
        times[i] = time.perf_counter() - t0
    return float(np.median(times))


def _allocation_costs(vehicle, feasible, saturating) -> None:
    alloc = Allocator.for_layout(vehicle.thrusters, vehicle.slots)
    m, k = len(vehicle.slots), len(vehicle.thrusters)
    # each path on the wrenches that take it (a rare large draw is still feasible)
    feasible = [w for w in feasible if alloc(w).method == "pinv"]
    saturating = [w for w in saturating if alloc(w).method == "lsq"]
    forces, unmet = np.zeros(k), np.zeros(m)
    into = _per_call(lambda w: alloc.solve_into(w, forces, unmet), feasible)
    call = _per_call(alloc, feasible)
    bounded = _per_call(lambda w: alloc.solve_into(w, forces, unmet), saturating)
    bounds = (alloc.lower, alloc.upper)
    bvls = _per_call(lambda w: lsq_linear(alloc.matrix, w, bounds=bounds, method="bvls",
                                          tol=1e-12), saturating)
    print(f"{vehicle.name:7s} k={k}: pinv {into * 1e6:7.1f} us/call (solve_into), "
          f"{call * 1e6:7.1f} us/call (__call__); bounded DAQP {bounded * 1e6:7.1f} "
          f"us/call, scipy bvls {bvls * 1e6:7.1f} us/call: bvls / DAQP "
          f"{bvls / bounded:.1f}x")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--duration", type=float, default=2.0)
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    rng = np.random.default_rng(0)
    for vehicle, small, large in ((PLANAR, 50.0, 3000.0), (FREE, 30.0, 3000.0)):
        _allocation_costs(vehicle, rng.uniform(-small, small, (args.calls, len(vehicle.slots))),
                          rng.uniform(-large, large, (args.calls, len(vehicle.slots))))
    walls = {}
    for label, actuators, compiled in (("ideal", "ideal", False),
                                       ("thrusters", "thrusters", False),
                                       ("ideal compiled", "ideal", True)):
        r = simulate("hybrid", duration=args.duration, compiled=compiled, actuators=actuators)
        walls[label] = r.metadata["wall_s"]
        steps = r.metadata["n_steps"]
        print(f"hybrid {args.duration:g} s, {label:14s}: {walls[label]:.3f} s "
              f"({walls[label] / steps * 1e6:.1f} us/step)")
    print(f"thrusters / ideal (pure loop): {walls['thrusters'] / walls['ideal']:.2f}x; "
          f"ideal pure / compiled: {walls['ideal'] / walls['ideal compiled']:.1f}x")


if __name__ == "__main__":
    main()
