"""The simulated scenario (the paper's Section 6): run length, step, seed, disturbance,
reference."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.current import Current, as_current
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import REFERENCES
from auv_mujoco.validation import (
    check_choice,
    check_int,
    check_positive,
    check_range,
    check_vector,
)

__all__ = ["DOFS", "MAX_NOISE_STD", "MAX_THRUST_OFFSET", "MIN_DT", "Scenario"]

DOFS = (3, 6)  # the planar vehicle and the vehicle free in six degrees of freedom
MAX_THRUST_OFFSET = 1.0  # [m] per component: the hull is 1.5 m long, 0.5 m across

MAX_STEPS = 50_000_000
MIN_DT = 1e-6  # [s]: a microsecond step is far below any vehicle's time scale
MAX_NOISE_STD = 1e15  # [N]: far past any force (a run diverges at once), far from overflow
# duration / dt may miss a whole number by float rounding (100 / 0.001 = 100000.00000000001);
# a run is a whole number of steps, so anything farther off than this is refused.
STEP_TOLERANCE = 1e-9


def _check_whole_steps(duration: float, dt: float, *, field: str = "Scenario.duration",
                       step: str = "dt") -> None:
    """``duration`` must be a whole number of steps of ``dt`` (else the run would end
    early or late, and its metadata would not say so); errors name ``field`` and the
    step as ``step``."""
    steps = duration / dt
    nearest = math.floor(steps + 0.5)
    if abs(steps - nearest) <= STEP_TOLERANCE * max(1.0, steps):
        return
    below, above = math.floor(steps), math.floor(steps) + 1
    raise ConfigError(field, duration,
                      f"a whole number of steps of {step}={dt:g} s: the nearest are "
                      f"{below * dt:.10g} s ({below} steps) and {above * dt:.10g} s "
                      f"({above} steps)")


def _check_perturbation(value) -> tuple[tuple[str, float], ...]:
    """Normalise ``{field: rel}`` or ``((field, rel), ...)`` and validate it (Eq. 8)."""
    from auv_mujoco.params import AUVParams

    field = "Scenario.plant_perturbation"
    if isinstance(value, dict):
        value = tuple(value.items())
    try:
        pairs = tuple((k, v) for k, v in value)
    except (TypeError, ValueError):
        raise ConfigError(field, value, "a mapping {parameter: relative change}") from None
    names = [k for k, _ in pairs]
    for k in names:
        if not isinstance(k, str):
            raise ConfigError(f"{field}.{k!r}", dict(pairs).get(k), "a parameter name (a string)")
    if len(set(names)) != len(names):
        twice = next(k for k in names if names.count(k) > 1)
        raise ConfigError(f"{field}.{twice}", [v for k, v in pairs if k == twice],
                          "one relative change per parameter")
    AUVParams().perturbed(dict(pairs))  # names and ranges, errors name the field
    return tuple(sorted(pairs))


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One closed-loop run.

    ``duration`` [s] and control/physics step ``dt`` [s] (dt <= duration, a whole
    number of steps up to float rounding, at most 5e7 steps); ``seed`` of the
    disturbance generator; ``noise_std`` sigma of the Eq. 33 disturbance [N, N, N m];
    ``reference`` a registered path name;
    ``plant_perturbation`` relative changes of Table 1 parameters in the plant only
    (Eq. 8), as ``((field, change), ...)``; ``eta0`` and ``nu0`` the initial state;
    ``position_limit`` [m] and ``velocity_limit`` [m/s or rad/s] mark a runaway.

    ``dof`` 3 (the paper's planar vehicle) or 6 (the vehicle free in six degrees of
    freedom: ``eta0``, ``nu0`` take six values, or three read as the planar
    (x, y, psi) and (u, v, r) with the rest zero); ``thrust_offset`` the thrust line's
    point relative to the centre of gravity [m], each component in [-1, 1] (6-DOF
    only); ``current`` None (still water) or a :class:`~auv_mujoco.current.Current`
    (or a mapping of its fields).
    """

    duration: float = 100.0
    dt: float = 1e-3
    seed: int = 0
    noise_std: float = 0.1
    reference: str = "paper"
    plant_perturbation: tuple[tuple[str, float], ...] = ()
    eta0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    nu0: tuple[float, float, float] = (0.0, 0.0, 0.0)
    position_limit: float = 1e4
    velocity_limit: float = 1e3
    dof: int = 3
    thrust_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    current: Current | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        p = "Scenario."
        set_(self, "duration", check_positive(p + "duration", self.duration))
        set_(self, "dt", check_range(p + "dt", self.dt, 0.0, 1.0, hi_open=False))
        if self.dt < MIN_DT:
            raise ConfigError(p + "dt", self.dt, f"a step in [{MIN_DT:g}, 1] s")
        if self.dt > self.duration:
            raise ConfigError(p + "dt", self.dt, f"<= duration ({self.duration:g} s)")
        if self.duration / self.dt > MAX_STEPS:
            raise ConfigError(p + "duration", self.duration,
                              f"at most {MAX_STEPS:.0e} steps of dt={self.dt:g} s")
        _check_whole_steps(self.duration, self.dt)
        set_(self, "seed", check_int(p + "seed", self.seed, minimum=0))
        set_(self, "noise_std", check_positive(p + "noise_std", self.noise_std, allow_zero=True))
        if self.noise_std > MAX_NOISE_STD:
            raise ConfigError(p + "noise_std", self.noise_std,
                              f"a disturbance sigma in [0, {MAX_NOISE_STD:g}] N")
        check_choice(p + "reference", self.reference, REFERENCES)
        set_(self, "plant_perturbation", _check_perturbation(self.plant_perturbation))
        dof = self.dof
        if isinstance(dof, (bool, np.bool_)) or not isinstance(dof, (int, np.integer)) \
                or dof not in DOFS:
            raise ConfigError(p + "dof", dof, "3 (planar) or 6 (free), an integer")
        set_(self, "dof", int(dof))
        for name in ("eta0", "nu0"):
            value = getattr(self, name)
            n = 6 if self.dof == 6 and hasattr(value, "__len__") and len(value) != 3 else 3
            set_(self, name, check_vector(p + name, value, n))
        set_(self, "thrust_offset", check_vector(p + "thrust_offset", self.thrust_offset, 3))
        for i, r in enumerate(self.thrust_offset):
            if abs(r) > MAX_THRUST_OFFSET:
                raise ConfigError(f"{p}thrust_offset[{i}]", r, "in [-1, 1] m")
        if self.dof == 3 and any(self.thrust_offset):
            raise ConfigError(p + "thrust_offset", self.thrust_offset,
                              "(0, 0, 0) for dof=3 (a thrust line off the centre of "
                              "gravity needs the 6-DOF vehicle: dof=6)")
        set_(self, "current", as_current(self.current))
        set_(self, "position_limit", check_positive(p + "position_limit", self.position_limit))
        set_(self, "velocity_limit", check_positive(p + "velocity_limit", self.velocity_limit))

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(duration / dt)."""
        return max(1, int(math.floor(self.duration / self.dt + 0.5)))

    def state0(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The initial ``(eta, nu)`` of ``dof`` values each (a planar start of a 6-DOF
        run is placed in the plane z = 0, level)."""
        if len(self.eta0) == self.dof and len(self.nu0) == self.dof:
            return self.eta0, self.nu0

        def lift(v):
            return v if len(v) == 6 else (v[0], v[1], 0.0, 0.0, 0.0, v[2])
        return lift(self.eta0), lift(self.nu0)

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))
