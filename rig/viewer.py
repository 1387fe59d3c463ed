"""Where recordings go: the file, a viewer watching a run live, a web viewer served locally.

Three modes (``rig run ... --viewer MODE``, ``rig.experiments.run(..., viewer=MODE)``):

``file``
    Write ``run.rrd`` (always done, in every mode).
``live``
    Stream the run while it is solved (the new sensor rows after every chunk of the solve,
    :class:`LiveStream`) to a viewer listening on 127.0.0.1 (the port is probed first: a
    connection to nothing would block and drop the data), or to a desktop viewer started
    for it where a display exists; the finished recording follows, in the same recording.
    With no viewer and no display it says so and writes the file only.
``serve``
    Host a gRPC server and Rerun's web viewer on 127.0.0.1 (ports settable) and stream into
    it as ``live`` does; a browser opens the printed address, during the run or after it.
    The data stay served until Ctrl-C (:meth:`Session.wait`).

:func:`view` opens a finished run (a run folder or an ``.rrd`` file) the same way: a viewer
already listening, else a desktop viewer where there is a display, else the web viewer on
127.0.0.1, printing its address. Nothing binds beyond 127.0.0.1 unless ``bind`` names an
address. Viewers started here run Rerun's own binary (``rerun_cli``), not its Python
launcher, so that stopping them stops what listens (docs/engine_notes.md section 10).
Rerun is imported where a recording is sent, so that the command line reads :data:`MODES`
without it.
"""
from __future__ import annotations

import atexit
import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Callable, Mapping
from pathlib import Path
from urllib.parse import quote

import numpy as np

from models.parameters import ParameterError

MODES = ("file", "live", "serve")
LOOPBACK = "127.0.0.1"
GRPC_PORT = 9876   # Rerun's default viewer port
WEB_PORT = 9090    # Rerun's default web viewer port
APPLICATION_ID = "friction-rig"   # as rig.recording.open_recording: one blueprint space


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


# --- ports, displays, processes ----------------------------------------------------------------

def listening(host: str, port: int, timeout_s: float = 0.3) -> bool:
    """Whether something accepts TCP connections on ``host:port``."""
    with contextlib.suppress(OSError), socket.create_connection((host, port), timeout=timeout_s):
        return True
    return False


def free_port(host: str = LOOPBACK) -> int:
    """A TCP port nothing listens on at ``host`` (the system's choice)."""
    with socket.socket() as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def has_display() -> bool:
    """Whether a desktop viewer can open a window (``DISPLAY`` or ``WAYLAND_DISPLAY`` set)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def grpc_url(host: str, port: int) -> str:
    """The address a recording stream sends to."""
    return f"rerun+http://{host}:{port}/proxy"


def _connect_host(bind: str) -> str:
    return LOOPBACK if bind in ("0.0.0.0", "::", "") else bind


def rerun_executable() -> str:
    """Path of Rerun's viewer binary shipped with rerun-sdk."""
    import rerun_cli

    exe = Path(rerun_cli.__file__).parent / "rerun"
    if not exe.exists():
        raise ParameterError(f"Rerun's viewer binary is missing ({exe}); reinstall rerun-sdk")
    return str(exe)


class ViewerProcess:
    """A Rerun binary started here (desktop viewer or web server), in its own process group."""

    def __init__(self, args: list[str], host: str, port: int, what: str, keep: bool = False):
        import tempfile

        self.host, self.port, self.what, self.keep = host, port, what, keep
        # the viewer's output goes to a file removed at once: it writes on, this process reads it
        # (last_words), and nothing is left behind however either ends
        fd, log = tempfile.mkstemp(prefix="rig-viewer-", suffix=".log")
        self._log = os.open(log, os.O_RDONLY)
        try:
            self.proc = subprocess.Popen([rerun_executable(), *args], stdin=subprocess.DEVNULL,
                                         stdout=fd, stderr=fd, start_new_session=True,
                                         preexec_fn=None if keep else _die_with_parent)
        finally:
            os.close(fd)
            os.unlink(log)
        if not keep:
            atexit.register(self.stop)

    def last_words(self) -> str:
        """The last line the viewer wrote (to say why it did not come up), or ""."""
        try:
            os.lseek(self._log, 0, os.SEEK_SET)
            lines = os.read(self._log, 1 << 20).decode("utf-8", "replace").strip().splitlines()
        except OSError:
            return ""
        return " ".join(lines[-1].split())[:200] if lines else ""

    def wait_listening(self, timeout_s: float = 15.0, settle_s: float = 0.0, also: tuple[int, ...] = ()) -> bool:
        """Wait until the process listens on its port (and on the ports ``also``, which it may
        open a little later) and is still running ``settle_s`` later (a viewer that cannot open
        its window listens, then exits); False if it exits or times out."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                return False
            if all(listening(self.host, p) for p in (self.port, *also)):
                time.sleep(settle_s)
                return self.proc.poll() is None
            time.sleep(0.1)
        return False

    def stop(self) -> None:
        """Stop the process and everything it started (a desktop viewer started to stay is the
        user's: only its log is closed)."""
        with contextlib.suppress(OSError):
            os.close(self._log)
        if self.proc.poll() is None and not self.keep:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5)


