"""Search spaces over the gains of the fsmc, hybrid and pd families.

Each searched parameter has a default range that holds the paper's value (Section 6:
K_s = 1000 N, alpha = 10, mu = 1.5, K1 = 400 N/m, K2 = 500 N s/m, K3 = 20 N/m^(1/2),
``switching="sign"``), searched on a log scale where the gain spans decades. The
diagonal gains (K_s, K1, K2, K3) are searched as one value used on both axes (x, y).
``boundary_layer`` (phi [m/s]) is searched only in trials that draw ``switching="sat"``.

A range may be changed (``K_s=100:5000``, optionally ``:log`` or ``:linear``) and any
parameter fixed (``mu=1.5``); so may any other :class:`ControllerGains` field
(``equivalent="paper"``, ``yaw="hold"``...), which is then the same in every trial.
Every error names the parameter. A range's ends and a fixed value must lie in the gain's
own domain, checked by :class:`ControllerGains`'s validators themselves (``mu`` in
(0, 2), ``alpha`` > 0...), and a range or a fixed value must change the runs: an option
with no effect on the family's controller on the tuner's (planar) vehicle under the
other fixed options (:func:`effective_gains`) is refused.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

from auv_mujoco.controllers import ControllerGains
from auv_mujoco.errors import ConfigError
from auv_mujoco.laws.options import ATTITUDE_MODES, SWITCHING, YAW_MODES
from auv_mujoco.validation import check_finite, closest_name

__all__ = ["FAMILIES", "PARAMETERS", "Parameter", "SearchSpace", "effective_gains",
           "gains_from"]

VECTOR_GAINS = ("K_s", "K1", "K2", "K3")
VEHICLE = "planar"  # the tuner's vehicle: the paper's (x, y, psi)
_DEFAULT = ControllerGains()
_GATES = {"yaw": YAW_MODES, "switching": SWITCHING, "attitude": ATTITUDE_MODES}


def effective_gains(controller: str, vehicle, options: dict) -> set[str]:
    """The :class:`ControllerGains` fields that change a run of ``controller`` on
    ``vehicle`` (a :class:`~auv_mujoco.vehicles.Vehicle` or its name) when the modes in
    ``options`` (``yaw``, ``switching``, ``attitude``; one not there at its default) are
    set: those the option table (:mod:`auv_mujoco.vehicles.options`) says act. Any
    other field is read by no law of that run."""
    from auv_mujoco.vehicles import vehicle_of
    from auv_mujoco.vehicles.options import inactive_options

    gains = _DEFAULT.replace(**{g: options[g] for g in _GATES if g in options})
    vehicle = vehicle_of(vehicle)
    return {name for name in ControllerGains.field_names()
            if not inactive_options(vehicle=vehicle, engine="analytic", controller=controller,
                                    gains=gains,
                                    gain_overrides={name: getattr(_DEFAULT, name)})}


def _no_effect(name: str, family: str, options: dict) -> str:
    """Why ``name`` has no effect, and what would give it one."""
    hints = [f"{gate}={value!r}" for gate, values in _GATES.items() for value in values
             if gate not in ("attitude",) and value != options.get(gate)
             and name in effective_gains(family, VEHICLE, {**options, gate: value})]
    if hints:
        return f"an option with an effect: {name} has none on the {family} controller " \
               f"unless {' or '.join(hints)} is fixed too"
    if name in effective_gains(family, "free", {}):
        return f"an option with an effect: {name} acts on the 6-DOF vehicle only, and the " \
               "tuner's vehicle is planar"
    users = [f for f in ("fsmc", "hybrid", "pd") if name in effective_gains(f, VEHICLE, options)]
    return f"an option with an effect: {name} has none on the {family} controller" + (
        f" (it acts on {', '.join(users)})" if users else "")


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One searched gain: a float range (``low``, ``high``, ``log``) or ``choices``;
    ``paper`` is the paper's value (None where the paper has none)."""

    name: str
    low: float = math.nan
    high: float = math.nan
    log: bool = False
    paper: object = None
    choices: tuple[str, ...] = ()
    unit: str = ""

    @property
    def is_choice(self) -> bool:
        return bool(self.choices)

    def text(self) -> str:
        if self.is_choice:
            return "{" + ", ".join(self.choices) + "}"
        return f"[{self.low:g}, {self.high:g}]{' log' if self.log else ''}"


PARAMETERS = {p.name: p for p in (
    Parameter("K_s", 50.0, 5000.0, True, 1000.0, unit="N"),
    Parameter("alpha", 0.5, 100.0, True, 10.0),
    Parameter("mu", 0.5, 1.95, False, 1.5),
    Parameter("switching", paper="sign", choices=("sign", "sat")),
    Parameter("boundary_layer", 0.01, 10.0, True, None, unit="m/s"),
    Parameter("K1", 10.0, 1e4, True, 400.0, unit="N/m"),
    Parameter("K2", 10.0, 1e4, True, 500.0, unit="N s/m"),
    Parameter("K3", 0.1, 1000.0, True, 20.0, unit="N/m^0.5"),
)}
_SLIDING = ("K_s", "alpha", "mu", "switching", "boundary_layer")
_HYBRID = ("K1", "K2", "K3")
FAMILIES: dict[str, tuple[str, ...]] = {
    "fsmc": _SLIDING, "hybrid": _SLIDING + _HYBRID, "pd": _HYBRID}


def gains_from(values: dict) -> ControllerGains:
    """ControllerGains of a trial's values (a diagonal gain's one value on both axes)."""
    kw = {k: ((float(v), float(v)) if k in VECTOR_GAINS and not isinstance(v, (list, tuple))
              else v) for k, v in values.items()}
    return ControllerGains(**kw)


