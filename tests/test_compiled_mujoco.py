"""The compiled MuJoCo closed loop against the pure-Python MuJoCo loop."""

import mujoco
import numpy as np
import pytest

pytest.importorskip("numba", reason="the compiled loop needs numba")

from auv_mujoco import ConfigError, DivergenceError, simulate  # noqa: E402
from auv_mujoco.compiled import mujoco_loop, unsupported_reason  # noqa: E402
from auv_mujoco.controllers import ControllerGains, make_controller  # noqa: E402
from auv_mujoco.engines import make_engine  # noqa: E402
from auv_mujoco.fractional import FastGL  # noqa: E402
from auv_mujoco.mujoco import capi  # noqa: E402
from auv_mujoco.params import AUVParams  # noqa: E402
from auv_mujoco.reference import make_reference  # noqa: E402

SHORT = dict(duration=1.5, dt=1e-3, seed=3)  # 1501 steps: GL blocks of 256 and level 2048
CASES = [
    ("pd", {}), ("pd", dict(yaw="hold", saturation=(100.0, 100.0, 10.0))),
    ("pd", dict(reference="circle")),
    ("fsmc", {}), ("fsmc", dict(surface="caputo")), ("fsmc", dict(equivalent="paper")),
    ("fsmc", dict(yaw="hold")), ("fsmc", dict(switching="sat", boundary_layer=0.05)),
    ("fsmc", dict(memory_window=1000)), ("fsmc", dict(saturation=(500.0, 500.0, 50.0))),
    ("hybrid", {}), ("hybrid", dict(surface="caputo")), ("hybrid", dict(equivalent="paper")),
    ("hybrid", dict(hybrid_sign="paper")), ("hybrid", dict(switching="sat", boundary_layer=0.2)),
    ("hybrid", dict(memory_window=50, yaw="hold")),
    ("hybrid", dict(plant_perturbation={"mass": 0.2, "X_u": -0.3}, noise_std=1.0)),
    ("hybrid", dict(mu=0.6, alpha=3.0, K_s=(200.0, 300.0), reference="circle")),
    ("hybrid", dict(hydrodynamics="fluid")), ("hybrid", dict(integrator="Euler")),
    ("hybrid", dict(duration=3.0)),  # 3001 steps: two level-2048 updates past the head
]


def _run(controller, compiled, **options):
    return simulate(controller, "mujoco", compiled=compiled, **{**SHORT, **options})


def _callback_state():
    """What a run must leave as it found: the callback, the handler, no vehicle active."""
    return mujoco.get_mjcb_passive(), mujoco.get_mju_user_warning(), capi.active_vehicles()


@pytest.mark.parametrize("controller, options", CASES)
def test_compiled_mujoco_loop_is_the_pure_loop_bit_for_bit(controller, options):
    fast, pure = _run(controller, True, **options), _run(controller, False, **options)
    assert fast.metadata["compiled"] and not pure.metadata["compiled"]
    assert fast.metadata["engine_info"] == pure.metadata["engine_info"]
    assert np.array_equal(fast.t, pure.t)
    for name in ("eta", "nu", "tau"):  # the same C mj_step on the same inputs
        a, b = getattr(fast, name), getattr(pure, name)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), name
        assert np.array_equal(a, b), name


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning",
                            "ignore:invalid value:RuntimeWarning")
@pytest.mark.parametrize("controller, options, variable", [
    ("fsmc", dict(equivalent="continuous"), "u"),  # unstable for mu > 1: a state limit
    ("hybrid", dict(equivalent="continuous"), "u"),
    ("fsmc", dict(equivalent="continuous", velocity_limit=1e300, position_limit=1e300),
     "BADCTRL"),  # MuJoCo discards the huge ctrl of step 3 (t = 0.003 s on its clock)
    ("pd", dict(nu0=(1e160, 0.0, 0.0), velocity_limit=1e300, position_limit=1e300),
     "BADQVEL"),  # MuJoCo resets a huge qvel at the first step
    ("hybrid", dict(noise_std=1e13), "BADQACC"),  # E bypasses the ctrl check
    ("fsmc", dict(memory_window=50, duration=6.0, seed=0), "v"),  # slow blow-up, t ~ 5.6 s
])
def test_divergence_raises_the_pure_loops_error(controller, options, variable):
    before = _callback_state()
    errors = []
    for compiled in (True, False):
        with pytest.raises(DivergenceError) as info:
            _run(controller, compiled, **options)
        errors.append(info.value)
        assert _callback_state() == before
    fast, pure = errors
    assert fast.variable.startswith(variable)
    assert (fast.t, fast.step, fast.variable) == (pure.t, pure.step, pure.variable)
    assert str(fast) == str(pure)


def test_dispatch_follows_the_analytic_rules():
    assert simulate("pd", "mujoco", duration=0.01).metadata["compiled"]
    assert not simulate("pd", "mujoco", duration=0.01, compiled=False).metadata["compiled"]
    slow = simulate("pd", "mujoco", duration=0.01, passive="python")
    assert not slow.metadata["compiled"]
    with pytest.raises(ConfigError, match=r"^compiled=True is invalid: expected a supported "
                       r"case: passive='python': the compiled loop needs the compiled"):
        simulate("pd", "mujoco", duration=0.01, passive="python", compiled=True)
    with pytest.raises(ConfigError, match="the controller must be a registered name"):
        simulate(lambda t, eta, nu: np.zeros(3), "mujoco", duration=0.01, compiled=True)
    params, dt = AUVParams(), 1e-3
    ctrl = make_controller("hybrid", params, ControllerGains(), make_reference("paper"), dt)
    assert unsupported_reason(ctrl, make_engine("mujoco", params, dt)) is None


def test_callback_global_is_restored_after_a_run_and_an_interrupt(monkeypatch):
    before = _callback_state()
    simulate("hybrid", "mujoco", duration=0.3)
    assert _callback_state() == before

    def interrupt(self, n):  # Ctrl-C lands in Python, between two kernel calls
        raise KeyboardInterrupt

    monkeypatch.setattr(FastGL, "commit", interrupt)
    with pytest.raises(KeyboardInterrupt):
        simulate("hybrid", "mujoco", duration=0.3)
    assert _callback_state() == before


def test_compiled_mujoco_agrees_with_the_analytic_engine():
    for controller in ("hybrid", "fsmc", "pd"):
        mj = simulate(controller, "mujoco", duration=3.0)
        an = simulate(controller, "analytic", duration=3.0)
        assert mj.metadata["compiled"] and an.metadata["compiled"]
        for name in ("eta", "nu"):
            assert np.max(np.abs(getattr(mj, name) - getattr(an, name))) <= 1e-9, name


def test_kernel_cache_key_covers_the_laws_and_the_c_api():
    """numba only watches the defining file; the kernel inlines the laws package and
    calls capi's intrinsics, so their hash is part of its cache index key."""
    from auv_mujoco.laws.jit import source_key

    cache = mujoco_loop.run_planar_steps._cache
    assert cache._index_key((), mujoco_loop.run_planar_steps.targetctx.codegen())[-1] \
        == source_key((capi.__file__,))


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pd", "fsmc", "hybrid"])
def test_compiled_mujoco_equals_pure_over_the_paper_default_run(controller):
    fast, pure = (simulate(controller, "mujoco", duration=100.0, compiled=c)
                  for c in (True, False))
    for name in ("eta", "nu", "tau"):
        assert np.array_equal(getattr(fast, name), getattr(pure, name)), name
