"""Bad input: every case raises the documented ``SymdynError`` subclass with a message naming
the argument (and state and element), the file or the setting; nothing crashes the
interpreter and nothing non-finite is returned."""

import numpy as np
import pytest

import symdyn


@pytest.fixture(scope="module")
def baxter():
    return symdyn.Robot("baxter_left")


def test_every_error_is_a_symdyn_error_and_a_value_error():
    for cls in (symdyn.ShapeError, symdyn.DTypeError, symdyn.NonFiniteError,
                symdyn.UnknownRobotError, symdyn.RobotFileError, symdyn.NotAvailableError,
                symdyn.SimulationError):
        assert issubclass(cls, symdyn.SymdynError)
    assert issubclass(symdyn.SymdynError, ValueError)


@pytest.mark.parametrize("bad", [np.zeros(6), np.zeros(8), np.zeros((3, 6)), np.zeros((2, 3, 7)),
                                 np.zeros(()), np.zeros((7, 1))])
def test_a_wrong_shape_names_the_argument_and_the_shape(baxter, bad):
    with pytest.raises(symdyn.ShapeError, match=r"`q` has shape .*the robot needs \(7,\) or \(k, 7\)"):
        baxter.mass_matrix(bad)


def test_arguments_must_agree_on_the_states(baxter):
    with pytest.raises(symdyn.ShapeError, match="batch argument `qd` has 4 states, expected 3"):
        baxter.coriolis_matrix(np.zeros((3, 7)), np.zeros((4, 7)))
    with pytest.raises(symdyn.ShapeError, match="give every argument one state"):
        baxter.coriolis_matrix(np.zeros(7), np.zeros((1, 7)))
    with pytest.raises(symdyn.ShapeError, match="`tau` has shape"):
        baxter.forward_dynamics(np.zeros(7), np.zeros(7), np.zeros(6))


@pytest.mark.parametrize("bad", [np.array(["a"] * 7), np.zeros(7, dtype=complex),
                                 np.array([None] * 7), "1234567", [[1, 2], [3]]])
def test_a_wrong_dtype_is_a_dtype_error(baxter, bad):
    with pytest.raises(symdyn.DTypeError, match="`q`"):
        baxter.gravity(bad)


def test_nan_and_infinity_in_a_state_name_the_element(baxter):
    q = np.zeros((3, 7))
    q[1, 2] = np.nan
    with pytest.raises(symdyn.NonFiniteError, match=r"q\[1\]\[2\]: expected a finite number, found NaN"):
        baxter.mass_matrix(q)
    qd = np.zeros(7)
    qd[4] = np.inf
    with pytest.raises(symdyn.NonFiniteError, match=r"qd\[4\]: expected a finite number, found inf"):
        baxter.bias(np.zeros(7), qd)
    # the lanes of a batch: a NaN state is refused before anything runs
    with pytest.raises(symdyn.NonFiniteError):
        baxter.dynamics(q, np.zeros((3, 7)))


def test_a_result_that_overflows_is_an_error_not_returned(baxter):
    # the bias is quadratic in q̇: 1e200² overflows
    qd = np.full((2, 7), 1e200)
    with pytest.raises(symdyn.NonFiniteError, match=r"state 0: bias\[\d+\] is not finite"):
        baxter.bias(np.zeros((2, 7)), qd)
    with pytest.raises(symdyn.NonFiniteError, match=r"tau\[\d+\] is not finite"):
        baxter.inverse_dynamics(np.zeros(7), np.zeros(7), np.full(7, 1e308))
    # the batched entry point (lanes): the same check
    with pytest.raises(symdyn.NonFiniteError, match=r"state \d+: qdd\[\d+\] is not finite"):
        baxter.forward_dynamics(np.zeros((9, 7)), np.full((9, 7), 1e200), np.zeros((9, 7)))


def test_an_unknown_robot_has_the_command_lines_message():
    with pytest.raises(symdyn.UnknownRobotError, match="unknown robot `nope`: not a compiled-in robot"):
        symdyn.Robot("nope")


def test_a_bad_robot_file_names_the_file_the_link_and_the_field(root, tmp_path):
    text = (root / "generated/robots/ur5.toml").read_text()
    bad = tmp_path / "broken.toml"
    bad.write_text(text.replace("mass = 3.7", "mass = -3.7", 1))
    with pytest.raises(symdyn.RobotFileError, match=r"broken\.toml.*mass.*negative"):
        symdyn.load(bad)
    with pytest.raises(symdyn.RobotFileError, match="missing.toml"):
        symdyn.load(tmp_path / "missing.toml")
    garbage = tmp_path / "garbage.toml"
    garbage.write_text("this is = = not toml")
    with pytest.raises(symdyn.RobotFileError, match="garbage.toml"):
        symdyn.load(garbage)


def test_the_numeric_reference_has_no_regressor(baxter):
    z = np.zeros(7)
    with pytest.raises(symdyn.NotAvailableError, match="no regressor"):
        baxter.numeric().regressor(z, z, z)
