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
    for key in ("q", "qd", "q_des", "qd_des", "e1", "tau_cmd", "tau", "q_pred", "effort"):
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


def test_series_elastic_actuators_and_torque_sensors():
    # `plant_sea=True` is Baxter's actuators (`--plant-sea`), three numbers the same on every
    # joint; the summary says which were on.
    run = dict(delay=0.1, duration=0.5, initial="gravity-hold")
    baxter = symdyn.simulate(plant_sea=True, **run)["report"]["plant"]["effects"]["sea"]
    assert baxter["preset"] == "baxter"
    assert [j["stiffness"] for j in baxter["joints"]] == [843.0] * 4 + [250.0] * 3
    uniform = symdyn.simulate(plant_sea=[300.0, 0.05, 2.0], **run)["report"]["plant"]["effects"]
    assert uniform["sea"]["joints"] == [pytest.approx({
        "stiffness": 300.0, "motor_inertia": 0.05, "torque_gain": 2.0,
        # The critically damped loop against a still link: D = 2√(B(1 + K)/k), ω = √(k(1 + K)/B).
        "torque_damping": 2.0 * np.sqrt(0.05 * 3.0 / 300.0),
        "torque_bandwidth": np.sqrt(300.0 * 3.0 / 0.05),
    }, rel=1e-12)]
    assert symdyn.simulate(**run)["report"]["plant"]["effects"]["sea"] is None
    # With gravity hold the plant adds no compensation: the reported effort is the sensors'
    # reading, a multiple of the resolution (after the first sample, the initial torque).
    ideal = symdyn.simulate(**run)
    q = symdyn.simulate(torque_sensor_resolution=0.05, **run)
    steps = q["effort"][1:] / 0.05
    assert np.abs(steps - np.round(steps)).max() < 1e-9
    assert np.abs(q["effort"][1:] - ideal["effort"][1:]).max() <= 0.025 + 1e-12
    # Noise σ shows in the effort (50 × 7 Gaussian draws: the sample deviation within 5 standard
    # errors σ/√(2(n − 1)), ≈ 27 %), not in the torque the joints get.
    sigma = 0.1
    n = symdyn.simulate(torque_sensor_noise=sigma, seed=3, **run)
    d = (n["effort"][1:] - ideal["effort"][1:]).ravel()
    assert abs(d.std(ddof=1) - sigma) < 5 * sigma / np.sqrt(2 * (d.size - 1))
    assert np.array_equal(n["tau"], ideal["tau"])
    for key, bad, message in (
        ("plant_sea", [0.0, 0.1, 4.0], "stiffness"),
        ("plant_sea", [843.0, 0.1], "three numbers"),
        ("plant_sea", "stiff", "plant_sea"),
        ("torque_sensor_resolution", 0.0, "--torque-sensor-resolution"),
        ("torque_sensor_noise", float("nan"), "--torque-sensor-noise"),
    ):
        with pytest.raises(symdyn.SimulationError, match=message):
            symdyn.simulate(delay=0.1, duration=0.2, **{key: bad})


def test_the_incremental_predictor_is_the_resimulation_on_an_exact_plant():
    # `scheme="incremental"` (an extension): with the audit it also runs the full
    # re-simulation at every step; on the exact plant the two predictions agree to the plant
    # integrator's rounding, and so do the closed loops.
    run = dict(delay=0.5, duration=1.5)
    full = symdyn.simulate(**run)
    inc = symdyn.simulate(scheme="incremental", incremental_audit=True, **run)
    stats = inc["summary"]["incremental"]
    assert inc["summary"]["scheme"] == "incremental-mid"
    assert stats["steps"] == len(inc["t"])
    assert stats["max_audited"] < 1e-9
    assert np.abs(inc["q"] - full["q"]).max() < 1e-9
    assert full["summary"]["incremental"] is None
    with pytest.raises(symdyn.SimulationError, match="incremental-tolerance"):
        symdyn.simulate(scheme="incremental", incremental_tolerance=0.0, **run)
    with pytest.raises(symdyn.SimulationError, match="need --scheme incremental"):
        symdyn.simulate(incremental_refresh=5, **run)
    with pytest.raises(symdyn.SimulationError, match="fixed model"):
        symdyn.simulate(scheme="incremental", disturbance_estimate=True, **run)
