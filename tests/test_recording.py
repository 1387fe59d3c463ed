"""The recordings read back: every view's entities are there and hold the run's values
(charts mapped back to data through their axes; animations against the signals)."""
import math

import numpy as np
import pyarrow as pa
import pytest
from rerun.chunk import RrdReader

from rig import recording as rec_
from rig.recording import Chart, nice_ticks


def _column(store, entity: str, component: str):
    """(times in s or None, values) of ``entity``'s ``component``, in time order."""
    times, values = [], []
    for chunk in store.stream().filter(content=entity, components=component):
        b = chunk.to_record_batch()
        name = next((n for n in b.schema.names if n.endswith(component)), None)
        if name is None:
            continue
        values += b.column(name).to_pylist()
        if "time" in b.schema.names:
            times += list(b.column("time").cast(pa.int64()).to_numpy() / 1e9)
    if times:
        order = np.argsort(times, kind="stable")
        return np.asarray(times)[order], [values[i] for i in order]
    return None, values


def _store(path):
    return RrdReader(str(path)).store()


def _paths(store) -> set:
    return set(map(str, store.schema().entity_paths()))


def _data(chart: Chart, points) -> np.ndarray:
    """Canvas points of ``chart`` back to data coordinates (the inverse of Chart.points)."""
    p = np.asarray(points, float)
    fx, fy = p[:, 0] / chart.width, 1.0 - p[:, 1] / chart.height
    (x0, x1), (y0, y1) = chart.x_range, chart.y_range
    x = 10 ** (math.log10(x0) + fx * (math.log10(x1) - math.log10(x0))) if chart.log_x else x0 + fx * (x1 - x0)
    y = 10 ** (math.log10(y0) + fy * (math.log10(y1) - math.log10(y0))) if chart.log_y else y0 + fy * (y1 - y0)
    return np.column_stack([x, y])


def _image(store, entity: str) -> np.ndarray:
    """The (height, width) float32 image of a DepthImage entity."""
    fmt = _column(store, entity, "DepthImage:format")[1][0]
    fmt = fmt[0] if isinstance(fmt, list) else fmt
    buf = _column(store, entity, "DepthImage:buffer")[1][0]
    buf = buf[0] if isinstance(buf[0], list) else buf
    return np.frombuffer(bytes(buf), np.float32).reshape(fmt["height"], fmt["width"])


def _labels(store, entity) -> list:
    return [t for row in _column(store, entity, "Points2D:labels")[1] for t in row]


def test_nice_ticks_and_chart_mapping():
    assert nice_ticks(0.25, 50.0).tolist() == [10.0, 20.0, 30.0, 40.0, 50.0]
    assert nice_ticks(-100.0, 0.0, 4).tolist() == [-100.0, -75.0, -50.0, -25.0, 0.0]
    c = Chart((0.0, 20.0), (1e-3, 1.0), "t [s]", "a [m]", 400, 200, log_y=True)
    pts = c.points([0.0, 10.0, 20.0], [1e-3, 1e-2, 1.0])
    np.testing.assert_allclose(pts, [[0, 200], [200, 200 * 2 / 3], [400, 0]], atol=1e-3)
    np.testing.assert_allclose(_data(c, pts), [[0, 1e-3], [10, 1e-2], [20, 1.0]], rtol=1e-5)


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    from rig import experiments

    out = experiments.run("case4", duration=1.0, out=tmp_path_factory.mktemp("lab"), progress=None)
    return out.result, _store(out.folder / "run.rrd")


def test_lab_stand_recording_holds_its_views(lab):
    from rig.lab_stand import views as report

    run, store = lab
    paths = _paths(store)
    for e in ("/spectrogram/high/image", "/spectrogram/low/cursor", "/spectrum/high/record", "/spectrum/low/at_cursor",
              "/signals/speed/stuck", "/events", "/stand/block/body", "/stand/belt/marks", "/stand/k1"):
        assert e in paths, e
    # the spectrogram image is the run's spectrogram in dB (clipped to its colour range, top row = top band)
    spectra = report._observed_mm(run)[2]
    sg = spectra.low
    img = _image(store, "/spectrogram/low/image")
    hi = math.ceil(np.nanmax(sg.level_db) / 10) * 10
    np.testing.assert_allclose(img[::-1], np.clip(sg.level_db, hi - rec_.DYNAMIC_RANGE_DB, hi), atol=1e-4)
    # its axes say what they are, the colour bar its reference
    assert {"time [s]", "frequency [Hz]"} <= set(_labels(store, "/spectrogram/low/axes/titles"))
    assert "dB re 1 mm" in _labels(store, "/spectrogram/low/colorbar_labels")
    # the whole-record spectrum, read back through the chart's axes
    sp = spectra.spectrum
    keep = sp.freqs_hz <= spectra.low_hz
    chart = rec_.spectrum_chart(spectra.low_hz, rec_.spectrum_range_db(sp.level_db[keep], sg.level_db), "mm",
                                **report.SPECTRUM)
    line = np.concatenate(_column(store, "/spectrum/low/record", "LineStrips2D:strips")[1][0])
    back = _data(chart, line)
    np.testing.assert_allclose(back[:, 0], sp.freqs_hz[keep], atol=1e-3)
    np.testing.assert_allclose(back[:, 1], np.maximum(sp.level_db[keep], chart.y_range[0]), atol=1e-3)
    # the spectrum at the cursor changes with the time line: one line per spectrogram window
    t_cursor, lines = _column(store, "/spectrum/low/at_cursor", "LineStrips2D:strips")
    np.testing.assert_allclose(t_cursor, sg.times_s, atol=1e-9)
    # the stick band is the belt speed while stuck, a gap elsewhere; one event per change
    t, band = _column(store, "/signals/speed/stuck", "Scalars:scalars")
    stuck = report.stuck(run)
    at = np.searchsorted(run.time_s, t)
    band = np.array(band, float).ravel()
    np.testing.assert_allclose(run.time_s[at], t)
    np.testing.assert_array_equal(np.isfinite(band), stuck[at])
    np.testing.assert_allclose(band[stuck[at]], 1e3 * run["belt_speed_m_s"][at][stuck[at]])
    edges = np.flatnonzero(np.diff(stuck.astype(int))) + 1
    assert set(edges) | set(edges - 1) <= set(at) and len(at) < len(run.time_s) / 2   # thinned, no phase end lost
    changes = int(np.count_nonzero(np.diff(stuck.astype(int))))
    assert len(_column(store, "/events", "TextLog:text")[1]) == min(changes, 2 * rec_.MAX_EVENTS) > 0


