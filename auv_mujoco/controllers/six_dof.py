"""A planar law on a vehicle that moves out of the plane: on a reference in the plane
the paper's controller acts in the horizontal plane as on the planar vehicle, the depth
and attitude regulator on the rest (:class:`SixDof`); on a reference in depth (helix,
lawnmower) the same law acts on x, y and z with the 6-DOF model in its equivalent
control, the yaw mode on psi and the roll and pitch regulator on the rest
(:class:`FourAxis`). :func:`on_vehicle` wraps a law for the vehicle that needs it."""

from __future__ import annotations

import numpy as np

from auv_mujoco.controllers.observer import DisturbanceObserver
from auv_mujoco.controllers.pid import PIDController
from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional import FastGL
from auv_mujoco.laws import control as law
from auv_mujoco.laws import free as free_law
from auv_mujoco.laws.options import CONTINUOUS, DISCRETE, PD
from auv_mujoco.laws.records import free_vehicle, new_memory
from auv_mujoco.reference import REFERENCES
from auv_mujoco.vehicles import FREE, Vehicle
from auv_mujoco.vehicles import PLANAR as PLANAR_VEHICLE

__all__ = ["FourAxis", "PLANAR", "SixDof", "heave_law", "on_vehicle"]

PLANAR = PLANAR_VEHICLE.slots  # (x, y, psi) in eta and (u, v, r) in nu, (X, Y, N) in tau


class SixDof:
    """``(t, eta, nu) -> tau`` with six values each: ``planar`` (a registered
    controller) sees (x, y, psi) and (u, v, r) and gives (X, Y, N); Z, K and M come
    from :func:`auv_mujoco.laws.control.attitude_tau` with the planar law's gains."""

    def __init__(self, planar):
        self.planar = planar
        self.law = planar.law
        self.name = planar.name

    def __getattr__(self, name):  # params, gains, reference, kind... of the planar law
        return getattr(self.__dict__["planar"], name)

    def reset(self) -> None:
        self.planar.reset()

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        tau = np.empty(6)
        tau[list(PLANAR)] = self.planar(t, eta[list(PLANAR)], nu[list(PLANAR)])
        tau[2], tau[3], tau[4] = law.attitude_tau(self.law, float(eta[2]), float(eta[3]),
                                                  float(eta[4]), float(nu[2]),
                                                  float(nu[3]), float(nu[4]))
        return tau


def heave_law(rec):
    """The law record of the heave axis: sway's gains on the x channel (the hull heaves
    like it sways: Z_wdot = Y_vdot, Z_w = Y_v)."""
    return rec._replace(ks_x=rec.ks_y, k1_x=rec.k1_y, k2_x=rec.k2_y, k3_x=rec.k3_y)


