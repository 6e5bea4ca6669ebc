"""Seeded random draws of a sweep: Monte Carlo over seeds, noise and parameter error.

Draw ``i`` of :class:`RandomDraws` takes, from ``numpy.random.default_rng(seed)`` in
this order: a disturbance seed (uniform integer in [0, 2^31)), a noise sigma
log-uniform in ``noise = (lo, hi)`` [N], and for each field of ``perturb`` (sorted by
name) a relative plant change uniform in ``[-r, r]`` (Eq. 8). The same ``seed`` gives
the same draws on every machine (PCG64 is a stable stream).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from auv_mujoco.errors import ConfigError
from auv_mujoco.params import AUVParams
from auv_mujoco.scenario import Scenario
from auv_mujoco.validation import check_finite, check_int, check_range

__all__ = ["Draw", "RandomDraws"]

SEED_SPAN = 2**31


@dataclasses.dataclass(frozen=True)
class Draw:
    """One random sample: disturbance ``seed``, ``noise_std`` [N] and ``perturbation``."""

    seed: int
    noise_std: float
    perturbation: tuple[tuple[str, float], ...]


@dataclasses.dataclass(frozen=True)
class RandomDraws:
    """``draws`` samples from generator ``seed``: sigma log-uniform in ``noise``
    (lo, hi) [N] with 0 < lo <= hi, and per field of ``perturb`` a relative change
    uniform in [-r, r] with 0 <= r < 1."""

    draws: int
    seed: int = 0
    noise: tuple[float, float] = (0.1, 100.0)
    perturb: tuple[tuple[str, float], ...] = ()

    def __post_init__(self):
        set_ = object.__setattr__
        p = "sweep.random."
        set_(self, "draws", check_int(p + "draws", self.draws, minimum=1))
        set_(self, "seed", check_int(p + "seed", self.seed, minimum=0))
        noise = self.noise
        if isinstance(noise, (str, bytes, dict)) or not hasattr(noise, "__len__") \
                or len(noise) != 2:
            raise ConfigError(p + "noise", noise, "a range [lo, hi] of sigma [N]")
        lo = check_range(p + "noise[0]", noise[0], 0.0, math.inf)
        hi = check_finite(p + "noise[1]", noise[1])
        if hi < lo:
            raise ConfigError(p + "noise[1]", noise[1], f">= noise[0] ({lo:g})")
        for i, end in enumerate((lo, hi)):  # every draw lies in [lo, hi]: both ends run
            try:
                Scenario(noise_std=end)
            except ConfigError as exc:
                raise ConfigError(p + f"noise[{i}]", end, exc.expected) from None
        set_(self, "noise", (lo, hi))
        if isinstance(self.perturb, dict):
            items = list(self.perturb.items())
        elif isinstance(self.perturb, (list, tuple)) and all(
                isinstance(pair, (list, tuple)) and len(pair) == 2 for pair in self.perturb):
            items = [tuple(pair) for pair in self.perturb]
        else:
            raise ConfigError(p + "perturb", self.perturb, "a table {field = r, ...}")
        names = AUVParams.__dataclass_fields__
        ranges = []
        for name, r in sorted(items, key=lambda item: str(item[0])):
            if not isinstance(name, str) or name not in names:
                raise ConfigError(p + f"perturb.{name}", r,
                                  "a field of AUVParams: " + ", ".join(names))
            ranges.append((name, check_range(p + f"perturb.{name}", r, 0.0, 1.0,
                                             lo_open=False)))
        set_(self, "perturb", tuple(ranges))

    def sample(self) -> list[Draw]:
        """The ``draws`` samples, in order (see the module docstring)."""
        rng = np.random.default_rng(self.seed)
        log_lo, log_hi = math.log(self.noise[0]), math.log(self.noise[1])
        out = []
        for _ in range(self.draws):
            seed = int(rng.integers(0, SEED_SPAN))
            sigma = float(math.exp(rng.uniform(log_lo, log_hi)))
            if self.noise[0] == self.noise[1]:
                sigma = self.noise[0]  # exp(log(x)) may be 1 ulp off x
            pert = tuple((name, float(rng.uniform(-r, r))) for name, r in self.perturb)
            out.append(Draw(seed, sigma, pert))
        return out
