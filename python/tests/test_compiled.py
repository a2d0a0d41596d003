"""The compiled-in robots against the generated code's own results (written by the Rust side),
bit for bit: one state per call, batches (through the batched entry points where the robot
has them), and the conversions of the arguments."""

import concurrent.futures

import numpy as np
import pytest

import symdyn
from conftest import FUNCTIONS, as_tuple, shape, stacked


def test_robots_lists_every_compiled_in_robot(expected):
    assert sorted(symdyn.robots()) == sorted(expected)


def test_properties_match_the_generated_code(expected, opened):
    for name, e in expected.items():
        r = opened[name]
        assert r.kind == "compiled"
        assert r.name == name
        assert r.dof == e["dof"]
        assert r.joint_names == e["joint_names"]
        assert np.array_equal(r.limits["effort"], np.array(e["effort"], dtype=float))
        assert r.limits["lower"].shape == (e["dof"],)
        assert np.array_equal(r.parameters, np.array(e["parameters"]))
        assert np.array_equal(r.base_parameters, np.array(e["base_parameters"]))
        assert len(r.base_parameter_names) == e["base_count"]
        assert r.source.endswith(e["source"])
        assert r.has_forward_dynamics


def test_gravity_vector_is_the_robot_files():
    # generated/robots/baxter_left.toml: gravity = [0.0, 0.0, -9.81]
    assert symdyn.Robot("baxter_left").gravity_vector.tolist() == [0.0, 0.0, -9.81]


@pytest.mark.parametrize("function", sorted(FUNCTIONS))
def test_one_state_per_call_is_bit_identical(expected, opened, function):
    args, results = FUNCTIONS[function]
    for name, e in expected.items():
        r, n, b = opened[name], e["dof"], e["base_count"]
        for s in e["states"]:
            got = as_tuple(getattr(r, function)(*[np.array(s[a]) for a in args]))
            assert len(got) == len(results)
            for field, g in zip(results, got):
                want = np.array(s[field]).reshape(shape(field, n, b))
                assert g.shape == want.shape, (name, function, field)
                assert g.dtype == np.float64
                assert np.array_equal(g, want), (name, function, field)


@pytest.mark.parametrize("function", sorted(FUNCTIONS))
def test_a_batch_is_bit_identical(expected, opened, function):
    args, results = FUNCTIONS[function]
    for name, e in expected.items():
        r, n, b = opened[name], e["dof"], e["base_count"]
        states = e["states"]
        got = as_tuple(getattr(r, function)(*[stacked(states, a) for a in args]))
        for field, g in zip(results, got):
            want = stacked(states, field).reshape((len(states),) + shape(field, n, b))
            assert g.shape == want.shape, (name, function, field)
            assert np.array_equal(g, want), (name, function, field)


@pytest.mark.parametrize("name", ["baxter_left", "ur5"])
def test_batched_robots_use_the_lanes_and_stay_bit_identical(opened, name):
    # 1001 states: several lane groups and a partial last one. Every function with a batched
    # entry point in Rust, against one state per call.
    r = opened[name]
    n = r.dof
    rng = np.random.default_rng(7)
    q, qd, qdd = rng.uniform(-3, 3, (3, 1001, n))
    tau = rng.uniform(-40, 40, (1001, n))
    batched = {
        "dynamics": (q, qd),
        "forward_dynamics": (q, qd, tau),
        "inverse_dynamics": (q, qd, qdd),
        "bias": (q, qd),
        "gravity": (q,),
        "mass_matrix": (q,),
        "tool_pose": (q,),
        "tool_jacobian": (q,),
        "base_regressor": (q, qd, qdd),
        "inverse_dynamics_derivatives": (q, qd, qdd),
        "forward_dynamics_derivatives": (q, qd, tau),
    }
    for function, args in batched.items():
        f = getattr(r, function)
        got = as_tuple(f(*args))
        for i in (0, 1, 500, 999, 1000):
            want = as_tuple(f(*[a[i] for a in args]))
            for g, w in zip(got, want):
                assert np.array_equal(g[i], w), (name, function, i)
    assert symdyn.instruction_set() in ("sse2", "avx2", "avx512")


