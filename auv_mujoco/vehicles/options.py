"""The option table: which options act on which run, so that none is accepted in vain.

A run is a vehicle (:data:`auv_mujoco.vehicles.VEHICLES`), an engine and its mode
(``hydrodynamics``), a controller (a registered name, or a callable of the user's) and
its modes (``switching``, ``yaw``, ``attitude``). An option *acts* on the run when
changing it can change the run's numbers; one that cannot is refused by every surface
(``simulate``, :class:`~auv_mujoco.runconfig.RunConfig`, the command lines, sweeps,
the tuner), since a sweep over it would tabulate identical runs as if it mattered.
Values equal to their defaults are not options given (they are the same run).

Where the facts live:

- the vehicle (:class:`~auv_mujoco.vehicles.Vehicle`): the parameters its plant reads
  (all of them, or those MuJoCo's fluid model leaves), and the scenario fields and gains
  that exist for it only (the free vehicle's thrust line and attitude PD);
- the controller class (:mod:`auv_mujoco.controllers`): ``gains_used`` (the
  :class:`~auv_mujoco.controllers.ControllerGains` fields its law reads) and
  ``uses_model`` (whether its law reads the nominal Table 1 model: the sliding laws'
  equivalent control does, the PD does not); a callable controller reads no gain and no
  nominal parameter;
- :data:`GAIN_MODES` here: a gain that acts only in one mode of another;
- the engine class: ``option_modes``, an engine option that acts only in one mode of
  another (MuJoCo's ``fluid_hull`` only with ``hydrodynamics="fluid"``).

Rules that follow: a nominal parameter (``params``) acts when the plant reads it or the
controller's model does; a plant perturbation (Eq. 8) acts only when the plant reads
it; the disturbance ``seed`` acts only when something random is drawn (``noise_std > 0``
or a Gauss-Markov current, ``current.std > 0``); a ``memory_window`` acts only when it is
shorter than the run.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles import VEHICLES, Vehicle
from auv_mujoco.vehicles.free import OUT_OF_PLANE_FIELDS
from auv_mujoco.vehicles.planar import TABLE1

__all__ = ["GAIN_MODES", "IN_PLANE", "Inactive", "inactive_options", "stays_in_plane"]

# A gain that acts only when the gain named first has one of the values that follow.
GAIN_MODES: dict[str, tuple[str, tuple[str, ...]]] = {
    "boundary_layer": ("switching", ("sat",)),
    "yaw_kp": ("yaw", ("hold",)),
    "yaw_kd": ("yaw", ("hold",)),
    "observer_gain": ("observer", ("disturbance",)),
    **{f"{axis}_{k}": ("attitude", ("pd",)) for axis in ("depth", "roll", "pitch")
       for k in ("kp", "kd")},
}


# Gains of the free vehicle's four-axis laws only (a reference in depth).
FOUR_AXIS_GAINS = ("observer", "observer_gain", "pid_kp", "pid_ki", "pid_kd")


def _in_depth(reference) -> bool:
    """Whether the scenario's ``reference`` (None: the default) moves in depth."""
    from auv_mujoco.reference import make_reference

    return reference is not None and getattr(make_reference(reference), "has_depth", False)


@dataclasses.dataclass(frozen=True)
class Inactive:
    """An option given to a run on which it has no effect: ``field`` (the keyword, or
    ``params.NAME`` / ``plant_perturbation.NAME``), its ``value`` and ``why``."""

    field: str
    value: object
    why: str

    def error(self) -> ConfigError:
        return ConfigError(self.field, self.value,
                           f"an option that acts on this run: {self.why}, so it would have "
                           "no effect")


def _names(items) -> str:
    items = list(items)
    return ", ".join(map(repr, items)) if items else "none"


def _other_vehicles(vehicle: Vehicle, attribute: str, name: str) -> list[str]:
    return [v.name for v in VEHICLES.values()
            if v.name != vehicle.name and name in getattr(v, attribute)]


