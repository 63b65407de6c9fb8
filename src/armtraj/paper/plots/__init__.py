"""Plotting for the book: functions take data (and an optional axes), return the figure, compute nothing.

Modules: :mod:`armtraj.paper.plots.profiles` (position/velocity/acceleration
profiles in task and joint space), :mod:`armtraj.paper.plots.stick` (stick models
of the arms), :mod:`armtraj.paper.plots.animate` (the stick models as JavaScript
animations that play offline) and :mod:`armtraj.paper.plots.style` (one figure style
for the book, :func:`~armtraj.paper.plots.style.use_book_style`); :mod:`armtraj.paper.plots.beyond`
holds the figures of the "Beyond the paper" chapter. Import the
submodules explicitly, e.g.
``from armtraj.paper.plots.stick import plot_stick``.
"""
