"""``symdyn.simulate``: the delay controller as ``symdyn simulate`` runs it; arrays of the run
checked against the summary's own definitions, and the command line's errors."""

import numpy as np
import pytest

import symdyn


def test_a_run_returns_arrays_and_the_summary():
    s = symdyn.simulate(delay=0.1, duration=0.5)
    n, k = 7, 51  # Ts = 0.01 s: samples at 0, 0.01, …, 0.5
    assert s["joint_names"] == symdyn.Robot("baxter_left").joint_names
    assert s["t"].shape == (k,) and abs(s["t"][1] - 0.01) < 1e-12
    for key in ("q", "qd", "q_des", "qd_des", "e1", "tau_cmd", "tau", "q_pred"):
        assert s[key].shape == (k, n), key
        assert np.isfinite(s[key]).all()
    assert np.array_equal(s["e1"], s["q_des"] - s["q"])
    summary = s["summary"]
    assert summary["delay"] == 0.1 and summary["predictor"] is True
    t0, t1 = summary["window"]
    inside = (s["t"] >= t0 - 1e-12) & (s["t"] <= t1 + 1e-12)
    assert summary["max_err_window"] == pytest.approx(np.abs(s["e1"][inside]).max(), rel=1e-12)
    assert summary["peak_torque"] == pytest.approx(np.abs(s["tau"]).max(axis=0), rel=1e-12)
    assert s["report"]["robot"] == "baxter_left"
    assert s["report"]["summary"] == summary


def test_the_torque_acts_after_the_delay():
    # `tau` is the total joint torque the plant applies; with `initial="gravity-hold"` the
    # robot adds no gravity compensation of its own, so it is the command, one delay later
    # (with `zero`, the default, it also holds the firmware's gravity compensation).
    s = symdyn.simulate(delay=0.05, duration=0.3, no_predictor=True, initial="gravity-hold",
                        alpha=[5.0] * 7, beta=5)
    d = 5  # samples
    assert np.array_equal(s["tau"][d:], s["tau_cmd"][:-d])
    assert s["summary"]["predictor"] is False
    assert s["summary"]["feedback_through_delay"] == "state"


def test_another_plant():
    p = symdyn.simulate(delay=0.1, duration=0.2, plant_model="baxter_left_urdf")
    assert p["report"]["plant"]["model"] == "baxter_left_urdf"


def test_bad_settings_have_the_command_lines_messages_or_name_the_keyword():
    with pytest.raises(symdyn.SimulationError, match="not a whole number of samples"):
        symdyn.simulate(delay=0.015)
    with pytest.raises(symdyn.SimulationError, match="--duration"):
        symdyn.simulate(delay=0.1, duration=-1)
    with pytest.raises(symdyn.SimulationError, match="unknown keyword argument `colour`"):
        symdyn.simulate(delay=0.1, colour="red")
    with pytest.raises(symdyn.SimulationError, match="--alpha takes one value or 7"):
        symdyn.simulate(delay=0.1, alpha=[1.0, 2.0])
    with pytest.raises(symdyn.SimulationError, match="returns the run"):
        symdyn.simulate(delay=0.1, out="somewhere")
    with pytest.raises(symdyn.UnknownRobotError, match="nope"):
        symdyn.simulate(delay=0.1, robot="nope")
    with pytest.raises(symdyn.SimulationError, match="delay"):
        symdyn.simulate()


def test_integral_action_reaches_the_run_and_bad_gains_raise():
    # Integral action (an extension beyond the paper) from the keyword, as `--integral`.
    fixed = symdyn.simulate(delay=0.5, duration=0.6, integral=2.0)["summary"]
    assert fixed["integral_gain"] == 2.0
    auto = symdyn.simulate(delay=0.5, duration=0.6, integral="auto")["summary"]
    # Routh at D = 0: s³ + 6s² + 9s + k is stable for k < 6 · 9 = 54 (α = β = 3), and a delay
    # only lowers that margin; `auto` is a third of the margin at the run's D.
    assert 0.0 < auto["integral_margin"] < 54.0
    assert auto["integral_gain"] == pytest.approx(auto["integral_margin"] / 3.0, rel=1e-12)
    assert symdyn.simulate(delay=0.5, duration=0.6)["summary"]["integral_gain"] is None
    for bad in (-1.0, "fast", float("nan")):
        with pytest.raises(symdyn.SimulationError):
            symdyn.simulate(delay=0.5, duration=0.6, integral=bad)
    with pytest.raises(symdyn.SimulationError):
        symdyn.simulate(delay=0.5, duration=0.6, integral=1.0, robot_side_loop="mhat:20")
