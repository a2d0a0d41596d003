"""``symdyn.Controller``: the delay controller stepped by a loop written in Python. Fed the
measured states of a ``symdyn.simulate`` run it sends the simulator's commands bit for bit; a
Python loop with a delayed plant (RK4 at 1 kHz on the robot's forward dynamics, the robot
compensating its own gravity as Baxter does in torque mode) converges on the paper's task; bad
steps raise the documented exceptions."""

from collections import deque

import numpy as np
import pytest

import symdyn


def test_defaults_are_the_papers_setting():
    c = symdyn.Controller("baxter_left", delay=1.0)
    assert (c.dof, c.ts, c.delay, c.steps) == (7, 0.01, 1.0, 0)
    assert c.robot == "baxter_left" and c.joint_names == symdyn.Robot("baxter_left").joint_names
    # Torque mode: the robot compensates gravity, nothing is sent over [0, D).
    assert c.robot_compensates_gravity and c.setpoint is None
    assert np.array_equal(c.initial_torque, np.zeros(7))
    assert symdyn.Controller().delay == 1.0


def test_stepping_through_a_simulated_run_sends_the_simulators_commands():
    run = symdyn.simulate(delay=1.0, duration=3.0)
    c = symdyn.Controller("baxter_left", delay=1.0)
    for k, t in enumerate(run["t"]):
        tau = c.step(t, run["q"][k], run["qd"][k])
        assert np.array_equal(tau, run["tau_cmd"][k]), k
    q, qd = c.prediction
    assert q.shape == (7,) and qd.shape == (7,)
    assert np.array_equal(q, run["q_pred"][-1])


def test_the_incremental_predictor_follows_the_full_resimulation():
    # Fed the measured states of a run with the full re-simulation on the exact plant, the
    # incremental predictor (an extension) predicts the same state to far below its 1e-6 rad
    # tolerance, and sends the same torques to match.
    run = symdyn.simulate(delay=1.0, duration=3.0)
    c = symdyn.Controller("baxter_left", delay=1.0, scheme="incremental")
    worst_q, worst_tau = 0.0, 0.0
    for k, t in enumerate(run["t"]):
        tau = c.step(t, run["q"][k], run["qd"][k])
        worst_q = max(worst_q, np.abs(c.prediction[0] - run["q_pred"][k]).max())
        worst_tau = max(worst_tau, np.abs(tau - run["tau_cmd"][k]).max())
    assert worst_q < 1e-8, worst_q
    assert worst_tau < 1e-5, worst_tau
    with pytest.raises(symdyn.SimulationError, match="incremental-tolerance"):
        symdyn.Controller("baxter_left", delay=1.0, scheme="incremental", incremental_tolerance=-1)


def rk4(robot, q, qd, tau, h):
    """One RK4 step of q̈ = FD(q, q̇, τ + G(q)): the robot compensates its own gravity."""
    f = lambda q, qd: (qd, robot.forward_dynamics(q, qd, tau + robot.gravity(q)))
    k1 = f(q, qd)
    k2 = f(q + h / 2 * k1[0], qd + h / 2 * k1[1])
    k3 = f(q + h / 2 * k2[0], qd + h / 2 * k2[1])
    k4 = f(q + h * k3[0], qd + h * k3[1])
    return (q + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            qd + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))


def test_a_python_loop_with_a_delayed_plant_converges():
    # The README's loop: a plant of our own, the torques delayed by D, the controller stepped.
    robot = symdyn.Robot("baxter_left")
    delay, sub = 1.0, 10
    c = symdyn.Controller(robot, delay=delay)
    q = c.prediction[0].copy()  # the task's pose at t = 0
    qd = np.zeros(7)
    line = deque([c.initial_torque] * round(delay / c.ts))
    h = c.ts / sub
    for k in range(round(6.0 / c.ts) + 1):
        t = k * c.ts
        line.append(c.step(t, q, qd))
        tau = line.popleft()  # sent D ago
        for _ in range(sub):
            q, qd = rk4(robot, q, qd, tau, h)
    run = symdyn.simulate(delay=delay)
    # The arm ends on the task's final pose, where symdyn's own simulator ends.
    assert np.abs(q - run["q_des"][-1]).max() < 1e-3
    assert np.abs(q - run["q"][-1]).max() < 1e-6


def test_a_robot_file_through_the_jit(root):
    arm = root / "examples" / "robots" / "arm5.toml"
    task = root / "examples" / "tasks" / "arm5_task.toml"
    c = symdyn.Controller(symdyn.load(arm), delay=0.5, trajectory=task)
    assert c.dof == 5
    run = symdyn.simulate(robot=str(arm), trajectory=str(task), delay=0.5, duration=1.0)
    for k, t in enumerate(run["t"]):
        assert np.array_equal(c.step(t, run["q"][k], run["qd"][k]), run["tau_cmd"][k]), k


def test_a_robot_side_loop_sends_a_setpoint():
    c = symdyn.Controller("baxter_left", delay=0.5, robot_side_loop="diagonal:10")
    q = c.prediction[0]
    c.step(0.0, q, np.zeros(7))
    q_start, qd_start, q_end, qd_end = c.setpoint
    assert q_start.shape == (7,) and np.isfinite(q_end).all()
    c.reset()
    assert c.setpoint is None and c.steps == 0


def test_bad_steps_raise():
    c = symdyn.Controller("baxter_left", delay=1.0)
    z = np.zeros(7)
    with pytest.raises(symdyn.ShapeError, match="`q` has shape"):
        c.step(0.0, np.zeros(6), z)
    with pytest.raises(symdyn.ShapeError):
        c.step(0.0, np.zeros((2, 7)), np.zeros((2, 7)))
    with pytest.raises(symdyn.NonFiniteError, match="qd"):
        c.step(0.0, z, [0, 0, np.nan, 0, 0, 0, 0])
    with pytest.raises(symdyn.TimingError, match="due at t = 0"):
        c.step(0.005, z, z)
    c.step(0.0, z, z)
    with pytest.raises(symdyn.TimingError):
        c.step(0.0, z, z)  # a time that does not advance
    with pytest.raises(symdyn.TimingError):
        c.step(0.03, z, z)  # a sample skipped
    c.step(0.0105, z, z)  # within the tolerance of Ts/10
    assert c.steps == 2


def test_bad_settings_raise():
    with pytest.raises(symdyn.SimulationError, match="plant_friction"):
        symdyn.Controller("baxter_left", delay=1.0, plant_friction=[1.0, 0.0])
    with pytest.raises(symdyn.SimulationError, match="whole number of samples|multiple"):
        symdyn.Controller("baxter_left", delay=0.015)
    with pytest.raises(symdyn.UnknownRobotError):
        symdyn.Controller("no_such_arm", delay=1.0)
    with pytest.raises(symdyn.SimulationError, match="tolerance"):
        symdyn.Controller("baxter_left", delay=1.0, tolerance=1.0)
    with pytest.raises(symdyn.SimulationError):
        symdyn.Controller(symdyn.Robot("baxter_left").numeric(), delay=1.0)
