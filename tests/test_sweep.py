"""rig.sweep: the local cluster and a scheduler give the serial rows, resume skips stored
points, a kill -9 of the sweep or of a worker loses nothing, errors are recorded and retried,
progress is reported, a store of another sweep or in use is refused.

The local cluster is started once for this module (rig.sweep keeps it for the process)."""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from rig.sweep import LOOPBACK_HTTP, StoreBusy, StoreMismatch, SweepProgress, grid, read_store, run_sweep
from rig.sweep_store import store_path, study_store

HERE, TOP = str(Path(__file__).parent), str(Path(__file__).parents[1])


def damped_peak(point):
    """A cheap deterministic function of two parameters with a list result."""
    a, b = point["a"], point["b"]
    return {"y": math.exp(-a) * math.cos(b), "series": [a * k + b for k in range(3)]}


def fails_at_two(point):
    if point["a"] == 2:
        raise ValueError("a = 2 is not allowed here")
    return {"y": point["a"] ** 2}


def interrupted_after(point):
    """Stands for Ctrl-C arriving while point a = 3 runs."""
    if point["a"] >= 3:
        raise KeyboardInterrupt
    return {"y": 10 * point["a"]}


def plain_square(point):
    return {"y": point["a"] ** 2}


def slow_square(point):
    time.sleep(0.1)
    return {"y": point["a"] ** 2}


def kills_its_worker_once(point):
    """Point a = 3 kills (-9) the worker running it the first time: the sweep must rerun it."""
    marker = Path(point["marker"])
    if point["a"] == 3 and not marker.exists():
        marker.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return {"y": point["a"] ** 2, "pid": os.getpid()}


def imports_once(point):
    """Which worker ran the point, and whether it imported ``rig.signals`` for it (no earlier
    task of this worker had): the stand-in for the rig a real point imports."""
    fresh = "rig.signals" not in sys.modules
    import rig.signals  # noqa: F401
    return {"pid": os.getpid(), "fresh": fresh}


def test_grid_order_and_plain_values():
    pts = grid(model=[0, 1], k1=np.linspace(83.0, 84.0, 3))
    assert len(pts) == 6
    assert pts[0] == {"model": 0, "k1": 83.0} and pts[-1] == {"model": 1, "k1": 84.0}
    assert type(pts[1]["k1"]) is float and pts[1]["k1"] == 83.5


def test_local_cluster_matches_serial(tmp_path):
    pts = grid(a=[0.0, 0.5, 1.0, 1.5], b=[0.0, 1.0])
    serial = run_sweep(damped_peak, pts, tmp_path / "serial", workers=1, progress=None)
    par = run_sweep(damped_peak, pts, tmp_path / "par", workers=2, progress=None)
    assert par.results == serial.results
    assert serial.results[3] == damped_peak(pts[3])
    assert par.computed == len(pts) and par.resumed == 0 and not par.failed
    table = par.to_arrow()
    assert table.num_rows == 8 and set(table.column_names) >= {"a", "b", "y", "series", "error", "wall_s"}
    assert table.column("series").to_pylist()[5] == damped_peak(pts[5])["series"]
    from rig import sweep  # the embedded cluster: scheduler, workers and their nannies on loopback only
    info = sweep._LOCAL["client"].scheduler_info()
    addresses = [sweep._LOCAL["cluster"].scheduler_address, *info["workers"],
                 *(w["nanny"] for w in info["workers"].values())]
    assert len(addresses) == 5 and all(a.startswith("tcp://127.0.0.1:") for a in addresses), addresses
    # the rows read back from the store (what a resumed sweep returns) are the same
    again = run_sweep(damped_peak, pts, tmp_path / "par", workers=2, progress=None)
    assert again.resumed == len(pts) and again.computed == 0 and again.results == serial.results


def test_workers_keep_their_imports(tmp_path):
    """A worker imports what a point needs once, for its first point, not for every point (the
    workers live as long as the process's cluster)."""
    res = run_sweep(imports_once, grid(a=list(range(8))), tmp_path / "store", workers=2, progress=None)
    rows = res.rows()
    assert len({r["pid"] for r in rows}) <= 2 and all(r["pid"] != os.getpid() for r in rows)
    for pid in {r["pid"] for r in rows}:
        assert sum(r["fresh"] for r in rows if r["pid"] == pid) <= 1, rows


