#!/usr/bin/env python3
"""Regenerate test-support/trajectory/rtb.json: reference values from Peter Corke's Robotics Toolbox.

Usage (the vitest suite reads the committed JSON and never needs Python):

    python3 -m venv /tmp/rtb && /tmp/rtb/bin/pip install roboticstoolbox-python
    /tmp/rtb/bin/python scripts/rtb/make_fixture.py
    npx prettier --write test-support/trajectory/rtb.json   # the repository's JSON formatting

Every case stores its inputs (including the exact sample times) and the toolbox's outputs, so the
TypeScript test feeds the same numbers in and compares. Cases the toolbox rejects or cannot compute
are stored with the error text, so the test can show where Arm3R does better.
"""
import json
import math
import pathlib
import platform

import numpy as np
import roboticstoolbox as rtb
from roboticstoolbox import jtraj, mstraj, quintic, trapezoidal
from roboticstoolbox.tools.trajectory import trapezoidal_func

OUT = pathlib.Path(__file__).resolve().parents[2] / "test-support" / "trajectory" / "rtb.json"


def arr(x):
    """A list of floats; NaN and infinities (which JSON cannot hold) become null."""
    a = np.asarray(x, dtype=float)
    return [v if v is None or math.isfinite(v) else None for v in a.ravel().tolist()] if a.ndim == 1 else [arr(r) for r in a]


def scalar_case(name, fn, q0, qf, t, **kw):
    t = np.asarray(t, dtype=float)
    case = {"name": name, "q0": q0, "qf": qf, "t": arr(t), **{k: v for k, v in kw.items()}}
    try:
        with np.errstate(divide="ignore", invalid="ignore"):
            tg = fn(q0, qf, t, **kw)
        case.update(q=arr(tg.q), qd=arr(tg.qd), qdd=arr(tg.qdd))
        if hasattr(tg, "tblend"):
            tb = float(tg.tblend)
            case["tblend"] = tb if math.isfinite(tb) else None
    except Exception as e:  # the toolbox refuses: record what it said
        case["error"] = f"{type(e).__name__}: {e}"
    return case


def main():
    T = np.linspace(0, 50, 101)  # the paper's Figs 6-9: tf = 50 s
    quintics = [
        scalar_case("Fig 6: tf 50, 0 -> 1, rest to rest", quintic, 0.0, 1.0, T),
        scalar_case("Fig 7: tf 50, 0 -> 1, v0 = 0.5", quintic, 0.0, 1.0, T, qd0=0.5),
        scalar_case("toolbox doc: 1 -> 2 over 1 s", quintic, 1.0, 2.0, np.linspace(0, 1, 11)),
        scalar_case("both velocities, downwards", quintic, 1.2, -0.3, np.linspace(0, 2.5, 26), qd0=0.2, qdf=-0.4),
        scalar_case("long: 1000 s", quintic, 1.0, 2.0, np.linspace(0, 1000, 21)),
        scalar_case("short: 1 ms", quintic, -1.0, 0.5, np.linspace(0, 0.001, 11), qd0=100.0),
        scalar_case("unevenly spaced samples", quintic, 0.0, 2.0, [0, 0.1, 0.15, 0.7, 1.3, 1.31, 2.0]),
    ]
    traps = [
        scalar_case("Fig 8: tf 50, 0 -> 1, default V", trapezoidal, 0.0, 1.0, T),
        scalar_case("Fig 9: V = 0.025", trapezoidal, 0.0, 1.0, T, V=0.025),
        scalar_case("Fig 9: V = 0.035", trapezoidal, 0.0, 1.0, T, V=0.035),
        scalar_case("Fig 9: V = 0.03", trapezoidal, 0.0, 1.0, T, V=0.03),
        scalar_case("upper bound V = 2D/T: triangle", trapezoidal, 0.0, 1.0, T, V=0.04),
        scalar_case("lower bound V = D/T: zero blend", trapezoidal, 0.0, 1.0, T, V=0.02),
        scalar_case("toolbox doc: 1 -> 2 over 1 s", trapezoidal, 1.0, 2.0, np.linspace(0, 1, 11)),
        scalar_case("downwards, V given negative", trapezoidal, 2.0, -1.0, np.linspace(0, 1.5, 31), V=-2.5),
        scalar_case("downwards, V given positive", trapezoidal, 2.0, -1.0, np.linspace(0, 1.5, 31), V=2.5),
        scalar_case("motionless q0 = qf", trapezoidal, 0.7, 0.7, np.linspace(0, 2, 5)),
        scalar_case("V too small", trapezoidal, 0.0, 1.0, T, V=0.01),
        scalar_case("V too big", trapezoidal, 0.0, 1.0, T, V=0.05),
    ]
    jtrajs = []
    for name, q0, qf, t, kw in [
        ("3 joints rest to rest", [0.0, -0.5, 1.0], [1.2, -1.5, 0.3], np.linspace(0, 2, 41), {}),
        ("3 joints with velocities", [0.1, 0.2, 0.3], [-0.4, 1.0, 0.3], np.linspace(0, 3, 31),
         {"qd0": [0.1, 0.0, -0.2], "qd1": [0.0, 0.3, 0.0]}),
    ]:
        tg = jtraj(q0, qf, t, **kw)
        jtrajs.append({"name": name, "q0": q0, "qf": qf, "t": arr(t), **kw,
                       "q": arr(tg.q), "qd": arr(tg.qd), "qdd": arr(tg.qdd)})
    # ctraj's path parameter s(t) for a time vector: trapezoidal_func(0, 1, 1)(t / max(t))
    ts = np.linspace(0, 3, 31)
    ctraj_s = {"t": arr(ts), "s": arr(trapezoidal_func(0, 1, 1.0)(ts / ts.max())[0])}
    # mstraj, for comparison only (Arm3R's viaPath differs deliberately, see src/trajectory/via.ts)
    via = np.array([[0.0, 0.0], [1.0, 0.5], [1.5, -0.5], [0.5, 0.0]])
    tg = mstraj(via, dt=0.05, tacc=0.4, qdmax=[1.0, 0.8])
    ms = {"via": arr(via), "dt": 0.05, "tacc": 0.4, "qdmax": [1.0, 0.8], "t": arr(tg.t),
          "q": arr(tg.q), "qd": arr(tg.qd), "qdd": arr(tg.qdd), "arrive": arr(tg.arrive)}

    # with tacc = 0 the toolbox's mstraj is straight segments timed by qdmax: directly comparable
    tg0 = mstraj(via, dt=0.05, tacc=0, qdmax=[1.0, 0.8])
    ms0 = {"via": arr(via), "dt": 0.05, "tacc": 0, "qdmax": [1.0, 0.8], "t": arr(tg0.t),
           "q": arr(tg0.q), "qd": arr(tg0.qd), "qdd": arr(tg0.qdd), "arrive": arr(tg0.arrive)}

    data = {
        "generator": "scripts/rtb/make_fixture.py",
        "toolbox": f"roboticstoolbox-python {rtb.__version__}, numpy {np.__version__}, Python {platform.python_version()}",
        "quintic": quintics,
        "trapezoidal": traps,
        "jtraj": jtrajs,
        "ctrajS": ctraj_s,
        "mstraj": ms,
        "mstrajNoBlend": ms0,
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(data, indent=1, allow_nan=False) + "\n")
    print(f"wrote {OUT} ({OUT.stat().st_size} bytes) with {data['toolbox']}")


if __name__ == "__main__":
    main()
