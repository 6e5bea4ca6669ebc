"""What the mutation run found unpinned in controllers/pid.py: the class's own
``control`` refuses to act alone (the law is FourAxis's "pid" branch), with its exact
message; and ``uses_model = True``, so a nominal parameter that only the PID's model
reads (X_u under MuJoCo's fluid model, which leaves the damping to MuJoCo) is accepted
and changes the force, where a law without a model refuses it."""

import numpy as np
import pytest

from auv_mujoco import AUVParams, simulate
from auv_mujoco.controllers import ControllerGains, make_controller
from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import make_reference


def test_the_pid_class_alone_refuses_to_act():
    ctrl = make_controller("pid", AUVParams(), ControllerGains(), make_reference("helix"), 1e-3)
    with pytest.raises(NotImplementedError) as err:
        ctrl.control(0.0, np.zeros(3), np.zeros(3))
    assert str(err.value) == ("the pid law acts on the free vehicle's four axes "
                              "(controllers.six_dof.FourAxis)")


def test_a_parameter_only_the_pid_s_model_reads_acts():
    kw = dict(vehicle="free", reference="helix", hydrodynamics="fluid", duration=0.003)
    base = simulate("pid", "mujoco", **kw)
    changed = simulate("pid", "mujoco", params=AUVParams(X_u=-77.0), **kw)
    # the model's surge damping (X_u) enters -f_1 once the vehicle moves (not at rest, t = 0)
    assert changed.tau[0, 0] == base.tau[0, 0]
    assert np.abs(changed.tau[1:, 0] - base.tau[1:, 0]).min() > 0
    with pytest.raises(ConfigError, match=r"^params\.X_u=-77\.0 is invalid: .* the controller "
                                          r"reads no nominal model"):
        simulate("pd", "mujoco", params=AUVParams(X_u=-77.0), **kw)
