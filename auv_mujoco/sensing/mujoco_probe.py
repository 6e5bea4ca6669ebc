"""What MuJoCo's own sensors do with ``noise``, ``interval`` and ``delay``: the evidence
for keeping one sensor model for both engines (docs/sensors.md).

``python -m auv_mujoco.sensing.mujoco_probe`` builds a body sliding at 1 m/s from
x = 1 m (dt = 1 ms, RK4, as our engines step) with ``framepos`` sensors carrying those
attributes, reads ``sensordata`` after ``mj_forward`` at each step, and prints what
they give against the state ``qpos``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["XML", "main", "probe"]

XML = """<mujoco><option timestep="0.001" integrator="RK4" gravity="0 0 0"/>
<worldbody><body><joint type="slide" axis="1 0 0"/><geom size="0.1" mass="1"/>
<site name="s"/></body></worldbody>
<sensor>
<framepos objtype="site" objname="s" noise="0.5"/>
<framepos objtype="site" objname="s" nsample="2" interval="0.5"/>
<framepos objtype="site" objname="s" nsample="300" delay="0.2"/>
<framepos objtype="site" objname="s" nsample="300" interval="0.5" delay="0.2"/>
<framepos objtype="site" objname="s" nsample="2" interval="0.3333333"/>
</sensor></mujoco>"""


def probe(n_steps: int = 1500) -> dict:
    """The facts docs/sensors.md cites, measured on the installed MuJoCo."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    d.qpos[0], d.qvel[0] = 1.0, 1.0
    rows = []
    for _ in range(n_steps):
        mujoco.mj_forward(m, d)
        rows.append((d.qpos[0], *d.sensordata[[0, 3, 6, 9, 12]]))
        mujoco.mj_step(m, d)
    q, noisy, periodic, delayed, both, third = np.array(rows).T
    mujoco.mj_step(m, d)
    changes = {name: (np.flatnonzero(np.diff(a)) + 1).tolist()
               for name, a in (("interval 0.5 s", periodic), ("interval 0.5 s, delay 0.2 s",
                                                              both),
                               ("interval 1/3 s", third))}
    return {
        "mujoco": mujoco.__version__,
        "noise=0.5: largest |sensordata - qpos|": float(np.abs(noisy - q).max()),
        "delay 0.2 s: value over the first 200 steps": sorted(set(delayed[:200].tolist())),
        "delay 0.2 s: largest |reading[n] - qpos[n-200]|": float(
            np.abs(delayed[200:] - q[:-200]).max()),
        "steps where the reading changes": {k: v[:4] for k, v in changes.items()},
        "sensordata after mj_step minus qpos [m]": float(d.sensordata[0] - d.qpos[0]),
    }


def main() -> int:
    for key, value in probe().items():
        print(f"{key}: {value}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