def _die_with_parent() -> None:
    """In a child before it runs: have Linux stop it when this process dies, however it dies
    (a served viewer must not outlive the command that serves it)."""
    if sys.platform.startswith("linux"):
        import ctypes

        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def start_desktop_viewer(port: int, bind: str = LOOPBACK) -> ViewerProcess | None:
    """A desktop viewer listening on ``bind:port``; it stays open after this process ends
    (it is the user's window). None if it did not come up."""
    v = ViewerProcess(["--bind", bind, "--port", str(port), "--expect-data-soon"], _connect_host(bind), port,
                      "desktop viewer", keep=True)
    if v.wait_listening(settle_s=2.0):
        v.stop()   # closes its log only: the window is the user's
        return v
    v.keep = False   # it did not come up: stop what is left of it
    v.stop()
    return None


def start_web_server(grpc_port: int, web_port: int, bind: str = LOOPBACK) -> ViewerProcess:
    """Rerun's gRPC server and web viewer on ``bind`` (stopped when this process ends)."""
    v = ViewerProcess(["--serve-web", "--bind", bind, "--port", str(grpc_port), "--web-viewer-port",
                       str(web_port)], _connect_host(bind), grpc_port, "web viewer")
    if not v.wait_listening(also=(web_port,)):   # the web port opens after the data port
        words = v.last_words()
        v.stop()
        raise ParameterError(f"the web viewer did not start on {bind}:{web_port} (data port {grpc_port})"
                             + (f": {words}" if words else ""))
    return v


def web_address(host: str, web_port: int, grpc_port: int) -> str:
    """The address a browser opens: the web viewer, told where the data are."""
    return f"http://{host}:{web_port}/?url={quote(grpc_url(host, grpc_port), safe='')}"


# --- sending recordings ---------------------------------------------------------------------

def send_file(path: str | os.PathLike, url: str, recording_id: str | None = None) -> None:
    """Send the recording of an ``.rrd`` file, and the layout it opens in, to the viewer at
    ``url``. ``recording_id``: add it to that recording (the live one of a run) instead of
    the file's own. Returns when the data are handed to the viewer."""
    import rerun as rr
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    recordings = reader.recordings()
    if not recordings:
        raise ParameterError(f"{path} holds no recording")
    entry = recordings[0]
    rec = rr.RecordingStream(entry.application_id, recording_id=recording_id or entry.recording_id,
                             send_properties=False)
    rec.set_sinks(rr.GrpcSink(url))
    rr.send_chunks(reader.store(store=entry), recording=rec)
    for bp in reader.blueprints()[:1]:
        _send_blueprint_store(reader, bp, url)
    rec.flush(timeout_sec=30.0)
    rec.disconnect()


def _send_blueprint_store(reader, entry, url: str) -> None:
    """Send a file's blueprint as it is stored (rerun-sdk 0.41 has no public call that sends
    blueprint chunks; this is what ``rerun.blueprint.Blueprint.connect_grpc`` does with the
    chunks it builds itself)."""
    import rerun as rr
    import rerun_bindings as bindings
    from rerun.recording_stream import RecordingStream

    stream = RecordingStream._from_native(bindings.new_blueprint(
        application_id=entry.application_id, make_default=False, make_thread_default=False, default_enabled=True))
    rr.send_chunks(reader.store(store=entry), recording=stream)
    bindings.connect_grpc_blueprint(url, True, True, stream.to_native())
    stream.flush(timeout_sec=10.0)


