"""MuJoCo as a second independent dynamics check, and its delayed plant harness.

The arms are loaded into MuJoCo by ``mujoco_arm.load_arm`` (Baxter from its URDF, the Panda and
the UR5 from a URDF written from their DH robot files), with geometry, damping, friction loss
and limits removed and the robot files' armature set. At random states MuJoCo's mass matrix
(``mj_fullM``), bias (``qfrc_bias`` = C(q, q̇) q̇ + G(q)) and gravity torque (``qfrc_bias`` at
rest, and ``qfrc_gravcomp``) are held to the generated code's ``mass_matrix``, ``bias`` and
``gravity``: the largest difference over the largest entry of MuJoCo's result, per state, at
most 1e-10. The harness (``run_delayed``) is exercised with a joint-space PD controller whose
convergence is known, and by replaying symdyn's own delayed run.
"""

import mujoco
import numpy as np
import pytest

import symdyn
from mujoco_arm import dynamics, joint_names, load_arm, run_delayed

# Baxter from its URDF (and with the illustrative armature of a `drives` table), from its DH
# file through `dh_urdf`; the Panda and the UR5 through `dh_urdf`. (The Puma 560 and the Stanford
# arm have singular link inertias, which MuJoCo rejects.)
ARMS = ["baxter_left_urdf", "baxter_left_armature", "baxter_left", "panda", "ur5"]
STATES = 200
TOL = 1e-10


def rel(a, b):
    """Per state: the largest |a − b| over the largest |b|."""
    k = a.shape[0]
    return (np.abs(a - b).reshape(k, -1).max(axis=1)
            / np.abs(b).reshape(k, -1).max(axis=1))


def mujoco_dynamics(model, q, qd):
    data = mujoco.MjData(model)
    model.body_gravcomp[:] = 1.0  # qfrc_gravcomp: G(q) as MuJoCo's gravity compensation
    try:
        out = [dynamics(model, data, a, b) for a, b in zip(q, qd)]
        gc = []
        for a in q:
            data.qpos[:] = a
            data.qvel[:] = 0.0
            mujoco.mj_forward(model, data)
            gc.append(data.qfrc_gravcomp.copy())
    finally:
        model.body_gravcomp[:] = 0.0
    m, bias, g = (np.array(x) for x in zip(*out))
    return m, bias, g, np.array(gc)


@pytest.fixture(scope="module")
def models():
    return {name: load_arm(name) for name in ARMS}


@pytest.mark.parametrize("name", ARMS)
def test_joints_gravity_and_settings_correspond(models, name):
    model, robot = models[name], symdyn.Robot(name)
    assert joint_names(model) == robot.joint_names
    assert model.nq == model.nv == robot.dof
    assert np.array_equal(model.opt.gravity, robot.gravity_vector)
    assert model.opt.timestep == 0.001
    assert (model.dof_armature > 0).all() == (name == "baxter_left_armature")
    assert not model.dof_damping.any()
    assert not model.dof_frictionloss.any() and not model.jnt_limited.any()
    assert (model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE).all()


@pytest.mark.parametrize("name", ARMS)
def test_mass_matrix_bias_and_gravity_match_mujoco(models, name):
    model, robot = models[name], symdyn.Robot(name)
    rng = np.random.default_rng(20261220)
    q = rng.uniform(-np.pi, np.pi, (STATES, robot.dof))
    qd = rng.uniform(-2.0, 2.0, (STATES, robot.dof))
    m, bias, g, gc = mujoco_dynamics(model, q, qd)
    assert rel(robot.mass_matrix(q), m).max() <= TOL
    assert rel(robot.bias(q, qd), bias).max() <= TOL
    assert rel(robot.gravity(q), g).max() <= TOL
    # MuJoCo's gravity compensation is its bias at rest (what the plant harness applies).
    assert rel(gc, g).max() <= 1e-12


