"""Grünwald–Letnikov weights (paper Eqs. 30-31; docs/readings.md)."""

from __future__ import annotations

import numpy as np

from auv_mujoco.validation import check_int, check_range

__all__ = ["check_order", "gl_weights"]

MAX_ORDER = 2.0


def check_order(mu: float, field: str = "mu") -> float:
    """Fractional order, validated in (0, 2)."""
    return check_range(field, mu, 0.0, MAX_ORDER)


def gl_weights(mu: float, n: int) -> np.ndarray:
    """First ``n`` weights ``w_j = (-1)^j binom(mu, j)``.

    Computed by the recursion ``w_0 = 1, w_j = w_{j-1} (1 - (mu + 1) / j)``, which is
    the generalized binomial coefficient (the paper's integer ``binom(n, r)`` is a typo).
    ``mu`` may be any real here (the controller also needs ``mu + 1`` and ``mu - 1``).
    """
    n = check_int("n", n, minimum=1)
    j = np.arange(1, n, dtype=float)
    w = np.empty(n)
    w[0] = 1.0
    w[1:] = np.cumprod(1.0 - (mu + 1.0) / j)
    return w
