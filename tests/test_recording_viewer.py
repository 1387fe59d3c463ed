"""Viewer sessions: live with no viewer carries on at once and writes the file; a live run
reaches a viewer on 127.0.0.1 while it is solved (read back from the viewer); serve and view
listen on 127.0.0.1 only and stop with their session."""
import os
import subprocess
import time

import pytest

from models.parameters import ParameterError
from rig import experiments, viewer
from rig.viewer import Session, free_port, listening

ICD = "/usr/lib/chromium/vk_swiftshader_icd.json"   # a software Vulkan driver for the headless viewer


@pytest.fixture(autouse=True)
def no_display(monkeypatch, tmp_path):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))   # Rerun's analytics file


def _listening_sockets(pid: int) -> set:
    psutil = pytest.importorskip("psutil")
    return {(c.laddr.ip, c.laddr.port) for c in psutil.Process(pid).net_connections(kind="inet")
            if c.status == psutil.CONN_LISTEN}


def test_live_without_a_viewer_carries_on_at_once_and_writes_the_file(tmp_path):
    said = []
    session = Session("live", port=free_port(), say=said.append)
    # "at once": well below what waiting for a viewer costs (a connection to nothing blocks
    # ~5 s, a viewer spawned without a display ~11 s; docs/engine_notes.md section 10)
    t0 = time.perf_counter()
    assert session.stream("lab-stand") is None
    assert time.perf_counter() - t0 < 2.0
    assert "no viewer listens" in said[0] and "writing run.rrd only" in said[0]
    t0 = time.perf_counter()
    out = experiments.run("case4", duration=0.5, out=tmp_path, progress=None, viewer=session)
    with_session = time.perf_counter() - t0
    assert (out.folder / "run.rrd").stat().st_size > 10_000
    t0 = time.perf_counter()
    experiments.run("case4", duration=0.5, out=tmp_path, progress=None)
    assert with_session < time.perf_counter() - t0 + 2.5


def test_serve_listens_on_loopback_only_and_stops_with_its_session(tmp_path, monkeypatch):
    import tempfile
    temp = tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temp))   # where the viewer's log went ($TMPDIR)
    grpc, web = free_port(), free_port()
    session = Session("serve", port=grpc, web_port=web, say=lambda m: None).open()
    try:
        assert list(temp.iterdir()) == []   # its log is read through an open file, never left behind
        pid = session.server.proc.pid
        sockets = _listening_sockets(pid)
        assert {p for _, p in sockets} == {grpc, web}
        assert {ip for ip, _ in sockets} == {"127.0.0.1"}
        assert session.web.startswith(f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}")
        out = experiments.run("case3", duration=0.3, out=tmp_path, progress=None, viewer=session)
        assert (out.folder / "run.rrd").exists()
    finally:
        session.close()
    assert not listening("127.0.0.1", grpc) and not listening("127.0.0.1", web)
    assert subprocess.run(["kill", "-0", str(pid)], capture_output=True).returncode != 0
    assert list(temp.iterdir()) == []


def test_view_serves_a_finished_run_where_there_is_no_display(tmp_path):
    from rig.viewer import recording_file

    out = experiments.run("case3", duration=0.3, out=tmp_path, progress=None)
    with pytest.raises(Exception, match="run folder"):
        recording_file(tmp_path / "nothing.txt")
    data = (out.folder / "run.rrd").read_bytes()
    grpc, web = free_port(), free_port()
    for name, bad in (("random.rrd", b"\x00garbage" * 100), ("truncated.rrd", data[: len(data) // 3])):
        (tmp_path / name).write_bytes(bad)   # refused in one line, before any viewer starts
        with pytest.raises(ParameterError, match=name):
            viewer.view(tmp_path / name, web=True, port=grpc, web_port=web, say=lambda m: None)
        assert not listening("127.0.0.1", grpc) and not listening("127.0.0.1", web)
    said = []
    s = viewer.view(out.folder, port=free_port(), web_port=free_port(), say=said.append)
    try:
        assert s.mode == "serve" and s.web and any("serving the web viewer" in m for m in said)
        assert {ip for ip, _ in _listening_sockets(s.server.proc.pid)} == {"127.0.0.1"}
    finally:
        s.close()


@pytest.fixture
def headless_viewer(tmp_path):
    """Rerun's viewer without a window, on a free loopback port; its client."""
    if not os.path.exists(ICD):
        pytest.skip(f"no software Vulkan driver ({ICD}) for a headless viewer")
    from rerun.experimental import ViewerClient

    port = free_port()
    env = dict(os.environ, VK_ICD_FILENAMES=ICD, LD_LIBRARY_PATH="/usr/lib/chromium")
    proc = subprocess.Popen([viewer.rerun_executable(), "--headless", "--bind", "127.0.0.1", "--port", str(port),
                             "--hide-welcome-screen", "--memory-limit", "1GB"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=env, start_new_session=True)
    try:
        for _ in range(150):
            try:
                client = ViewerClient.connect(viewer.grpc_url("127.0.0.1", port))
                client.get_state()
                break
            except Exception:
                time.sleep(0.1)
        else:
            pytest.skip("the headless viewer did not start")
        yield port, client
    finally:
        os.killpg(proc.pid, 15)
        proc.wait(10)


def _ends(client) -> dict:
    """Recording -> the end of its time line (s), as the viewer has it."""
    return {r.store_id: max((t.end for t in r.timelines if t.name == "time"), default=0) / 1e9
            for r in client.get_state().recordings}


def test_a_live_run_reaches_the_viewer_while_it_is_solved(headless_viewer, tmp_path):
    from rig.stern_bearing.rig import simulate
    from rig.stern_bearing.study_sets import run_parameters

    port, client = headless_viewer
    session = Session("live", port=port, say=lambda m: None)
    live = session.stream("stern-bearing")
    assert live is not None
    live.min_interval_s = 0.0
    duration, seen = 60.0, []

    def probe(mbs, sensors, on_chunk=None):
        send = live(mbs, sensors)

        def chunk_done(t):
            send(t)
            if not seen and t > duration / 2:   # half-way: what has the viewer got?
                live.rec.flush(timeout_sec=5.0)
                for _ in range(50):
                    ends = _ends(client)
                    if any(e > 0 for e in ends.values()):
                        break
                    time.sleep(0.1)
                seen.append((t, ends))
        return chunk_done

    run = simulate(run_parameters(), None, duration, release=(0.01, 0.0), stream=probe)
    t_half, ends = seen[0]
    end = ends.get(f"Recording:friction-rig:{live.recording_id}", 0.0)
    assert 0.0 < end <= t_half < duration   # data up to where the solve was, before it finished
    session.show(run.to_rerun(tmp_path / "run.rrd"), live)
    for _ in range(100):
        if _ends(client).get(f"Recording:friction-rig:{live.recording_id}", 0.0) >= duration - 1e-6:
            break
        time.sleep(0.1)
    schema = client.get_recording_schema()
    entities = {e.entity_path for e in schema.entities}
    assert {"/live/pos", "/live/vel", "/displacement", "/phase/steady", "/mechanism/slider"} <= entities
    assert _ends(client)[schema.store_id] == pytest.approx(duration)
    assert "phase portrait" in " ".join(v.name for v in client.get_state().views)   # the run's own layout
