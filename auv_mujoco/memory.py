"""Memory a run will need, checked before it starts: one line instead of an
out-of-memory kill halfway through.

- :func:`available_memory`: what a job may still use (``/proc/meminfo``'s MemAvailable,
  capped by the memory cgroup's room).
- :func:`check_run_memory`: one API run's estimate (:data:`RUN_ESTIMATE_BYTES_PER_STEP`
  per step, an upper bound of the measured costs in :mod:`auv_mujoco.run.plan`), refused
  with a ConfigError naming ``duration`` when it exceeds what is available.
"""

from __future__ import annotations

import os

from auv_mujoco.errors import ConfigError

__all__ = ["RUN_ESTIMATE_BYTES_PER_STEP", "available_memory", "check_run_memory",
           "format_bytes"]

# One run being simulated and returned, per step: the Result and loop arrays (240 B),
# two fractional operators' histories (2 x 170 B, the equivalent="paper" form) and the
# 6-DOF vehicle's extra (190 B) -- the measured costs of run/plan.py, summed as a bound.
RUN_ESTIMATE_BYTES_PER_STEP = 240 + 2 * 170 + 190


def _meminfo() -> dict[str, int]:
    values = {}
    with open("/proc/meminfo", encoding="ascii") as f:
        for line in f:
            name, _, rest = line.partition(":")
            words = rest.split()
            if words and words[0].isdigit():
                values[name] = int(words[0]) * (1024 if words[1:] == ["kB"] else 1)
    return values


def _cgroup_room() -> int | None:
    """What this process's memory cgroup (v2 or v1) still allows, if it is limited."""
    for limit, usage in (("memory.max", "memory.current"),
                         ("memory/memory.limit_in_bytes", "memory/memory.usage_in_bytes")):
        try:
            with open(f"/sys/fs/cgroup/{limit}") as f_limit, \
                    open(f"/sys/fs/cgroup/{usage}") as f_usage:
                cap, used = f_limit.read().strip(), f_usage.read().strip()
        except OSError:
            continue
        if cap.isdigit() and used.isdigit() and int(cap) < 2**60:
            return max(0, int(cap) - int(used))
    return None


def available_memory() -> int | None:
    """Memory [bytes] a job may still use: MemAvailable of /proc/meminfo (else MemFree +
    Buffers + Cached, else the free pages sysconf reports), capped by the memory
    cgroup's room; None where none of these can be read."""
    room = None
    try:
        info = _meminfo()
    except (OSError, ValueError):
        info = {}
    if "MemAvailable" in info:
        room = info["MemAvailable"]
    elif "MemFree" in info:
        room = info["MemFree"] + info.get("Buffers", 0) + info.get("Cached", 0)
    else:
        try:
            room = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (AttributeError, OSError, ValueError):
            room = None
    cgroup = _cgroup_room()
    if cgroup is not None:
        room = cgroup if room is None else min(room, cgroup)
    return room


def format_bytes(n: float) -> str:
    return f"{n / 2**30:.1f} GiB" if n >= 2**30 else f"{n / 2**20:.0f} MiB"


def check_run_memory(scenario, available: int | None = None) -> int:
    """The estimated memory [bytes] of one run of ``scenario``; a ConfigError naming
    ``duration`` if it exceeds ``available`` (default :func:`available_memory`;
    unknown: not checked)."""
    need = scenario.n_steps * RUN_ESTIMATE_BYTES_PER_STEP
    room = available_memory() if available is None else available
    if room is not None and need > room:
        raise ConfigError("duration", scenario.duration,
                          f"a run that fits in memory: {scenario.n_steps} steps of dt="
                          f"{scenario.dt:g} s need about {format_bytes(need)}, and "
                          f"{format_bytes(room)} is available; shorten duration or raise dt")
    return need
