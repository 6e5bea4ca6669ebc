"""MuJoCo runs sharing one process in threads give the numbers they give alone.

MuJoCo's passive callback and warning handler are process-wide; these tests run many
vehicles at once (compiled loop, pure loop, the Python reference callback, dm_control
suite physics, a Dask worker with several threads) and require every trajectory to be
bit-identical to the same run made alone, and the process-wide state to be what it was.
"""

from __future__ import annotations

import concurrent.futures
import threading

import mujoco
import numpy as np
import pytest

from auv_mujoco import DivergenceError, simulate
from auv_mujoco.mujoco import capi

SHORT = {"duration": 2.0, "dt": 1e-3}
# (controller, simulate keywords): every loop and callback the MuJoCo engine has.
RUNS = [
    ("hybrid", {}),                                 # compiled MuJoCo loop
    ("fsmc", {}),
    ("pd", {"noise_std": 5.0, "seed": 3}),
    ("hybrid", {"compiled": False}),                # pure loop, compiled callback
    ("fsmc", {"compiled": False, "passive": "python"}),  # pure loop, Python callback
    ("hybrid", {"hydrodynamics": "fluid"}),
]


def _run(case):
    controller, options = case
    result = simulate(controller, "mujoco", **{**SHORT, **options})
    return np.concatenate([result.eta, result.nu, result.tau], axis=1)


def _process_state():
    return mujoco.get_mjcb_passive(), mujoco.get_mju_user_warning(), capi.active_vehicles()


def _in_threads(fn, cases, threads):
    """``fn`` over ``cases`` started together in ``threads`` threads (a barrier makes
    them overlap from their first step)."""
    barrier = threading.Barrier(min(threads, len(cases)))

    def task(case):
        barrier.wait(timeout=60)
        return fn(case)

    with concurrent.futures.ThreadPoolExecutor(threads) as pool:
        return list(pool.map(task, cases))


def test_threads_give_the_serial_numbers_bit_for_bit():
    before = _process_state()
    serial = [_run(case) for case in RUNS]
    assert _process_state() == before
    for threaded in (_in_threads(_run, RUNS, len(RUNS)), _in_threads(_run, RUNS[::-1], 3)[::-1]):
        for case, a, b in zip(RUNS, serial, threaded, strict=True):
            assert np.array_equal(a, b), case
    assert _process_state() == before


def test_same_configuration_in_many_threads_is_one_answer():
    cases = [("hybrid", {"noise_std": 1.0, "seed": s % 2}) for s in range(8)]
    results = _in_threads(_run, cases, 8)
    for case, r in zip(cases, results, strict=True):
        assert np.array_equal(r, results[case[1]["seed"]])
    assert not np.array_equal(results[0], results[1])  # the seeds do differ


def test_a_failing_run_in_a_thread_leaves_the_others_exact():
    """A MuJoCo warning in one run (a huge ctrl MuJoCo ignores) is that run's
    DivergenceError only, with its own warning text; the runs beside it are unaffected."""
    good = [("hybrid", {}), ("fsmc", {"compiled": False})]
    serial = [_run(case) for case in good]

    def task(case):
        if case == "bad":
            with pytest.raises(DivergenceError, match="BADCTRL") as info:
                simulate(lambda t, eta, nu: np.array([1e300, 0.0, 0.0]), "mujoco", **SHORT)
            return info.value
        return _run(case)

    out = _in_threads(task, ["bad", *good, "bad"], 4)
    for a, b in zip(serial, out[1:3], strict=True):
        assert np.array_equal(a, b)
    for error in (out[0], out[3]):
        assert "diverged at t=0 s (step 0): BADCTRL" in str(error)
        assert "Nan, Inf or huge value in CTRL" in str(error)


def test_suite_physics_in_threads_match_serial():
    from auv_mujoco import suite
    from auv_mujoco.suite.policy import ControllerPolicy

    def episode(task):
        env = suite.load(task, task_kwargs={"random": 0})
        policy = ControllerPolicy(env, "hybrid")
        step = env.reset()
        rewards, poses = [], []
        for _ in range(40):
            step = env.step(policy(step))
            rewards.append(step.reward)
            poses.append(env.physics.pose().copy())
        return np.array(rewards), np.array(poses)

    tasks = ["track_lissajous", "station_keep", "track_circle"]
    serial = [episode(t) for t in tasks]
    threaded = _in_threads(episode, tasks * 2, 6)
    for i, (rewards, poses) in enumerate(threaded):
        assert np.array_equal(rewards, serial[i % 3][0]) and np.array_equal(poses,
                                                                              serial[i % 3][1])
    assert capi.active_vehicles() == 0


def test_dask_worker_with_three_threads_matches_the_local_pool(tmp_path):
    distributed = pytest.importorskip("distributed")
    from auv_mujoco.sweep import SweepSpec, run_sweep

    spec = SweepSpec(controllers=("hybrid", "fsmc", "pd"), engines=("mujoco",), seeds=(0, 1),
                     noise=(1.0,), duration=1.0, dt=1e-3)
    local = run_sweep(spec, tmp_path / "local", workers=0)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=3, processes=False,
                                  dashboard_address=None) as cluster:
        dask = run_sweep(spec, tmp_path / "dask", dask=cluster.scheduler_address)
    assert not local.failed and not dask.failed and len(dask.records) == 6

    def metrics(records):
        return {r["key"]: {k: v for k, v in r["metrics"].items() if k != "wall_s"}
                for r in records}

    assert metrics(local.records) == metrics(dask.records)


def test_the_vehicle_table_holds_capacity_vehicles_and_refuses_one_more():
    """Every row can be claimed at once (the table is sized for CAPACITY vehicles); one
    more is a clear error, and every row is free again afterwards."""
    import contextlib

    owner = object()
    with contextlib.ExitStack() as stack:
        for k in range(capi.CAPACITY):  # fake addresses: no mjData ever has them
            stack.enter_context(capi.passive_hook(8 * (k + 1), owner, (0,) * 8))
        assert capi.active_vehicles() == capi.CAPACITY
        with pytest.raises(RuntimeError, match=f"more than {capi.CAPACITY} MuJoCo vehicles"):
            stack.enter_context(capi.passive_hook(8 * (capi.CAPACITY + 1), owner, (0,) * 8))
        with pytest.raises(RuntimeError, match="already stepping"):
            stack.enter_context(capi.passive_hook(8, owner, (0,) * 8))
    assert capi.active_vehicles() == 0 and mujoco.get_mjcb_passive() is None
    assert capi.TABLE[0] == 0
