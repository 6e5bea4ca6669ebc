"""Reference paths: values and analytic derivatives at given times, on both paths."""

import math

import numpy as np
import pytest

from auv_mujoco.errors import ConfigError
from auv_mujoco.reference import CircleReference, SineReference, make_reference

numba = pytest.importorskip("numba", reason="the compiled kernels need numba")
import kernel_api as K  # noqa: E402


def _sine_by_hand(t, ax=8.0, ay=10.0, w=0.01):
    s, c = math.sin(w * t), math.cos(w * t)
    return ((ax * s, ay * s, 0.0), (ax * w * c, ay * w * c, 0.0),
            (-ax * w * w * s, -ay * w * w * s, 0.0))


def _circle_by_hand(t, R=5.0, w=0.05, cx=-5.0, cy=0.0):
    s, c = math.sin(w * t), math.cos(w * t)
    return ((cx + R * c, cy + R * s, 0.0), (-R * w * s, R * w * c, 0.0),
            (-R * w * w * c, -R * w * w * s, 0.0))


def test_paper_sine_hand_values():
    ref = SineReference()
    # t = 0: at the origin, moving at (8, 10) * 0.01 m/s, no acceleration
    for got, expected in zip(ref(0.0), [(0, 0, 0), (0.08, 0.1, 0), (0, 0, 0)], strict=True):
        np.testing.assert_allclose(got, expected, atol=1e-17)
    # a quarter period, t = 50 pi: at (8, 10), at rest, acceleration -(8, 10) 1e-4
    for got, expected in zip(ref(50 * math.pi), [(8, 10, 0), (0, 0, 0), (-8e-4, -1e-3, 0)],
                             strict=True):
        np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-17)
    for got, expected in zip(ref(50.0), _sine_by_hand(50.0), strict=True):
        np.testing.assert_allclose(got, expected, rtol=1e-15)
    custom = SineReference(amplitude_x=-2.0, amplitude_y=3.0, omega=0.5)
    for got, expected in zip(custom(1.3), _sine_by_hand(1.3, -2.0, 3.0, 0.5), strict=True):
        np.testing.assert_allclose(got, expected, rtol=1e-15)


def test_circle_hand_values():
    ref = CircleReference()
    # t = 0: on the centre's +x side (0, 0), moving along +y at R w = 0.25 m/s
    for got, expected in zip(ref(0.0), [(0, 0, 0), (0, 0.25, 0), (-0.0125, 0, 0)],
                             strict=True):
        np.testing.assert_allclose(got, expected, atol=1e-17)
    # a quarter turn, t = 10 pi: at (-5, 5), velocity (-0.25, 0), acceleration (0, -0.0125)
    for got, expected in zip(ref(10 * math.pi), [(-5, 5, 0), (-0.25, 0, 0), (0, -0.0125, 0)],
                             strict=True):
        np.testing.assert_allclose(got, expected, rtol=1e-14, atol=1e-15)
    custom = CircleReference(radius=2.0, omega=0.3, center_x=1.0, center_y=-4.0)
    for got, expected in zip(custom(2.2), _circle_by_hand(2.2, 2.0, 0.3, 1.0, -4.0),
                             strict=True):
        np.testing.assert_allclose(got, expected, rtol=1e-15)


@pytest.mark.parametrize("ref", [SineReference(), CircleReference(),
                                 SineReference(amplitude_x=3.0, amplitude_y=-1.0, omega=2.0)])
@pytest.mark.parametrize("t", [0.0, 7.3, 123.4])
def test_derivatives_are_derivatives(ref, t):
    d = 1e-3
    (p_minus, v_minus, _), (_, v, a), (p_plus, v_plus, _) = ref(t - d), ref(t), ref(t + d)
    np.testing.assert_allclose((p_plus - p_minus) / (2 * d), v, rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose((v_plus - v_minus) / (2 * d), a, rtol=1e-5, atol=1e-12)


@pytest.mark.parametrize("ref", [SineReference(), CircleReference()])
def test_sample_is_the_path(ref):
    t = np.array([0.0, 1.5, 40.0, 300.0])
    np.testing.assert_allclose(ref.sample(t), [ref(ti)[0] for ti in t], rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize("t", [0.0, 0.001, 50.0, 50 * math.pi, 1000.0])
def test_kernel_reference_values(t):
    sine = K.reference_xy(K.REF_SINE, np.array([8.0, 10.0, 0.01]), t)
    (px, py, _), (vx, vy, _), (ax, ay, _) = _sine_by_hand(t)
    np.testing.assert_allclose(sine, [px, py, vx, vy, ax, ay], rtol=1e-15, atol=1e-18)
    circle = K.reference_xy(K.REF_CIRCLE, np.array([2.0, 0.3, 1.0, -4.0]), t)
    (px, py, _), (vx, vy, _), (ax, ay, _) = _circle_by_hand(t, 2.0, 0.3, 1.0, -4.0)
    np.testing.assert_allclose(circle, [px, py, vx, vy, ax, ay], rtol=1e-15, atol=1e-15)


def test_registry_and_validation():
    assert make_reference() == SineReference()
    assert make_reference("circle", radius=3.0) == CircleReference(radius=3.0)
    with pytest.raises(ConfigError, match="omega"):
        SineReference(omega=0.0)
    with pytest.raises(ConfigError, match="radius"):
        CircleReference(radius=-1.0)
