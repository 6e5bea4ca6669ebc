"""The vehicle free in six degrees of freedom: Table 1 plus the out-of-plane terms,
buoyancy, the metacentric moment and a thrust line that may sit off the centre of
gravity (the out-of-plane values' rules: :data:`auv_mujoco.params.OUT_OF_PLANE`)."""

from __future__ import annotations

from auv_mujoco.vehicles.base import Vehicle
from auv_mujoco.vehicles.planar import TABLE1

__all__ = ["ATTITUDE_GAINS", "FREE", "OUT_OF_PLANE_FIELDS"]

OUT_OF_PLANE_FIELDS = ("inertia_x", "inertia_y", "Z_w", "K_p", "M_q", "Z_wdot", "K_pdot",
                       "M_qdot", "Z_ww", "K_pp", "M_qq", "buoyancy_ratio",
                       "metacentric_height", "gravity")
# Depth, roll and pitch are held by a PD (the paper's laws act in the plane).
ATTITUDE_GAINS = ("attitude", "depth_kp", "depth_kd", "roll_kp", "roll_kd", "pitch_kp",
                  "pitch_kd")

FREE = Vehicle(
    name="free", dof=6, slots=(0, 1, 2, 3, 4, 5), scene="scene6.xml", body="auv6.xml",
    actuators=("surge", "sway", "heave", "roll_moment", "pitch_moment", "yaw_moment"),
    params=TABLE1 + OUT_OF_PLANE_FIELDS,
    fluid_params=("mass", "inertia_x", "inertia_y", "inertia_z", "buoyancy_ratio",
                  "metacentric_height", "gravity"),
    scenario=("thrust_offset",), gains=ATTITUDE_GAINS, joint="free",
    description="the same hull free in six degrees of freedom, with buoyancy, restoring "
                "and a thrust line off the centre of gravity")
