"""The README's screenshots, regenerated from the default runs: ``python scenarios/readme_screenshots.py``.

Runs case 4, shaft-run and lugre-run with their defaults and compares case 1 with case 2 (into
``--out``, a temporary folder by default), then renders each ``run.rrd`` in Rerun's own viewer,
headless, and writes ``docs/figures/screenshots/{lab-stand,stern-bearing,lugre,compare}.png``.

The headless viewer renders with a software Vulkan driver; on a machine without a GPU install
it once with ``apt-get install -y chromium`` (it ships SwiftShader, found at
``/usr/lib/chromium/vk_swiftshader_icd.json``), or point ``VK_ICD_FILENAMES`` at another
driver. The viewer listens on 127.0.0.1 only and is stopped after each screenshot.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "docs" / "figures" / "screenshots"
SWIFTSHADER = Path("/usr/lib/chromium/vk_swiftshader_icd.json")
#: name -> (the runs to make, what to render, the time cursor in s)
SCREENSHOTS = {"lab-stand": ([["case4"]], "case4", 5.0), "stern-bearing": ([["shaft-run"]], "shaft-run", 250.0),
               "lugre": ([["lugre-run"]], "lugre-run", 10.0),
               "compare": ([["case1"], ["case2"]], "compare", 5.0)}


def viewer_env() -> dict:
    """The environment of a headless viewer: a Vulkan driver and a private config folder."""
    env = dict(os.environ)
    if not env.get("VK_ICD_FILENAMES"):
        if not SWIFTSHADER.exists():
            raise SystemExit(f"no Vulkan driver for the headless viewer: `apt-get install -y chromium` installs "
                             f"{SWIFTSHADER} (or set VK_ICD_FILENAMES)")
        env["VK_ICD_FILENAMES"] = str(SWIFTSHADER)
        env["LD_LIBRARY_PATH"] = f"{SWIFTSHADER.parent}:{env.get('LD_LIBRARY_PATH', '')}"
    home = tempfile.mkdtemp(prefix="rig-shots-")
    for var in ("XDG_CONFIG_HOME", "XDG_CACHE_HOME", "XDG_DATA_HOME"):
        env[var] = os.path.join(home, var.lower())
    return env


def screenshot(rrd: Path, png: Path, at_s: float, size: str = "1600x1000", settle_s: float = 8.0) -> None:
    """Open ``rrd`` in a headless Rerun viewer on 127.0.0.1, put the time cursor at ``at_s``
    and write what it shows to ``png``."""
    import rerun_cli
    from rerun.experimental import ViewerClient

    from rig.viewer import free_port

    port = free_port()
    exe = Path(rerun_cli.__file__).parent / "rerun"
    viewer = subprocess.Popen([str(exe), "--headless", "--bind", "127.0.0.1", "--port", str(port), "--window-size",
                               size, "--hide-welcome-screen", "--memory-limit", "2GB"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, env=viewer_env(), start_new_session=True)
    try:
        client = None
        for _ in range(150):
            try:
                client = ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
                client.get_state()
                break
            except Exception:   # noqa: BLE001 - not listening yet
                client = None
                time.sleep(0.2)
        if client is None:
            raise SystemExit("the headless viewer did not start")
        client.open(str(rrd.resolve()))
        time.sleep(settle_s)
        client.set_time("time", duration=at_s, play_state="paused")
        time.sleep(2.0)
        png.write_bytes(client.take_screenshot())
    finally:
        if viewer.poll() is None:
            os.killpg(viewer.pid, signal.SIGTERM)
            try:
                viewer.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(viewer.pid, signal.SIGKILL)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="where the runs go (default: a temporary folder)")
    ap.add_argument("--only", action="append", choices=list(SCREENSHOTS), help="only this screenshot (repeatable)")
    args = ap.parse_args(argv)
    from rig.compare import compare_folders
    from rig.experiments import run

    out = Path(args.out or tempfile.mkdtemp(prefix="rig-shots-runs-"))
    for name in args.only or SCREENSHOTS:
        runs, shown, at_s = SCREENSHOTS[name]
        folders = [run(exp, out=out, progress=None).folder for (exp,) in runs]
        rrd = (compare_folders(folders, out / f"compare-{name}")[0] if shown == "compare" else folders[0]) / "run.rrd"
        png = SHOTS / f"{name}.png"
        screenshot(rrd, png, at_s)
        print(f"wrote {png.relative_to(ROOT)} from {rrd}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
