"""armtraj.paper.plots.style: one look for the book's figures, sized to its text column."""

import matplotlib as mpl
import matplotlib.pyplot as plt

from armtraj.paper.plots.style import BOOK_RC, use_book_style


def test_the_style_sets_exactly_its_parameters_and_is_idempotent():
    with mpl.rc_context():
        mpl.rcParams["font.size"] = 23.0
        mpl.rcParams["lines.markersize"] = 11.0  # not the style's: left alone
        use_book_style()
        first = {k: mpl.rcParams[k] for k in BOOK_RC}
        use_book_style()
        assert {k: mpl.rcParams[k] for k in BOOK_RC} == first
        for key, value in BOOK_RC.items():
            got = mpl.rcParams[key]
            assert (list(got) == list(value)) if isinstance(value, tuple) else got == value, key
        assert mpl.rcParams["lines.markersize"] == 11.0
        # a default figure fills the book's ~750 px column at its dpi
        fig = plt.figure()
        width_px = fig.get_size_inches()[0] * fig.dpi
        plt.close(fig)
        assert 700 <= width_px <= 800
    assert mpl.rcParams["font.size"] != 23.0  # rc_context restored the caller's style
