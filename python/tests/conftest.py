"""Shared fixtures: the expected values written by the Rust side (``tests/tests/all/python.rs`` of
symdyn-tests, from the generated code) and the workspace root. Run the suite through
``cargo test -p symdyn-tests --test all python::``, which builds and installs the wheel first."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

import symdyn

# Each method, its arguments (fields of a state in the expected file) and its results.
FUNCTIONS = {
    "mass_matrix": (["q"], ["M"]),
    "coriolis_matrix": (["q", "qd"], ["C"]),
    "gravity": (["q"], ["G"]),
    "mass_matrix_inverse": (["q"], ["Minv"]),
    "bias": (["q", "qd"], ["bias"]),
    "friction": (["qd"], ["F"]),
    "inverse_dynamics": (["q", "qd", "qdd"], ["tau"]),
    "forward_dynamics": (["q", "qd", "tau_in"], ["qdd_out"]),
    "dynamics": (["q", "qd"], ["M", "C", "G", "Minv"]),
    "tool_pose": (["q"], ["T_tip"]),
    "tool_jacobian": (["q"], ["J_tip"]),
    "tool_jacobian_dot_qd": (["q", "qd"], ["Jdot_qd"]),
    "inverse_dynamics_derivatives": (["q", "qd", "qdd"], ["dtau_dq", "dtau_dqd"]),
    "forward_dynamics_derivatives": (
        ["q", "qd", "tau_in"],
        ["dqdd_dq", "dqdd_dqd", "dqdd_dtau"],
    ),
    "regressor": (["q", "qd", "qdd"], ["Y"]),
    "base_regressor": (["q", "qd", "qdd"], ["Yb"]),
}


def shape(field, n, b):
    """The per-state shape of a result field."""
    return {
        "M": (n, n), "C": (n, n), "Minv": (n, n), "G": (n,), "bias": (n,), "F": (n,),
        "tau": (n,), "qdd_out": (n,), "T_tip": (4, 4), "J_tip": (6, n), "Jdot_qd": (6,),
        "dtau_dq": (n, n), "dtau_dqd": (n, n), "dqdd_dq": (n, n), "dqdd_dqd": (n, n),
        "dqdd_dtau": (n, n), "Y": (n, 10 * n), "Yb": (n, b),
    }[field]


def as_tuple(r):
    return r if isinstance(r, tuple) else (r,)


@pytest.fixture(scope="session")
def expected():
    path = os.environ.get("SYMDYN_EXPECTED")
    if not path:
        pytest.fail(
            "SYMDYN_EXPECTED is not set: run the suite with "
            "`cargo test -p symdyn-tests --test all python::`, which writes the expected values"
        )
    return json.loads(Path(path).read_text())


@pytest.fixture(scope="session")
def root():
    return Path(os.environ.get("SYMDYN_ROOT", Path(__file__).resolve().parents[2]))


def stacked(states, field):
    return np.array([s[field] for s in states], dtype=np.float64)


@pytest.fixture(scope="session")
def robot_names(expected):
    return sorted(expected)


@pytest.fixture(scope="session")
def opened():
    return {name: symdyn.Robot(name) for name in symdyn.robots()}