def _range(field: str, param: Parameter, value) -> Parameter:
    """``(low, high)`` or ``(low, high, "log"|"linear")`` -> the parameter with that range."""
    if param.is_choice:
        raise ConfigError(field, value, f"no range for a choice ({param.text()}): fix it "
                          f"instead, e.g. {param.name}={param.choices[-1]}")
    if not isinstance(value, (list, tuple)) or len(value) not in (2, 3):
        raise ConfigError(field, value, "LOW:HIGH[:log|linear], e.g. 100:5000")
    low = check_finite(field + " low", value[0])
    high = check_finite(field + " high", value[1])
    log = param.log
    if len(value) == 3:
        if value[2] not in ("log", "linear"):
            raise ConfigError(field, value, "a scale 'log' or 'linear' after LOW:HIGH")
        log = value[2] == "log"
    if not low < high:
        raise ConfigError(field, value, f"a non-empty range LOW < HIGH (got {low:g}:{high:g})")
    for end, bound in (("LOW", low), ("HIGH", high)):
        try:  # the gain's own validator says what its domain is
            gains_from({param.name: bound})
        except ConfigError as exc:
            raise ConfigError(field, value, f"LOW and HIGH in the domain of {param.name}: "
                              f"{exc.expected} (got {end} = {bound:g})") from None
    if log and low <= 0:
        raise ConfigError(field, value, "LOW > 0 on a log scale (or add ':linear')")
    return dataclasses.replace(param, low=low, high=high, log=log)


@dataclasses.dataclass(frozen=True)
class SearchSpace:
    """The searched parameters of a family (ranges applied) and the fixed values."""

    family: str
    parameters: tuple[Parameter, ...]
    fixed: tuple[tuple[str, object], ...] = ()

    @classmethod
    def build(cls, family: str, ranges: dict | None = None, fixed: dict | None = None,
              source: str = "") -> SearchSpace:
        """Validate ``ranges`` ({name: (low, high[, scale])}) and ``fixed`` ({name:
        value}) for ``family``; ``source`` prefixes field names (``--range``)."""
        if family not in FAMILIES:
            raise ConfigError(source + "family", family, "one of " + ", ".join(FAMILIES))
        names = FAMILIES[family]
        ranges, fixed = dict(ranges or {}), dict(fixed or {})
        params = {n: PARAMETERS[n] for n in names}
        for name, value in ranges.items():
            field = f"{source}range {name}"
            if name not in params:
                raise ConfigError(field, value, _unknown(name, names, family))
            if name in fixed:
                raise ConfigError(field, value, f"a parameter not also fixed ({name} is)")
            params[name] = _range(field, params[name], value)
        options = set(ControllerGains.field_names())
        for name, value in fixed.items():
            if name not in params and name not in options:
                raise ConfigError(f"{source}fix {name}", value,
                                  _unknown(name, sorted(set(names) | options), family,
                                           "a searched parameter or a ControllerGains field"))
        try:
            gains_from(fixed)
        except ConfigError as exc:
            bad = exc.field.removeprefix("ControllerGains.").split("[")[0]
            raise ConfigError(f"{source}fix {bad}", fixed.get(bad, exc.value),
                              exc.expected) from None
        kept = tuple(p for n, p in params.items() if n not in fixed)
        _check_effect(family, kept, ranges, fixed, source)
        if not kept:
            raise ConfigError(f"{source}fix", sorted(fixed), "at least one parameter left "
                              f"to search (of {', '.join(names)})")
        return cls(family, kept, tuple(sorted(fixed.items())))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def suggest(self, trial) -> dict:
        """The trial's values (searched, then fixed), drawn through Optuna's trial."""
        values: dict = {}
        fixed = dict(self.fixed)
        for p in self.parameters:
            if p.name == "boundary_layer" and values.get(
                    "switching", fixed.get("switching", "sign")) != "sat":
                continue  # phi only matters with a boundary layer
            if p.is_choice:
                values[p.name] = trial.suggest_categorical(p.name, p.choices)
            else:
                values[p.name] = trial.suggest_float(p.name, p.low, p.high, log=p.log)
        values.update(fixed)
        return values

    def paper_values(self) -> dict:
        """The paper's gains for this family (fixed values kept as fixed)."""
        values = {n: PARAMETERS[n].paper for n in FAMILIES[self.family]
                  if PARAMETERS[n].paper is not None}
        values.update(dict(self.fixed))
        return values

    def describe(self) -> list[str]:
        lines = [f"{p.name} in {p.text()}" + (f" (paper {p.paper})" if p.paper is not None
                                               else "") for p in self.parameters]
        return lines + [f"{k} = {v!r} (fixed)" for k, v in self.fixed]


def _check_effect(family: str, searched, ranges: dict, fixed: dict, source: str) -> None:
    """Refuse a range or a fixed value of an option with no effect in any trial: the
    effective fields are those of every combination of the searched choices."""
    choices = [p for p in searched if p.is_choice]
    effective: set[str] = set()
    for combo in itertools.product(*(p.choices for p in choices)):
        drawn = dict(zip((p.name for p in choices), combo, strict=True))
        effective |= effective_gains(family, VEHICLE, {**fixed, **drawn})
    for kind, given in (("range", ranges), ("fix", fixed)):
        for name, value in given.items():
            if name not in effective:
                raise ConfigError(f"{source}{kind} {name}", value,
                                  _no_effect(name, family, fixed))


def _unknown(name: str, names, family: str, what: str | None = None) -> str:
    close = closest_name(name, names)
    what = what or f"a parameter of the {family} family"
    return f"{what}: one of {', '.join(names)}" + (f" (did you mean {close!r}?)" if close
                                                   else "")
