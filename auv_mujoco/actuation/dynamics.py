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

from auv_mujoco.actuation.allocation import WRENCH_MAX, Allocator
from auv_mujoco.actuation.layout import ThrusterLayout
from auv_mujoco.errors import ConfigError, DivergenceError
from auv_mujoco.vehicles.base import TAU_NAMES
from auv_mujoco.versions import config_hash

__all__ = ["ACTUATORS", "Actuation", "Fault", "actuated_key", "actuation_metadata",
           "canonical_faults", "check_actuators", "check_faults", "fault_dicts",
           "fault_step"]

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


def canonical_faults(faults, layout: ThrusterLayout, duration: float = math.inf,
                     dt: float | None = None) -> tuple:
    """``thruster_faults`` checked (:func:`check_faults`) in their one stored form: by
    time, each ``(("at", t), ("efficiency", e), ("thruster", name))``."""
    return tuple((("at", at), ("efficiency", e), ("thruster", layout.names[i]))
                 for i, at, e in check_faults(fault_dicts(faults), layout, duration, dt))


def check_actuators(value) -> str:
    if not isinstance(value, str) or value not in ACTUATORS:
        raise ConfigError("actuators", value, " or ".join(map(repr, ACTUATORS))
                          + " (ideal body-frame forces, or the vehicle's thrusters)")
    return value


def check_faults(faults, layout: ThrusterLayout, duration: float = math.inf,
                 dt: float | None = None) -> tuple[Fault, ...]:
    """``thruster_faults``: a list of ``{"thruster": index or name, "at": t in [0,
    duration] [s], "efficiency": e in [0, 1]}``, as ``(index, at, e)`` sorted by time
    (a fault after the run's end would have no effect: refused); with the step ``dt``,
    each ``at`` a whole number of steps (a fault takes effect at a sample) and at most
    one fault per thruster and step (two would contradict each other). One ConfigError
    naming the entry and field otherwise."""
    if faults is None:
        return ()
    if not isinstance(faults, (list, tuple)):
        raise ConfigError("thruster_faults", faults,
                          'a list of {"thruster": ..., "at": ..., "efficiency": ...}')
    out = []
    seen = {}  # (thruster, step or time) -> the entry that set it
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
        when = float(at)
        if dt is not None:
            when = fault_step(at, dt)
            if when is None:
                lo = math.floor(at / dt)
                near = " or ".join(f"{j * dt:.10g}" for j in (lo, lo + 1)
                                   if j * dt <= duration * (1 + 1e-12))
                raise ConfigError(f"{where}.at", at, "a time of a whole number of steps of "
                                  f"dt={dt:g} s (the nearest: {near} s)")
        if (isinstance(eff, bool) or not isinstance(eff, numbers.Real)
                or not 0.0 <= eff <= 1.0):
            raise ConfigError(f"{where}.efficiency", eff,
                              "a number in [0, 1] (the share of its force the thruster "
                              "still gives)")
        if (index, when) in seen:
            raise ConfigError(where, fault, "one fault per thruster and time: "
                              f"thruster_faults[{seen[index, when]}] already sets thruster "
                              f"{layout.names[index]!r} at t={at:g} s")
        seen[index, when] = i
        out.append((index, float(at), float(eff)))
    return tuple(sorted(out, key=lambda f: f[1]))


def fault_step(at: float, dt: float) -> int | None:
    """The sample at which a fault at ``at`` [s] takes effect: ``at / dt`` as a whole
    number of steps (to 1e-9 of a step, as the sensors' periods), else None."""
    steps = round(at / dt)
    return int(steps) if abs(at / dt - steps) <= 1e-9 * max(1.0, steps) else None


def _first_sample(at: float, dt: float) -> int:
    """The first sample at or after ``at``: its step on the grid (:func:`fault_step`),
    else the next one (only a fault not checked with ``dt``)."""
    step = fault_step(at, dt)
    return step if step is not None else math.ceil(at / dt)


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
        # the sample each fault takes effect at (its time on the step grid, as checked)
        self._fault_steps = tuple(_first_sample(at, dt) for _, at, _ in self.faults)
        self._tau_names = tuple("tau_" + TAU_NAMES[s] for s in slots)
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
        while (self._next_fault < len(self.faults)
               and self._fault_steps[self._next_fault] <= n):
            index, _, eff = self.faults[self._next_fault]
            self.efficiency[index] = eff
            self._next_fault += 1
            self.allocator.set_efficiency(self.efficiency)
        w = np.asarray(wrench, dtype=float)
        if not np.all(np.abs(w) <= WRENCH_MAX):
            j = int(np.flatnonzero(~(np.abs(w) <= WRENCH_MAX))[0])
            raise DivergenceError(t, n, self._tau_names[j], float(w[j]),
                                  f"control beyond {WRENCH_MAX:g}: the wrench the thrusters "
                                  "cannot deliver would overflow its measure")
        u = self.commanded[n]
        self.allocator.solve_into(w, u, self.unmet[n])
        u[np.abs(u) < self.dead_band] = 0.0
        np.clip(u, self.lower, self.upper, out=u)
        self.a += (u - self.a) * self.alpha
        given = self.thrust[n]
        np.multiply(self.efficiency, self.a, out=given)
        return given

    def metadata(self) -> dict:
        return actuation_metadata(self.layout, self.faults)