class LiveStream:
    """The live hook of a rig's ``simulate(..., stream=...)``: ``stream(mbs, sensors, on_chunk)``
    returns the callback that the checked solve (:func:`rig.engine.solve`) calls after every
    chunk; it sends the sensor rows stored since the last call (``send_columns``, one
    entity per sensor under ``/live``) and then calls ``on_chunk``.

    ``labels``: sensor name -> (title, column names), which sensors to send and what their
    columns are (a rig's view module has them as ``LIVE``); default every sensor, its
    columns numbered. So that watching costs the solve little, sending waits at least
    ``min_interval_s`` of wall time between chunks and thins the rows to at most
    ``max_rate_hz`` per simulated second; the finished recording brings everything.
    """

    def __init__(self, url: str, labels: Mapping | None = None, min_interval_s: float = 0.1,
                 max_rate_hz: float = 200.0, application_id: str = APPLICATION_ID):
        import rerun as rr

        self.url, self.labels, self.min_interval_s = url, dict(labels or {}), min_interval_s
        self.max_rate_hz = max_rate_hz
        self.recording_id = str(uuid.uuid4())
        self.rec = rr.RecordingStream(application_id, recording_id=self.recording_id, send_properties=False)
        self.rec.set_sinks(rr.GrpcSink(url))
        self.rows_sent = 0

    def __call__(self, mbs, sensors: Mapping[str, int], on_chunk: Callable | None = None) -> Callable:
        chosen = {n: s for n, s in sensors.items() if not self.labels or n in self.labels}
        sent = dict.fromkeys(chosen, 0)
        self._send_layout(chosen)
        last = [-np.inf]

        def chunk_done(t: float) -> None:
            now = time.perf_counter()
            if now - last[0] >= self.min_interval_s:
                last[0] = now
                for name, sensor in chosen.items():
                    sent[name] = self._send_rows(name, np.asarray(mbs.GetSensorStoredData(sensor)), sent[name])
            if on_chunk:
                on_chunk(t)

        return chunk_done

    def _names(self, name: str, n: int) -> tuple[str, list[str]]:
        title, columns = self.labels.get(name, (name, []))
        return title, (list(columns) + [f"{name}[{i}]" for i in range(len(columns), n)])[:n]

    def _send_layout(self, sensors: Mapping) -> None:
        import rerun.blueprint as rrb

        views = [rrb.TimeSeriesView(origin=f"/live/{n}", name=f"live: {self._names(n, 0)[0]}") for n in sensors]
        self.rec.send_blueprint(rrb.Blueprint(rrb.Grid(*views), collapse_panels=True))

    def _send_rows(self, name: str, data: np.ndarray, done: int) -> int:
        import rerun as rr

        if len(data) > 1 and self.max_rate_hz:
            dt = (data[-1, 0] - data[0, 0]) / (len(data) - 1)
            step = max(1, int(np.ceil(1.0 / (self.max_rate_hz * dt)))) if dt > 0 else 1
        else:
            step = 1
        new = data[done::step]
        if not len(new):
            return done
        values = new[:, 1:]
        title, columns = self._names(name, values.shape[1])
        if len(columns) < values.shape[1]:
            values = values[:, : len(columns)]
        entity = f"/live/{name}"
        if done == 0:
            self.rec.log(entity, rr.SeriesLines(names=columns), static=True)
        self.rec.send_columns(entity, indexes=[rr.TimeColumn("time", duration=new[:, 0])],
                              columns=rr.Scalars.columns(scalars=values if values.shape[1] > 1 else values[:, 0]))
        self.rows_sent += len(new)
        return done + step * len(new)

    def close(self) -> None:
        """Hand over what is queued and disconnect (waits at most a few seconds; a viewer that
        went away loses the rest of the live rows, never the file)."""
        with contextlib.suppress(RuntimeError):
            self.rec.flush(timeout_sec=5.0)
        self.rec.disconnect()


# --- sessions -----------------------------------------------------------------------------------

