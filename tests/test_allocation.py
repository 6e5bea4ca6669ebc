"""Thruster layouts and control allocation: each layout field refused with one line
naming the thruster and the field; a layout that cannot push every controlled axis
refused; the built-in layouts' configuration matrices against hand-computed columns;
a feasible wrench reproduced to 1e-12 by the weighted pseudo-inverse (hypothesis); a
saturated one solved optimally (the KKT conditions of bounded least squares, and no
better point found by an independent solver); faults re-solved over what is left; DAQP's
bounded optimum against scipy's bvls (the same objective to 1e-9, the same delivered
wrench), and equal optima resolved by least weighted effort (against SLSQP), so the
forces move continuously along a line of wrenches into saturation."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import lsq_linear, minimize

from auv_mujoco.actuation import FREE_LAYOUT, PLANAR_LAYOUT, Thruster, ThrusterLayout
from auv_mujoco.actuation.allocation import Allocator
from auv_mujoco.errors import ConfigError
from auv_mujoco.vehicles import FREE, PLANAR

H = math.sqrt(0.5)


def _thruster(**change):
    base = dict(name="t0", position=(0.5, 0.2, 0.0), direction=(1.0, 0.0, 0.0),
                forward=100.0, reverse=80.0, tau=0.1, dead_band=0.5)
    return Thruster(**{**base, **change})


@pytest.mark.parametrize("change, message", [
    (dict(tau=-0.1), "thruster 't0': tau=-0.1 is invalid: expected a finite time "
                     "constant >= 0 [s]"),
    (dict(direction=(0, 0, 0)), "thruster 't0': direction=(0, 0, 0) is invalid: expected "
                                "a non-zero direction (it is normalised)"),
    (dict(reverse=120.0), "thruster 't0': reverse=120.0 is invalid: expected a finite "
                          "force in [0, forward = 100] [N] (a propeller is not stronger "
                          "astern)"),
    (dict(forward=0.0), "thruster 't0': forward=0.0 is invalid: expected a finite force "
                        "> 0 [N]"),
    (dict(dead_band=100.0), "thruster 't0': dead_band=100.0 is invalid: expected a finite "
                            "force in [0, forward = 100) [N]"),
    (dict(position=(0, float("nan"), 0)), "thruster 't0': position=(0, nan, 0) is invalid: "
                                          "expected three finite numbers (body frame x, y, z)"),
    (dict(name="front left"), "thruster.name='front left' is invalid: expected a non-empty "
                              "identifier (letters, digits, underscores)"),
])
def test_a_bad_thruster_is_one_line_naming_it_and_the_field(change, message):
    with pytest.raises(ConfigError) as err:
        _thruster(**change)
    assert str(err.value) == message


def test_a_layout_without_yaw_is_refused_by_the_vehicle():
    # four thrusters all through the centre: surge and sway, never a yaw moment
    no_yaw = ThrusterLayout("no_yaw", tuple(
        _thruster(name=f"t{i}", position=(0, 0, 0), direction=d)
        for i, d in enumerate([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)])))
    with pytest.raises(ConfigError) as err:
        dataclasses.replace(PLANAR, name="stiff", thrusters=no_yaw)
    assert str(err.value) == (
        "vehicle 'stiff': thrusters='no_yaw' is invalid: expected a layout whose thrusters "
        "can produce every controlled axis (X, Y, N); this one cannot produce N "
        "independently")
    with pytest.raises(ConfigError, match="distinct thruster names"):
        ThrusterLayout("twice", (_thruster(), _thruster()))
    with pytest.raises(ConfigError, match="thruster of layout 'vectored4': an index 0..3"):
        PLANAR_LAYOUT.index("bow")


def test_the_built_in_layouts_columns_by_hand():
    assert PLANAR.thrusters is PLANAR_LAYOUT and FREE.thrusters is FREE_LAYOUT
    b = PLANAR_LAYOUT.matrix(PLANAR.slots)
    arm = (0.5 + 0.2) * H  # r x d of a corner at (0.5, 0.2) pushing at 45 degrees
    expected = np.array([[H, H, H, H], [H, -H, -H, H], [arm, -arm, arm, -arm]])
    np.testing.assert_allclose(b, expected, atol=1e-15)
    b6 = FREE_LAYOUT.matrix()
    assert b6.shape == (6, 8) and np.linalg.matrix_rank(b6) == 6
    # a vertical thruster at (0.4, 0.2) pushing up: Z = 1, K = y = 0.2, M = -x = -0.4
    np.testing.assert_allclose(b6[:, 5], [0, 0, 1, 0.2, -0.4, 0], atol=1e-15)
    lower, upper = PLANAR_LAYOUT.bounds()
    assert list(lower) == [-160.0] * 4 and list(upper) == [200.0] * 4


wrench3 = st.tuples(*[st.floats(-100, 100, allow_nan=False)] * 3)


@settings(max_examples=60, deadline=None)
@given(wrench3, st.lists(st.floats(0.2, 5.0), min_size=4, max_size=4))
def test_a_feasible_wrench_is_reproduced_exactly_with_least_weighted_effort(w, weights):
    # |w| <= 100 per axis is within the planar thrusters' reach (each < 160 N unweighted)
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots, weights)
    out = alloc(w)
    b, lo, hi = alloc.matrix, alloc.lower, alloc.upper
    f_pinv = alloc._pinv @ np.asarray(w)
    assert out.method == ("pinv" if np.all((f_pinv >= lo) & (f_pinv <= hi)) else "lsq")
    np.testing.assert_allclose(out.delivered, w, rtol=0, atol=1e-9)
    np.testing.assert_allclose(out.unmet, 0.0, atol=1e-9)
    # least weighted effort: any other exact solution f + n within the limits (n in B's
    # null space) costs more
    null = np.linalg.svd(b)[2][-1]
    cost = float(np.sum(np.asarray(weights) * out.forces ** 2))
    for step in (-1.0, -1e-3, 1e-3, 1.0):
        other = out.forces + step * null
        if np.all((other >= lo) & (other <= hi)):
            assert np.sum(np.asarray(weights) * other ** 2) > cost - 1e-9 * (1 + cost)


def _kkt_violation(b, w, f, lo, hi, tol=1e-7):
    g = b.T @ (b @ f - w)  # gradient of 1/2 ||B f - w||^2
    scale = 1.0 + float(np.abs(b).sum() * np.abs(w).max())
    bad = []
    for j in range(len(f)):
        at_lo = f[j] <= lo[j] + 1e-9
        at_hi = f[j] >= hi[j] - 1e-9
        if not (lo[j] - 1e-9 <= f[j] <= hi[j] + 1e-9):
            bad.append((j, "outside"))
        elif not at_lo and not at_hi and abs(g[j]) > tol * scale:
            bad.append((j, g[j]))
        elif at_lo and not at_hi and g[j] < -tol * scale:
            bad.append((j, g[j]))
        elif at_hi and not at_lo and g[j] > tol * scale:
            bad.append((j, g[j]))
    return bad


wrench6 = st.tuples(*[st.floats(-2000, 2000, allow_nan=False)] * 6)


@settings(max_examples=40, deadline=None)
@given(wrench6)
def test_a_saturated_wrench_is_the_bounded_least_squares_optimum(w):
    alloc = Allocator.for_layout(FREE_LAYOUT, FREE.slots)
    out = alloc(w)
    b, lo, hi = alloc.matrix, alloc.lower, alloc.upper
    assert np.all(out.forces >= lo) and np.all(out.forces <= hi)
    assert _kkt_violation(b, np.array(w), out.forces, lo, hi) == []
    np.testing.assert_allclose(out.delivered + out.unmet, w, atol=1e-9)
    # an independent solver (L-BFGS-B from the centre) finds nothing better
    res = minimize(lambda f: 0.5 * np.sum((b @ f - w) ** 2), np.zeros(8),
                   jac=lambda f: b.T @ (b @ f - w), bounds=list(zip(lo, hi, strict=True)),
                   method="L-BFGS-B", options=dict(ftol=1e-15, gtol=1e-12, maxiter=2000))
    ours = 0.5 * np.sum(out.unmet ** 2)
    assert ours <= res.fun + 1e-6 * (1.0 + res.fun)


def test_saturation_by_hand_and_a_fault_re_solved():
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots)
    # full surge ahead: all four at their 200 N forward limit, 4 * 200 * cos 45 delivered
    out = alloc([2000.0, 0.0, 0.0])
    assert out.method == "lsq"
    np.testing.assert_allclose(out.forces, 200.0, atol=1e-9)
    np.testing.assert_allclose(out.delivered, [800 * H, 0, 0], atol=1e-9)
    np.testing.assert_allclose(out.unmet, [2000 - 800 * H, 0, 0], atol=1e-9)
    # the front starboard thruster dead: the others still deliver a small surge exactly
    alloc.set_efficiency([0.0, 1.0, 1.0, 1.0])
    out = alloc([50.0, 0.0, 0.0])
    assert out.forces[0] == 0.0 and out.method == "pinv"
    np.testing.assert_allclose(out.delivered, [50, 0, 0], atol=1e-12)
    # at half efficiency it is asked twice the force for the same share
    alloc.set_efficiency([0.5, 1.0, 1.0, 1.0])
    out = alloc([50.0, 0.0, 0.0])
    b = alloc.matrix
    np.testing.assert_allclose(b @ (out.forces * [0.5, 1, 1, 1]), [50, 0, 0], atol=1e-12)


def _bvls(b, w, lo, hi):
    return lsq_linear(b, w, bounds=(lo, hi), method="bvls", tol=1e-12).x


@pytest.mark.parametrize("layout, vehicle, efficiency", [
    (PLANAR_LAYOUT, PLANAR, None), (FREE_LAYOUT, FREE, None),
    (FREE_LAYOUT, FREE, [1, 0.5, 1, 0, 1, 1, 0.25, 1]),  # two faults, one dead
    (PLANAR_LAYOUT, PLANAR, [0, 0, 1, 1]),  # an axis lost: least squares only
])
def test_daqp_reaches_the_optimum_scipys_bvls_reaches(layout, vehicle, efficiency):
    alloc = Allocator.for_layout(layout, vehicle.slots)
    if efficiency is not None:
        alloc.set_efficiency(efficiency)
    e = np.ones(len(layout)) if efficiency is None else np.asarray(efficiency, float)
    b = alloc.matrix * e
    rng = np.random.default_rng(7)
    for w in rng.uniform(-2500, 2500, (40, len(vehicle.slots))):
        out = alloc(w)
        assert out.method == "lsq"
        assert np.all(out.forces >= alloc.lower) and np.all(out.forces <= alloc.upper)
        ref = _bvls(b, w, alloc.lower, alloc.upper)
        ours, theirs = 0.5 * np.sum(out.unmet ** 2), 0.5 * np.sum((b @ ref - w) ** 2)
        assert abs(ours - theirs) <= 1e-9 * (1.0 + theirs)
        # the delivered wrench of an optimum is unique: the same, whatever the forces
        # (to 1e-8 of the wrench: both solvers stop within their tolerances)
        np.testing.assert_allclose(out.delivered, b @ ref, rtol=0, atol=1e-8 * 2500)
        assert np.all(out.forces[e == 0] == 0.0)
    assert alloc.fallbacks == 0  # DAQP solved every one itself
    with pytest.raises(ConfigError, match=r"wrench=.* is invalid: expected \d finite values"):
        alloc([float("nan")] * len(vehicle.slots))


def test_equal_optima_are_resolved_by_least_weighted_effort_so_forces_are_continuous():
    weights = [1.0, 1.0, 0.25, 3.0]
    alloc = Allocator.for_layout(PLANAR_LAYOUT, PLANAR.slots, weights)
    b, lo, hi = alloc.matrix, alloc.lower, alloc.upper
    # feasible, but the weighted pseudo-inverse leaves the limits: among the exact
    # solutions within them, the least weighted effort (an independent solver: SLSQP)
    w = np.array([0.0, 143.0, -108.0])
    out = alloc(w)
    assert out.method == "lsq"
    np.testing.assert_allclose(out.unmet, 0.0, atol=1e-9)
    ref = minimize(lambda f: np.sum(np.asarray(weights) * f ** 2), np.zeros(4),
                   jac=lambda f: 2 * np.asarray(weights) * f, method="SLSQP",
                   bounds=list(zip(lo, hi, strict=True)),
                   constraints=[{"type": "eq", "fun": lambda f: b @ f - w,
                                 "jac": lambda f: b}],
                   options=dict(ftol=1e-14, maxiter=500))
    np.testing.assert_allclose(out.forces, ref.x, atol=1e-5)
    # along a line from a feasible wrench through the pseudo-inverse's limit into
    # saturation the forces move in steps of the order of the wrench's steps: no jump
    # between equal optima
    line = np.linspace(0.0, 6.0, 601)[:, None] * w
    forces = np.array([alloc(v).forces for v in line])
    methods = {alloc(v).method for v in line}
    assert methods == {"pinv", "lsq"}
    step = np.linalg.norm(line[1] - line[0])
    assert np.abs(np.diff(forces, axis=0)).max() <= 5.0 * step
