"""A layout's thrusters in a MuJoCo model: one ``<site>`` per thruster on the vehicle's
body and one site actuator on it (:func:`add_thrusters`, on an ``MjSpec`` before
compiling), its gear set after the vehicle's family has written Table 1 into the model
(:func:`set_thruster_gears`).

The actuator's control is the thruster's force [N] (gain 1, no activation dynamics:
the lag is :mod:`.dynamics`', the same for every engine), limited to
``[-reverse, forward]`` by MuJoCo's ``forcerange``. Its gear is ``(f, m)`` in the site's
frame (the body's): the force ``f`` at the thruster's position, so that MuJoCo applies
``r x f`` itself, and a torque ``m``. With Table 1 MuJoCo's translational inertia is
isotropic and the vehicle's motors scale each force axis by ``s_i = m_ref / m_i`` to give
the anisotropic added mass (docs/mujoco.md); a thruster's gear is the same scaling of its
direction, ``f = sum_i d_i s_i e_i``, and ``m = r x d - r x f`` keeps its moment the
unscaled ``r x d`` (0 for the paper's isotropic mass), exactly what the motors would
apply for its column of the configuration matrix.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["add_thrusters", "set_thruster_gears", "site_name"]


def site_name(thruster) -> str:
    return f"thruster_{thruster.name}"


def add_thrusters(spec, layout, body: str = "auv") -> None:
    """Add a site and a site actuator per thruster of ``layout`` to ``body`` of ``spec``."""
    parent = spec.body(body)
    for th in layout.thrusters:
        parent.add_site(name=site_name(th), pos=list(th.position), size=[0.03, 0, 0],
                        group=4, rgba=[0.2, 0.6, 1.0, 1.0])
        act = spec.add_actuator(name=site_name(th), target=site_name(th),
                                trntype=mujoco.mjtTrn.mjTRN_SITE)
        act.dyntype = mujoco.mjtDyn.mjDYN_NONE
        act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        act.biastype = mujoco.mjtBias.mjBIAS_NONE
        act.gainprm[0] = 1.0
        act.gear = list(th.direction) + [0.0, 0.0, 0.0]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-th.reverse, th.forward]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE


def set_thruster_gears(model, layout, slots, motors, motor_site: int) -> list[int]:
    """Write each thruster actuator's gear (module docstring) from the configured
    vehicle motors (``motors``: their actuator ids, one per slot of ``slots``, on site
    ``motor_site``); returns the thrusters' actuator ids, in the layout's order."""
    b = layout.matrix(slots)
    p = np.array(model.site_pos[motor_site])
    ids = []
    for j, th in enumerate(layout.thrusters):
        force = np.zeros(3)
        moment = np.zeros(3)
        for k, a in enumerate(motors):
            g = np.array(model.actuator_gear[a])
            force += b[k, j] * g[:3]
            moment += b[k, j] * (g[3:] + np.cross(p, g[:3]))  # about the body origin
        r = np.array(th.position)
        a_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, site_name(th))
        model.actuator_gear[a_id] = np.concatenate([force, moment - np.cross(r, force)])
        ids.append(a_id)
    return ids


def thruster_scene_xml(scene_file, layout, slots, motor_names, motor_site="thruster") -> str:
    """The MJCF of ``scene_file`` with ``layout``'s thrusters, their gears computed from
    the file's own motors (its default parameters), as one self-contained file: the
    form of ``models/auv_thrusters.xml`` and ``models/auv6_thrusters.xml``, to view or
    load in MuJoCo alone (the engine builds the same elements from the vehicle's layout
    and its parameters)."""
    spec = mujoco.MjSpec.from_file(str(scene_file))
    add_thrusters(spec, layout)
    model = spec.compile()
    motors = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in motor_names]
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, motor_site)
    ids = set_thruster_gears(model, layout, slots, motors, site)
    for th, a in zip(layout.thrusters, ids, strict=True):
        spec.actuator(site_name(th)).gear = [float(g) for g in model.actuator_gear[a]]
    header = (f"<!--\n  Generated from {scene_file.name} and the {layout.name!r} thruster "
              "layout by\n  auv_mujoco.actuation.mjcf.thruster_scene_xml (docs/thrusters.md); "
              "edit the layout,\n  not this file (MuJoCo writes 6 significant digits; the "
              "engine computes\n  the gears at full precision). Each thruster: a site and a site "
              "actuator whose control is\n  its force [N]; the engine writes the same "
              "elements from the vehicle's layout.\n-->\n")
    return header + spec.to_xml()
