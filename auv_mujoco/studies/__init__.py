"""Studies that use the simulator and the plant: they sit above both and are never
imported by them.

- ``comparison``: the analytic model against the MuJoCo vehicle (open and closed loop);
  ``python -m auv_mujoco.studies.comparison`` prints the agreement table.
- ``fluid``: MuJoCo's own fluid forces measured on the vehicle (apparent inertia, drag).
- ``calibration``: the least-squares fit of MuJoCo's fluid hull to Table 1's damping.
- ``fluid_table``: the fluid-vs-Table 1 table built from the three above;
  ``python -m auv_mujoco.studies.fluid_table`` prints it.
"""
