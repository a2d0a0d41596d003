"""``symdyn.load``: robot files through the symbolic expansion compiled at run time (the JIT),
against their compiled-in twins (≤ 1e-12; the JIT computes the same expressions with the same
math, so in practice they agree bit for bit), and the numeric reference against the generated
code."""

import shutil

import numpy as np
import pytest

import symdyn
from conftest import FUNCTIONS, as_tuple, stacked


def close(a, b, tol):
    return np.abs(a - b).max() <= tol * max(1.0, np.abs(b).max())


@pytest.mark.parametrize("function", sorted(FUNCTIONS))
def test_a_loaded_robot_file_matches_its_compiled_twin(expected, opened, root, function):
    args, results = FUNCTIONS[function]
    for name, e in expected.items():
        loaded = symdyn.load(root / "generated" / e["source"])
        assert loaded.kind == "jit" and loaded.name == name
        states = e["states"][:4]
        values = [stacked(states, a) for a in args]
        got = as_tuple(getattr(loaded, function)(*values))
        want = as_tuple(getattr(opened[name], function)(*values))
        for field, g, w in zip(results, got, want):
            assert g.shape == w.shape
            assert close(g, w, 1e-12), (name, function, field, np.abs(g - w).max())


def test_a_loaded_robot_has_the_same_properties(opened, root):
    r = opened["puma560"]
    loaded = symdyn.load(str(root / "generated/robots/puma560.toml"))
    assert loaded.joint_names == r.joint_names and loaded.dof == r.dof
    assert np.array_equal(loaded.parameters, r.parameters)
    assert close(loaded.base_parameters, r.base_parameters, 1e-12)
    for k in ("lower", "upper", "velocity", "effort"):
        assert np.array_equal(loaded.limits[k], r.limits[k])
    assert np.array_equal(loaded.gravity_vector, r.gravity_vector)


def test_robot_of_a_path_uses_the_compiled_code_only_for_the_same_model(root, tmp_path):
    path = root / "generated/robots/ur5.toml"
    assert symdyn.Robot(str(path)).kind == "compiled"
    edited = tmp_path / "ur5.toml"
    text = path.read_text()
    assert "mass = 3.7" in text
    edited.write_text(text.replace("mass = 3.7", "mass = 3.8", 1))
    assert symdyn.Robot(str(edited)).kind == "jit"


NUMERIC = ["mass_matrix", "coriolis_matrix", "gravity", "mass_matrix_inverse", "bias",
           "friction", "inverse_dynamics", "forward_dynamics", "tool_pose", "tool_jacobian",
           "tool_jacobian_dot_qd"]


@pytest.mark.parametrize("function", NUMERIC)
def test_the_numeric_reference_agrees_with_the_generated_code(expected, opened, function):
    args, results = FUNCTIONS[function]
    for name, e in expected.items():
        r = opened[name]
        num = r.numeric()
        assert num.kind == "numeric"
        values = [stacked(e["states"], a) for a in args]
        got = getattr(num, function)(*values)
        want = getattr(r, function)(*values)
        assert close(got, want, 1e-9), (name, function, np.abs(got - want).max())


def test_numeric_derivatives_agree_to_the_difference_step(opened):
    r = opened["ur5"]
    q, qd, qdd = np.random.default_rng(5).uniform(-1, 1, (3, 6))
    for g, w in zip(r.numeric().inverse_dynamics_derivatives(q, qd, qdd),
                    r.inverse_dynamics_derivatives(q, qd, qdd)):
        assert close(g, w, 1e-6)


def test_a_singular_robot_has_no_inverse(root):
    r = symdyn.load(root / "tests/robots/ur5_point_mass.toml")
    assert not r.has_forward_dynamics
    q = np.zeros(6)
    m = r.mass_matrix(q)
    assert m.shape == (6, 6) and np.isfinite(m).all()
    assert r.inverse_dynamics(q, q, q).shape == (6,)
    for call in (lambda: r.mass_matrix_inverse(q), lambda: r.forward_dynamics(q, q, q),
                 lambda: r.tool_pose(q), lambda: r.numeric().mass_matrix_inverse(q)):
        with pytest.raises(symdyn.NotAvailableError, match="mass matrix is singular"):
            call()


def test_a_urdf_robot_file_loads_with_its_urdf(root, tmp_path):
    for f in ("baxter_left_urdf.toml", "baxter_left.urdf"):
        shutil.copy(root / "generated/robots" / f, tmp_path / f)
    loaded = symdyn.load(tmp_path / "baxter_left_urdf.toml")
    q = np.linspace(-1, 1, 7)
    assert close(loaded.mass_matrix(q), symdyn.Robot("baxter_left_urdf").mass_matrix(q), 1e-12)


@pytest.mark.parametrize("states", [1, 2, 7])
def test_a_loaded_batch_is_its_compiled_twin_state_by_state(opened, root, states):
    # A batch of a robot file runs the JIT's lane functions (two states per call, the odd one
    # alone): each state bit for bit the compiled twin's scalar code at that state.
    rng = np.random.default_rng(states)
    for name in ["baxter_left", "ur5"]:
        loaded, twin = symdyn.load(root / f"generated/robots/{name}.toml"), opened[name]
        n = twin.dof
        values = {"q": rng.uniform(-2, 2, (states, n)), "qd": rng.uniform(-2, 2, (states, n)),
                  "qdd": rng.uniform(-5, 5, (states, n)), "tau_in": rng.uniform(-20, 20, (states, n))}
        for function, (args, _) in FUNCTIONS.items():
            got = as_tuple(getattr(loaded, function)(*(values[a] for a in args)))
            for i in range(states):
                want = as_tuple(getattr(twin, function)(*(values[a][i] for a in args)))
                for g, w in zip(got, want):
                    assert np.array_equal(g[i], w), (name, function, states, i)


def test_a_loaded_batch_names_the_state_that_overflows(root):
    loaded = symdyn.load(root / "generated/robots/ur5.toml")
    qd = np.zeros((5, 6))
    qd[3] = 1e200
    with pytest.raises(symdyn.NonFiniteError, match=r"^state 3: bias\[\d+\] is not finite"):
        loaded.bias(np.zeros((5, 6)), qd)
    with pytest.raises(symdyn.NonFiniteError, match=r"^state 3: tau\[\d+\] is not finite"):
        loaded.inverse_dynamics(np.zeros((5, 6)), qd, np.zeros((5, 6)))


def test_a_mimic_robot_files_regressor_has_ten_columns_per_chain_body(root):
    """The mimic joint's body has parameters of its own: Y is n × 10·bodies, and Y π is the
    inverse dynamics without the armature (Y π = τ − (Aᵀ diag(armature) A) q̈, here with q̈ = 0
    so that the armature drops out)."""
    r = symdyn.load(str(root / "tests/robots/mimic/planar_mimic.toml"))
    n, bodies = r.dof, r.parameters.size // 10
    assert bodies > n
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.zeros(n)
    y = r.regressor(q, qd, qdd)
    assert y.shape == (n, 10 * bodies)
    tau = r.inverse_dynamics(q, qd, qdd)
    assert close(y @ r.parameters, tau, 1e-10), np.abs(y @ r.parameters - tau).max()
