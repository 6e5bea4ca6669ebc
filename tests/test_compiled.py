"""The compiled (numba) closed loop against the pure-numpy reference loop."""

import numpy as np
import pytest

pytest.importorskip("numba", reason="the compiled loop needs numba")

from auv_mujoco import ConfigError, DivergenceError, simulate  # noqa: E402
from auv_mujoco.compiled import unsupported_reason  # noqa: E402
from auv_mujoco.controllers import ControllerGains, HybridController  # noqa: E402
from auv_mujoco.engines import make_engine  # noqa: E402
from auv_mujoco.fractional import GLStream  # noqa: E402
from auv_mujoco.laws import planar as plant_laws  # noqa: E402
from auv_mujoco.laws.records import vehicle  # noqa: E402
from auv_mujoco.laws.reference import reference_xy  # noqa: E402
from auv_mujoco.params import AUVParams  # noqa: E402
from auv_mujoco.reference import CircleReference, SineReference, make_reference  # noqa: E402

TOL = 1e-12
SHORT = dict(duration=2.5, dt=1e-3, seed=3)  # 2501 steps: GL levels of 256 and 2048 close

CASES = [
    ("pd", {}), ("pd", dict(yaw="hold", saturation=(100.0, 100.0, 10.0))),
    ("pd", dict(reference="circle")),
    ("fsmc", {}), ("fsmc", dict(surface="caputo")), ("fsmc", dict(equivalent="paper")),
    ("fsmc", dict(yaw="hold")), ("fsmc", dict(switching="sat")),
    ("fsmc", dict(switching="sat", boundary_layer=0.05)), ("fsmc", dict(memory_window=1000)),
    ("fsmc", dict(saturation=(500.0, 500.0, 50.0))), ("fsmc", dict(reference="circle")),
    ("hybrid", {}), ("hybrid", dict(surface="caputo")), ("hybrid", dict(equivalent="paper")),
    ("hybrid", dict(hybrid_sign="paper")), ("hybrid", dict(yaw="hold")),
    ("hybrid", dict(switching="sat", boundary_layer=0.2)), ("hybrid", dict(memory_window=50)),
    ("hybrid", dict(saturation=(500.0, 500.0, 50.0), yaw="hold")),
    ("hybrid", dict(plant_perturbation={"mass": 0.2, "X_u": -0.3}, noise_std=1.0)),
    ("hybrid", dict(mu=0.6, alpha=3.0, K_s=(200.0, 300.0), reference="circle")),
]


def _pair(controller, **options):
    return (simulate(controller, compiled=True, **options),
            simulate(controller, compiled=False, **options))


def _assert_agree(fast, pure):
    for name in ("eta", "nu", "tau"):
        a, b = getattr(fast, name), getattr(pure, name)
        assert np.max(np.abs(a - b)) <= TOL * np.max(np.abs(b)), name


@pytest.mark.parametrize("controller, options", CASES)
def test_compiled_equals_pure_on_a_full_closed_loop(controller, options):
    fast, pure = _pair(controller, **{**SHORT, **options})
    assert fast.metadata["compiled"] and not pure.metadata["compiled"]
    assert np.array_equal(fast.t, pure.t)
    _assert_agree(fast, pure)


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning",
                            "ignore:invalid value:RuntimeWarning")
@pytest.mark.parametrize("controller, options", [
    ("fsmc", dict(equivalent="continuous")),  # unstable for mu > 1: diverges in ms
    ("hybrid", dict(equivalent="continuous")),
    ("hybrid", dict(eta0=(1.0, -2.0, 0.3), nu0=(0.5, 0.1, 0.05))),  # RL spike at t -> 0
    ("fsmc", dict(velocity_limit=1e308, nu0=(1e200, 0.0, 0.0))),  # tau overflows first
    ("fsmc", dict(memory_window=50, duration=6.0, seed=0)),  # a slow blow-up, t ~ 5.6 s
])
def test_divergence_raises_the_same_error(controller, options):
    errors = []
    for compiled in (True, False):
        with pytest.raises(DivergenceError) as info:
            simulate(controller, compiled=compiled, **{**SHORT, **options})
        errors.append(info.value)
    fast, pure = errors
    assert (fast.t, fast.step, fast.variable) == (pure.t, pure.step, pure.variable)
    assert fast.value == pytest.approx(pure.value, rel=1e-6, nan_ok=True)
    assert str(fast).split("=")[0] == str(pure).split("=")[0]


def test_automatic_dispatch_and_the_compiled_option():
    assert simulate("pd", duration=0.01).metadata["compiled"]
    assert not simulate(lambda t, eta, nu: np.zeros(3), duration=0.01).metadata["compiled"]
    with pytest.raises(ConfigError, match=r"^compiled=True is invalid: expected a supported "
                       r"case: the controller must be a registered name"):
        simulate(lambda t, eta, nu: np.zeros(3), duration=0.01, compiled=True)
    with pytest.raises(ConfigError, match=r"^compiled='yes' is invalid: expected None"):
        simulate("pd", duration=0.01, compiled="yes")


def test_a_law_with_another_gl_operator_takes_the_pure_path(monkeypatch):
    class DirectHybrid(HybridController):  # not a registered law: exact classes only
        gl_operator = GLStream

    params, dt = AUVParams(), 1e-3
    engine = make_engine("analytic", params, dt)
    ctrl = DirectHybrid(params, ControllerGains(), make_reference("paper"), dt)
    assert "registered name" in unsupported_reason(ctrl, engine)
    monkeypatch.setattr(HybridController, "gl_operator", GLStream)
    assert not simulate("hybrid", duration=0.01).metadata["compiled"]
    with pytest.raises(ConfigError, match="GL operator is GLStream, not FastGL"):
        simulate("hybrid", duration=0.01, compiled=True)