def test_interrupted_sweep_resumes_without_redoing_points(tmp_path):
    ck = tmp_path / "store"
    pts = grid(a=[0, 1, 2, 3, 4])
    with pytest.raises(KeyboardInterrupt):
        run_sweep(interrupted_after, pts, ck, workers=1, progress=None)
    kept = read_store(ck)
    assert sorted(r["point"]["a"] for r in kept.values()) == [0, 1, 2]
    # the "fixed" function: points 0..2 come from the store, only 3 and 4 are computed
    res = run_sweep(plain_square, pts, ck, workers=1, progress=None)
    assert res.resumed == 3 and res.computed == 2
    assert [r["y"] for r in res.results] == [0, 10, 20, 9, 16]


def test_interrupt_in_parallel_keeps_finished_points(tmp_path):
    ck = tmp_path / "store"
    pts = grid(a=[0, 1, 2, 3, 4, 5])
    with pytest.raises(KeyboardInterrupt):
        run_sweep(interrupted_after, pts, ck, workers=2, progress=None)
    kept = {r["point"]["a"] for r in read_store(ck).values()}
    assert kept <= {0, 1, 2} and 3 not in kept
    res = run_sweep(plain_square, pts, ck, workers=2, progress=None)
    assert res.resumed == len(kept) and res.computed == len(pts) - len(kept)


def test_cut_writes_are_ignored_and_parts_are_packed(tmp_path, monkeypatch):
    import rig.sweep_store
    store = tmp_path / "store"
    run_sweep(plain_square, grid(a=[1, 2]), store, workers=1, progress=None)
    (store / "parts" / ".tmp-cut").write_bytes(b"PAR1 cut short by a kill")  # a write cut by kill -9
    (store / "parts" / "0000.parquet").write_bytes(b"not parquet")  # unreadable: no point of it is kept
    monkeypatch.setattr(rig.sweep_store.Store.pack, "__defaults__", (2,))
    res = run_sweep(plain_square, grid(a=[1, 2, 3]), store, workers=1, progress=None)
    assert res.resumed == 2 and res.computed == 1 and res.results[2] == {"y": 9}
    # packed when it started (3 parts > 2; the unreadable one dropped), then the new point's part
    assert len(list(store.glob("packed-*.parquet"))) == 1 and len(list((store / "parts").iterdir())) == 1
    assert sorted(r["point"]["a"] for r in read_store(store).values()) == [1, 2, 3]


def test_error_in_one_point_is_recorded_and_retried(tmp_path):
    ck = tmp_path / "store"
    res = run_sweep(fails_at_two, grid(a=[1, 2, 3]), ck, workers=2, progress=None)
    assert res.failed == [1]
    assert "ValueError: a = 2 is not allowed here" in res.errors[1]
    assert res.results[0] == {"y": 1} and res.results[2] == {"y": 9}
    assert res.to_arrow().column("error").to_pylist()[1] == res.errors[1]
    assert [r["error"] is None for r in read_store(ck).values()].count(False) == 1
    again = run_sweep(plain_square, grid(a=[1, 2, 3]), ck, workers=1, progress=None)
    assert again.computed == 1 and again.results[1] == {"y": 4} and not again.failed
    assert all(r["error"] is None for r in read_store(ck).values())  # the retry replaced the failure


def test_progress_is_reported(tmp_path, capsys):
    seen = []
    run_sweep(plain_square, grid(a=[1, 2]), tmp_path / "store", workers=1, progress=None)
    run_sweep(plain_square, grid(a=[1, 2, 3, 4]), tmp_path / "store", workers=1, progress=seen.append)
    assert [s.done for s in seen] == [2, 3, 4] and all(s.resumed == 2 for s in seen)
    assert all(s.total == 4 for s in seen) and seen[-1].fraction == 1.0
    assert seen[-1].rate_per_s == pytest.approx(2 / seen[-1].elapsed_s)  # this run's points only
    assert seen[-1].eta_s == 0.0 and seen[-1].left == 0
    assert "4/4 points" in str(seen[-1]) and "2 from the store" in str(seen[-1])
    run_sweep(plain_square, grid(a=[5, 6]), tmp_path / "store2", workers=1)  # default: stderr
    err = capsys.readouterr().err
    assert "2/2" in err and "0 failed, 0 left" in err and "ETA 0:00" in err
    run_sweep(plain_square, grid(a=[5, 6]), tmp_path / "store2", workers=1)
    assert "2 of 2 points from the store" in capsys.readouterr().err
    assert str(SweepProgress(0, 5, 0, 0, 1.0)).endswith("ETA ?")
    assert "2 failed, 3 left" in str(SweepProgress(2, 5, 2, 2, 1.0))


