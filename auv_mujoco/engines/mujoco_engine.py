"""MuJoCo engine: the MJCF vehicle of ``models/`` behind the analytic engine's interface.

One engine for every vehicle: the vehicle's dynamics family (``vehicle.family``) picks
how it sits in MuJoCo, and so how the model is configured, read and written
(:data:`~auv_mujoco.mujoco.families.FAMILIES`, shared with the renderer and the suite).

The controller acts only through the vehicle's motors (``data.ctrl`` = tau, body
frame, via site gear; ``vehicle.actuators``). The disturbance E (body frame, Eq. 33)
and the current enter the applied terms of the passive callback
(:mod:`auv_mujoco.laws.hydro`), evaluated at every RK4 stage exactly like ``tau`` in
the analytic model; all are held over the step. ``state()`` reads MuJoCo's own state:
planar, ``eta = qpos`` and ``nu = R(psi)^T qvel`` (docs/mujoco.md); free,
``eta = (qpos[:3], ZYX Euler angles of the quaternion)`` with a continuous heading and
``nu = (R^T qvel[:3], qvel[3:])`` (docs/six_dof.md).

Options: ``hydrodynamics`` (``"table1"``, exact Table 1; ``"fluid"``, MuJoCo's fluid
model), ``model_path`` (an MJCF with the vehicle's named elements; default
``models/`` + ``vehicle.scene``), ``integrator`` (MuJoCo's; ``"RK4"`` is the exact one),
``passive`` (``"auto"``, ``"compiled"`` (numba) or ``"python"`` callback), ``fluid_hull`` (a
:class:`~auv_mujoco.mujoco.hydrodynamics.FluidHull` for the fluid mode).
"""

from __future__ import annotations

import contextlib
import dataclasses
from pathlib import Path

import mujoco
import numpy as np

from auv_mujoco.actuation import mjcf
from auv_mujoco.engines.base import Engine, check_thrusters, register_engine, thrust_line
from auv_mujoco.errors import ConfigError, DivergenceError
from auv_mujoco.mujoco import capi
from auv_mujoco.mujoco.families import FAMILIES
from auv_mujoco.mujoco.hydrodynamics import HYDRODYNAMICS, FluidHull
from auv_mujoco.mujoco.model import load_model, scene_path
from auv_mujoco.mujoco.passive import CALLBACKS, PassiveForces
from auv_mujoco.validation import check_choice
from auv_mujoco.vehicles import PLANAR

__all__ = ["INTEGRATORS", "MujocoEngine"]

