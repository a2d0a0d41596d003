"""Benchmark of the Python package against the same work timed in Rust, in the same run.

Install the release wheel first (see docs/src/guide/python.md), then
``python python/bench.py`` from the workspace root. Prints ns per state for a batch of 10 000
Baxter states (M + C + G + M⁻¹ as four calls and as one batched call), the overhead of one call
on one state, the controller's step from Python against Rust, the JIT-compiled robot file
against the compiled code, and Pinocchio if its Python bindings are installed.
"""

import os
import sys
import time
from pathlib import Path

# This file's folder holds the package's sources (python/symdyn/, without the compiled
# extension): keep it from shadowing the installed wheel.
sys.path = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

import symdyn  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
K = 10_000
FOUR = ["mass_matrix", "coriolis_matrix", "gravity", "mass_matrix_inverse"]


def best_ns(f, per, repeat=7):
    """Best of `repeat` wall-clock runs of `f`, in ns per `per` items."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter_ns()
        f()
        times.append(time.perf_counter_ns() - t)
    return min(times) / per


def args_of(function, q, qd):
    return (q, qd) if function in ("coriolis_matrix", "dynamics") else (q,)


def main():
    rng = np.random.default_rng(2026)
    q, qd = rng.uniform(-2.0, 2.0, (2, K, 7))
    r = symdyn.Robot("baxter_left")
    print(f"machine: nproc={os.cpu_count()}, batched instruction set {symdyn.instruction_set()}")

    def four():
        for f in FOUR:
            getattr(r, f)(*args_of(f, q, qd))

    py_four = best_ns(four, K)
    rust_parts = {f: r.time_rust(f, *args_of(f, q, qd), repeat=7) for f in FOUR}
    rust_four = sum(rust_parts.values())
    print(f"batch of {K}: M + C + G + M⁻¹ as four calls: Python {py_four:.0f} ns/state, "
          f"Rust {rust_four:.0f} ns/state ({', '.join(f'{k} {v:.0f}' for k, v in rust_parts.items())}), "
          f"ratio {py_four / rust_four:.2f}")
    reused = sum(r.time_rust(f, *args_of(f, q, qd), repeat=7, allocate=False) for f in FOUR)
    print(f"  (Rust into buffers allocated once, no page faults: {reused:.0f} ns/state, "
          f"ratio {py_four / reused:.2f})")
    py_dyn = best_ns(lambda: r.dynamics(q, qd), K)
    rust_dyn = r.time_rust("dynamics", q, qd, repeat=7)
    reused_dyn = r.time_rust("dynamics", q, qd, repeat=7, allocate=False)
    print(f"batch of {K}: dynamics() (M, C, G, M⁻¹ in one batched call): Python {py_dyn:.0f} "
          f"ns/state, Rust {rust_dyn:.0f} ns/state ({reused_dyn:.0f} into reused buffers), "
          f"ratio {py_dyn / rust_dyn:.2f}")
    tau = rng.uniform(-20, 20, (K, 7))
    py_fd = best_ns(lambda: r.forward_dynamics(q, qd, tau), K)
    rust_fd = r.time_rust("forward_dynamics", q, qd, tau, repeat=7)
    print(f"batch of {K}: forward_dynamics (batched): Python {py_fd:.0f} ns/state, "
          f"Rust {rust_fd:.0f} ns/state, ratio {py_fd / rust_fd:.2f}")

    calls = 20_000
    q0, qd0 = q[0], qd[0]

    def single(f, a):
        def run():
            for _ in range(calls):
                f(*a)
        return run

    for name, f, a in [("mass_matrix", r.mass_matrix, (q0,)), ("gravity", r.gravity, (q0,)),
                       ("coriolis_matrix", r.coriolis_matrix, (q0, qd0))]:
        py_one = best_ns(single(f, a), calls, repeat=5)
        rust_one = r.time_rust(name, *args_of(name, q, qd), repeat=7)
        print(f"one state per call: {name} {py_one:.0f} ns per call, Rust {rust_one:.0f} ns: "
              f"overhead {py_one - rust_one:.0f} ns per call")

    loaded = symdyn.load(ROOT / "generated/robots/baxter_left.toml")
    few = 200
    for name in ["mass_matrix", "gravity", "dynamics", "forward_dynamics", "inverse_dynamics"]:
        qq, vv = q[:few], qd[:few]
        a = {"inverse_dynamics": (qq, vv, vv), "forward_dynamics": (qq, vv, tau[:few])}.get(
            name, args_of(name, qq, vv))
        interp = best_ns(lambda: getattr(loaded, name)(*a), few, repeat=3)
        compiled = best_ns(lambda: getattr(r, name)(*a), few, repeat=7)
        print(f"load() (JIT) vs compiled, {name}: {interp:.0f} ns vs "
              f"{compiled:.0f} ns per state: {interp / compiled:.1f}× slower")

    # The controller's step: Python's call against the same steps taken in Rust. At D = 1 s
    # (the paper's setting: 100 re-simulated periods per step) the step's own run-to-run spread
    # is larger than the call's overhead; at D = 0.01 s (one period) the overhead stands out.
    for delay in (1.0, 0.01):
        c = symdyn.Controller("baxter_left", delay=delay)
        q0c, qd0c = c.prediction[0].copy(), np.zeros(7)
        steps = 300
        ts = c.ts
        rust_step = min(c.time_rust_steps(q0c, qd0c, steps) for _ in range(7))

        def stepping():
            c.reset()
            for k in range(steps):
                c.step(k * ts, q0c, qd0c)

        py_step = best_ns(stepping, steps, repeat=7)
        print(f"Controller.step (D = {delay} s): {py_step / 1e3:.2f} µs per step from Python, "
              f"Rust {rust_step / 1e3:.2f} µs: overhead {(py_step - rust_step) / 1e3:.2f} µs "
              "per step")

    pinocchio_comparison(r, rng)


# The joints of the chain baxter_left_urdf.toml cuts from its URDF (torso -> left_wrist).
CHAIN = ["left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"]


def pinocchio_comparison(r, rng):
    """Pinocchio's Python `crba` and `rnea`, one call per state, against symdyn's `load()`
    (the JIT) and `Robot()` (compiled) per state and batched, on Baxter's left arm from the
    repository's URDF, in the same process. Skipped when Pinocchio is not installed."""
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio: not installed (pip install pin), no comparison")
        return
    import re

    # The same chain as the robot file: the head (a branch off the torso, its link and its pan
    # joint) cut from the URDF. (`buildReducedModel` would lock the pan joint instead, but
    # refuses this URDF: its fixed joint `left_hand` and its link `left_hand` share a name.)
    urdf = (ROOT / "generated/robots/baxter_left.urdf").read_text()
    urdf = re.sub(r'<link name="head">.*?</link>', "", urdf, flags=re.S)
    urdf = re.sub(r'<joint name="head_pan".*?</joint>', "", urdf, flags=re.S)
    model = pin.buildModelFromXML(urdf)
    assert list(model.names[1:]) == CHAIN, list(model.names)
    data = model.createData()
    loaded = symdyn.load(ROOT / "generated/robots/baxter_left_urdf.toml")
    k = 2000
    q, qd, qdd = rng.uniform(-2.0, 2.0, (3, k, 7))

    def crba(i):
        m = pin.crba(model, data, q[i])
        return np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle

    err_m = max(np.abs(crba(i) - loaded.mass_matrix(q[i])).max() / np.abs(crba(i)).max()
                for i in range(50))
    err_t = max(np.abs(pin.rnea(model, data, q[i], qd[i], qdd[i])
                       - loaded.inverse_dynamics(q[i], qd[i], qdd[i])).max()
                for i in range(50))
    print(f"pinocchio {pin.__version__} on baxter_left.urdf (reduced to the chain): M agrees "
          f"with load()'s to {err_m:.1e} (relative), tau to {err_t:.1e} N m")
    assert err_m < 1e-12 and err_t < 1e-9

    def loop(f, *arrays):
        def run():
            for i in range(k):
                f(*(a[i] for a in arrays))
        return run

    rows = [
        ("M: pin.crba per state", loop(lambda x: pin.crba(model, data, x), q)),
        ("M: load() per state", loop(loaded.mass_matrix, q)),
        ("M: Robot() per state", loop(r.mass_matrix, q)),
        ("M: load() batched", lambda: loaded.mass_matrix(q)),
        ("M: Robot() batched", lambda: r.mass_matrix(q)),
        ("tau: pin.rnea per state", loop(lambda x, v, a: pin.rnea(model, data, x, v, a), q, qd, qdd)),
        ("tau: load() per state", loop(loaded.inverse_dynamics, q, qd, qdd)),
        ("tau: Robot() per state", loop(r.inverse_dynamics, q, qd, qdd)),
        ("tau: load() batched", lambda: loaded.inverse_dynamics(q, qd, qdd)),
        ("tau: Robot() batched", lambda: r.inverse_dynamics(q, qd, qdd)),
    ]
    times = {name: best_ns(f, k, repeat=7) for name, f in rows}
    for name, t in times.items():
        base = "M: pin.crba per state" if name.startswith("M") else "tau: pin.rnea per state"
        print(f"  {name}: {t:.0f} ns/state ({times[base] / t:.1f}x faster than Pinocchio's loop)")


if __name__ == "__main__":
    main()