def test_store_of_another_context_or_a_file_is_refused(tmp_path):
    ck = tmp_path / "store"
    run_sweep(plain_square, grid(a=[1]), ck, workers=1, progress=None, context={"duration": 40})
    with pytest.raises(StoreMismatch, match="another context"):
        run_sweep(plain_square, grid(a=[1]), ck, workers=1, progress=None, context={"duration": 10})
    old = tmp_path / "old.jsonl"
    old.write_text("{}\n")
    with pytest.raises(StoreMismatch, match="is a file"):
        run_sweep(plain_square, grid(a=[1]), old, workers=1, progress=None)
    assert old.read_text() == "{}\n"


def test_a_store_is_named_by_its_name_context_and_version(tmp_path):
    ctx = {"k1": 85.0, "duration_s": 40.0, "options": {"model": "full"}}
    one = store_path(tmp_path, "fig4", ctx, 1)
    assert one.parent == tmp_path and one.name.startswith("fig4-") and one.suffix == ".sweep"
    # the same context (numpy or not, keys in any order) names the same store; any change another
    assert store_path(tmp_path, "fig4", {"options": {"model": "full"}, "duration_s": 40.0, "k1": np.float64(85)},
                      1) == one
    others = [store_path(tmp_path, "fig4", ctx, 2), store_path(tmp_path, "fig4", {**ctx, "k1": 85.001}, 1),
              store_path(tmp_path, "fig4b", ctx, 1)]
    assert len({one, *others}) == 4
    # a study resumes from its store in the cache; keep=False removes it (and the emptied cache) when done
    cache = tmp_path / "cache"
    with study_store(cache, "s", ctx, 1) as path:
        first = run_sweep(plain_square, grid(a=[1, 2]), path, workers=1, progress=None, context=ctx)
    with study_store(cache, "s", ctx, 1, keep=False) as again_path:
        again = run_sweep(plain_square, grid(a=[1, 2, 3]), again_path, workers=1, progress=None, context=ctx)
    assert again_path == path and again.resumed == 2 and again.computed == 1 and again.results[:2] == first.results
    assert not cache.exists()
    # a study stopped by an error keeps its store for the next run, even with keep=False
    with pytest.raises(RuntimeError), study_store(cache, "s", ctx, 1, keep=False) as path:
        run_sweep(plain_square, grid(a=[1]), path, workers=1, progress=None, context=ctx)
        raise RuntimeError("stopped")
    assert read_store(path)
    # no cache: a temporary store, gone afterwards
    with study_store(None, "s", ctx, 1) as tmp_store:
        run_sweep(plain_square, grid(a=[1]), tmp_store, workers=1, progress=None)
        assert tmp_store.is_dir()
    assert not tmp_store.parent.exists()


def test_duplicate_points_are_evaluated_once(tmp_path):
    res = run_sweep(plain_square, [{"a": 2}, {"a": 3}, {"a": 2}], tmp_path / "store", workers=1, progress=None)
    assert res.computed == 2 and [r["y"] for r in res.results] == [4, 9, 4]


def test_kill_9_of_a_worker_and_the_sweep_still_finishes(tmp_path):
    marker = tmp_path / "killed"
    pts = grid(a=range(8), marker=[str(marker)])
    res = run_sweep(kills_its_worker_once, pts, tmp_path / "store", workers=2, progress=None)
    assert marker.exists(), "no worker was killed"
    assert not res.failed and [r["y"] for r in res.results] == [a * a for a in range(8)]
    assert res.results[3]["pid"] != int(marker.read_text())  # rerun on another (or a restarted) worker


# --- sweeps in a process of their own: kill -9, Ctrl-C, a remote scheduler -----------------------

