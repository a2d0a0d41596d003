"""MuJoCo as the plant of symdyn's delay controller: Baxter's left arm, the paper's 6 s task.

    python python/examples/mujoco_delay.py                  # D = 0.8 s and 1 s, symdyn.Controller
    python python/examples/mujoco_delay.py --controller replay  # symdyn's own commands
    python python/examples/mujoco_delay.py --controller pd --delay 0 0.05   # a plain PD

MuJoCo (``pip install mujoco``) loads Baxter's left arm from ``generated/robots/baxter_left.urdf``
(``mujoco_arm.load_arm``: geometry stripped, the head left out, no damping, armature or limits,
RK4 at 1 kHz). ``mujoco_arm.run_delayed`` is the loop: every Ts the controller gets the measured
(q, q̇); its torque goes into a delay line and acts D later, held over one sample; the robot adds
its own gravity compensation (MuJoCo's ``qfrc_gravcomp``: G(q) of the plant, evaluated at every
integrator stage) as Baxter's firmware does in torque mode, the paper's setting. Over [0, D)
the line holds the controller's ``initial_torque`` (the paper's: zero).

Each run is printed beside ``symdyn.simulate`` on the same settings (symdyn's own plant: the
same model, RK4 at 1 kHz, the firmware's gravity compensation): the tracking error over the
summary's window (the last second) and the largest joint-angle difference between the two
plants. With
``--out DIR`` the arrays are written to ``DIR/mujoco_dD.npz`` and, if matplotlib is installed,
a figure of e₁(t) to ``DIR/mujoco_dD.png``.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from mujoco_arm import load_arm, run_delayed  # noqa: E402

import symdyn  # noqa: E402

ROBOT = "baxter_left"  # the controller's model
PLANT = "baxter_left_urdf"  # the same arm from its URDF, loaded into MuJoCo


def symdyn_controller(delay):
    """The delay controller in the paper's setting: (step, Ts, torque over [−D, 0)). The only
    place that knows the controller: swap it for another ``step(t, q, qd) -> tau``."""
    c = symdyn.Controller(ROBOT, delay=delay)
    return c.step, c.ts, np.asarray(c.initial_torque, dtype=float)


def replay_controller(ref):
    """symdyn.simulate's commands of the same run, replayed open loop (the measured state is
    not read): MuJoCo's motion is then symdyn's plant's if the two plants agree."""
    commands, ts = ref["tau_cmd"], float(ref["t"][1] - ref["t"][0])
    return (lambda t, q, qd: commands[round(t / ts)]), ts, np.zeros(commands.shape[1])


def pd_controller(delay, q_des, robot):
    """A joint-space PD towards the task's path (no delay compensation), with the constant gain
    matrices K_p = ω² M(q₀), K_d = 2ω M(q₀) at ω = 4 rad/s (near q₀ every mode critically
    damped). The robot compensates gravity, so the command is the PD torque alone. It tolerates
    small delays only (ωD ≪ 1): try ``--delay 0 0.05``."""
    m0 = robot.mass_matrix(q_des[0])
    kp, kd, ts = 16.0 * m0, 8.0 * m0, 0.01

    def step(t, q, qd):
        k = min(int(round(t / ts)), len(q_des) - 1)
        return kp @ (q_des[k] - q) - kd @ qd

    return step, ts, np.zeros(robot.dof)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--delay", type=float, nargs="+", default=[0.8, 1.0], help="D (s)")
    p.add_argument("--duration", type=float, default=6.0)
    p.add_argument("--controller", choices=["symdyn", "replay", "pd"], default="symdyn",
                   help="symdyn.Controller; symdyn.simulate's commands replayed open loop; a PD")
    p.add_argument("--damping", action="store_true",
                   help="keep the URDF's <dynamics damping friction> (Baxter's URDF has none)")
    p.add_argument("--out", type=Path, help="folder for the arrays and figures")
    args = p.parse_args()
    model = load_arm(PLANT, damping=args.damping)
    robot = symdyn.Robot(ROBOT)
    for delay in args.delay:
        # symdyn's own plant on the same settings: the reference run, and the task's path.
        ref = symdyn.simulate(delay=delay, duration=args.duration)
        q0 = ref["q"][0]
        if args.controller == "symdyn":
            step, ts, tau0 = symdyn_controller(delay)
        elif args.controller == "replay":  # symdyn's commands, open loop: the plants compared
            step, ts, tau0 = replay_controller(ref)
        else:
            step, ts, tau0 = pd_controller(delay, ref["q_des"], robot)
        try:
            run = run_delayed(model, step, delay, ts, args.duration, q0,
                              gravity_compensation=True, initial_torque=tau0)
        except RuntimeError as e:  # MuJoCo found the closed loop unstable
            print(f"D = {delay:g} s, {args.controller} controller on MuJoCo: {e}")
            continue
        e1 = ref["q_des"] - run["q"]
        t0, t1 = ref["summary"]["window"]  # symdyn's error window: the run's last second
        inside = (run["t"] >= t0 - 1e-9) & (run["t"] <= t1 + 1e-9)
        print(f"D = {delay:g} s, {args.controller} controller on MuJoCo: "
              f"max |e1| over {t0:g}-{t1:g} s = {np.abs(e1[inside]).max():.3e} rad, "
              f"final |e1| = {np.abs(e1[-1]).max():.3e} rad, "
              f"peak |tau| = {np.abs(run['tau'] + run['gravcomp']).max():.1f} N m")
        if args.controller != "pd":
            print(f"  symdyn's plant: max |e1| over the window = "
                  f"{ref['summary']['max_err_window']:.3e} rad; "
                  f"max |q_mujoco - q_symdyn| = {np.abs(run['q'] - ref['q']).max():.3e} rad, "
                  f"max |tau_cmd difference| = {np.abs(run['tau_cmd'] - ref['tau_cmd']).max():.3e} N m")
        if args.out:
            args.out.mkdir(parents=True, exist_ok=True)
            stem = args.out / f"mujoco_d{delay:g}"
            np.savez(f"{stem}.npz", e1=e1, q_des=ref["q_des"], q_symdyn=ref["q"],
                     **run)
            try:
                import matplotlib
                matplotlib.use("Agg")
                import matplotlib.pyplot as plt
            except ImportError:
                continue
            fig, ax = plt.subplots(figsize=(7, 3.5))
            ax.plot(run["t"], e1, lw=1)
            ax.set(xlabel="t (s)", ylabel="e1 (rad)",
                   title=f"{ROBOT} on MuJoCo, D = {delay:g} s ({args.controller})")
            ax.legend(robot.joint_names, fontsize=7, ncol=4)
            fig.tight_layout()
            fig.savefig(f"{stem}.png", dpi=120)
            plt.close(fig)


if __name__ == "__main__":
    main()