def test_lab_stand_animation_follows_the_block(lab):
    from rig.lab_stand import views as report

    run, store = lab
    idx = rec_.frame_indices(run.time_s)
    t, moves = _column(store, "/stand/block", "Transform3D:translation")
    moves = np.array(moves).reshape(len(t), 3)
    np.testing.assert_allclose(t, run.time_s[idx])
    x = run["block_x_m"]
    np.testing.assert_allclose(moves[:, 0], report.ANIMATION_GAIN * (x - x.mean())[idx], atol=1e-9)
    # the block is red exactly while it sticks
    _, colors = _column(store, "/stand/block/body", "Boxes2D:colors")
    red = np.array([c[0] for c in colors]) == int.from_bytes(bytes(rec_.rgba(rec_.STICK_COLOR)), "big")
    np.testing.assert_array_equal(red, report.stuck(run)[idx])
    assert len(idx) < len(run.time_s) / 5   # frames, not samples


def test_stern_bearing_recording_holds_its_views(tmp_path):
    from rig.stern_bearing import views as plots
    from rig.stern_bearing.measures import steady_from
    from rig.stern_bearing.rig import simulate
    from rig.stern_bearing.study_sets import run_parameters

    run = simulate(run_parameters(), None, 30.0, release=(0.01, 0.0))
    store = _store(run.to_rerun(tmp_path / "run.rrd"))
    assert {"/phase/steady", "/phase/state", "/spectrum/record", "/mechanism/slider", "/mechanism/rubber",
            "/mechanism/k1", "/mechanism/k", "/velocity/stuck", "/events"} <= _paths(store)
    w = run.window(steady_from(run))
    chart = plots._phase_chart(w["x_m"], w["vx_m_s"], run.params["v_b"])
    orbit = _data(chart, np.concatenate(_column(store, "/phase/steady", "LineStrips2D:strips")[1][0]))
    np.testing.assert_allclose(orbit, np.column_stack([w["x_m"], w["vx_m_s"]]), atol=1e-5 * np.ptp(w["vx_m_s"]))
    assert {"x [m]", "x' [m/s]"} <= set(_labels(store, "/phase/axes/titles"))
    # the slider moves with x, its bottom on the rubber compressed by y
    idx = rec_.frame_indices(run.time_s)
    t, moves = _column(store, "/mechanism/slider", "Transform3D:translation")
    moves = np.array(moves).reshape(len(t), 3)
    np.testing.assert_allclose(t, run.time_s[idx])
    np.testing.assert_allclose(moves[:, 0], run["x_m"][idx], atol=1e-6)
    sc = plots._scene(run)
    np.testing.assert_allclose(moves[:, 1], -(sc.rubber - run["y_m"][idx]) - sc.height / 2, atol=1e-6)
    _, labels = _column(store, "/mechanism/rubber", "Boxes2D:labels")
    lost = (run["normal_force_N"] <= 0)[idx]
    assert [row[0].endswith("contact lost") for row in labels] == list(lost)


