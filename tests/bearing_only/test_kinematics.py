"""The exact zero-order-hold step against a fine forward Euler, and its special cases."""

import numpy as np
import pytest

from problems.bearing_only.kinematics import arc_step, euler_step, exact_step, propagate, propagate_vectors


def fine_euler(x, y, theta, speed, turn_rate, duration, n_sub):
    h = duration / n_sub
    for _ in range(n_sub):
        x, y = x + speed * h * np.cos(theta), y + speed * h * np.sin(theta)
        theta = theta + turn_rate * h
    return x, y, theta


@pytest.mark.parametrize("turn_rate", [0.0, 1e-9, 0.05, -0.2618, 0.2618])
def test_exact_step_matches_fine_euler(turn_rate):
    x, y, theta = 20.0, 20.0, 0.5
    ex = exact_step(x, y, theta, 30.0, turn_rate, 0.1)
    fe = fine_euler(x, y, theta, 30.0, turn_rate, 0.1, 20000)
    # forward Euler's global error is O(h): V T (omega T) / n_sub ~ 4e-6 m here
    assert abs(ex[0] - fe[0]) < 2e-5 and abs(ex[1] - fe[1]) < 2e-5
    assert abs(np.angle(np.exp(1j * (ex[2] - fe[2])))) < 1e-10  # the reference sums 20000 rounded increments


def test_exact_step_over_long_arc_stays_on_its_circle():
    # a full 2 s at the maximal turn rate: the arc's centre is V / omega to the left of the start
    speed, turn_rate, theta = 10.0, 0.2618, 1.0
    centre = np.array([np.cos(theta + np.pi / 2), np.sin(theta + np.pi / 2)]) * speed / turn_rate
    for duration in (0.1, 0.7, 2.0, 20.0):
        x, y, _ = exact_step(0.0, 0.0, theta, speed, turn_rate, duration)
        assert np.hypot(x - centre[0], y - centre[1]) == pytest.approx(speed / turn_rate, rel=1e-12)


def test_euler_next_position_does_not_depend_on_turn_rate():
    a = euler_step(0.0, 0.0, 0.3, 20.0, -0.2, 0.1)
    b = euler_step(0.0, 0.0, 0.3, 20.0, 0.2, 0.1)
    assert a[:2] == b[:2] and a[2] != b[2]


def test_vector_form_matches_angle_form():
    rng = np.random.default_rng(3)
    x, y, theta = rng.uniform(-100, 100, 3)
    speed, turn_rate = rng.uniform(5, 30, 50), rng.uniform(-0.26, 0.26, 50)
    for integrator, n_steps in (("exact", 1), ("exact", 7), ("euler", 1), ("euler", 4)):
        x1, y1, th1 = propagate(x, y, theta, speed, turn_rate, 0.1, n_steps, integrator)
        heading = (np.cos(theta), np.sin(theta))
        x2, y2, c2, s2 = propagate_vectors(x, y, *heading, speed, turn_rate, 0.1, n_steps, integrator)
        np.testing.assert_allclose(x1, x2, atol=1e-9)
        np.testing.assert_allclose(y1, y2, atol=1e-9)
        np.testing.assert_allclose(np.cos(th1), c2, atol=1e-12)
        np.testing.assert_allclose(np.sin(th1), s2, atol=1e-12)


def test_exact_horizon_is_one_arc():
    one = arc_step(0.0, 0.0, 1.0, 0.0, 12.0, 0.1, 1.0)
    ten = propagate_vectors(0.0, 0.0, 1.0, 0.0, 12.0, 0.1, 0.1, 10, "exact")
    stepwise = (0.0, 0.0, 1.0, 0.0)
    for _ in range(10):
        stepwise = arc_step(*stepwise, 12.0, 0.1, 0.1)
    np.testing.assert_allclose(one, ten, atol=1e-12)
    np.testing.assert_allclose(one, stepwise, atol=1e-10)
