"""Sensors between the plant and the controller (docs/sensors.md).

:mod:`auv_mujoco.sensing.sensors` is the model (sampling, delay, noise, hold), the
same for every engine; :mod:`auv_mujoco.sensing.mujoco_probe` shows why it is not
MuJoCo's own sensors; :mod:`auv_mujoco.sensing.measure` measures what measured errors
do to the paper's laws.
"""

from auv_mujoco.sensing.sensors import (
    SENSORS,
    Sensing,
    SensorSpec,
    available,
    check_sensors,
    sensed_key,
)

__all__ = ["SENSORS", "Sensing", "SensorSpec", "available", "check_sensors", "sensed_key"]
