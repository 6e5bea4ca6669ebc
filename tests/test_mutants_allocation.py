"""Hand values that the mutation run found unpinned in actuation/allocation.py: the
bounds check's exact limits (0 is allowed on either side), the pseudo-inverse accepted
when a force lands exactly on its limit, one live thruster solved by hand (and none:
nothing commanded, the whole wrench unmet), and each DAQP stage's failure counted once
in ``fallbacks`` with the stage's fallback answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auv_mujoco.actuation import PLANAR_LAYOUT
from auv_mujoco.actuation.allocation import Allocator
from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles import PLANAR

H = math.sqrt(0.5)


@pytest.mark.parametrize("lower, upper, shown", [
    ([0.5, -1.0], [1.0, 1.0], "(array([ 0.5, -1. ]), array([1., 1.]))"),
    ([-1.0, -1.0], [1.0, -0.5], "(array([-1., -1.]), array([ 1. , -0.5]))"),
])
def test_bounds_that_exclude_zero_are_refused_in_one_line(lower, upper, shown):
    with pytest.raises(ConfigError) as err:
        Allocator(np.eye(2), lower, upper)
    assert str(err.value) == (f"allocation bounds={shown} is invalid: expected lower <= 0 "
                              "<= upper for every thruster")


def test_bounds_at_zero_are_allowed_and_give_nothing():
    # lower = upper = 0: a thruster that cannot push is allowed, it gives no force
    out = Allocator(np.eye(2), [0.0, 0.0], [0.0, 0.0])([1.0, 2.0])
    assert out.method == "lsq"
    assert out.forces.tolist() == [0.0, 0.0] and out.unmet.tolist() == [1.0, 2.0]


@pytest.mark.parametrize("w", [[-1.0, 4.0], [3.0, -2.0]])
def test_forces_exactly_on_their_limits_are_the_pseudo_inverse(w):
    # B = I: the pseudo-inverse is w itself, here exactly on [lower, upper] = [-1, 3] x
    # [-2, 4]; within the limits (inclusive), so step 1 delivers it
    out = Allocator(np.eye(2), [-1.0, -2.0], [3.0, 4.0])(w)
    assert out.method == "pinv"
    assert out.forces.tolist() == w and out.unmet.tolist() == [0.0, 0.0]


def test_one_live_thruster_is_the_projection_onto_its_column():
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots)
    alloc.set_efficiency([0.0, 0.0, 0.0, 1.0])
    # rear port column (H, H, -0.7 H): f = b.w / |b|^2 = 10 H / (1 + 0.245), within limits
    out = alloc([10.0, 0.0, 0.0])
    assert out.method == "lsq"
    f = 10 * H / (1.0 + 0.49 * 0.5)
    np.testing.assert_allclose(out.forces, [0.0, 0.0, 0.0, f], rtol=1e-12, atol=0)
    np.testing.assert_allclose(out.delivered, f * np.array([H, H, -0.7 * H]), rtol=1e-12)


def test_no_live_thruster_commands_nothing_and_leaves_the_wrench_unmet():
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots)
    alloc.set_efficiency([0.0, 0.0, 0.0, 0.0])
    out = alloc([10.0, -3.0, 2.0])
    assert out.method == "lsq" and alloc.fallbacks == 0
    assert out.forces.tolist() == [0.0] * 4 and out.unmet.tolist() == [10.0, -3.0, 2.0]


class _Failing:
    """A DAQP model whose every solve reports a failure (flag -1)."""

    def __init__(self, inner):
        self.inner = inner

    def update(self, **kw):
        self.inner.update(**kw)

    def solve(self):
        x, f, _, info = self.inner.solve()
        return x, f, -1, info


def test_a_failed_stage_a_is_solved_by_bvls_and_counted_once_per_solve():
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots)
    alloc._qp1 = _Failing(alloc._qp1)
    out = alloc([2000.0, 0.0, 0.0])  # full surge: every thruster at its 200 N limit
    assert alloc.fallbacks == 1
    np.testing.assert_allclose(out.forces, 200.0, atol=1e-9)
    alloc._qp1 = _Failing(alloc._qp1)  # a failure rebuilt the workspace: fail it again
    alloc([2000.0, 0.0, 0.0])
    assert alloc.fallbacks == 2


def test_a_failed_stage_b_keeps_stage_a_and_is_counted_once_per_solve():
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots)
    alloc._qp2 = _Failing(alloc._qp2)
    out = alloc([2000.0, 0.0, 0.0])
    assert alloc.fallbacks == 1
    np.testing.assert_allclose(out.forces, 200.0, atol=1e-9)
    np.testing.assert_allclose(out.unmet, [2000 - 800 * H, 0, 0], atol=1e-9)
    alloc._qp2 = _Failing(alloc._qp2)  # a failure rebuilt the workspace: fail it again
    alloc([-2000.0, 0.0, 0.0])
    assert alloc.fallbacks == 2