class Session:
    """Where the recordings of one command go (see the module doc), decided once: :meth:`open`
    finds or starts the viewer, :meth:`stream` makes the live hook of a run, :meth:`show`
    sends a finished recording, :meth:`wait` keeps a served viewer up until Ctrl-C.

    Parameters
    ----------
    mode : {"file", "live", "serve"}
    port : int, optional
        ``live``: where the viewer listens (default 9876); ``serve``: the data port (default
        9876, or a free one if that is taken).
    web_port : int, optional
        ``serve``: the web viewer's port (default 9090, or a free one if that is taken).
    bind : str
        Address the viewers started here listen on (default 127.0.0.1).
    say : callable(str)
        Where messages go (default stderr).
    """

    def __init__(self, mode: str = "file", port: int | None = None, web_port: int | None = None,
                 bind: str = LOOPBACK, say: Callable[[str], None] = _say):
        if mode not in MODES:
            raise ParameterError(f"viewer mode {mode!r} is not one of: {', '.join(MODES)}")
        for name, p in (("port", port), ("web_port", web_port)):
            if p is not None and not (0 < int(p) < 65536):
                raise ParameterError(f"{name} = {p} is outside the allowed range 1-65535")
        self.mode, self.bind, self.say = mode, bind, say
        self.port, self.web_port = port, web_port
        self.url: str | None = None
        self.web: str | None = None
        self.server: ViewerProcess | None = None
        self._opened = False

    def open(self) -> "Session":
        """Find or start the viewer of this mode (once); say where the data go."""
        if self._opened:
            return self
        self._opened = True
        if self.bind not in (LOOPBACK, "localhost"):
            self.say(f"viewer: binding to {self.bind} as asked: other machines may reach it")
        if self.mode == "live":
            self.url = self._find_or_start_viewer(self.port or GRPC_PORT)
        elif self.mode == "serve":
            self._serve()
        return self

    def _find_or_start_viewer(self, port: int) -> str | None:
        host = _connect_host(self.bind)
        if listening(host, port):
            self.say(f"viewer: streaming to the viewer listening on {host}:{port}")
            return grpc_url(host, port)
        if has_display():
            if start_desktop_viewer(port, self.bind):
                self.say(f"viewer: started a desktop viewer on {host}:{port}")
                return grpc_url(host, port)
            self.say("viewer: the desktop viewer did not start (no window? graphics driver?); writing run.rrd "
                     "only (--viewer serve shows it in a browser)")
            return None
        self.say(f"viewer: no viewer listens on {host}:{port} and there is no display: writing run.rrd only "
                 "(start one with `rerun --bind 127.0.0.1`, or use --viewer serve, or `rig view RUN_DIR` later)")
        return None

    def _serve(self) -> None:
        host = _connect_host(self.bind)
        grpc, web = self.port or GRPC_PORT, self.web_port or WEB_PORT
        if listening(host, grpc):
            grpc = free_port(host)
            self.say(f"viewer: port {self.port or GRPC_PORT} is taken; serving the data on {grpc}")
        if listening(host, web) or web == grpc:
            web = free_port(host)
            self.say(f"viewer: port {self.web_port or WEB_PORT} is taken; serving the web viewer on {web}")
        self.server = start_web_server(grpc, web, self.bind)
        self.port, self.web_port = grpc, web
        self.url = grpc_url(host, grpc)
        self.web = web_address(host, web, grpc)
        self.say(f"viewer: open {self.web} in a browser (data on {host}:{grpc})")

    def stream(self, rig: str | None = None) -> LiveStream | None:
        """The live hook of one run (a new recording in the viewer), or None where there is
        no viewer; ``rig`` picks the sensors' labels (its view module's ``LIVE``)."""
        self.open()
        if self.url is None:
            return None
        return LiveStream(self.url, _live_labels(rig))

    def show(self, path: str | os.PathLike, stream: LiveStream | None = None) -> bool:
        """Send the finished recording ``path`` to the viewer (into ``stream``'s recording if
        given); False where there is no viewer."""
        self.open()
        if stream is not None:
            stream.close()
        if self.url is None or not Path(path).exists():
            return False
        try:
            send_file(path, self.url, stream.recording_id if stream else None)
        except RuntimeError as e:   # the viewer went away: the file is there, say so and go on
            self.say(f"viewer: the viewer at {self.url} did not take the recording ({e}); it is in {path}")
            return False
        return True

    def wait(self) -> None:
        """Keep a served viewer up until Ctrl-C (returns at once in the other modes)."""
        if self.server is None:
            return
        self.say(f"viewer: serving {self.web} until Ctrl-C")
        previous = signal.signal(signal.SIGTERM, _interrupt)
        try:
            while self.server.proc.poll() is None:
                time.sleep(0.5)
        except KeyboardInterrupt:
            pass
        finally:
            signal.signal(signal.SIGTERM, previous)
            self.close()

    def close(self) -> None:
        """Stop what this session started to serve (a desktop viewer stays: it is the user's)."""
        if self.server is not None:
            self.server.stop()
            self.server = None

    def __enter__(self) -> "Session":
        return self.open()

    def __exit__(self, *exc) -> None:
        self.close()


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def session(viewer: "str | Session | None", **kw) -> Session | None:
    """``viewer`` as a :class:`Session`: a mode name makes a new one; None and ``"file"`` none."""
    if viewer is None or viewer == "file":
        return None
    return viewer if isinstance(viewer, Session) else Session(viewer, **kw)


