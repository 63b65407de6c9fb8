"""Plotting for the book: functions take data (and an optional axes), return the figure, compute nothing.

Modules: :mod:`armtraj.plots.profiles` (position/velocity/acceleration
profiles in task and joint space) and :mod:`armtraj.plots.stick` (stick models
of the arms). Import the submodules explicitly, e.g.
``from armtraj.plots.stick import plot_stick``.
"""
