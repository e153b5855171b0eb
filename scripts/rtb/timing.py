"""Times Peter Corke's Robotics Toolbox for Python on the inputs of bench/kinematics.bench.ts and
bench/trajectory.bench.ts, so docs/figures.md can set our figures beside the toolbox's on the same
machine:

    python3 -m venv /tmp/rtb && /tmp/rtb/bin/pip install roboticstoolbox-python
    /tmp/rtb/bin/python scripts/rtb/timing.py

Each row: the median over 7 repeats of the CPU time per call (timeit on time.process_time,
enough calls per repeat for about 0.1 s). The toolbox has no closed-form IK for the planar arm; ikine_LM (its numeric
Levenberg-Marquardt solver) is timed as what a toolbox user would call instead. Its ctraj returns
poses only (no IK per sample), so it does less work than ours. The load average is printed.
"""

import os
import statistics
import time
import timeit

import numpy as np
import roboticstoolbox as rtb
from spatialmath import SE3

LINKS = (10.5, 9.8, 1.0)  # the paper arm, cm
LIMITS = np.radians([[0, 180], [-120, 0], [0, 150]])


def per_call(fn):
    # CPU time of this process, as bench/cpu-figures.ts measures ours: on a shared machine the
    # wall clock mostly measures the wait for a core.
    timer = timeit.Timer(fn, timer=time.process_time)
    n, _ = timer.autorange()  # calls for at least 0.2 s of CPU
    n = max(1, n // 2)
    return statistics.median(t / n for t in timer.repeat(repeat=7, number=n))


def fmt(s):
    return f"{s * 1e9:.0f} ns" if s < 1e-6 else f"{s * 1e6:.1f} µs" if s < 1e-3 else f"{s * 1e3:.2f} ms"


def main():
    print(f"load average before: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")
    robot = rtb.DHRobot([rtb.RevoluteDH(a=a) for a in LINKS], name="paper")
    rng = np.random.default_rng(42)
    qs = LIMITS[:, 0] + (LIMITS[:, 1] - LIMITS[:, 0]) * rng.random((1024, 3))
    poses = [robot.fkine(q) for q in qs[:64]]
    t1000 = np.linspace(0, 2, 1000)
    q0, qf = np.array([0, -0.5, 1]), np.array([1.2, -1.5, 0.3])
    a = SE3(16, 10, 0) * SE3.Rz(np.radians(45))
    b = SE3(10, 10, 0) * SE3.Rz(np.radians(45))
    vias = np.array([[0, 0, 0], [1, -0.5, 0.5], [1.5, -1, 1], [0.5, -1.5, 0.2], [0, 0, 0]])
    qdmax = np.radians([353, 353, 353])
    i = iter(range(1 << 62))
    rows = [
        ("fkine (FK)", lambda: robot.fkine(qs[next(i) & 1023])),
        ("jacob0 (Jacobian)", lambda: robot.jacob0(qs[next(i) & 1023])),
        (
            "ikine_LM (numeric IK, 3 DOF mask x y yaw)",
            lambda: robot.ikine_LM(poses[next(i) & 63], mask=[1, 1, 0, 0, 0, 1], q0=qs[0]),
        ),
        ("quintic 1 joint x 1000 samples", lambda: rtb.quintic(0, 1, t1000)),
        ("trapezoidal (lspb) 1 joint x 1000 samples", lambda: rtb.trapezoidal(0, 1, t1000)),
        ("jtraj 3 joints x 1000 samples", lambda: rtb.jtraj(q0, qf, t1000)),
        ("ctraj 1000 samples (poses only)", lambda: rtb.ctraj(a, b, t1000)),
        ("mstraj 3 joints, 5 vias, 20 ms, tacc 0.1", lambda: rtb.mstraj(vias, 0.02, 0.1, qdmax=qdmax)),
    ]
    print("\n| toolbox function | time per call, median |\n|---|---:|")
    for name, fn in rows:
        print(f"| {name} | {fmt(per_call(fn))} |")
    print(f"\nload average after: {', '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
