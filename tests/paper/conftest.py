"""The chapter and plot tests draw with matplotlib's Agg backend (no display), and every figure is closed after its
test, so a long run does not hold hundreds of open figures."""

import matplotlib
import pytest

matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
