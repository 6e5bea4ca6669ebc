"""Grünwald–Letnikov fractional derivative (paper Eqs. 30-31; docs/readings.md)."""

from auv_mujoco.fractional.batch import grunwald_letnikov
from auv_mujoco.fractional.fast import FastGL, window_error_bound
from auv_mujoco.fractional.streaming import GLStream
from auv_mujoco.fractional.weights import check_order, gl_weights

__all__ = [
    "FastGL",
    "GLStream",
    "check_order",
    "gl_weights",
    "grunwald_letnikov",
    "window_error_bound",
]
