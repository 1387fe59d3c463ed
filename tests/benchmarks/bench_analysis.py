"""Time the analysis functions and the paper figure on a 40 s record at 2000 Hz.

Run: /work/venv/bin/python tests/benchmarks/bench_analysis.py   (prints one line per step)
"""
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy import signal as ssig

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from rig import signals as an  # noqa: E402
from rig.figures import paper_figure  # noqa: E402
from rig.output import save_figure  # noqa: E402


def timed(label, fn, repeat=3):
    best = min(_once(fn) for _ in range(repeat))
    print(f"{label:<34s} {best * 1e3:8.1f} ms")


def _once(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    fs = 2000.0
    t = np.arange(int(40 * fs)) / fs
    rng = np.random.default_rng(0)
    y = 1.2 * ssig.sawtooth(2 * np.pi * 4.0 * t, width=0.8) + 0.01 * np.sin(2 * np.pi * 200 * t)
    y += 1e-3 * rng.normal(size=t.size)
    v = np.gradient(y, t)
    spectra = an.paper_spectra(t, y)
    print(f"record: {t.size} samples ({t[-1]:.0f} s at {fs:g} Hz)")
    timed("magnitude_spectrum_db (whole)", lambda: an.magnitude_spectrum_db(t, y))
    timed("magnitude_spectrum_db (1 s avg)", lambda: an.magnitude_spectrum_db(t, y, segment_s=1.0))
    timed("psd", lambda: an.psd(t, y))
    timed("spectrogram_db 0-1000 Hz", lambda: an.spectrogram_db(t, y, 1000.0))
    timed("spectrogram_db 0-50 Hz", lambda: an.spectrogram_db(t, y, 50.0))
    timed("dominant_frequency", lambda: an.dominant_frequency(t, y, 0.5, 50.0))
    timed("frequency_track + steps (high)",
          lambda: an.frequency_steps(*an.frequency_track(spectra.high, 1.0, 50.0)))
    timed("stick_phases", lambda: an.stick_phases(t, v, 0.05))
    timed("amplitude_range", lambda: an.amplitude_range(t, y, f_max=50.0))
    timed("line_level_db", lambda: an.line_level_db(spectra.spectrum, 200.0))
    timed("poincare_section", lambda: an.poincare_section(t, y, v))
    timed("paper_figure (build)", lambda: paper_figure(t, y, "x", "mm", "bench", spectra=spectra), 1)
    with tempfile.TemporaryDirectory() as tmp:
        timed("paper_figure + save_figure (png)",
              lambda: save_figure(paper_figure(t, y, "x", "mm", "bench"), Path(tmp) / "f.png"), 1)


if __name__ == "__main__":
    main()