def test_the_check_sees_a_part_per_billion_of_one_mass(models):
    # The comparison is sharp: 1e-9 more mass on Baxter's forearm shows above the tolerance.
    model, robot = load_arm("baxter_left_urdf"), symdyn.Robot("baxter_left_urdf")
    model.body_mass[model.body("left_upper_forearm").id] *= 1 + 1e-9
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (20, 7))
    qd = np.ones((20, 7))
    m, bias, _, _ = mujoco_dynamics(model, q, qd)
    assert rel(robot.mass_matrix(q), m).max() > TOL
    assert rel(robot.bias(q, qd), bias).max() > TOL


def test_the_baxter_urdf_keeps_the_chain_and_leaves_out_the_head(models):
    model = models["baxter_left_urdf"]
    bodies = [model.body(i).name for i in range(model.nbody)]
    assert "head" not in bodies and "left_hand" not in bodies  # left out; fused into the wrist
    wrist = model.body("left_wrist").id
    assert model.body_mass[wrist] == pytest.approx(0.55268 + 0.35, rel=1e-15)


# --- the plant harness ---------------------------------------------------------------------------

Q0 = np.array([0.55, 0.10, -0.20, 1.30, 0.15, 1.05, -0.30])  # the paper's task, t = 0
TARGET = Q0 + np.array([0.2, -0.2, 0.15, -0.2, 0.25, -0.2, 0.3])


def pd(robot, omega, add_gravity):
    """Joint-space PD (plus the model's G(q)) with the constant gain matrices
    K_p = ω² M(q₀), K_d = 2ω M(q₀), symmetric positive definite: with exact gravity
    compensation it converges from anywhere (Lyapunov: kinetic energy + ½ eᵀK_p e), and near q₀
    every mode is critically damped at ω."""
    m0 = robot.mass_matrix(Q0)
    kp, kd = omega**2 * m0, 2.0 * omega * m0

    def step(t, q, qd):
        tau = kp @ (TARGET - q) - kd @ qd
        return tau + robot.gravity(q) if add_gravity else tau

    return step


@pytest.mark.parametrize("robot_compensates", [True, False])
def test_pd_converges_on_the_mujoco_plant_without_delay(models, robot_compensates):
    # With the robot's gravity compensation (qfrc_gravcomp), the plain PD; without it, PD + the
    # model's G(q). Either way q → TARGET (PD + exact gravity is globally convergent).
    robot = symdyn.Robot("baxter_left_urdf")
    run = run_delayed(models["baxter_left_urdf"], pd(robot, 4.0, not robot_compensates),
                      delay=0.0, ts=0.01, duration=6.0, q0=Q0,
                      gravity_compensation=robot_compensates)
    assert run["q"].shape == (601, 7) and run["t"][-1] == pytest.approx(6.0)
    assert np.abs(run["q"][0] - Q0).max() == 0.0
    assert np.abs(run["q"][-1] - TARGET).max() < 1e-6
    assert np.abs(run["qd"][-1]).max() < 1e-5
    assert np.array_equal(run["tau"], run["tau_cmd"])  # D = 0: applied at once
    if robot_compensates:
        g = robot.gravity(run["q"])
        assert rel(run["gravcomp"], g).max() <= 1e-10
    else:
        assert not run["gravcomp"].any()


def test_the_delay_line_holds_the_initial_torque_then_shifts_the_commands(models):
    robot = symdyn.Robot("baxter_left_urdf")
    d = 5  # samples: D = 0.05 s
    run = run_delayed(models["baxter_left_urdf"], pd(robot, 4.0, False), delay=0.05, ts=0.01,
                      duration=3.0, q0=Q0)
    assert np.array_equal(run["tau"][d:], run["tau_cmd"][:-d])
    assert not run["tau"][:d].any()
    # Zero torque and the robot's gravity compensation over [0, D): the arm stays at rest.
    assert np.abs(run["q"][: d + 1] - Q0).max() < 1e-12
    assert np.abs(run["q"][d + 2] - Q0).max() > 1e-6  # the first command has arrived
    # A small delay at these gains (ωD = 0.2 rad of phase) still converges.
    assert np.abs(run["q"][-1] - TARGET).max() < 1e-3


