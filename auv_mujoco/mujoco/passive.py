"""The applied hydrodynamic terms as MuJoCo's ``mjcb_passive``, one vehicle's view of it.

MuJoCo calls ``mjcb_passive`` inside ``mj_passive`` at every evaluation of the
dynamics, i.e. at each of RK4's four stages, after the native passive forces (joint
damping, fluid forces) and before the accelerations; the callback *adds* to
``qfrc_passive``. That is what makes the applied terms exact under RK4: they are
functions of the stage state, like the analytic right-hand side.

``mjcb_passive`` is one process-global pointer; :mod:`capi` owns it and routes each
mjData to its own vehicle, so any number of vehicles may step at once in threads of
one process. :meth:`PassiveForces.installed` (re-entrant) registers this vehicle for
the duration of a block: a run enters it once, a lone ``step``/``forward`` per call.
An engine and its PassiveForces belong to one thread at a time.
"""

from __future__ import annotations

import contextlib

import mujoco
import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.laws.hydro import (
    COEF_NAMES,
    DISTURBANCE,
    FREE_COEF_NAMES,
    FREE_DISTURBANCE,
    applied_force,
    applied_force_current,
    applied_force_free,
)
from auv_mujoco.mujoco import capi

__all__ = ["CALLBACKS", "PassiveForces", "resolve_kind"]

CALLBACKS = ("auto", "compiled", "python")


def resolve_kind(kind: str) -> str:
    """``"auto"`` -> ``"compiled"``; ``"python"`` evaluates the terms in Python (called
    from the compiled callback, which routes every mjData; numba is required)."""
    if kind not in CALLBACKS:
        raise ConfigError("passive", kind, "one of " + ", ".join(map(repr, CALLBACKS)))
    return "compiled" if kind == "auto" else kind


class PassiveForces:
    """Applied terms for one mjData: the planar vehicle's (``ids`` a
    :class:`~.model.VehicleIds`, ``coefficients`` laid out as ``COEF_NAMES``) or the
    free vehicle's (a :class:`~.free.FreeIds`, ``FREE_COEF_NAMES``).

    ``kind="compiled"`` (or ``"auto"``) uses the callback of :mod:`capi` (no Python per
    stage); ``"python"`` calls the same law, :func:`applied_force`, from Python per stage
    (slower stepping, kept to cross-check the compiled one). ``kind`` holds the resolved
    choice.
    """

    def __init__(self, data: mujoco.MjData, ids, coefficients: np.ndarray,
                 kind: str = "auto", current: bool = False):
        self.data = data
        self.ids = ids
        self.kind = resolve_kind(kind)
        self.vehicle = (capi.FREE if isinstance(ids.dof, int) else
                        capi.PLANAR_CURRENT if current else capi.PLANAR)
        names = COEF_NAMES if self.vehicle == capi.PLANAR else FREE_COEF_NAMES
        self.coefficients = np.array(coefficients, dtype=np.float64)
        if self.coefficients.shape != (len(names),):
            raise ConfigError("coefficients", f"shape {self.coefficients.shape}",
                              f"a vector of {len(names)} ({', '.join(names)})")
        self.data_address = capi.address(data)
        qpos, qvel, qfrc = (int(a.ctypes.data) for a in (data.qpos, data.qvel,
                                                          data.qfrc_passive))
        f64 = data.qpos.itemsize
        coef = int(self.coefficients.ctypes.data)
        if self.vehicle == capi.FREE:
            self._pointers = (qpos + f64 * ids.qpos, qvel + f64 * ids.dof,
                              qfrc + f64 * ids.dof, 0, 0, 0, 0, coef)
        else:
            dx, dy, dyaw = ids.dof
            self._pointers = (qpos + f64 * ids.qpos[2],
                              qvel + f64 * dx, qvel + f64 * dy, qvel + f64 * dyaw,
                              qfrc + f64 * dx, qfrc + f64 * dy, qfrc + f64 * dyaw, coef)
        self._depth = 0
        self._session = None
        self._hook = capi.HOOK(self._python_hook) if self.kind == "python" else None
        self._hook_error: BaseException | None = None

    def set_disturbance(self, disturbance) -> None:
        """Hold the body-frame disturbance E [N, N, N m] over the next step."""
        self.coefficients[DISTURBANCE if self.vehicle == capi.PLANAR
                          else FREE_DISTURBANCE] = disturbance

    def _python_hook(self, model_address: int, data_address: int) -> None:
        """Called by the compiled callback for this mjData only; an exception (Ctrl-C
        included) cannot cross MuJoCo's C frames, so it is kept for :meth:`_reraise`."""
        try:
            data = self.data
            if self.vehicle == capi.FREE:
                a, d = self.ids.qpos, self.ids.dof
                applied_force_free(self.coefficients, data.qpos[a: a + 7], data.qvel[d: d + 6],
                               data.qfrc_passive[d: d + 6])
                return
            ix, iy, iyaw = self.ids.dof
            qvel = data.qvel
            law = applied_force if self.vehicle == capi.PLANAR else applied_force_current
            f = law(self.coefficients, data.qpos[self.ids.qpos[2]], qvel[ix], qvel[iy],
                    qvel[iyaw])
            data.qfrc_passive[ix] += f[0]
            data.qfrc_passive[iy] += f[1]
            data.qfrc_passive[iyaw] += f[2]
        except BaseException as exc:  # noqa: BLE001 - re-raised after the step
            if self._hook_error is None:
                self._hook_error = exc

    def _reraise(self) -> None:
        if self._hook_error is not None:
            exc, self._hook_error = self._hook_error, None
            raise exc

    @property
    def active(self) -> bool:
        """True inside :meth:`installed`."""
        return self._depth > 0

    @contextlib.contextmanager
    def installed(self):
        """Context in which MuJoCo applies our terms to this mjData (re-entrant)."""
        if self._depth == 0:
            session = capi.passive_hook(self.data_address, self, self._pointers, self._hook,
                                        self.vehicle)
            session.__enter__()
            self._session = session
        self._depth += 1
        try:
            yield self
        finally:
            self._depth -= 1
            if self._depth == 0:
                session, self._session = self._session, None
                session.__exit__(None, None, None)

    def step(self, model: mujoco.MjModel) -> None:
        """``mj_step`` with our terms (the hot path inside :meth:`installed`)."""
        if self._depth:
            mujoco.mj_step(model, self.data)
        else:
            with self.installed():
                mujoco.mj_step(model, self.data)
        self._reraise()

    def forward(self, model: mujoco.MjModel) -> None:
        """``mj_forward`` with our terms (sensors, qacc, rendering)."""
        with self.installed():
            mujoco.mj_forward(model, self.data)
        self._reraise()