INTEGRATORS = {
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
_DEFAULTS = {"hydrodynamics": "table1", "model_path": None, "integrator": "RK4",
             "passive": "auto", "fluid_hull": None}
_WARNINGS = tuple(w for name, w in mujoco.mjtWarning.__members__.items()
                  if name != "mjNWARNING")
_BAD_NAMES = {"BADQPOS", "BADQVEL", "BADQACC", "BADCTRL"}


def _hull(value) -> FluidHull | None:
    """None, a FluidHull, or its ``(name, value)`` pairs as a RunConfig stores it (also
    as JSON lists)."""
    if value is None or isinstance(value, FluidHull):
        return value
    if isinstance(value, (list, tuple)) and all(
            isinstance(p, (list, tuple)) and len(p) == 2 and isinstance(p[0], str)
            for p in value):
        fields = {k: tuple(v) if isinstance(v, list) else v for k, v in value}
        if set(fields) <= {f.name for f in dataclasses.fields(FluidHull)}:
            return FluidHull(**fields)
    raise ConfigError("fluid_hull", value, "None or a FluidHull(semi_axes, fluidcoef)")


@register_engine("mujoco")
class MujocoEngine(Engine):
    """The vehicle in MuJoCo; ``model`` and ``data`` are public for renderers,
    ``family`` how the vehicle's family sits in MuJoCo
    (:class:`~auv_mujoco.mujoco.families.Family`)."""

    options = tuple(_DEFAULTS)
    option_defaults = _DEFAULTS
    # An option that acts only in one mode of another (auv_mujoco.vehicles.options).
    option_modes = {"fluid_hull": ("hydrodynamics", ("fluid",))}
    # Options that choose how the same numbers are computed (the passive callback in
    # Python or compiled): not part of a run's identity (its RunConfig and hash).
    implementation_options = ("passive",)
    hydrodynamics_modes = HYDRODYNAMICS  # every family's: "table1", "fluid"

    @staticmethod
    def default_model(vehicle) -> Path:
        """The model a run of ``vehicle`` loads when ``model_path`` is None (a RunConfig
        leaves that path out of the run's identity)."""
        return scene_path(vehicle)

    @classmethod
    def check_options(cls, options: dict) -> None:
        """The options' values, checked as the engine checks them, without building it
        (a RunConfig refuses what this engine would refuse)."""
        opts = {**_DEFAULTS, **options}
        check_choice("hydrodynamics", opts["hydrodynamics"], cls.hydrodynamics_modes)
        check_choice("integrator", opts["integrator"], INTEGRATORS)
        check_choice("passive", opts["passive"], CALLBACKS)
        _hull(opts["fluid_hull"])
        path = opts["model_path"]
        if path is not None and (not isinstance(path, (str, Path)) or not Path(path).is_file()):
            raise ConfigError("model_path", path, "None or the path of an MJCF file")

    def __init__(self, params, dt, *, vehicle=PLANAR, thrust_offset=(0.0, 0.0, 0.0),
                 current: bool = False, thrusters=None, **options):
        super().__init__(params, dt, vehicle=vehicle, **options)
        self.family = family = FAMILIES[self.vehicle.family]
        self.thrust_offset = thrust_line(self.vehicle, thrust_offset)
        self.thrusters = check_thrusters(self.vehicle, thrusters, self.thrust_offset)
        self.with_current = bool(current)
        opts = {**_DEFAULTS, **options}
        self.hydrodynamics = check_choice("hydrodynamics", opts["hydrodynamics"],
                                          family.hydrodynamics)
        self.integrator = check_choice("integrator", opts["integrator"], INTEGRATORS)
        passive = check_choice("passive", opts["passive"], CALLBACKS)
        hull = _hull(opts["fluid_hull"])
        if opts["model_path"] is not None and not isinstance(opts["model_path"], (str, Path)):
            raise ConfigError("model_path", opts["model_path"], "None or a file path (a string)")
        self.model_path = Path(self.default_model(self.vehicle) if opts["model_path"] is None
                               else opts["model_path"])
        self.hull = hull
        self.model = load_model(self.model_path,
                                hull_size=None if hull is None else hull.semi_axes,
                                hull_fluidcoef=None if hull is None else hull.fluidcoef,
                                edit=None if thrusters is None else
                                (lambda spec: mjcf.add_thrusters(spec, thrusters)))
        self.ids = family.resolve(self.model, self.model_path)
        coefficients = family.configure(self.hydrodynamics, self.model, self.ids, params,
                                        self.thrust_offset, current=self.with_current)
        # the thrusters' actuators, geared like the motors they stand in for
        self.thruster_ids = None if thrusters is None else mjcf.set_thruster_gears(
            self.model, thrusters, self.vehicle.slots, self.ids.actuators,
            self.ids.thruster)
        terms = family.terms(self.hydrodynamics, self.with_current)
        self.model.opt.timestep = dt
        self.model.opt.integrator = INTEGRATORS[self.integrator]
        self.data = mujoco.MjData(self.model)
        mujoco.mj_setConst(self.model, self.data)
        self.forces = PassiveForces(self.data, self.ids, coefficients, kind=passive,
                                    current=terms.passive_current)
        coef = self.forces.coefficients
        self._disturbance = coef[terms.disturbance]  # views
        self._current = None if terms.current is None else coef[terms.current]
        acts = self.ids.actuators
        self._ctrl = self.data.ctrl[: len(acts)] if acts == tuple(range(len(acts))) else None
        self._scratch = family.scratch()  # the reader's history (the free heading)
        self._t_prev = 0.0
        self._sessions = 0
        # Live view of MuJoCo's warning counters: it ignores a bad ctrl and resets mjData
        # on a bad qpos/qvel/qacc with a warning only, so any warning ends the run.
        self._warnings = self.data.warning.number

    @contextlib.contextmanager
    def session(self):
        """A run: our passive terms registered and MuJoCo's warnings captured once for
        the whole block (re-entrant; ``step``/``forward`` outside one open their own)."""
        with capi.warnings_captured(), self.forces.installed():
            self._sessions += 1
            try:
                yield self
            finally:
                self._sessions -= 1

    def reset(self, eta0, nu0) -> None:
        """Start from earth-frame pose ``eta0`` and body-frame velocity ``nu0`` (the
        vehicle's own state: ``vehicle.eta_names``, ``vehicle.nu_names``)."""
        if self.ids.home_key >= 0:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.ids.home_key)
        else:
            mujoco.mj_resetData(self.model, self.data)
        self.family.write_state(self.data, self.ids, eta0, nu0, self._scratch)
        if self.thruster_ids is not None:
            self.data.ctrl[self.thruster_ids] = 0.0
        self.apply(np.zeros(len(self.ids.actuators)), (0.0, 0.0, 0.0),
                   None if self._current is None else (0.0, 0.0))
        self.forward()
        self._t_prev = self.data.time

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """``(eta, nu)``: earth-frame pose and body velocity, read from MuJoCo's state."""
        return self.family.state(self.data, self.ids, self._scratch)

    def apply(self, tau, disturbance, current=None) -> None:
        """Set ``tau`` on the actuators (data.ctrl), hold ``E`` for the applied terms and
        the earth-frame current ``(c_x, c_y)`` [m/s] (None: still water)."""
        if self._ctrl is not None:
            self._ctrl[:] = tau
        else:
            self.data.ctrl[list(self.ids.actuators)] = tau
        self._disturbance[:] = disturbance
        if current is not None:
            self.set_current(current)

    def set_current(self, current) -> None:
        """Hold the earth-frame current ``(c_x, c_y)`` [m/s]: MuJoCo's ``wind`` (the
        medium's velocity) for the fluid model, the applied terms' input where they
        hold one (refused, non-zero, for an engine built without a current that has
        nowhere to put it)."""
        if self._current is not None:
            self._current[:] = current
        elif self.hydrodynamics != "fluid" and (current[0] != 0.0 or current[1] != 0.0):
            raise ConfigError("current", tuple(current),
                              "still water for an engine built without a current")
        if self._current is not None or self.hydrodynamics == "fluid":
            # MuJoCo's wind, the fluid model's medium velocity (no effect in table1
            # mode, whose medium has no density)
            self.model.opt.wind[:2] = current

    def step(self, tau, disturbance, current=None) -> None:
        """One ``mj_step`` of ``dt`` with ``tau`` (actuators), ``E`` (applied) and the
        current held."""
        self.apply(tau, disturbance, current)
        if self._sessions:
            self.forces.step(self.model)
        else:
            with self.session():
                self.forces.step(self.model)
        self.check_step(self._t_prev)

    def step_thrust(self, forces, disturbance, current=None) -> None:
        """One ``mj_step`` with the thrusters' ``forces`` [N] on their site actuators
        (the motors at 0), ``E`` and the current held."""
        if self.thruster_ids is None:
            super().step_thrust(forces, disturbance, current)
        self.data.ctrl[self.thruster_ids] = forces
        self.step(np.zeros(len(self.ids.actuators)), disturbance, current)

    def check_step(self, t_prev: float) -> None:
        """After an ``mj_step`` from time ``t_prev`` [s]: a :class:`DivergenceError` if
        MuJoCo reset the state (time did not advance) or warned. Public for compiled
        loops that call ``mj_step`` themselves (``auv_mujoco/compiled/mujoco_loop.py``)."""
        self._t_prev = t_prev
        t = self.data.time
        if t <= t_prev or self._warnings.any():
            self._raise_bad_state()
        self._t_prev = t

    def forward(self) -> None:
        """``mj_forward`` with the applied terms (fresh sensors, qacc, render state)."""
        with self.session():
            self.forces.forward(self.model)

    def _raise_bad_state(self):
        """MuJoCo resets mjData on a bad state and ignores a bad ctrl, with a warning
        only; make any warning a DivergenceError naming it."""
        names = [w.name.removeprefix("mjWARN_") for w in _WARNINGS
                 if self.data.warning[w].number > 0]
        step = int(round(self._t_prev / self.dt))
        reason = "MuJoCo warning" + (": it discarded a non-finite or huge value"
                                     if set(names) & _BAD_NAMES else "")
        if capi.last_warning():
            reason += f": {capi.last_warning()}"
        raise DivergenceError(self._t_prev, step, "/".join(names) or "state", float("nan"),
                              reason)

    def metadata(self) -> dict:
        info = {"engine": self.name, "hydrodynamics": self.hydrodynamics,
                "model_path": str(self.model_path), "integrator": self.integrator,
                "passive": self.forces.kind, "timestep": self.model.opt.timestep,
                "fluid_hull": None if self.hull is None else
                {"semi_axes": list(self.hull.semi_axes),
                 "fluidcoef": list(self.hull.fluidcoef)}}
        if "thrust_offset" in self.vehicle.scenario:
            info.update(dof=self.vehicle.dof, thrust_offset=list(self.thrust_offset))
        return info
