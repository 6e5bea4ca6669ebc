"""The references in depth (helix, lawnmower): closed forms, derivatives against finite
differences, continuity where the lawnmower's pieces meet, parameter validation, the
planar vehicle refusing them, and the paths in the plane unchanged."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auv_mujoco import ConfigError, simulate
from auv_mujoco.laws.options import REFERENCE_KINDS
from auv_mujoco.reference import make_reference

HELIX = make_reference("helix")
MOWER = make_reference("lawnmower")


def _xyz(ref, t):
    p, v, a = ref(t)
    z = ref.z_at(t)
    return np.array([p[0], p[1], z[0]]), np.array([v[0], v[1], z[1]]), np.array(
        [a[0], a[1], z[2]])


def test_helix_is_the_paper_path_with_a_dive():
    for t in (0.0, 17.3, 62.83, 400.0):
        p, v, a = _xyz(HELIX, t)
        s, c = math.sin(0.01 * t), math.cos(0.01 * t)
        sz, cz = math.sin(0.05 * t), math.cos(0.05 * t)
        np.testing.assert_allclose(p, (8 * s, 10 * s, -(1 - cz)), rtol=1e-15, atol=1e-15)
        np.testing.assert_allclose(v, (0.08 * c, 0.1 * c, -0.05 * sz), rtol=1e-14, atol=1e-17)
        np.testing.assert_allclose(a, (-8e-4 * s, -1e-3 * s, -0.0025 * cz), rtol=1e-14,
                                   atol=1e-18)
    z = HELIX.sample_xyz(np.linspace(0.0, 2 * math.pi / 0.05, 1001))[:, 2]
    assert z.max() == 0.0 and z.min() == pytest.approx(-2.0)  # dives 2 m and climbs back


def test_lawnmower_corners_by_hand():
    """speed 0.5, legs 20 m, lanes 5 m (arcs of radius 2.5 m), depth 1.5 m."""
    arc = math.pi * 2.5 / 0.5  # seconds on a half circle
    p, v, a = _xyz(MOWER, 10.0)  # halfway along the first leg
    np.testing.assert_allclose((*p, *v, *a), (5, 0, 0, 0.5, 0, 0, 0, 0, 0), atol=1e-15)
    p, v, a = _xyz(MOWER, 40.0 + arc / 2)  # the top of the first turn, half dived
    np.testing.assert_allclose(p, (22.5, 2.5, -0.75), atol=1e-12)
    np.testing.assert_allclose(v, (0.0, 0.5, -0.75 * 0.5 / 2.5), atol=1e-12)
    np.testing.assert_allclose(a, (-0.1, 0.0, 0.0), atol=1e-12)
    p, v, _ = _xyz(MOWER, 40.0 + arc + 20.0)  # halfway back, at depth
    np.testing.assert_allclose((*p, *v), (10, 5, -1.5, -0.5, 0, 0), atol=1e-12)
    p, _, _ = _xyz(MOWER, 2 * (40.0 + arc) + 10.0)  # the next lane pair, back at z = 0
    np.testing.assert_allclose(p, (5, 10, 0), atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(["helix", "lawnmower"]), st.floats(0.01, 600.0))
def test_derivatives_are_the_paths_own(name, t):
    """Central differences of the position and velocity give the velocity and the
    acceleration (away from the lawnmower's joins, where the acceleration steps)."""
    ref = make_reference(name)
    h = 1e-4
    if name == "lawnmower":
        period = 2 * (20.0 + math.pi * 2.5) / 0.5
        q = t % period
        joins = np.array([0.0, 40.0, 40.0 + 5 * math.pi, 80.0 + 5 * math.pi, period])
        if np.abs(q - joins).min() < 2 * h:
            return
    p0, v0, a0 = _xyz(ref, t)
    (pp, vp, _), (pm, vm, _) = _xyz(ref, t + h), _xyz(ref, t - h)
    np.testing.assert_allclose((pp - pm) / (2 * h), v0, rtol=0, atol=1e-8)
    np.testing.assert_allclose((vp - vm) / (2 * h), a0, rtol=0, atol=1e-7)


def test_lawnmower_is_continuous_where_its_pieces_meet():
    arc = 5 * math.pi
    for join in (40.0, 40.0 + arc, 80.0 + arc, 80.0 + 2 * arc, 160 + 4 * arc):
        (pa, va, _), (pb, vb, _) = _xyz(MOWER, join - 1e-9), _xyz(MOWER, join + 1e-9)
        np.testing.assert_allclose(pa, pb, atol=1e-8)
        np.testing.assert_allclose(va, vb, atol=1e-8)


def test_the_paths_in_the_plane_stay_in_it():
    for name in ("paper", "circle"):
        ref = make_reference(name)
        assert not ref.has_depth and ref.z_at(12.5) == (0.0, 0.0, 0.0)
    assert HELIX.has_depth and MOWER.has_depth
    assert REFERENCE_KINDS[:2] == ("sine", "circle")  # the compiled codes keep their values


@pytest.mark.parametrize("name, kwargs, message", [
    ("helix", {"dpth": 1.0}, "reference.dpth=1.0 is invalid: expected a parameter of "
     "reference 'helix': amplitude_x, amplitude_y, omega, depth, omega_z"),
    ("helix", {"depth": -1.0}, "reference.depth=-1.0 is invalid: expected a value in (0, 100]"),
    ("helix", {"omega_z": 0.0}, "reference.omega_z=0.0 is invalid: expected a value in "
     "(0, 6.28319]"),
    ("lawnmower", {"spacing": 0.0}, "reference.spacing=0.0 is invalid: expected a value in "
     "(0, 1000]"),
    ("lawnmower", {"speed": math.nan}, "reference.speed=nan is invalid: expected a finite "
     "real number"),
    ("lawnmower", {"omega": 1.0}, "reference.omega=1.0 is invalid: expected a parameter of "
     "reference 'lawnmower': speed, leg_length, spacing, depth"),
])
def test_bad_parameters_are_one_line_naming_them(name, kwargs, message):
    with pytest.raises(ConfigError) as info:
        make_reference(name, **kwargs)
    assert str(info.value) == message


@pytest.mark.parametrize("name", ["helix", "lawnmower"])
def test_a_reference_in_depth_on_the_planar_vehicle_is_refused(name):
    with pytest.raises(ConfigError) as info:
        simulate("hybrid", "analytic", duration=0.05, reference=name)
    assert str(info.value) == (
        f"Scenario.reference={name!r} is invalid: expected a reference in the plane ('paper' or "
        "'circle') for vehicle 'planar', which does not move in depth (a reference in depth "
        "needs the free vehicle: vehicle='free' or dof=6)")


def test_every_surface_refuses_a_reference_in_depth_on_the_planar_vehicle_before_a_run(
        tmp_path, capsys):
    from auv_mujoco.run import main

    path = tmp_path / "helix.toml"
    path.write_text('[scenario]\nreference = "helix"\n')
    assert main(["--config", str(path), "--no-video", "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (
        f"error: {path}: [scenario] reference='helix' is invalid: expected a reference in "
        "the plane ('paper' or 'circle') for vehicle 'planar', which does not move in depth "
        "(a reference in depth needs the free vehicle: vehicle='free' or dof=6)\n")
    assert not (tmp_path / "out").exists()  # nothing made, not even the lock