def test_compiled_laws_equal_their_interpreted_python_bit_for_bit():
    """What ``NUMBA_DISABLE_JIT=1`` runs (``py_func``) gives the compiled numbers."""
    rng = np.random.default_rng(0)
    P = vehicle(AUVParams().perturbed({"mass": 0.1, "N_rr": -0.2}))
    k, y = np.empty((4, 6)), np.empty(6)
    for _ in range(200):
        x, f = rng.normal(size=6) * 3, rng.normal(size=3) * 500
        x_jit, x_py = x.copy(), x.copy()
        plant_laws.rk4_step(P, x_jit, f[0], f[1], f[2], 1e-3, k, y)
        plant_laws.rk4_step.py_func(P, x_py, f[0], f[1], f[2], 1e-3, k, y)
        assert np.array_equal(x_jit, x_py)
        assert (plant_laws.body_acceleration(P, *x[3:], *f)
                == plant_laws.body_acceleration.py_func(P, *x[3:], *f))
        assert plant_laws.earth_a0(P, x[2], *x[3:]) == plant_laws.earth_a0.py_func(P, x[2],
                                                                                  *x[3:])


@pytest.mark.parametrize("reference", [SineReference(), CircleReference()])
def test_reference_law_compiled_equals_interpreted(reference):
    for t in np.linspace(0.0, 700.0, 57):
        pos, vel, acc = reference(float(t))
        got = reference_xy.py_func(reference.path, float(t))
        assert got == (pos[0], pos[1], vel[0], vel[1], acc[0], acc[1])


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pd", "fsmc", "hybrid"])
def test_compiled_equals_pure_over_the_paper_default_run(controller):
    fast, pure = _pair(controller, duration=100.0)
    _assert_agree(fast, pure)


def test_a_runs_timing_leaves_the_kernel_warm_up_out(monkeypatch):
    """The kernel is called once over no step (compiling it or loading it from numba's
    cache) before the clock starts; wall_s times the steps, compile_s the warm-up."""
    from auv_mujoco.compiled import analytic_loop as loop

    calls, events = [], []
    kernel = loop.run_planar_steps

    def counting(n0, n1, *args):
        calls.append((n0, n1))
        return kernel(n0, n1, *args)

    monkeypatch.setattr(loop, "run_planar_steps", counting)
    meta = simulate("hybrid", duration=0.5).metadata
    assert calls[0] == (0, 0) and all(b > a for a, b in calls[1:])
    assert meta["compile_s"] >= 0.0 and meta["wall_s"] > 0.0
    from auv_mujoco import Scenario
    from auv_mujoco.controllers import make_controller
    from auv_mujoco.params import AUVParams
    from auv_mujoco.reference import make_reference

    scenario = Scenario(duration=0.1)
    params = AUVParams()
    ctrl = make_controller("pd", params, ControllerGains(), make_reference("paper"),
                           scenario.dt, capacity=scenario.n_steps + 2)
    calls.clear()
    loop.run_loop(ctrl, make_engine("analytic", params, scenario.dt), scenario,
                  np.zeros((scenario.n_steps, 3)), ready=lambda: events.append(len(calls)))
    assert events == [1]  # ready() after the warm-up call, before any step


def test_pending_pair_is_pending_row_bit_for_bit():
    """The fused head sum of both rows reproduces each row's own sum exactly (compiled
    and interpreted), for every head length and position of the chains' remainder."""
    from auv_mujoco.laws.gl import pending_pair, pending_row

    rng = np.random.default_rng(4)
    xs, acc = rng.normal(size=(2, 600)), rng.normal(size=(2, 1800))
    for head in (1, 2, 3, 4, 5, 7, 256):
        w = rng.normal(size=head + 1)
        for n in (0, 1, 2, 3, 4, 5, 6, 9, 255, 256, 257, 599):
            rows = (pending_row(xs, acc, w, head, n, 0), pending_row(xs, acc, w, head, n, 1))
            assert pending_pair(xs, acc, w, head, n) == rows
            assert pending_pair.py_func(xs, acc, w, head, n) == rows


class _CountingKernel:
    """A kernel's stand-in counting the calls that go through numba's dispatcher."""

    def __init__(self, kernel, overloads: bool):
        self.kernel, self.calls = kernel, 0
        self.typeof_pyval = kernel.typeof_pyval
        if overloads:
            self.get_overload = kernel.get_overload

    def __call__(self, *args):
        self.calls += 1
        return self.kernel(*args)


def test_a_run_types_its_kernel_arguments_once(monkeypatch):
    """Only the warm-up call goes through numba's dispatcher; every GL block after it
    calls the compiled overload directly, with the same numbers as dispatching each
    block (and a kernel without overloads is dispatched every block)."""
    from auv_mujoco.compiled import analytic_loop as loop

    runs = {}
    for overloads in (True, False):
        counting = _CountingKernel(loop.run_planar_steps, overloads)
        monkeypatch.setattr(loop, "run_planar_steps", counting)
        runs[overloads] = simulate("hybrid", duration=1.0, seed=2), counting.calls
        monkeypatch.undo()
    (fast, once), (slow, every) = runs[True], runs[False]
    assert once == 1 and every == 1 + 4  # warm-up, then blocks of 256 over 1001 steps
    for field in ("eta", "nu", "tau"):
        assert np.array_equal(getattr(fast, field), getattr(slow, field))
