"""A vehicle as a value: which degrees of freedom it moves, its state's names, its MJCF
model and the parameters and options that act on it.

A :class:`Vehicle` is data, not a class hierarchy: the paper's planar vehicle and the
vehicle free in six degrees of freedom are two values of it (:mod:`.planar`,
:mod:`.free`). Every slot index below is into Fossen's 6-vectors
``eta = (x, y, z, phi, theta, psi)``, ``nu = (u, v, w, p, q, r)`` and
``tau = (X, Y, Z, K, M, N)``; a vehicle that moves fewer degrees of freedom lists the
slots it fills, in the order of its own (shorter) state.
"""

from __future__ import annotations

import dataclasses

from auv_mujoco.actuation.layout import FREE_LAYOUT, PLANAR_LAYOUT, ThrusterLayout
from auv_mujoco.params import AUVParams

__all__ = ["ETA_NAMES", "FAMILY_LAYOUTS", "FAMILY_SLOTS", "NU_NAMES", "TAU_NAMES", "Vehicle"]

ETA_NAMES = ("x", "y", "z", "phi", "theta", "psi")
NU_NAMES = ("u", "v", "w", "p", "q", "r")
TAU_NAMES = ("X", "Y", "Z", "K", "M", "N")
# The dynamics families the engines step, and the slots each moves (a family not here is
# refused by the engines, with the families they know).
FAMILY_SLOTS = {"planar": (0, 1, 5), "free": (0, 1, 2, 3, 4, 5)}
# The thruster layout a vehicle of each family has when it names none.
FAMILY_LAYOUTS = {"planar": PLANAR_LAYOUT, "free": FREE_LAYOUT}


@dataclasses.dataclass(frozen=True)
class Vehicle:
    """One vehicle design.

    ``name``: what users call it (``simulate(..., vehicle=name)``); ``dof``: the number
    of degrees of freedom it moves, the ``Scenario.dof`` value that selects it;
    ``slots``: those degrees of freedom as indices into the 6-vectors (the planar
    vehicle: 0, 1, 5); ``planar_slots``: where (x, y, psi) sit in its own state;
    ``scene`` and ``body``: its MJCF scene and vehicle files under ``models/``;
    ``actuators``: the names of its MuJoCo motors, one per slot;
    ``params``: the :class:`~auv_mujoco.params.AUVParams` fields its plant reads;
    ``fluid_params``: those its plant still reads under MuJoCo's own fluid model
    (``hydrodynamics="fluid"``: the rigid body and, free, the restoring terms);
    ``scenario``, ``gains``: the :class:`~auv_mujoco.scenario.Scenario` and
    :class:`~auv_mujoco.controllers.ControllerGains` fields that exist for this vehicle
    only (the option table refuses them on another); ``description``: one line;
    ``defaults``: its nominal parameters, what a run of it uses when no ``params`` are
    given (both built-in vehicles: Table 1 with the out-of-plane rules, ``AUVParams()``);
    ``family``: its dynamics family, the one key the physics layers select by: the plant
    law (``"planar"``: Eq. 2, :mod:`auv_mujoco.laws.planar`; ``"free"``: Fossen's 6-DOF
    body with quaternion attitude, :mod:`auv_mujoco.laws.free`), the kind of MJCF joints
    it moves on (planar: one slide or hinge per slot, qpos = eta; free: one free joint,
    the position then the unit quaternion (w, x, y, z) of the ZYX Euler angles)
    and the compiled kernels that step it;
    ``thrusters``: its :class:`~auv_mujoco.actuation.ThrusterLayout`, what
    ``simulate(..., actuators="thrusters")`` drives (None: its family's default,
    :data:`FAMILY_LAYOUTS`); it must be able to push every degree of freedom in ``slots``.
    """

    name: str
    dof: int
    slots: tuple[int, ...]
    scene: str
    body: str
    actuators: tuple[str, ...]
    params: tuple[str, ...]
    fluid_params: tuple[str, ...]
    scenario: tuple[str, ...] = ()
    gains: tuple[str, ...] = ()
    description: str = ""
    defaults: AUVParams = AUVParams()
    family: str = "planar"
    thrusters: ThrusterLayout | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ValueError(f"vehicle name {self.name!r}: a non-empty identifier (letters, "
                             "digits, underscores), as runs and files name it")
        if (not all(isinstance(s, int) and 0 <= s < 6 for s in self.slots)
                or list(self.slots) != sorted(set(self.slots))):
            raise ValueError(f"vehicle {self.name!r}: slots {self.slots!r} must be distinct "
                             "indices 0..5 of Fossen's 6-vectors, in increasing order")
        known = FAMILY_SLOTS.get(self.family)
        if known is not None and tuple(self.slots) != known:
            raise ValueError(f"vehicle {self.name!r}: the {self.family!r} family moves slots "
                             f"{known}, not {tuple(self.slots)}")
        if len(self.slots) != self.dof or len(self.actuators) != self.dof:
            raise ValueError(f"vehicle {self.name!r}: slots and actuators need {self.dof} "
                             "entries each")
        if not set(self.fluid_params) <= set(self.params):
            raise ValueError(f"vehicle {self.name!r}: fluid_params must be among params")
        if not isinstance(self.defaults, AUVParams):
            raise ValueError(f"vehicle {self.name!r}: defaults must be an AUVParams")
        if self.thrusters is None:
            object.__setattr__(self, "thrusters", FAMILY_LAYOUTS.get(self.family))
        if self.thrusters is not None:
            if not isinstance(self.thrusters, ThrusterLayout):
                raise ValueError(f"vehicle {self.name!r}: thrusters must be a ThrusterLayout")
            self.thrusters.check_axes(self.slots, f"vehicle {self.name!r}")

    def __repr__(self) -> str:
        """Short: the name and what selects its physics (the fields are attributes)."""
        return f"Vehicle({self.name!r}, family={self.family!r}, dof={self.dof})"

    @property
    def planar_slots(self) -> tuple[int, int, int]:
        """The positions of (x, y, psi) in this vehicle's own state vectors."""
        return tuple(self.slots.index(s) for s in (0, 1, 5))

    @property
    def eta_names(self) -> tuple[str, ...]:
        return tuple(ETA_NAMES[s] for s in self.slots)

    @property
    def nu_names(self) -> tuple[str, ...]:
        return tuple(NU_NAMES[s] for s in self.slots)

    @property
    def tau_names(self) -> tuple[str, ...]:
        return tuple(TAU_NAMES[s] for s in self.slots)