def _live_labels(rig: str | None) -> dict:
    from rig.rigs import views

    view = views(rig) if rig is not None else None
    return dict(getattr(view, "LIVE", {}))


# --- opening finished runs ---------------------------------------------------------------------

def recording_file(target) -> Path:
    """The ``.rrd`` of ``target``: a run folder (its ``run.rrd``), an ``.rrd`` file, or a
    :class:`rig.run.Run` / :class:`rig.study.StudyResult` (recorded into a temporary file)."""
    if hasattr(target, "to_rerun"):
        import tempfile

        return Path(target.to_rerun(Path(tempfile.mkdtemp(prefix="rig-view-")) / "run.rrd"))
    path = Path(target)
    if path.is_dir():
        rrd = path / "run.rrd"
        if not rrd.exists():
            found = sorted(p.name for p in path.iterdir() if p.suffix == ".rrd")
            if len(found) != 1:
                raise ParameterError(f"{path} holds no run.rrd" + (f" (it has: {', '.join(found)})" if found else
                                                                  ": give a run folder or an .rrd file"))
            rrd = path / found[0]
        return rrd
    if path.suffix != ".rrd" or not path.exists():
        raise ParameterError(f"{path} is neither a run folder nor an .rrd file")
    return path


#: The largest recording :func:`view` opens (bytes).
MAX_RECORDING_BYTES = 8 << 30


def _readable_recording(path: Path) -> Path:
    """``path`` if Rerun reads a recording from it; its reader's complaint otherwise."""
    import warnings

    from rerun.chunk import RrdReader

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # a damaged file is refused below, in one line
        reader = RrdReader(str(path))
        recordings = reader.recordings()
        if not recordings:
            raise ValueError("it holds no recording")
        reader.store(store=recordings[0])
    return path


def check_recording_file(path: str | os.PathLike) -> Path:
    """``path`` if it is an .rrd file Rerun reads (:func:`models.input_files.read_input`), else
    :class:`ParameterError` naming it: checked before any viewer is started or served."""
    from models.input_files import read_input

    return read_input(path, "recording", MAX_RECORDING_BYTES, _readable_recording, "a Rerun recording", as_path=True)


def view(target, web: bool = False, port: int | None = None, web_port: int | None = None,
         bind: str = LOOPBACK, say: Callable[[str], None] = _say) -> Session:
    """Open a finished run in a viewer: one listening on ``bind:port`` (default 9876) if
    there is one, else a desktop viewer started for it where a display exists, else (or with
    ``web``) the web viewer served on 127.0.0.1, its address printed. The returned session's
    :meth:`Session.wait` keeps a served viewer up until Ctrl-C, :meth:`Session.close` stops it."""
    rrd = check_recording_file(recording_file(target))
    host, p = _connect_host(bind), port or GRPC_PORT
    s = Session("live", p, web_port, bind, say)
    s._opened = True
    if not web and listening(host, p):
        s.url = grpc_url(host, p)
        say(f"viewer: sending {rrd} to the viewer listening on {host}:{p}")
    elif not web and has_display() and start_desktop_viewer(p, bind):
        s.url = grpc_url(host, p)
        say(f"viewer: opened {rrd} in a desktop viewer (listening on {host}:{p})")
    else:
        if not web:
            say("viewer: no viewer listens and no desktop viewer opened here: serving the web viewer instead")
        s = Session("serve", port if web else None, web_port, bind, say).open()
    if not s.show(rrd) and s.mode == "live" and not web:
        s = Session("serve", None, web_port, bind, say).open()
        s.show(rrd)
    return s
