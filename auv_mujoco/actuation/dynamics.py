"""The thrusters between the controller and the plant, stepped once per control step.

Each step the controller's wrench ``w_n`` (body frame, the vehicle's degrees of freedom)
is allocated (:class:`~auv_mujoco.actuation.allocation.Allocator`, knowing the faults in
force at ``t_n``) into commands ``u_n``; then, per thruster:

1. dead band: ``|u| < dead_band`` gives 0;
2. limits: ``u`` clipped to ``[-reverse, forward]`` (allocation already keeps it there);
3. lag: ``a_{n+1} = a_n + (u_n - a_n) (1 - exp(-dt / tau))``, the exact solution of
   ``tau a' = u - a`` over the step with ``u`` held (``tau = 0``: ``a_{n+1} = u_n``);
4. fault: the thruster gives ``e a_{n+1}`` (``e``: its efficiency at ``t_n``).

That force is held over ``[t_n, t_{n+1})``, applied by the engine at the thruster's
position along its direction (:meth:`~auv_mujoco.engines.Engine.step_thrust`), so a
command held from ``t = 0`` gives ``1 - exp(-t_{n+1} / tau)`` of itself over step ``n``
(docs/thrusters.md says why the lag is ours and not MuJoCo's ``filterexact``).

:func:`check_faults` checks ``thruster_faults`` before a run; :class:`Actuation` is a
run's thrusters and their records.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from auv_mujoco.actuation.allocation import Allocator
from auv_mujoco.actuation.layout import ThrusterLayout
from auv_mujoco.errors import ConfigError
from auv_mujoco.versions import config_hash

__all__ = ["ACTUATORS", "Actuation", "Fault", "actuated_key", "actuation_metadata",
           "canonical_faults", "check_actuators", "check_faults", "fault_dicts"]

ACTUATORS = ("ideal", "thrusters")  # simulate(..., actuators=...)
Fault = tuple  # (thruster index, at [s], efficiency)


def actuated_key(run_key: str, actuation: dict) -> str:
    """The identity of a run with thrusters: its run's key (which knows nothing of
    thrusters) and its layout and faults (:meth:`Actuation.metadata`), hashed together,
    so a run with thrusters never shares a key with the same run on ideal forces."""
    return config_hash({"run_key": run_key, "actuation": actuation})


def actuation_metadata(layout: ThrusterLayout, faults) -> dict:
    """A run's thrusters as recorded and hashed: the layout and the faults (``faults``
    from :func:`check_faults`, thrusters by name)."""
    return {"actuators": "thrusters", "layout": layout.as_dict(),
            "faults": [{"thruster": layout.names[i], "at": at, "efficiency": e}
                       for i, at, e in faults]}


def fault_dicts(faults) -> list:
    """``thruster_faults`` entries as dicts: each given as a dict, or as the
    ``((key, value), ...)`` pairs a :class:`~auv_mujoco.scenario.Scenario` stores (lists
    of pairs once saved as JSON); anything else is left for :func:`check_faults` to
    refuse."""
    if not isinstance(faults, (list, tuple)):
        return faults
    out = []
    for fault in faults:
        if isinstance(fault, (list, tuple)) and all(
                isinstance(p, (list, tuple)) and len(p) == 2 and isinstance(p[0], str)
                for p in fault):
            fault = dict(fault)
        out.append(fault)
    return out


def canonical_faults(faults, layout: ThrusterLayout, duration: float = math.inf) -> tuple:
    """``thruster_faults`` checked (:func:`check_faults`) in their one stored form: by
    time, each ``(("at", t), ("efficiency", e), ("thruster", name))``."""
    return tuple((("at", at), ("efficiency", e), ("thruster", layout.names[i]))
                 for i, at, e in check_faults(fault_dicts(faults), layout, duration))


def check_actuators(value) -> str:
    if not isinstance(value, str) or value not in ACTUATORS:
        raise ConfigError("actuators", value, " or ".join(map(repr, ACTUATORS))
                          + " (ideal body-frame forces, or the vehicle's thrusters)")
    return value


def check_faults(faults, layout: ThrusterLayout,
                 duration: float = math.inf) -> tuple[Fault, ...]:
    """``thruster_faults``: a list of ``{"thruster": index or name, "at": t in [0,
    duration] [s], "efficiency": e in [0, 1]}``, as ``(index, at, e)`` sorted by time
    (a fault after the run's end would have no effect: refused); one ConfigError
    naming the entry and field otherwise."""
    if faults is None:
        return ()
    if not isinstance(faults, (list, tuple)):
        raise ConfigError("thruster_faults", faults,
                          'a list of {"thruster": ..., "at": ..., "efficiency": ...}')
    out = []
    for i, fault in enumerate(faults):
        where = f"thruster_faults[{i}]"
        if not isinstance(fault, dict) or set(fault) != {"thruster", "at", "efficiency"}:
            raise ConfigError(where, fault, 'a dict with exactly the keys "thruster", "at" '
                              'and "efficiency"')
        index = layout.index(fault["thruster"], f"{where}.thruster")
        at, eff = fault["at"], fault["efficiency"]
        if (isinstance(at, bool) or not isinstance(at, numbers.Real)
                or not math.isfinite(at) or at < 0):
            raise ConfigError(f"{where}.at", at, "a finite time >= 0 [s]")
        if at > duration:
            raise ConfigError(f"{where}.at", at, f"a time within the run, 0..{duration:g} s "
                              "(a later fault has no effect)")
        if (isinstance(eff, bool) or not isinstance(eff, numbers.Real)
                or not 0.0 <= eff <= 1.0):
            raise ConfigError(f"{where}.efficiency", eff,
                              "a number in [0, 1] (the share of its force the thruster "
                              "still gives)")
        out.append((index, float(at), float(eff)))
    return tuple(sorted(out, key=lambda f: f[1]))


class Actuation:
    """A run's thrusters (module docstring): ``layout``, the vehicle's ``slots``, the
    step ``dt`` [s], ``faults`` from :func:`check_faults`. :meth:`step` takes sample
    ``n``'s wrench and returns the forces held over the step; the records, one row per
    sample: ``commanded`` and ``thrust`` (n+1, k) [N], ``unmet`` (n+1, dof) the wrench
    allocation could not deliver."""

    def __init__(self, layout: ThrusterLayout, slots, dt: float, n_samples: int,
                 faults=()):
        self.layout = layout
        self.allocator = Allocator.for_layout(layout, slots)
        k = len(layout)
        self.lower, self.upper = self.allocator.lower, self.allocator.upper
        self.dead_band = np.array([t.dead_band for t in layout.thrusters])
        self.alpha = np.array([1.0 if t.tau == 0.0 else -math.expm1(-dt / t.tau)
                               for t in layout.thrusters])
        self.faults = tuple(faults)
        self.commanded = np.zeros((n_samples, k))
        self.thrust = np.zeros((n_samples, k))
        self.unmet = np.zeros((n_samples, len(slots)))
        self.reset()

    def reset(self) -> None:
        self.a = np.zeros(len(self.layout))
        self.efficiency = np.ones(len(self.layout))
        self._next_fault = 0
        self.allocator.set_efficiency(self.efficiency)

    def step(self, n: int, t: float, wrench) -> np.ndarray:
        """Allocate ``wrench`` at sample ``n`` (time ``t``), advance the thrusters one
        step; the forces [N] they give over it (recorded in ``thrust[n]``)."""
        while self._next_fault < len(self.faults) and self.faults[self._next_fault][1] <= t:
            index, _, eff = self.faults[self._next_fault]
            self.efficiency[index] = eff
            self._next_fault += 1
            self.allocator.set_efficiency(self.efficiency)
        u = self.commanded[n]
        self.allocator.solve_into(np.asarray(wrench, dtype=float), u, self.unmet[n])
        u[np.abs(u) < self.dead_band] = 0.0
        np.clip(u, self.lower, self.upper, out=u)
        self.a += (u - self.a) * self.alpha
        given = self.thrust[n]
        np.multiply(self.efficiency, self.a, out=given)
        return given

    def metadata(self) -> dict:
        return actuation_metadata(self.layout, self.faults)
