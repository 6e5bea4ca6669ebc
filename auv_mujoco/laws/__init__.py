"""The laws, each written once: numba functions that Python calls too.

Every law of the model and the controllers lives here as a scalar function: the plant
laws of the two dynamics families (the planar vehicle's Eqs. 1-7 with RK4,
:mod:`.planar`; the free vehicle's 6-DOF body with quaternion attitude, :mod:`.free`),
the references (:mod:`.reference`), the Grünwald–Letnikov pending sum (:mod:`.gl`), the
FSMC / hybrid / PD laws (:mod:`.control`) and the MuJoCo applied terms of both families
(:mod:`.hydro`). The readable classes (``dynamics``, ``engines.analytic``,
``controllers``, ``reference``, ``fractional``, ``mujoco.hydrodynamics``) call them,
and the compiled loops inline them, so both paths run the same operations in the same
order. Parameters travel as named records
(:mod:`.records`); option codes come from one table (:mod:`.options`).

With numba installed the functions are compiled (``NUMBA_DISABLE_JIT=1`` runs them as
plain, debuggable Python); without it they are plain Python. Compiled code is cached on
disk under a key that covers every file of this package (:func:`.jit.source_key`), so
an edit of any law recompiles every function that inlines it.
"""