def test_identities_hold(opened):
    rng = np.random.default_rng(3)
    for r in opened.values():
        q, qd, qdd = rng.uniform(-1.5, 1.5, (3, 20, r.dof))
        m, c, g = r.mass_matrix(q), r.coriolis_matrix(q, qd), r.gravity(q)
        # bias = C q̇ + G (a different generated function: Newton–Euler, not Christoffel)
        b = np.einsum("kij,kj->ki", c, qd) + g
        assert np.abs(r.bias(q, qd) - b).max() <= 1e-11 * max(1.0, np.abs(b).max())
        # τ = M q̈ + C q̇ + G, and forward dynamics inverts it (with friction added to τ)
        tau = np.einsum("kij,kj->ki", m, qdd) + b
        assert np.abs(r.inverse_dynamics(q, qd, qdd) - tau).max() <= 1e-10 * np.abs(tau).max()
        back = r.forward_dynamics(q, qd, tau + r.friction(qd))
        assert np.abs(back - qdd).max() <= 1e-8 * max(1.0, np.abs(qdd).max())
        eye = np.einsum("kij,kjl->kil", r.mass_matrix_inverse(q), m)
        assert np.abs(eye - np.eye(r.dof)).max() <= 1e-9
        # Y π = Y_b π_b
        y, yb = r.regressor(q, qd, qdd), r.base_regressor(q, qd, qdd)
        assert np.abs(y @ r.parameters - yb @ r.base_parameters).max() <= 1e-9


def test_lists_integers_and_strided_arrays_are_accepted(opened):
    r = opened["panda"]
    q = np.array([[0.1, -0.4, 0.3, -1.2, 0.2, 1.0, -0.5], [1, 0, 0, -1, 0, 1, 0]])
    want = r.gravity(q)
    assert np.array_equal(r.gravity(q.tolist()), want)
    assert np.array_equal(r.gravity(q[1].astype(np.int64)), want[1])
    assert np.array_equal(r.gravity(np.asfortranarray(q)), want)
    wide = np.zeros((2, 14))
    wide[:, ::2] = q
    assert np.array_equal(r.gravity(wide[:, ::2]), want)
    assert r.gravity(np.zeros((0, 7))).shape == (0, 7)


def test_batches_release_the_gil_and_agree_across_threads(opened):
    r = opened["baxter_left"]
    q, qd = np.random.default_rng(11).uniform(-2, 2, (2, 4, 2000, 7))
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda i: r.coriolis_matrix(q[i], qd[i]), range(4)))
    for i in range(4):
        assert np.array_equal(parallel[i], r.coriolis_matrix(q[i], qd[i]))


def test_time_rust_reports_ns_per_state(opened):
    r = opened["ur5"]
    q = np.zeros((100, 6))
    assert 0 < r.time_rust("mass_matrix", q, repeat=2) < 1e6
    with pytest.raises(symdyn.SymdynError, match="unknown function"):
        r.time_rust("nope", q)


def test_link_poses_and_the_pose_jacobian_pair_match_the_numeric_reference(opened):
    rng = np.random.default_rng(11)
    for r in opened.values():
        if not r.has_forward_dynamics:
            continue
        q = rng.uniform(-1.5, 1.5, (5, r.dof))
        poses = r.link_poses(q)
        assert poses.shape == (5, r.dof, 4, 4)
        # The numeric reference is an independent forward-kinematics recursion.
        assert np.abs(poses - r.numeric().link_poses(q)).max() <= 1e-12
        assert np.array_equal(poses[:, :, 3, :], np.tile([0.0, 0.0, 0.0, 1.0], (5, r.dof, 1)))
        pose, jacobian = r.tool_pose_jacobian(q)
        assert np.array_equal(pose, r.tool_pose(q))
        assert np.array_equal(jacobian, r.tool_jacobian(q))
        one_pose, one_jacobian = r.tool_pose_jacobian(q[0])
        assert one_pose.shape == (4, 4) and one_jacobian.shape == (6, r.dof)
