"""Smoke test of the paper-style figure: panels, labels, what is drawn, and the PNG."""
import numpy as np
import pytest

from rig import signals as an
from rig.figures import decimate_for_plot, paper_figure
from rig.output import save_figure


def stick_slip_like(duration_s=6.0, fs=2000.0):
    t = np.arange(int(duration_s * fs)) / fs
    y = 1.2 * (2 * ((4.0 * t) % 1.0) - 1) + 0.01 * np.sin(2 * np.pi * 200.0 * t)
    return t, y


def test_paper_figure_panels_and_png(tmp_path):
    t, y = stick_slip_like()
    fig = paper_figure(t, y, "block displacement", "mm", "synthetic case",
                       events=[(2.0, "exciter on")], overlay=(t, 7.2 * (1 - t / 6), "belt speed", "deg/s"))
    # time history + its twin axis, and (spectrogram, magnitude, colour bar) per band; the info is text
    assert len(fig.axes) == 8
    labels = [ax.get_ylabel() for ax in fig.axes] + [ax.get_xlabel() for ax in fig.axes]
    assert "block displacement [mm]" in labels and "belt speed [deg/s]" in labels
    assert "frequency [Hz]" in labels and "time [s]" in labels
    assert "magnitude [dB re 1 mm]" in labels and labels.count("spectrogram level [dB re 1 mm]") == 2
    images = [ax.images[0] for ax in fig.axes if ax.images]
    high = an.spectrogram_db(t, y, f_max=1000.0)
    low = an.spectrogram_db(t, y, f_max=50.0)
    assert [im.get_array().shape[:2] for im in images] == [high.level_db.shape, low.level_db.shape]
    bars = [ax._colorbar for ax in fig.axes if hasattr(ax, "_colorbar")]   # each band's colour scale
    assert np.array_equal(images[0].get_array(), bars[0].mappable.to_rgba(high.level_db, bytes=True))
    assert bars[0].mappable.norm.vmax == pytest.approx(high.level_db.max())
    spectrum_axes = [ax for ax in fig.axes if ax.get_xlabel().startswith("magnitude")]
    assert [ax.get_ylim()[1] for ax in spectrum_axes] == [1000.0, 50.0]

    path = tmp_path / "figure.png"
    save_figure(fig, path)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 50_000
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_paper_figure_without_overlay_has_no_twin_axis():
    t, y = stick_slip_like(3.0)
    fig = paper_figure(t, y, "pendulum arm", "mm", "synthetic")
    assert len(fig.axes) == 7


def test_decimate_for_plot_keeps_the_extremes():
    t = np.arange(80000) / 2000.0
    y = np.sin(2 * np.pi * 4.0 * t) + 0.1 * np.sin(2 * np.pi * 200.0 * t)
    td, yd = decimate_for_plot(t, y, max_points=2000)
    assert td.size <= 4000 + 40 and np.all(np.diff(td) >= 0)
    assert yd.max() == y.max() and yd.min() == y.min()
    assert decimate_for_plot(t[:100], y[:100])[0].size == 100
