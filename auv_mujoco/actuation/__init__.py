"""Real actuation: thrusters in place of ideal body-frame forces.

- :mod:`.layout`: :class:`Thruster` and :class:`ThrusterLayout`, values (positions,
  directions, asymmetric force limits, time constant, dead band) and the configuration
  matrix ``B`` that maps thruster forces to the body wrench; the built-in layouts
  :data:`PLANAR_LAYOUT` (4 vectored horizontal thrusters) and :data:`FREE_LAYOUT`
  (8 thrusters, 4 vectored horizontal and 4 vertical).
- :mod:`.allocation`: wrench -> thruster forces (weighted pseudo-inverse, or bounded
  least squares with DAQP when limits bind, equal optima resolved by least weighted
  effort), with the wrench that could not be delivered.
- :mod:`.dynamics`: the thrusters' dead band, limits, first-order lag and faults, stepped
  once per control step (the same numbers for every engine).
"""

from auv_mujoco.actuation.layout import (
    FREE_LAYOUT,
    PLANAR_LAYOUT,
    Thruster,
    ThrusterLayout,
)

__all__ = ["FREE_LAYOUT", "PLANAR_LAYOUT", "Thruster", "ThrusterLayout"]
