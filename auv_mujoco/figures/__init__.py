"""Paper-style figures of a study (matplotlib, Agg canvas), PNG and SVG.

``make_figures(study, directory)`` writes every figure the study's runs support:
``fig3_xy_tracking``, ``fig4_psi``, ``fig5_errors``, ``fig6_velocities``, ``fig7_noise``
(the paper's Figs. 3-7), ``control_signals``, ``engines_overlay``, ``baselines`` and,
for the 6-DOF study, ``six_dof_attitude`` and ``six_dof_errors``.
"""

from auv_mujoco.figures import extra, paper, six_dof  # noqa: F401  (register the figures)
from auv_mujoco.figures.catalog import FIGURES, make_figures, register_figure
from auv_mujoco.figures.style import envelope, save_figure

__all__ = ["FIGURES", "envelope", "make_figures", "register_figure", "save_figure"]
