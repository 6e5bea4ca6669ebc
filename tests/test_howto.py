"""docs/architecture.md's "Adding things", done: each recipe there is run here as written.

A controller subclasses ``Controller`` and writes ``control`` (not ``__call__``, which
adds the yaw mode and the saturation every law shares), lists its gains and registers;
the run then goes through every surface that takes a registered name.
"""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco import ConfigError, simulate
from auv_mujoco.controllers import CONTROLLERS
from auv_mujoco.controllers.base import Controller, register_controller


@pytest.fixture
def my_pd():
    """The docs' example law, registered for one test and removed after it."""

    @register_controller("my_pd")
    class MyPD(Controller):
        """K1 e + K2 e_dot in the earth frame, rotated into the body frame."""

        gains_used = (*Controller.gains_used, "K1", "K2")

        def control(self, t, eta, nu):
            p, v, _ = self.reference(t)
            psi = float(eta[2])
            c, s = np.cos(psi), np.sin(psi)
            v_earth = np.array([c * nu[0] - s * nu[1], s * nu[0] + c * nu[1]])
            force = (np.multiply(self.gains.K1, p[:2] - eta[:2])
                     + np.multiply(self.gains.K2, v[:2] - v_earth))
            tau = np.zeros(3)
            tau[:2] = self.to_body(psi, force)
            return tau

    try:
        yield MyPD
    finally:
        dict.pop(CONTROLLERS, "my_pd")


@pytest.mark.parametrize("engine", ["analytic", "mujoco"])
def test_a_registered_controller_is_the_pd_law_it_writes(my_pd, engine):
    """With K3 = 0 the package's PD is exactly K1 e + K2 e_dot: the new law, run by name,
    gives its trajectory on both engines (the yaw mode and saturation included)."""
    common = dict(duration=1.0, noise_std=0.0, yaw="hold", saturation=(50.0, 50.0, 5.0),
                  eta0=(0.5, -0.3, 0.4))
    mine = simulate("my_pd", engine, K1=(400.0, 300.0), K2=(500.0, 400.0), **common)
    pd = simulate("pd", engine, K1=(400.0, 300.0), K2=(500.0, 400.0), K3=(0.0, 0.0),
                  compiled=False, **common)
    np.testing.assert_allclose(mine.tau, pd.tau, rtol=0, atol=1e-9)
    np.testing.assert_allclose(mine.eta, pd.eta, rtol=0, atol=1e-12)
    assert np.abs(mine.tau).max(axis=0) == pytest.approx([50.0, 50.0, 5.0])  # saturated
    assert mine.metadata["controller"] == "my_pd" and not mine.metadata["compiled"]


def test_a_registered_controller_runs_on_the_free_vehicle(my_pd):
    """The free vehicle wraps a registered planar law with its depth and attitude PD."""
    common = dict(duration=0.5, noise_std=0.0, vehicle="free", eta0=(0.5, -0.3, 0.2, 0.05,
                                                                     -0.05, 0.4))
    mine = simulate("my_pd", "analytic", **common)
    pd = simulate("pd", "analytic", K3=(0.0, 0.0), compiled=False, **common)
    np.testing.assert_allclose(mine.eta, pd.eta, rtol=0, atol=1e-12)
    assert mine.tau.shape == (501, 6) and np.abs(mine.tau[:, 2:5]).max() > 0.0


def test_the_table_refuses_a_gain_the_new_law_does_not_read(my_pd):
    with pytest.raises(ConfigError, match="K3") as err:
        simulate("my_pd", duration=0.1, K3=(1.0, 1.0))
    assert "my_pd" in str(err.value)


def test_the_compiled_loop_says_why_it_does_not_take_the_new_law(my_pd):
    with pytest.raises(ConfigError) as err:
        simulate("my_pd", duration=0.1, compiled=True)
    assert "the controller must be a registered name with a compiled law (fsmc, hybrid, " \
           "pd)" in str(err.value)


# -- A vehicle: one Vehicle value (a file in auv_mujoco/vehicles/) plus its model --------

@pytest.fixture
def heavy():
    """The docs' example vehicle, registered for one test and removed after it."""
    import dataclasses

    from auv_mujoco import AUVParams
    from auv_mujoco.vehicles import PLANAR, VEHICLES, register_vehicle

    vehicle = register_vehicle(dataclasses.replace(
        PLANAR, name="heavy", defaults=AUVParams(mass=260.0, inertia_z=70.0),
        description="the paper's hull carrying a 75 kg payload"))
    try:
        yield vehicle
    finally:
        VEHICLES.pop("heavy")


def test_a_new_vehicle_runs_on_both_engines_with_its_own_parameters(heavy):
    from auv_mujoco import AUVParams

    common = dict(duration=1.0, noise_std=0.0)
    analytic = simulate("hybrid", "analytic", vehicle="heavy", **common)
    mujoco = simulate("hybrid", "mujoco", vehicle="heavy", **common)
    np.testing.assert_allclose(mujoco.eta, analytic.eta, rtol=0, atol=1e-9)
    # It is the planar vehicle with its defaults as the nominal (and plant) parameters.
    same = simulate("hybrid", "analytic", params=AUVParams(mass=260.0, inertia_z=70.0),
                    **common)
    np.testing.assert_array_equal(analytic.eta, same.eta)
    assert analytic.metadata["params"]["mass"] == 260.0
    assert analytic.metadata["run"]["scenario"]["vehicle"] == "heavy"
    assert analytic.metadata["config_hash"] != same.metadata["config_hash"]
    # The option table knows it: the free vehicle's fields are refused on it.
    with pytest.raises(ConfigError, match="thrust_offset"):
        simulate("hybrid", vehicle="heavy", duration=0.1, thrust_offset=(0.0, 0.0, -0.1))


# -- A study: runs described as RunConfigs, measured from their Results -------------------

def switching_gain_study(gains=(500.0, 1000.0), engines=("analytic", "mujoco"),
                         duration=2.0):
    """The docs' example study: the hybrid's steady RMS position error against K_s."""
    from auv_mujoco import RunConfig

    configs = {(k, engine): RunConfig("hybrid", engine, duration=duration,
                                      gains={"K_s": (k, k)}, t_from=duration / 2)
               for k in gains for engine in engines}      # every run checked up front
    rows = {}
    for (k, engine), config in configs.items():
        m = simulate(config).metrics(t_from=config.t_from)
        rows[k, engine] = float(np.hypot(m["rms_e_x"], m["rms_e_y"]))
    return rows


def test_the_example_study_measures_what_it_says():
    rows = switching_gain_study()
    assert set(rows) == {(500.0, "analytic"), (500.0, "mujoco"), (1000.0, "analytic"),
                         (1000.0, "mujoco")}
    for k in (500.0, 1000.0):  # the two engines agree on each run
        assert rows[k, "mujoco"] == pytest.approx(rows[k, "analytic"], rel=1e-6)
    assert rows[500.0, "analytic"] != rows[1000.0, "analytic"]  # K_s acts
    with pytest.raises(ConfigError, match="K_s"):  # a bad run is refused before any runs
        switching_gain_study(gains=(500.0, -1.0))
