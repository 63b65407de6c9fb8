"""One look for every figure of the book: sizes, fonts and grid readable at the book's width.

Call :func:`use_book_style` once at the top of a notebook (after importing
pyplot). The book's text column is about 750 px wide; a figure of
:data:`BOOK_RC` ``figure.figsize`` at its ``figure.dpi`` fills it without
being scaled down, so 10 pt text stays readable.
"""

from __future__ import annotations

import matplotlib as mpl

__all__ = ["BOOK_RC", "use_book_style"]

#: The rcParams :func:`use_book_style` sets.
BOOK_RC = {
    "figure.figsize": (7.5, 4.2),  # in; 750 x 420 px at 100 dpi: the book's column width
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "font.size": 10.0,
    "axes.titlesize": 11.0,
    "axes.labelsize": 10.0,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "legend.fontsize": 9.0,
    "legend.framealpha": 0.85,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linestyle": "-",
    "lines.linewidth": 1.8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.formatter.useoffset": False,  # no "+1.5e-1" offsets: axes show the values
    "figure.facecolor": "white",  # readable in the theme's dark mode too
    "savefig.facecolor": "white",
}


def use_book_style() -> None:
    """Apply :data:`BOOK_RC` to matplotlib's rcParams (idempotent).

    Examples
    --------
    >>> with mpl.rc_context():  # restores the previous style afterwards
    ...     use_book_style()
    ...     print(mpl.rcParams["figure.dpi"], mpl.rcParams["axes.grid"])
    100.0 True
    """
    mpl.rcParams.update(BOOK_RC)
