"""The link to the robot from Python (issue #22, items 2 and 4): ``delay_jitter``,
``network_delay``, ``packet_loss``, ``measurement_delay`` and ``command_rate_limit`` reach the
run and its report; bad values raise ``SimulationError``; ``Controller`` takes the measurement
delay (it compensates D + S) and refuses the robot-side settings."""

import numpy as np
import pytest

import symdyn


def test_jitter_behind_the_buffer_and_no_loss_are_the_plain_run():
    plain = symdyn.simulate(delay=0.1, duration=0.4)
    jittered = symdyn.simulate(delay=0.1, duration=0.4, delay_jitter=0.08, network_delay=0.02,
                               packet_loss=0.0, seed=3)
    for key in ("q", "qd", "tau", "tau_cmd"):
        assert np.array_equal(plain[key], jittered[key]), key
    net = jittered["report"]["plant"]["network"]
    assert net == {"min_delay": 0.02, "jitter": 0.08, "loss": 0.0, "seed": 3}


def test_the_rate_limit_and_the_measurement_delay_are_reported():
    s = symdyn.simulate(delay=0.1, duration=0.4, measurement_delay=0.02, command_rate_limit=1000,
                        initial="gravity-hold")
    plant = s["report"]["plant"]
    assert plant["measurement_delay"] == 0.02 and plant["command_rate_limit"] == 1000.0
    assert s["summary"]["delay"] == pytest.approx(0.12, abs=1e-12)
    # Every plant step changes the torque by at most 1000 N·m/s · 1 ms, so a sample (ten
    # steps) by at most 10 N·m (with `gravity-hold` the robot adds no gravity term to `tau`).
    assert np.abs(np.diff(s["tau"], axis=0)).max() <= 10.0 * (1 + 1e-9)


def test_bad_link_keywords_raise():
    for kw, match in [
        ({"delay_jitter": -0.01}, "--delay-jitter"),
        ({"delay_jitter": 0.2}, "exceeds the input delay"),
        ({"packet_loss": 1.0}, "--packet-loss"),
        ({"packet_loss": float("nan")}, "--packet-loss"),
        ({"measurement_delay": 0.015}, "whole number of samples"),
        ({"command_rate_limit": 0.0}, "--command-rate-limit"),
    ]:
        with pytest.raises(symdyn.SimulationError, match=match):
            symdyn.simulate(delay=0.1, duration=0.2, **kw)


def test_a_controller_compensates_the_measurement_delay_and_refuses_the_link():
    c = symdyn.Controller("baxter_left", delay=0.5, measurement_delay=0.1)
    assert c.delay == pytest.approx(0.6, abs=1e-12)
    for kw in ({"packet_loss": 0.1}, {"delay_jitter": 0.1}, {"command_rate_limit": 1000.0}):
        with pytest.raises(symdyn.SimulationError):
            symdyn.Controller("baxter_left", delay=0.5, **kw)