class FourAxis(SixDof):
    """The planar law ``planar`` (FSMC, hybrid or PD) on x, y and z of the free vehicle
    tracking a reference in depth: per earth axis the law's error, GL surface of order
    mu and commanded acceleration ``A`` (each axis through the planar law's own pieces
    of :mod:`auv_mujoco.laws.control`, z with sway's gains: :func:`heave_law`), the force
    :func:`~auv_mujoco.laws.control.free_sliding_force` (the nominal 6-DOF model in the
    equivalent control; the PD: ``R^T u_h``), N from the yaw mode, K and M from the
    roll and pitch regulator; a ``saturation`` limits Z by sway's limit.

    ``planar`` a :class:`~.pid.PIDController`: the same force with ``A = a_d`` and
    ``F = Kp e + Ki I + Kd e_dot``. With ``observer="disturbance"`` the estimate of
    :class:`~.observer.DisturbanceObserver` is subtracted from (X, Y, Z) before the
    limits, and the observer steps with the force given; :attr:`disturbance_estimate`
    is its record, one row per call."""

    def __init__(self, planar):
        super().__init__(planar)
        g = planar.gains
        opts = dict(dim=3, capacity=planar.capacity, window=g.memory_window)
        self._gl = FastGL(g.mu, planar.dt, **opts)
        self._gl_paper = FastGL(g.mu - 1.0, planar.dt, **opts) if g.equivalent == "paper" \
            else None
        self._model = free_vehicle(planar.params)  # the thrust line is unknown to the law
        self.law_z = heave_law(self.law)
        self._pid = isinstance(planar, PIDController)
        self.observer = (DisturbanceObserver(self._model, g.observer_gain, planar.dt,
                                             planar.capacity)
                         if g.observer == "disturbance" else None)
        self.reset()

    @property
    def disturbance_estimate(self) -> np.ndarray | None:
        """The observer's estimate (X, Y, Z) [N], body frame, at each call so far
        (n, 3); None without an observer."""
        return None if self.observer is None else self.observer.recorded()

    def reset(self) -> None:
        self.planar.reset()
        self._gl.reset()
        if self._gl_paper is not None:
            self._gl_paper.reset()
        if self.observer is not None:
            self.observer.reset()
        self._mem, self._mem_z = new_memory(), new_memory()
        self._integral = np.zeros(3)
        self.last_surface = np.zeros(3)

    def _pid_force(self, R, body, ref, ref_z, e, e_dot):
        """(X, Y, Z) of the PID with feed-forward (:mod:`.pid`)."""
        g = self.planar.gains
        self._integral += self.planar.dt * e
        F = np.asarray(g.pid_kp) * e + np.asarray(g.pid_ki) * self._integral \
            + np.asarray(g.pid_kd) * e_dot
        return law.free_sliding_force(self._model, R, *body, ref[4], ref[5], ref_z[4],
                                      *map(float, F))

    def _reference(self, t):
        """The laws' reference tuples of (x, y) and of (z, 0) at ``t``."""
        z, vz, az = self.planar.reference.z_at(t)
        return self.planar.reference_at(t), (z, 0.0, vz, 0.0, az, 0.0)

    def __call__(self, t: float, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        rec, rz = self.law, self.law_z
        R = free_law.rotation(*free_law.quaternion(*map(float, eta[3:])))
        body = tuple(map(float, nu))
        ve = free_law.to_earth(R, *body[:3])
        # each channel as a planar state at psi = 0: position and earth velocity
        xy = np.array([eta[0], eta[1], 0.0, ve[0], ve[1], 0.0])
        xz = np.array([eta[2], 0.0, 0.0, ve[2], 0.0, 0.0])
        ref, ref_z = self._reference(t)
        n = self._gl.n
        ex, ey, edx, edy, vx, vy, gx, gy = law.tracking(n, t, xy, rec, self._mem, ref)
        ez, _, edz, _, vz, _, gz, _ = law.tracking(n, t, xz, rz, self._mem_z, ref_z)
        if self._pid:
            X, Y, Z = self._pid_force(R, body, ref, ref_z, np.array([ex, ey, ez]),
                                      np.array([edx, edy, edz]))
        elif rec.kind == PD:
            fx, fy = law.hybrid_force(rec, ex, ey, edx, edy)
            fz, _ = law.hybrid_force(rz, ez, 0.0, edz, 0.0)
            X, Y, Z = free_law.to_body(R, fx, fy, fz)
        else:
            D = self._gl.push((gx, gy, gz))
            sx, sy = law.surface(rec, edx, edy, float(D[0]), float(D[1]))
            sz, _ = law.surface(rz, edz, 0.0, float(D[2]), 0.0)
            self.last_surface = np.array([sx, sy, sz])
            if rec.equivalent == DISCRETE:
                H = self._gl.pending_sum()
                ref_next, ref_z_next = self._reference(t + rec.dt)
                ax, ay = law.a_discrete(t, xy, vx, vy, sx, sy, rec, self._mem, ref_next,
                                        float(H[0]), float(H[1]))
                az, _ = law.a_discrete(t, xz, vz, 0.0, sz, 0.0, rz, self._mem_z, ref_z_next,
                                       float(H[2]), 0.0)
            elif rec.equivalent == CONTINUOUS:
                ax, ay = law.a_continuous(rec, self._mem, ref, float(D[0]), float(D[1]))
                az, _ = law.a_continuous(rz, self._mem_z, ref_z, float(D[2]), 0.0)
            else:
                P = self._gl_paper.push((gx, gy, gz))
                ax, ay = law.a_paper(rec, ref, float(P[0]), float(P[1]))
                az, _ = law.a_paper(rz, ref_z, float(P[2]), 0.0)
            fx, fy = law.switching_force(rec, sx, sy)
            fz, _ = law.switching_force(rz, sz, 0.0)
            if rec.hybrid != 0.0:
                hx, hy = law.hybrid_force(rec, ex, ey, edx, edy)
                hz, _ = law.hybrid_force(rz, ez, 0.0, edz, 0.0)
                fx, fy, fz = fx + rec.hybrid * hx, fy + rec.hybrid * hy, fz + rec.hybrid * hz
            X, Y, Z = law.free_sliding_force(self._model, R, *body, ax, ay, az, fx, fy, fz)
        if self.observer is not None:
            d = self.observer.estimate(np.asarray(body[:3]))
            X, Y, Z = X - float(d[0]), Y - float(d[1]), Z - float(d[2])
        tau = np.empty(6)
        tau[0], tau[1], tau[5] = law.yaw_and_limits(rec, float(eta[5]), body[5], X, Y)
        tau[2] = law.clip(Z, rec.sat_y) if rec.saturate != 0 else Z
        _, tau[3], tau[4] = law.attitude_tau(rec, 0.0, float(eta[3]), float(eta[4]), 0.0,
                                             body[3], body[4])
        if self.observer is not None:
            self.observer.update(R, body, tau[:3])
        return tau


def on_vehicle(planar, vehicle: Vehicle):
    """The registered planar law ``planar`` as the controller of ``vehicle``: itself
    for a vehicle that moves in the plane only (its slots are the plane's), the
    :class:`SixDof` wrapper for one that moves in all six (the free vehicle's slots),
    :class:`FourAxis` there on a reference in depth, which a vehicle in the plane
    cannot follow (a ConfigError naming both)."""
    depth = getattr(planar.reference, "has_depth", False)
    four_axis = depth and vehicle.slots == FREE.slots
    if not four_axis and isinstance(planar, PIDController):
        raise ConfigError("controller", "pid",
                          "a law of the paper ('fsmc', 'hybrid', 'pd'): the pid baseline acts "
                          "on the free vehicle (vehicle='free' or dof=6) tracking a reference "
                          "in depth ('helix' or 'lawnmower')")
    if not four_axis and planar.gains.observer != "none":
        raise ConfigError("ControllerGains.observer", planar.gains.observer,
                          "'none': the disturbance observer acts on the free vehicle "
                          "(vehicle='free' or dof=6) tracking a reference in depth ('helix' "
                          "or 'lawnmower')")
    if depth and 2 not in vehicle.slots:
        name = next((k for k, cls in REFERENCES.items() if type(planar.reference) is cls),
                    type(planar.reference).__name__)
        raise ConfigError("reference", name,
                          f"a reference in the plane ('paper' or 'circle') for vehicle "
                          f"{vehicle.name!r}, which does not move in depth (a reference in "
                          f"depth needs the free vehicle: vehicle='free' or dof=6)")
    if vehicle.slots == PLANAR_VEHICLE.slots:
        return planar
    if vehicle.slots == FREE.slots:
        return FourAxis(planar) if depth else SixDof(planar)
    raise ConfigError("vehicle", vehicle.name,
                      f"a vehicle moving in the plane {PLANAR_VEHICLE.slots} or in all six "
                      f"degrees of freedom {FREE.slots} (its slots: {vehicle.slots})")
