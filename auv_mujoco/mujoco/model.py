"""Loading the MJCF vehicles (:func:`scene_path`) and resolving the planar vehicle's
elements by name, once (docs/mujoco.md; the free vehicle's: :mod:`.free`).

``models/auv.xml`` is the vehicle, ``models/scene.xml`` includes it and adds the seabed,
light, cameras and markers. Every element the engine touches is reached by name:
joints ``x``, ``y`` (slides, earth frame) and ``yaw`` (hinge), actuators ``surge``,
``sway``, ``yaw_moment`` on site ``thruster``, body ``auv`` and hull geom ``hull``.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from pathlib import Path

import mujoco

from auv_mujoco.errors import ConfigError

__all__ = [
    "ACTUATOR_NAMES",
    "DEFAULT_MODEL",
    "JOINT_NAMES",
    "MODELS_DIR",
    "VEHICLE_MODEL",
    "VehicleIds",
    "load_model",
    "object_id",
    "resolve_ids",
    "scene_path",
]

def _models_dir() -> Path:
    """``models/`` of the checkout (editable install), else the copy a regular install
    puts under ``<prefix>/share/auv_mujoco/models``; ``AUV_MUJOCO_MODELS`` overrides."""
    override = os.environ.get("AUV_MUJOCO_MODELS")
    if override:
        return Path(override)
    checkout = Path(__file__).resolve().parents[2] / "models"
    installed = Path(sys.prefix) / "share" / "auv_mujoco" / "models"
    return checkout if checkout.is_dir() or not installed.is_dir() else installed


MODELS_DIR = _models_dir()
DEFAULT_MODEL = MODELS_DIR / "scene.xml"
VEHICLE_MODEL = MODELS_DIR / "auv.xml"


def scene_path(vehicle) -> Path:
    """The MJCF scene of a :class:`~auv_mujoco.vehicles.Vehicle` (``vehicle.scene``
    under :data:`MODELS_DIR`): the MuJoCo engine's default model for it."""
    return MODELS_DIR / vehicle.scene


JOINT_NAMES = ("x", "y", "yaw")
ACTUATOR_NAMES = ("surge", "sway", "yaw_moment")
BODY_NAME = "auv"
HULL_NAME = "hull"
THRUSTER_SITE = "thruster"


@dataclasses.dataclass(frozen=True)
class VehicleIds:
    """Indices of the vehicle's elements in one compiled model.

    ``qpos`` and ``dof`` are the addresses of joints (x, y, yaw) in ``qpos`` and
    ``qvel``; ``actuators`` the ids of (surge, sway, yaw_moment).
    """

    body: int
    hull: int
    thruster: int
    joints: tuple[int, int, int]
    qpos: tuple[int, int, int]
    dof: tuple[int, int, int]
    actuators: tuple[int, int, int]
    home_key: int  # keyframe "home", -1 if the model has none


def load_model(path: str | Path | None = None, *, hull_size=None,
               hull_fluidcoef=None, edit=None) -> mujoco.MjModel:
    """Compile the MJCF file at ``path`` (default ``models/scene.xml``).

    ``hull_size`` (semi-axes [m]) and ``hull_fluidcoef`` (the five ``fluidcoef``
    values) replace those of geom ``hull`` before compiling, so that the compiler
    recomputes the fluid model's virtual mass and inertia from the new shape;
    ``edit(spec)`` (if given) changes the ``MjSpec`` before compiling (the thrusters).
    Raises :class:`ConfigError` naming the path if it is missing, not a file, or
    does not compile (MuJoCo's message is included).
    """
    path = DEFAULT_MODEL if path is None else Path(path)
    if not path.is_file():
        what = "a directory" if path.is_dir() else "missing"
        override = os.environ.get("AUV_MUJOCO_MODELS")
        if override and path.parent == MODELS_DIR:
            raise ConfigError("AUV_MUJOCO_MODELS", override,
                              f"a folder holding the MJCF models ({path.name} is {what})")
        raise ConfigError("model_path", str(path),
                          f"an existing MJCF file (the path is {what})")
    try:
        if hull_size is None and hull_fluidcoef is None and edit is None:
            return mujoco.MjModel.from_xml_path(str(path))
        return _compile_with_hull(path, hull_size, hull_fluidcoef, edit)
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise ConfigError("model_path", str(path),
                          f"a valid MJCF file (MuJoCo: {message})") from None


def _compile_with_hull(path: Path, size, fluidcoef, edit=None) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(path))
    if edit is not None:
        edit(spec)
    if size is None and fluidcoef is None:
        return spec.compile()
    geom = spec.geom(HULL_NAME)
    if geom is None:
        raise ConfigError("model_path", str(path), f"a model with a geom named {HULL_NAME!r}")
    if size is not None:
        geom.size = list(size)
    if fluidcoef is not None:
        geom.fluid_coefs = list(fluidcoef)
    return spec.compile()


def object_id(model: mujoco.MjModel, obj: mujoco.mjtObj, name: str, path: str) -> int:
    """The id of the element ``name`` of type ``obj``, or a ConfigError naming ``path``."""
    i = mujoco.mj_name2id(model, obj, name)
    if i < 0:
        kind = obj.name.removeprefix("mjOBJ_").lower()
        raise ConfigError("model_path", path, f"a model with a {kind} named {name!r}")
    return i


def resolve_ids(model: mujoco.MjModel, path: str | Path = "model") -> VehicleIds:
    """Resolve the vehicle's elements by name and check the joint types."""
    path = str(path)
    obj = mujoco.mjtObj
    joints = tuple(object_id(model, obj.mjOBJ_JOINT, n, path) for n in JOINT_NAMES)
    types = (mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_SLIDE,
             mujoco.mjtJoint.mjJNT_HINGE)
    for name, j, kind in zip(JOINT_NAMES, joints, types, strict=True):
        if model.jnt_type[j] != kind:
            raise ConfigError("model_path", path,
                              f"joint {name!r} of type {kind.name.removeprefix('mjJNT_')}")
    key = mujoco.mj_name2id(model, obj.mjOBJ_KEY, "home")
    return VehicleIds(
        body=object_id(model, obj.mjOBJ_BODY, BODY_NAME, path),
        hull=object_id(model, obj.mjOBJ_GEOM, HULL_NAME, path),
        thruster=object_id(model, obj.mjOBJ_SITE, THRUSTER_SITE, path),
        joints=joints,
        qpos=tuple(int(model.jnt_qposadr[j]) for j in joints),
        dof=tuple(int(model.jnt_dofadr[j]) for j in joints),
        actuators=tuple(object_id(model, obj.mjOBJ_ACTUATOR, n, path) for n in ACTUATOR_NAMES),
        home_key=int(key),
    )
