"""Controller gains and options (Eqs. 11–23, read as in docs/readings.md); the paper's
Section 6 values are the defaults."""

from __future__ import annotations

import dataclasses

from auv_mujoco.errors import ConfigError
from auv_mujoco.fractional.weights import check_order
from auv_mujoco.laws.options import (  # the choices, defined once with the laws' codes
    ATTITUDE_MODES,
    EQUIVALENT_FORMS,
    HYBRID_SIGNS,
    SURFACES,
    SWITCHING,
    YAW_MODES,
)
from auv_mujoco.validation import (
    check_choice,
    check_int,
    check_positive,
    check_vector,
)

__all__ = ["ControllerGains", "EQUIVALENT_FORMS", "OBSERVERS", "SURFACES", "SWITCHING",
           "YAW_MODES"]

OBSERVERS = ("none", "disturbance")  # the free vehicle's disturbance observer



@dataclasses.dataclass(frozen=True)
class ControllerGains:
    """Gains and options of the FSMC, hybrid and PD controllers.

    Sliding surface ``s = e_dot + alpha D^mu e`` (Eq. 11): ``alpha`` [1/s^(1-mu)],
    ``mu`` in (0, 2). ``K_s`` switching force [N] and hybrid gains ``K1`` [N/m],
    ``K2`` [N s/m], ``K3`` [N/m^(1/2)] are diagonals on (x, y), earth frame (Eq. 23).

    Options: ``surface`` "rl" (GL of e, as written) or "caputo" (GL of
    e - e(0) - t e_dot(0)); ``equivalent`` "discrete" (one-step s_{n+1} = s_n, default),
    "continuous" (s_dot = 0 with D^(mu+1) e) or "paper" (Eq. 13 as printed);
    ``hybrid_sign`` "+" (u = u_FSMC + u_h, stabilising) or "paper" (Eq. 22's minus);
    ``yaw`` "free" (tau_N = 0) or "hold" (PD toward psi = 0 with ``yaw_kp`` [N m/rad],
    ``yaw_kd`` [N m s/rad]); ``switching`` "sign" or "sat" (boundary layer
    ``boundary_layer`` phi [m/s]; with the discrete law one step moves s by about
    ``(h + alpha h^(2-mu)) K_s / m``, so phi must exceed roughly half of that, ~0.75 m/s
    at the paper's gains and h = 1 ms, for the layer to stop the switching; default 1);
    ``saturation`` None or (X, Y, N) limits [N, N, N m];
    ``memory_window`` None (full memory) or a number of past samples.

    The 6-DOF vehicle's depth and attitude (the paper's laws act in the plane):
    ``attitude`` "pd" (Z, K, M by PD toward z = 0, phi = theta = 0: ``depth_kp``
    [N/m], ``depth_kd`` [N s/m], ``roll_kp``, ``pitch_kp`` [N m/rad], ``roll_kd``,
    ``pitch_kd`` [N m s/rad]; defaults near critical damping of the default vehicle)
    or "restoring" (Z = K = M = 0: buoyancy and the metacentric moment alone).

    The free vehicle on a reference in depth (docs/six_dof.md): ``observer`` "none" or
    "disturbance" (a nonlinear disturbance observer on surge, sway and heave, gains
    ``observer_gain`` [1/s] per body axis, its estimate subtracted from the force);
    ``pid_kp`` [N/m], ``pid_ki`` [N/(m s)], ``pid_kd`` [N s/m]: the ``"pid"``
    controller's gains on the earth axes (x, y, z).
    """

    alpha: float = 10.0
    mu: float = 1.5
    K_s: tuple[float, float] = (1000.0, 1000.0)
    K1: tuple[float, float] = (400.0, 400.0)
    K2: tuple[float, float] = (500.0, 500.0)
    K3: tuple[float, float] = (20.0, 20.0)
    surface: str = "rl"
    equivalent: str = "discrete"
    hybrid_sign: str = "+"
    yaw: str = "free"
    yaw_kp: float = 50.0
    yaw_kd: float = 50.0
    switching: str = "sign"
    boundary_layer: float = 1.0
    saturation: tuple[float, float, float] | None = None
    memory_window: int | None = None
    attitude: str = "pd"
    depth_kp: float = 265.0
    depth_kd: float = 430.0
    roll_kp: float = 50.0
    roll_kd: float = 50.0
    pitch_kp: float = 200.0
    pitch_kd: float = 250.0
    observer: str = "none"
    observer_gain: tuple[float, float, float] = (5.0, 5.0, 5.0)
    pid_kp: tuple[float, float, float] = (2580.0, 3180.0, 3180.0)
    pid_ki: tuple[float, float, float] = (1720.0, 2120.0, 2120.0)
    pid_kd: tuple[float, float, float] = (1290.0, 1590.0, 1590.0)

    def __post_init__(self):
        set_ = object.__setattr__
        p = "ControllerGains."
        set_(self, "alpha", check_positive(p + "alpha", self.alpha))
        set_(self, "mu", check_order(self.mu, p + "mu"))
        for name in ("K_s", "K1", "K2", "K3"):
            set_(self, name, check_vector(p + name, getattr(self, name), 2, positive=True))
        for name, choices in (("surface", SURFACES), ("equivalent", EQUIVALENT_FORMS),
                              ("hybrid_sign", HYBRID_SIGNS), ("yaw", YAW_MODES),
                              ("switching", SWITCHING)):
            set_(self, name, check_choice(p + name, getattr(self, name), choices))
        set_(self, "attitude", check_choice(p + "attitude", self.attitude, ATTITUDE_MODES))
        for name in ("depth_kp", "depth_kd", "roll_kp", "roll_kd", "pitch_kp", "pitch_kd"):
            set_(self, name, check_positive(p + name, getattr(self, name), allow_zero=True))
        set_(self, "yaw_kp", check_positive(p + "yaw_kp", self.yaw_kp, allow_zero=True))
        set_(self, "yaw_kd", check_positive(p + "yaw_kd", self.yaw_kd, allow_zero=True))
        set_(self, "boundary_layer", check_positive(p + "boundary_layer", self.boundary_layer))
        set_(self, "observer", check_choice(p + "observer", self.observer, OBSERVERS))
        set_(self, "observer_gain", check_vector(p + "observer_gain", self.observer_gain, 3,
                                                 positive=True, allow_zero=False))
        for name in ("pid_kp", "pid_ki", "pid_kd"):
            set_(self, name, check_vector(p + name, getattr(self, name), 3, positive=True))
        if self.saturation is not None:
            set_(self, "saturation", check_vector(p + "saturation", self.saturation, 3,
                                                  positive=True, allow_zero=False))
        if self.memory_window is not None:
            set_(self, "memory_window", check_int(p + "memory_window", self.memory_window,
                                                  minimum=1))

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))

    def replace(self, **changes) -> ControllerGains:
        unknown = set(changes) - set(self.field_names())
        if unknown:
            name = sorted(unknown)[0]
            raise ConfigError(name, changes[name],
                              "a ControllerGains field: " + ", ".join(self.field_names()))
        return dataclasses.replace(self, **changes)
