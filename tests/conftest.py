"""Every figure any test saves says the unit of every axis that shows numbers
(rig.figures.axes_without_units, checked on the figure object once it is drawn): a figure
without one fails the test that saved it."""
import pytest


@pytest.fixture(autouse=True, scope="session")
def _figures_say_their_units():
    from matplotlib.figure import Figure

    from rig.figures import axes_without_units

    save = Figure.savefig

    def savefig(self, fname, *args, **kwargs):
        save(self, fname, *args, **kwargs)
        missing = axes_without_units(self)
        if missing:
            raise AssertionError(f"{fname}: " + "; ".join(missing))

    Figure.savefig = savefig
    yield
    Figure.savefig = save
