"""Write the rigid-frame signals that tests/test_frame.py holds the rig to, made by the code at ROOT.

The file in the repository was made by the code before the frame existed (commit b7edf57):
``git worktree add /tmp/before b7edf57 && python tests/data/make_rigid_frame_signals.py /tmp/before
tests/data/lab_stand_rigid_frame.json``.
"""
import json
import subprocess
import sys

CODE = r'''
import json, sys
sys.path.insert(0, sys.argv[1])
from models import lab_stand as ls
from rig.lab_stand import rig as rl
SIGNALS = ("block_x_m", "block_y_m", "pendulum_y1_m", "arm_x_m", "normal_force_N", "friction_force_N",
           "rotor_angle_rad", "belt_speed_m_s")
SETS = {"simplified, exciter on": ({"omega_un": 1256.6}, {}), "full, exciter off": ({}, {"model": "full"})}
data = {}
for name, (params, options) in SETS.items():
    p = ls.machine_driven_chain_table1().updated(params) if params else ls.machine_driven_chain_table1()
    run = rl.simulate(p, ls.lab_stand_options(**options), 1.0)
    data[name] = {"params": params, "options": options, "duration_s": 1.0, "every": 50,
                  "time_s": run.time_s[::50].tolist(), **{k: run[k][::50].tolist() for k in SIGNALS}}
print(json.dumps(data))
'''


def main(root: str, out: str) -> None:
    made = subprocess.run([sys.executable, "-c", CODE, root], check=True, capture_output=True, text=True)
    commit = subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    note = (f"Signals of the rig on the rigid frame (Table 1, noise off, 1 s, every 50th sample at 2000 Hz), made "
            f"by the code at commit {commit} with `python tests/data/make_rigid_frame_signals.py ROOT {out}` (ROOT: "
            "a checkout of that commit); tests/test_frame.py checks that frame = rigid still gives them")
    with open(out, "w") as f:
        json.dump({"note": note, "cases": json.loads(made.stdout)}, f, indent=1)


if __name__ == "__main__":
    main(*sys.argv[1:3])
