"""The paper's vehicle: surge, sway and yaw in the horizontal plane (Eqs. 1-2, Table 1)."""

from __future__ import annotations

from auv_mujoco.vehicles.base import Vehicle

__all__ = ["PLANAR", "TABLE1"]

# Table 1: the rigid body about the body z axis and the planar hydrodynamic derivatives.
TABLE1 = ("mass", "inertia_z", "X_u", "Y_v", "N_r", "X_udot", "Y_vdot", "N_rdot",
          "X_uu", "Y_vv", "N_rr")

PLANAR = Vehicle(
    name="planar", dof=3, slots=(0, 1, 5), scene="scene.xml", body="auv.xml",
    actuators=("surge", "sway", "yaw_moment"),
    params=TABLE1, fluid_params=("mass", "inertia_z"), joint="axes",
    description="the paper's planar AUV: surge x, sway y, yaw psi (Table 1)")
