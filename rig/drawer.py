"""A helper process that draws a run's figure and recording, its libraries loaded while the
run solves.

A run's ``figure.png`` and ``run.rrd`` need matplotlib, Rerun and pandas (which pyarrow loads
to read and hand over arrays): 1.3-1.7 s of CPU to import and to load the fonts, which a
fresh ``rig run`` would otherwise pay after its solve. ``rig run`` therefore starts a
:class:`Drawer` before it solves: a helper process imports those libraries on another core
while Exudyn integrates (Exudyn holds Python's lock during a solve, so a thread could not),
then waits. Once the run has written ``signals.parquet`` and ``summary.json``, the helper
reads the run back (:meth:`rig.run.Run.load`) and writes both files with the functions a run
uses itself (:meth:`rig.run.Run.plot`, :meth:`rig.run.Run.to_rerun`): on Linux the figure in a
fork of itself while it writes the recording (the run waits on both cores then), elsewhere
one after the other. The run waits for it before its folder is committed. A file the helper
could not write, for any reason, the run draws itself: the files are the same, only the wait
is longer (``tests/test_drawer.py`` compares them).

The helper pays off only on a machine with a second core, in a process that has not loaded
matplotlib yet (:func:`worth_it`), for a run whose signals fit twice in memory (above
:data:`rig.run.DRAW_ASIDE_MAX_BYTES` the run draws itself); it listens on nothing but its
standard input.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

#: The project's root, handed to the helper so it imports this very ``rig``.
_ROOT = str(Path(__file__).resolve().parents[1])


def worth_it() -> bool:
    """A helper pays off: two cores or more for this process, matplotlib not loaded in it."""
    from rig.sweep import default_workers  # the cores this process may use (a run has it loaded)

    return default_workers() >= 2 and "matplotlib" not in sys.modules


#: The parts the helper draws, and the name of each one's file.
PARTS = {"figure": "figure.png", "recording": "run.rrd"}


class Drawer:
    """The helper process for one run of the rig ``rig_name`` (:mod:`rig.drawer`)."""

    def __init__(self, rig_name: str):
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [_ROOT, os.environ.get("PYTHONPATH")])),
               "OPENBLAS_NUM_THREADS": "1"}   # no idle BLAS threads when the helper forks
        # a session of its own: Ctrl-C goes to the run, which ends the helper and its fork
        # "--for PID" names the run it serves (in `ps`; the tests look for leftovers by it)
        self.proc = subprocess.Popen([sys.executable, "-m", "rig.drawer", rig_name, f"--for={os.getpid()}"],
                                     stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                                     start_new_session=True)
        self.failures: dict[str, str] = {}

    def draw(self, folder: str | os.PathLike) -> list[str]:
        """Have the helper write the parts of the run saved in ``folder``; the parts it could
        not write (each one's reason in :attr:`failures`)."""
        try:
            out, err = self.proc.communicate(json.dumps({"folder": str(folder)}) + "\n")
        except OSError as e:   # it ended before reading (a broken pipe)
            out, err = "", f"the helper ended early ({e})"
        lines = out.splitlines()
        drawn = {line.split()[1] for line in lines if line.startswith("drawn ")}
        why = "; ".join(line for line in lines if not line.startswith("drawn ")) or \
            (err.strip().splitlines() or [f"exit {self.proc.returncode}"])[-1]
        self.failures = {part: why[:300] for part in PARTS if part not in drawn}
        return list(self.failures)

    def close(self) -> None:
        """End the helper and its fork (a run that needs no drawing, or one interrupted)."""
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except (AttributeError, OSError):   # no process groups (Windows), or gone already
                self.proc.kill()
            self.proc.wait()
        for stream in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
            if stream and not stream.closed:
                stream.close()


def _prepare(rig_name: str) -> None:
    """Import what drawing a run of ``rig_name`` needs, and draw a small figure with the kinds
    of text, lines and images a run's figure has (the first figure of a process loads fonts
    and caches: measured 0.45 s for the case figure after a bare start, 0.37 s after this)."""
    import io

    import numpy as np
    import pandas  # noqa: F401  (pyarrow loads it to read the signals)
    import pyarrow.parquet  # noqa: F401

    from rig import recording  # noqa: F401
    from rig.figures import new_figure
    from rig.rigs import views

    views(rig_name)
    fig, axes = new_figure(2, 2, width=6.0, height=4.0)
    for ax in axes.flat:
        ax.plot(np.arange(10.0), np.arange(10.0))
        ax.set(title="(a) warm", xlabel="time [s]", ylabel="frequency [Hz]")
        ax.text(0.5, 0.5, "text", fontsize=8)
    fig.colorbar(axes[1, 0].imshow(np.eye(8), aspect="auto"), ax=axes[1, 1])
    axes[0, 1].pcolormesh(np.eye(4))
    fig.suptitle("title")
    fig.savefig(io.BytesIO(), format="png", dpi=40)


def _draw(folder: Path, part: str) -> None:
    """Write ``part`` of the run saved in ``folder`` and say so on standard output."""
    from rig.run import Run

    try:
        run = Run.load(folder)
        if part == "figure":
            from rig.output import save_figure
            save_figure(run.plot(), folder / PARTS[part])
        else:
            run.to_rerun(folder / PARTS[part])
        print(f"drawn {part}", flush=True)
    except Exception as e:   # the run draws it itself, and shows the real error if it recurs
        print(f"{part}: {type(e).__name__}: {e}".replace("\n", " ")[:300], flush=True)


def _serve(rig_name: str) -> int:
    _prepare(rig_name)
    line = sys.stdin.readline()
    if not line.strip():
        return 0   # the run needed no drawing
    folder = Path(json.loads(line)["folder"])
    if sys.platform == "linux":   # the figure in a fork, made before the run is read (fewer threads)
        pid = os.fork()
        if pid == 0:
            try:
                _draw(folder, "figure")
            finally:
                os._exit(0)
        _draw(folder, "recording")
        os.waitpid(pid, 0)
    else:
        for part in PARTS:
            _draw(folder, part)
    return 0


def main(rig_name: str) -> int:
    """The helper's life: prepare, draw one run, its exit code."""
    try:
        return _serve(rig_name)
    except KeyboardInterrupt:
        return 130
    except Exception as e:   # the run draws both itself, and shows the real error if it recurs
        print(f"{type(e).__name__}: {e}".replace("\n", " ")[:300], flush=True)
        return 1


if __name__ == "__main__":
    code = main(sys.argv[1])
    sys.stdout.flush()
    os._exit(code)   # its files are closed: skip the interpreter's shutdown (0.2-0.3 s with these libraries)