def inactive_options(*, vehicle: Vehicle, engine: str, controller: str | None, gains,
                     gain_overrides: Mapping, param_overrides: Mapping = {},  # noqa: B006
                     perturbation: Mapping = {}, scenario_overrides: Mapping = {},  # noqa: B006
                     engine_options: Mapping = {}, seed: int = 0,  # noqa: B006
                     noise_std: float = 0.0, current=None,
                     n_steps: int | None = None, in_plane: bool = False) -> list[Inactive]:
    """Every given option that has no effect on the run, in a fixed order (gains,
    nominal parameters, perturbation, scenario, seed, engine options); empty when all act.

    ``controller``: a registered controller's name, or None for a callable;
    ``gains``: the run's full :class:`~auv_mujoco.controllers.ControllerGains` (for the
    modes); the ``*_overrides``, ``perturbation`` and ``engine_options``: the values
    given (non-default), by name; ``n_steps``: the run's length in steps, if known (a
    memory window that spans the whole run is full memory); ``in_plane``: whether a run
    of a vehicle that moves out of the plane provably never leaves it
    (:func:`stays_in_plane`): then its out-of-plane gains and parameters act on
    nothing."""
    from auv_mujoco.controllers import CONTROLLERS

    out: list[Inactive] = []
    cls = None if controller is None else CONTROLLERS.lookup(controller)
    used = () if cls is None else tuple(cls.gains_used) + vehicle.gains
    four_axis = vehicle.family == "free" and _in_depth(scenario_overrides.get("reference"))
    for name, value in gain_overrides.items():
        elsewhere = _other_vehicles(vehicle, "gains", name)
        if cls is None:
            why = f"{name} is a gain of the registered controllers ({_names(CONTROLLERS)}) " \
                  "and a callable controller reads none"
        elif name not in vehicle.gains and elsewhere:
            why = (f"{name} acts on the {' or '.join(elsewhere)} vehicle only, and this run's "
                   f"vehicle is {vehicle.name!r}")
        elif name not in used:
            users = [c for c in CONTROLLERS if name in CONTROLLERS.lookup(c).gains_used]
            why = (f"{name} is read by the {_names(users)} controller(s), not by "
                   f"{controller!r}")
        elif name == "memory_window" and n_steps is not None and value is not None \
                and value >= n_steps:
            why = (f"a window of {value} past samples spans the whole run ({n_steps} steps): "
                   "the same run as full memory (memory_window=None)")
        elif in_plane and name in vehicle.gains:
            why = f"{name} regulates depth, roll and pitch, and {IN_PLANE}"
        elif name in FOUR_AXIS_GAINS and not four_axis:
            why = (f"{name} acts on the free vehicle tracking a reference in depth "
                   "('helix' or 'lawnmower')")
        elif name in GAIN_MODES and getattr(gains, GAIN_MODES[name][0]) not in \
                GAIN_MODES[name][1]:
            mode, values = GAIN_MODES[name]
            why = (f"{name} acts only with {mode}={values[0]!r}, and this run has "
                   f"{mode}={getattr(gains, mode)!r}")
        else:
            continue
        out.append(Inactive(name, value, why))
    fluid = engine_options.get("hydrodynamics") == "fluid"
    plant_reads = vehicle.fluid_params if fluid else vehicle.params
    model_reads = TABLE1 if cls is not None and cls.uses_model else ()
    plant_text = (f"the {vehicle.name!r} vehicle's plant"
                  + (" under MuJoCo's fluid model (hydrodynamics='fluid')" if fluid else ""))
    if in_plane:
        plant_reads = tuple(n for n in plant_reads if n not in OUT_OF_PLANE_FIELDS
                            or n == "buoyancy_ratio")
        plant_text += f" (which {IN_PLANE})"
    for name, value in param_overrides.items():
        if name in plant_reads or name in model_reads:
            continue
        reader = ("the controller reads no nominal model" if cls is None or not cls.uses_model
                  else "nor does the controller's model (Table 1)")
        out.append(Inactive(f"params.{name}", value,
                            f"{plant_text} does not read {name}, {reader}"))
    for name, value in perturbation.items():
        if name not in plant_reads:
            out.append(Inactive(f"plant_perturbation.{name}", value,
                                f"{plant_text} does not read {name} (a perturbation "
                                "changes the plant only)"))
    for name, value in scenario_overrides.items():
        elsewhere = _other_vehicles(vehicle, "scenario", name)
        if name not in vehicle.scenario and elsewhere:
            out.append(Inactive(name, value, f"{name} acts on the {' or '.join(elsewhere)} "
                                f"vehicle only, and this run's vehicle is {vehicle.name!r}"))
    out += _current_fields(current)
    random_current = current is not None and current.std > 0 and (
        n_steps is None or n_steps > 1)
    if seed != 0 and noise_std == 0 and not random_current:
        out.append(Inactive("seed", seed, "the seed draws the disturbance and a Gauss-Markov "
                            "current, and this run has noise_std=0 and no random current"))
    if engine_options:
        from auv_mujoco.engines import ENGINES

        modes = getattr(ENGINES.lookup(engine), "option_modes", {})
        for name, value in engine_options.items():
            if name in modes:
                mode, values = modes[name]
                current_mode = engine_options.get(mode, getattr(
                    ENGINES.lookup(engine), "option_defaults", {}).get(mode))
                if current_mode not in values and value is not None:
                    out.append(Inactive(name, value, f"{name} acts only with "
                                        f"{mode}={values[0]!r}, and this run has "
                                        f"{mode}={current_mode!r}"))
    return out