def test_harness_rejects_bad_timing_and_bad_commands(models):
    model = models["ur5"]
    ok = lambda t, q, qd: np.zeros(6)  # noqa: E731
    with pytest.raises(ValueError, match="whole number of samples"):
        run_delayed(model, ok, delay=0.015, ts=0.01, duration=1.0, q0=np.zeros(6))
    with pytest.raises(ValueError, match="plant steps"):
        run_delayed(model, ok, delay=0.0, ts=0.0105, duration=1.0, q0=np.zeros(6))
    with pytest.raises(ValueError, match="6 finite values"):
        run_delayed(model, lambda t, q, qd: np.full(6, np.nan), delay=0.0, ts=0.01,
                    duration=0.1, q0=np.zeros(6))


def test_symdyns_delayed_commands_replayed_on_mujoco_give_symdyns_run(models):
    # The paper's run at D = 1 s on symdyn's plant (the DH model, RK4 at 1 kHz, the firmware's
    # gravity compensation); its commands replayed open loop through the harness's delay line
    # on MuJoCo's plant (the URDF, MuJoCo's RK4 and qfrc_gravcomp) give the same motion: the two
    # plants, delay lines and holds agree.
    ref = symdyn.simulate(delay=1.0)
    commands = ref["tau_cmd"]
    run = run_delayed(models["baxter_left_urdf"], lambda t, q, qd: commands[round(t / 0.01)],
                      delay=1.0, ts=0.01, duration=6.0, q0=ref["q"][0])
    assert np.array_equal(run["t"], ref["t"])
    assert np.abs(run["q"] - ref["q"]).max() < 1e-10
    assert np.abs(run["qd"] - ref["qd"]).max() < 1e-9
    # symdyn's `tau` is the total torque: the command acting plus the firmware's G(q).
    assert np.abs(run["tau"] + run["gravcomp"] - ref["tau"]).max() < 1e-9


@pytest.mark.parametrize("delay", [0.8, 1.0])
def test_the_controller_converges_on_the_mujoco_plant(models, delay):
    # The paper's controller (symdyn.Controller, the paper's task and setting) in the harness's
    # loop: MuJoCo's plant from Baxter's real URDF (MuJoCo's RK4 at 1 kHz, its gravcomp as the
    # robot's own compensation), the commands through the delay line. The controller's model is
    # the DH robot file, MuJoCo's the URDF: the two agree to ~1e-14 (above), so the run must be
    # symdyn's own closed loop on its own plant, to a small multiple of that.
    c = symdyn.Controller("baxter_left", delay=delay)
    ref = symdyn.simulate(delay=delay)
    run = run_delayed(models["baxter_left_urdf"], c.step, delay=delay, ts=c.ts, duration=6.0,
                      q0=ref["q"][0], initial_torque=c.initial_torque)
    final = np.abs(run["q"][-1] - ref["q_des"][-1]).max()
    window = run["t"] >= 5.0 - 1e-9
    assert np.abs(run["q"][window] - ref["q_des"][window]).max() < 1e-3, final
    # The same closed loop as symdyn's simulator, to well within the tracking error.
    # (Measured: 8.7e-15 rad and 5.2e-14 N·m at D = 0.8 s, 1.0e-14 and 6.4e-14 at 1 s.)
    assert np.abs(run["q"] - ref["q"]).max() < 1e-10
    assert np.abs(run["tau_cmd"] - ref["tau_cmd"]).max() < 1e-9


def test_the_readmes_mujoco_loop_converges(root, capsys, monkeypatch):
    # The README's 20-line loop, run as written (from the workspace root): it must print a
    # final error below a millirad, as its comment says it does.
    text = (root / "README.md").read_text()
    start = text.index('import sys; sys.path.insert(0, "python/tests")')
    block = text[start:text.index("```", start)]
    monkeypatch.chdir(root)
    exec(compile(block, "README.md", "exec"), {})
    printed = float(capsys.readouterr().out.split()[-1])
    assert printed < 1e-3, printed
