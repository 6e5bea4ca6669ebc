"""Off-screen frames of the MuJoCo scene: vehicle pose, drawn paths, text overlay.

One :class:`FrameRenderer` holds one OpenGL context sized for ``n_panes`` side-by-side
viewports; every pane is drawn into its own viewport of the same framebuffer and the
whole frame is read back once. The look is the scene's own (``models/world.xml``: a
seabed of squares fixed to the earth, so that motion shows under a tracking camera, a
water-coloured skybox and fog); lean for software rasterisers (Mesa llvmpipe): no
multisampling, shadows or reflections. The travelled path and
the reference are appended as line geoms after ``mjv_updateScene``; the scene's own
fixed markers (site group 2) are hidden so that any reference is drawn correctly.

A result is replayed on its vehicle's scene (:attr:`Vehicle.scene
<auv_mujoco.vehicles.Vehicle.scene>`: ``models/scene.xml`` for the planar vehicle,
``scene6.xml`` for the free one), its pose written into qpos as the vehicle's
:attr:`~auv_mujoco.vehicles.Vehicle.family` holds it
(:data:`~auv_mujoco.mujoco.families.FAMILIES`, as the MuJoCo engine writes it: one
value per slide or hinge joint, or a free joint's position and the quaternion of its
Euler angles), with each out-of-plane coordinate the vehicle moves (depth, roll, pitch) in
the overlay.

Requires ``MUJOCO_GL`` to be set before ``mujoco`` is imported (see ``backend``).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from auv_mujoco.errors import RenderError
from auv_mujoco.mujoco.families import FAMILIES
from auv_mujoco.mujoco.model import MODELS_DIR, load_model
from auv_mujoco.render.polyline import simplify
from auv_mujoco.render.settings import RenderSettings
from auv_mujoco.vehicles import PLANAR, Vehicle, vehicle_of

__all__ = ["FrameRenderer", "Track"]

PATH_DEPTH = -0.3  # [m] z of the travelled path, below the hull's axis
REFERENCE_DEPTH = -0.32  # [m] z of the reference, just under the travelled path
TRAVELLED_RGBA = np.array([0.2, 0.8, 1.0, 1.0], np.float32)
REFERENCE_RGBA = np.array([0.2, 1.0, 0.5, 1.0], np.float32)
TARGET_RGBA = np.array([1.0, 0.2, 0.2, 0.8], np.float32)
TARGET_RADIUS = 0.12  # [m]
LINE_WIDTH_PX = 3.0
# The scene's own look (models/world.xml: textured seabed, water skybox, fog), less
# what costs most on a software rasteriser and shows little under water.
_FLAGS_ON = (mujoco.mjtRndFlag.mjRND_FOG, mujoco.mjtRndFlag.mjRND_SKYBOX)
_FLAGS_OFF = (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION)
_MARKER_GROUP = 2  # site group of scene.xml's fixed reference markers
_EYE = np.eye(3).ravel()


# Out-of-plane slots -> (overlay label, value shown): depth as a length, angles in degrees.
_OVERLAY = {2: ("z", lambda x: _fmt_length(float(x))),
            3: ("roll", lambda x: f"{np.degrees(x):+.3f} deg"),
            4: ("pitch", lambda x: f"{np.degrees(x):+.3f} deg")}


@dataclasses.dataclass(frozen=True)
class Track:
    """One pane's replay data at the video's frame times: ``t (F,)`` [s], ``eta``
    ``(F, dof)`` of ``vehicle`` and ``eta_d`` ``(F, 3)`` earth frame, ``reference``
    ``(P, 3)`` the whole reference path (decimated), the pane's title (e.g.
    ``"hybrid · mujoco"``), and ``qpos`` ``(F, n)``: each frame's pose as the vehicle's
    family holds it (:meth:`~auv_mujoco.mujoco.families.Family.pose_to_qpos`; the free
    vehicle: position and quaternion)."""

    title: str
    t: np.ndarray
    eta: np.ndarray
    eta_d: np.ndarray
    reference: np.ndarray
    speed: float
    vertices: np.ndarray  # frame indices of the simplified travelled path
    vehicle: Vehicle = PLANAR
    qpos: np.ndarray | None = None  # (F, n): the pose in the qpos of the vehicle's family

    @property
    def dof(self) -> int:
        return int(self.eta.shape[1])

    @classmethod
    def from_result(cls, result, times: np.ndarray, settings: RenderSettings,
                    title: str | None = None) -> Track:
        idx = np.clip(np.searchsorted(result.t, times - 1e-12), 0, result.t.shape[0] - 1)
        n = settings.path_segments + 1
        ref = result.eta_d[:, :2]
        meta = result.metadata
        eta = result.eta[idx]
        vehicle = vehicle_of(result)
        return cls(title=title or f"{meta.get('controller', '?')} | {meta.get('engine', '?')}",
                   t=result.t[idx], eta=eta, eta_d=result.eta_d[idx],
                   reference=ref[simplify(ref, max_vertices=n)], speed=settings.speed,
                   vertices=simplify(eta[:, :2], max_vertices=n), vehicle=vehicle,
                   qpos=FAMILIES[vehicle.family].pose_to_qpos(vehicle, eta))


def _fmt_length(x: float, sign: str = "+") -> str:
    """A length [m] in m, mm or um (the overlay font has no micro sign)."""
    if abs(x) >= 0.1:
        return f"{x:{sign}.3f} m"
    if abs(x) >= 1e-3:
        return f"{x * 1e3:{sign}.2f} mm"
    return f"{x * 1e6:{sign}.1f} um"


def _add_line(scene: mujoco.MjvScene, a, b, rgba, width: float = LINE_WIDTH_PX) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_LINE, np.zeros(3), np.zeros(3), _EYE, rgba)
    mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_LINE, width, a, b)
    scene.ngeom += 1


def _add_polyline(scene, xy: np.ndarray, rgba, depth: float) -> None:
    pts = np.column_stack([xy[:, 0], xy[:, 1], np.full(xy.shape[0], depth)])
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        _add_line(scene, a, b, rgba)


def _add_target(scene, pos) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_SPHERE, np.full(3, TARGET_RADIUS),
                        np.array([pos[0], pos[1], PATH_DEPTH]), _EYE, TARGET_RGBA)
    scene.ngeom += 1


class FrameRenderer:
    """Renders frames of ``n_panes`` tracks of ``vehicle`` (a :class:`Vehicle` or its
    name) side by side, ``width * n_panes`` x ``height``, on ``model_path`` (default
    the vehicle's scene)."""

    def __init__(self, settings: RenderSettings, n_panes: int = 1, model_path=None,
                 vehicle: Vehicle | str = PLANAR):
        self.settings = settings
        self.n_panes = n_panes
        self.vehicle = vehicle_of(vehicle)
        w, h = settings.width, settings.height
        family = FAMILIES[self.vehicle.family]
        model_path = MODELS_DIR / self.vehicle.scene if model_path is None else model_path
        self.model = load_model(model_path)
        self.ids = family.resolve(self.model, model_path)
        self._qpos = family.qpos_addresses(self.ids)
        self.camera = self._camera(model_path)
        vis = self.model.vis
        vis.global_.offwidth, vis.global_.offheight = w * n_panes, h
        vis.quality.offsamples = 0
        self.data = mujoco.MjData(self.model)
        self.gl = mujoco.GLContext(w * n_panes, h)
        self.gl.make_current()
        font = (mujoco.mjtFontScale.mjFONTSCALE_150 if h >= 480
                else mujoco.mjtFontScale.mjFONTSCALE_100)
        self.context = mujoco.MjrContext(self.model, font)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self.context)
        self.scene = mujoco.MjvScene(self.model, self.model.ngeom + 2 * settings.path_segments
                                     + 16)
        self.option = mujoco.MjvOption()
        self.option.sitegroup[_MARKER_GROUP] = 0
        self.viewports = [mujoco.MjrRect(i * w, 0, w, h) for i in range(n_panes)]
        self.full = mujoco.MjrRect(0, 0, w * n_panes, h)
        self._rgb = np.empty((h, w * n_panes, 3), np.uint8)

    def _camera(self, model_path) -> mujoco.MjvCamera:
        """The tracking camera, or the model's camera named ``settings.camera`` (a
        :class:`RenderError` if the model has none of that name)."""
        cam, s = mujoco.MjvCamera(), self.settings
        if s.camera == "track":
            cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            cam.trackbodyid = self.ids.body
            cam.distance, cam.elevation, cam.azimuth = (s.track_distance, s.track_elevation,
                                                        s.track_azimuth)
        else:
            cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            cam.fixedcamid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, s.camera)
            if cam.fixedcamid < 0:
                names = [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_CAMERA, i)
                         for i in range(self.model.ncam)]
                raise RenderError(f"the model {model_path} has no camera named "
                                  f"{s.camera!r} (its cameras: "
                                  f"{', '.join(map(repr, names)) or 'none'})")
        return cam

    def _scene_for(self, track: Track, k: int) -> None:
        if track.vehicle != self.vehicle:
            raise RenderError(f"a {track.dof}-DOF track on a renderer of the "
                              f"{self.vehicle.dof}-DOF vehicle")
        self.data.qpos[self._qpos] = track.qpos[k]
        mujoco.mj_kinematics(self.model, self.data)  # bodies, geoms, sites; not cameras
        mujoco.mj_comPos(self.model, self.data)  # subtree_com, which the tracking camera uses
        # Poses of the model's cameras (cam_xpos, cam_xmat), which a fixed MjvCamera
        # views from; after mj_comPos, since "trackcom" cameras follow subtree_com.
        mujoco.mj_camlight(self.model, self.data)
        mujoco.mjv_updateScene(self.model, self.data, self.option, None, self.camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self.scene)
        flags = self.scene.flags
        for flag in _FLAGS_ON:
            flags[flag] = 1
        for flag in _FLAGS_OFF:
            flags[flag] = 0
        _add_polyline(self.scene, track.reference, REFERENCE_RGBA, REFERENCE_DEPTH)
        done = track.vertices[: np.searchsorted(track.vertices, k)]
        _add_polyline(self.scene, np.vstack([track.eta[done, :2], track.eta[k, :2]]),
                      TRAVELLED_RGBA, PATH_DEPTH)
        _add_target(self.scene, track.eta_d[k])

    def _overlay(self, track: Track, k: int, viewport) -> None:
        e = track.eta_d[k, :2] - track.eta[k, :2]
        left = "\n".join((track.title, "t", "e_x", "e_y", "|e|"))
        right = "\n".join((f"x{track.speed:g}", f"{track.t[k]:7.1f} s", _fmt_length(e[0]),
                           _fmt_length(e[1]), _fmt_length(float(np.hypot(*e)), "")))
        for i, slot in enumerate(track.vehicle.slots):
            if slot in _OVERLAY:
                label, shown = _OVERLAY[slot]
                left += f"\n{label}"
                right += f"\n{shown(track.eta[k, i])}"
        mujoco.mjr_overlay(mujoco.mjtFont.mjFONT_NORMAL, mujoco.mjtGridPos.mjGRID_TOPLEFT,
                           viewport, left, right, self.context)

    def render(self, tracks: list[Track], k: int) -> np.ndarray:
        """Frame ``k`` of every track, side by side: ``(height, width * n_panes, 3)``
        uint8, bottom row first (OpenGL order; flip with ``[::-1]``). The returned
        array is reused by the next call."""
        for track, viewport in zip(tracks, self.viewports, strict=True):
            self._scene_for(track, k)
            mujoco.mjr_render(viewport, self.scene, self.context)
            self._overlay(track, k, viewport)
        mujoco.mjr_readPixels(self._rgb, None, self.full, self.context)
        return self._rgb

    def close(self) -> None:
        self.context.free()
        self.gl.free()