IN_PLANE = ("this run never leaves the plane: it starts level in the plane at rest out "
            "of it, with neutral buoyancy, a thrust line at the centre of gravity's height "
            "and a registered controller, so depth, roll and pitch stay 0")


def stays_in_plane(vehicle: Vehicle, *, eta0, nu0, thrust_offset, buoyancy_ratio: float,
                   callable_controller: bool) -> bool:
    """Whether a run of ``vehicle`` provably stays in the plane z = phi = theta = 0: a
    vehicle that moves out of the plane, started there (``eta0``, ``nu0`` of its own
    length, or the planar three), with neutral buoyancy in the plant, no vertical thrust
    offset (a thrust line off the centre of gravity's height turns planar forces into
    roll and pitch moments; one off it in x or y only into a yaw moment) and a
    registered controller (the attitude PD of a state in the plane is zero; the
    disturbance and the current are horizontal). Then nothing drives heave, roll or
    pitch: the equations keep them exactly 0."""
    if vehicle.dof != 6 or callable_controller or buoyancy_ratio != 1.0 \
            or thrust_offset[2] != 0.0:
        return False
    out_of_plane = [i for i, s in enumerate(vehicle.slots) if s in (2, 3, 4)]
    return all(len(v) != vehicle.dof or all(v[i] == 0.0 for i in out_of_plane)
               for v in (eta0, nu0))


def _current_fields(current) -> list[Inactive]:
    """A current's fields that act on nothing: the Gauss-Markov time constant of a
    steady current, the direction of still water."""
    if current is None:
        return []
    from auv_mujoco.current import Current

    default = Current()
    out = []
    if current.std == 0.0 and current.time_constant != default.time_constant:
        out.append(Inactive("current.time_constant", current.time_constant,
                            "the time constant shapes the Gauss-Markov speed, and this "
                            "current is steady (std=0)"))
    if current.speed == 0.0 and current.std == 0.0 and current.direction != default.direction:
        out.append(Inactive("current.direction", current.direction,
                            "this current is still water (speed=0, std=0): it has no "
                            "direction"))
    return out