def test_lugre_recording_draws_the_bristles(tmp_path):
    from rig.lugre import animation
    from rig.lugre.rig import parameters, run_options, simulate

    run = simulate(parameters(), run_options(), duration=4.0)
    store = _store(run.to_rerun(tmp_path / "run.rrd"))
    assert {"/velocity/stuck", "/mechanism/mass", "/mechanism/bristles", "/mechanism/spring"} <= _paths(store)
    idx = rec_.frame_indices(run.time_s)
    t, strips = _column(store, "/mechanism/bristles", "LineStrips2D:strips")
    np.testing.assert_allclose(t, run.time_s[idx])
    tilt = np.array([[s[1][0] - s[0][0] for s in frame] for frame in strips])   # tip - root, each bristle
    gain = animation._gain(run, 0.25 * animation.scene(run).size)
    np.testing.assert_allclose(tilt, np.repeat((gain * run["z_m"][idx])[:, None], animation.N_BRISTLES, 1),
                               atol=1e-6 * animation.scene(run).size)
    shaft = simulate(parameters().updated(Omega=1.0), run_options(body="shaft"), duration=1.0)
    assert "/mechanism/journal/spoke" in _paths(_store(shaft.to_rerun(tmp_path / "shaft.rrd")))


def test_stability_map_and_curves_on_their_axes(tmp_path):
    from models import stern_bearing as sb
    from rig.stern_bearing import views as plots
    from rig.stern_bearing.studies import critical_curves, eigen_map
    from rig.stern_bearing.study_sets import stability_parameters

    p = stability_parameters()
    mu, F = np.linspace(0.0, 2.0, 21), np.linspace(0.25, 50.0, 11)
    lam, _ = eigen_map(p, mu, F, 5.0)
    fams = critical_curves(p, 6, 6)
    path = tmp_path / "maps.rrd"
    rec = rec_.open_recording(path)
    plots.record_stability_maps(rec, {5.0: lam}, "notes", mu=mu, F=F)
    plots.record_critical_curves(rec, fams)
    rec_.close_recording(rec)
    store = _store(path)
    np.testing.assert_allclose(_image(store, "/map/k_nl_5/image")[::-1], lam[..., 0].real, rtol=1e-5, atol=1e-6)
    assert {"mu [-]", "F [N]"} <= set(_labels(store, "/map/k_nl_5/axes/titles"))
    # each white dot marks Re lambda = 0 between two grid points: within a step of the critical mu
    dots = _data(plots._map_chart(mu, F), _column(store, "/map/k_nl_5/critical", "Points2D:positions")[1][0])
    mc = sb.critical_mu({**p, "F": dots[:, 1], "k_nl": 5.0})
    assert len(dots) == len(F) and np.all(np.abs(dots[:, 0] - mc) < mu[1] - mu[0])
    axis, x, curves = fams["fig6_mu_F_knl"]
    label, mc = next(iter(curves.items()))
    line = np.concatenate(_column(store, f"/fig6_mu_F_knl/{label.replace(' ', '').replace('=', '_')}",
                                  "LineStrips2D:strips")[1][0])
    back = _data(plots._curves_chart(axis, x, curves), line)
    np.testing.assert_allclose(back, np.column_stack([x, mc]), rtol=1e-5, atol=1e-5)


def test_lugre_study_curves_keep_their_units(tmp_path):
    from rig.lugre import views as plots

    v = np.linspace(0.0, 0.5, 50)
    curves = [(v, 0.06 + 0.1 * np.exp(-(v / 0.3) ** 2)), (v, 0.05 + 0.2 * np.exp(-(v / 0.2) ** 2))]
    path = tmp_path / "curves.rrd"
    rec = rec_.open_recording(path)
    chart = plots.plot_curves(rec, "/mu", curves, ["A", "B"], "v [m/s]", "mu [-]", rows=2)
    rec_.close_recording(rec)
    store = _store(path)
    for i, name in enumerate(("A", "B")):
        line = np.concatenate(_column(store, f"/mu/{name}", "LineStrips2D:strips")[1][0])
        np.testing.assert_allclose(_data(chart, line), np.column_stack(curves[i]), atol=1e-5)
    assert _labels(store, "/mu/legend") == ["A", "B"]
    assert {"v [m/s]", "mu [-]"} <= set(_labels(store, "/mu/axes/titles"))


def test_compare_names_runs_by_what_differs_and_records_each(tmp_path):
    from rig import cli, experiments
    from rig.compare import compare

    off = experiments.run("case3", duration=0.5, out=tmp_path, progress=None)
    on = experiments.run("case4", duration=0.5, out=tmp_path, progress=None)
    c = compare([off.folder, on.folder])
    assert c.names == ["omega_un = 0 rad/s", "omega_un = 1257 rad/s"]
    out = tmp_path / "cmp"
    assert cli.main(["compare", str(off.folder), str(on.folder), "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {"run.rrd", "overlay.png", "summary.json", "table.csv"}
    store = _store(out / "run.rrd")
    for i, run in enumerate((off.result, on.result)):
        t, x = _column(store, f"/compare/block_x1/{i}", "Scalars:scalars")
        np.testing.assert_allclose(t, run.time_s)
        np.testing.assert_allclose(np.array(x, float).ravel(), 1e3 * run["block_x_m"], rtol=1e-6)
        assert f"/rigs/{i}/block" in _paths(store)
    assert _labels(store, "/compare/spectrum/legend") == c.names
    with pytest.raises(Exception, match="one rig"):
        compare([off.folder, experiments.run("lugre-run", duration=0.2, out=tmp_path, progress=None).folder])