def _sweep_process(store, n, workers):
    """A sweep of ``n`` slow points in a new session (a process group, as in a terminal)."""
    code = (f"import sys; sys.path[:0] = [{HERE!r}, {TOP!r}]\n"
            "from test_sweep import slow_square\nfrom rig.sweep import grid, run_sweep\n"
            "if __name__ == '__main__':\n"
            f"    run_sweep(slow_square, grid(a=range({n})), {str(store)!r}, workers={workers}, progress=None)\n")
    # a process that ignores SIGINT (a pytest-xdist worker can) passes that on to its children:
    # restore the terminal's default, so that Python turns Ctrl-C into KeyboardInterrupt
    return subprocess.Popen([sys.executable, "-c", code], start_new_session=True, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _wait_for_points(proc, store, count, timeout_s=180.0):  # a loaded machine starts slowly
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not ((store / "parts").exists() and len(read_store(store)) >= count):
        time.sleep(0.1)
    assert proc.poll() is None, f"the sweep ended before it could be stopped: {proc.stderr.read()}"


def test_kill_9_of_the_sweep_resumes_every_point_exactly_once(tmp_path):
    """kill -9 of the sweep: the store keeps whole points only; a second sweep into the store
    while it runs is refused; the rerun computes exactly the missing points."""
    store, n = tmp_path / "store", 400
    proc = _sweep_process(store, n, workers=1)
    try:
        _wait_for_points(proc, store, 4)
        with pytest.raises(StoreBusy, match=rf"in use by another sweep \(pid {proc.pid}\)"):
            run_sweep(plain_square, grid(a=range(n)), store, workers=1, progress=None)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate(timeout=20)
    kept = read_store(store)
    assert 4 <= len(kept) < n and all(r["error"] is None for r in kept.values())
    res = run_sweep(plain_square, grid(a=range(n)), store, workers=1, progress=None)
    assert res.resumed == len(kept) and res.computed == n - len(kept)
    assert [r["y"] for r in res.results] == [a * a for a in range(n)]
    assert sorted(r["point"]["a"] for r in read_store(store).values()) == list(range(n))


def test_ctrl_c_stops_the_sweep_and_keeps_results(tmp_path):
    """A real SIGINT to the whole process group (as a terminal sends it): the sweep on its
    local cluster stops, the store keeps what is done, a rerun completes the rest."""
    store, n = tmp_path / "store", 600  # 30 s of work on 2 workers: far more than the wait below
    proc = _sweep_process(store, n, workers=2)
    _wait_for_points(proc, store, 4)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=90)
    assert proc.returncode != 0 and "KeyboardInterrupt" in err
    assert "run the same sweep again to resume" in err
    kept = len(read_store(store))
    assert 4 <= kept < n
    res = run_sweep(plain_square, grid(a=range(n)), store, workers=1, progress=None)
    assert res.resumed == kept and res.computed == n - kept
    assert [r["y"] for r in res.results] == [a * a for a in range(n)]


def test_remote_scheduler_matches_serial(tmp_path):
    """A scheduler started here on 127.0.0.1 (with one in-process worker, the cheapest kind),
    reached by its address as a remote one is, gives the rows of the serial sweep."""
    from distributed import LocalCluster
    pts = grid(a=[0.0, 0.5, 1.0], b=[0.0, 1.0])
    serial = run_sweep(damped_peak, pts, tmp_path / "serial", workers=1, progress=None)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", host="127.0.0.1",
                      dashboard_address=None, scheduler_kwargs=LOOPBACK_HTTP) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        remote = run_sweep(damped_peak, pts, tmp_path / "remote", progress=None, scheduler=cluster.scheduler_address)
        from rig import sweep
        sweep.use_scheduler(cluster.scheduler_address)   # probed (it answers), then used by every later sweep
        try:
            later = run_sweep(damped_peak, pts, tmp_path / "later", progress=None)
        finally:
            sweep.use_scheduler(None)
    assert remote.computed == len(pts) and remote.results == serial.results == later.results


def test_a_scheduler_address_is_checked_and_used_by_every_later_sweep(tmp_path, monkeypatch):
    from models.parameters import ParameterError
    from rig import sweep

    for bad in ("localhost:8786", "tcp://host", "tcp://h:0", "tcp://h:99999", "http://h:1"):
        with pytest.raises(ParameterError, match="scheduler"):
            sweep.use_scheduler(bad)
    with pytest.raises(ParameterError, match="nothing answers there"):   # probed at once, before any point
        sweep.use_scheduler("tcp://127.0.0.1:9")  # nothing listens on the discard port
    assert sweep._SCHEDULER["address"] is None
    import socket
    monkeypatch.setattr(sweep, "PROBE_TIMEOUT_S", 0.5)
    with socket.socket() as listener:   # a port that accepts but says nothing: Dask's client would wait forever
        listener.bind(("127.0.0.1", 0))
        listener.listen()
        with pytest.raises(ParameterError, match="no Dask handshake"):
            sweep.use_scheduler(f"tcp://127.0.0.1:{listener.getsockname()[1]}")
    assert sweep._SCHEDULER["address"] is None
