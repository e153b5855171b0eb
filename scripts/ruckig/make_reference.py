#!/usr/bin/env python3
"""Reference durations of time-optimal jerk-limited moves from Ruckig (the library's Python package,
`pip install ruckig`, 0.19.4 when this was written), for src/trajectory/scurve.test.ts.

Every case starts and ends with zero acceleration (the profile Arm3R plans); the cases cover rest to
rest, start and end velocities, the limits binding in different phases and near-degenerate moves.
Single-axis cases give each axis's shortest duration; the multi-axis (3 joint) rest-to-rest cases
give Ruckig's synchronised duration (Synchronization.Time: every axis arrives together).

    python3 scripts/ruckig/make_reference.py > test-support/trajectory/ruckig.json
"""
import json
import sys

import ruckig
from ruckig import InputParameter, Ruckig, Trajectory, Result


def duration(p0, pf, v0, vf, vmax, amax, jmax):
    n = len(p0)
    otg = Ruckig(n)
    inp = InputParameter(n)
    inp.current_position = p0
    inp.current_velocity = v0
    inp.current_acceleration = [0.0] * n
    inp.target_position = pf
    inp.target_velocity = vf
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = vmax
    inp.max_acceleration = amax
    inp.max_jerk = jmax
    traj = Trajectory(n)
    r = otg.calculate(inp, traj)
    if r != Result.Working:
        raise RuntimeError(f"ruckig failed: {r}")
    return traj.duration


# name, p0, pf, v0, vf, V, A, J (one axis)
ONE = [
    ("rest: all three limits reached", 0, 10, 0, 0, 2, 1, 1),
    ("rest: speed never reached", 0, 1, 0, 0, 10, 1, 1),
    ("rest: acceleration never reached", 0, 1, 0, 0, 10, 10, 1),
    ("rest: speed reached, acceleration not", 0, 10, 0, 0, 1, 10, 1),
    ("rest: backwards", 3, -2, 0, 0, 1.5, 2, 5),
    ("rest: tiny move", 0, 1e-6, 0, 0, 6.16, 30, 300),
    ("rest: MG995 joint 90 deg", 0, 1.5707963267948966, 0, 0, 6.16, 30, 300),
    ("rest: MG995 joint 1 deg", 0, 0.017453292519943295, 0, 0, 6.16, 30, 300),
    ("rest: MG995 joint 180 deg", 0, 3.141592653589793, 0, 0, 6.16, 30, 300),
    ("rest: jerk very large (near LSPB)", 0, 2, 0, 0, 1, 1, 1e4),
    ("rest: jerk very small", 0, 2, 0, 0, 1, 1, 0.01),
    ("start speed, end at rest", 0, 5, 1, 0, 2, 1, 1),
    ("start at rest, end speed", 0, 5, 0, 1, 2, 1, 1),
    ("start and end speed, cruise", 0, 20, 0.5, 0.8, 2, 1, 1),
    ("start and end speed, short", 0, 1, 0.5, 0.8, 2, 1, 1),
    ("start speed too fast: overshoot and return", 0, 0.1, 1.5, 0, 2, 1, 1),
    ("start speed backwards", 0, 3, -1, 0, 2, 1, 1),
    ("end speed backwards", 0, 3, 0, -1, 2, 1, 1),
    ("start at the speed limit", 0, 10, 2, 0, 2, 1, 1),
    ("start and end at the speed limit", 0, 10, 2, 2, 2, 1, 1),
    ("start and end equal, exact cruise", 0, 1, 1, 1, 2, 1, 1),
    ("dip below both speeds", 0, 0.5, 1, 1, 2, 1, 1),
    ("speed change only, acceleration not reached", 0, 0.3, 0, 0.5, 2, 1, 10),
    ("backwards with forward start speed", 0, -2, 1, 0, 1.5, 2, 3),
    ("tiny move with speeds", 0, 1e-5, 0.01, 0.02, 1, 1, 1),
]

# name, p0, pf, V, A, J per axis (3 axes, rest to rest)
MULTI = [
    ("MG995 arm, three joints", [0, 0, 0], [1.0, -0.5, 2.0], [6.16] * 3, [30] * 3, [300] * 3),
    ("different limits bind different joints", [0, 0, 0], [3, 1, 0.5], [1, 5, 5], [5, 0.5, 5], [50, 50, 0.2]),
    ("one joint still", [0.3, 0.2, 0.1], [0.3, 1.2, -0.4], [2, 2, 2], [3, 3, 3], [10, 10, 10]),
]


def main():
    one = []
    for name, p0, pf, v0, vf, V, A, J in ONE:
        one.append(dict(name=name, p0=p0, pf=pf, v0=v0, vf=vf, V=V, A=A, J=J,
                        duration=duration([p0], [pf], [v0], [vf], [V], [A], [J])))
    multi = []
    for name, p0, pf, V, A, J in MULTI:
        multi.append(dict(name=name, p0=p0, pf=pf, V=V, A=A, J=J,
                          duration=duration(p0, pf, [0.0] * 3, [0.0] * 3, V, A, J)))
    json.dump({"generator": "scripts/ruckig/make_reference.py", "ruckig": ruckig.__version__,
               "one": one, "multi": multi}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
