"""The metrics against trajectories whose values are known by hand."""
import math

import numpy as np
import pytest

from drl_nav.analysis.metrics import difference_ci95, episode_metrics, jerk, mean_ci95

DT = 0.1


def test_straight_line_at_constant_speed():
    t = np.arange(51) * DT
    v = np.full_like(t, 0.8)
    m = episode_metrics(t, 0.8 * t, np.zeros_like(t), v, np.zeros_like(t), DT)
    assert m["steps"] == 50 and m["time"] == pytest.approx(5.0)
    assert m["path_length"] == pytest.approx(4.0)
    assert m["linear_jerk"] == 0.0 and m["angular_jerk"] == 0.0


def test_circle():
    r, w = 2.0, 0.5  # a full circle takes 4 pi s
    t = np.arange(0, 4 * math.pi + 1e-9, DT)
    x, y = r * np.cos(w * t), r * np.sin(w * t)
    m = episode_metrics(t, x, y, np.full_like(t, r * w), np.full_like(t, w), DT)
    assert m["path_length"] == pytest.approx(r * w * t[-1], rel=1e-3)  # chords, nearly the arc
    assert m["angular_jerk"] == 0.0


def test_constant_acceleration_has_no_jerk_and_a_cubic_ramp_has_known_jerk():
    t = np.arange(40) * DT
    assert jerk(0.3 * t, DT) == pytest.approx(0.0, abs=1e-9)  # v = a t
    J = 2.5
    assert jerk(0.5 * J * t ** 2, DT) == pytest.approx(J)  # v = J t^2 / 2: dv^2/dt^2 = J
    # Without the division by dt^2 the figure would be 100 times too small at dt = 0.1.
    assert jerk(0.5 * J * t ** 2, DT) == pytest.approx(100 * np.mean(np.abs(np.diff(0.5 * J * t ** 2, 2))))


def test_a_velocity_step_gives_the_expected_spikes():
    v = np.array([0.0, 0.0, 1.0, 1.0, 1.0])
    # second differences: 1, -1, 0 -> |j| = 100, 100, 0 per s^2 ... mean 66.7
    assert jerk(v, DT) == pytest.approx(200.0 / 3)


def test_confidence_interval():
    m, h = mean_ci95([1.0, 2.0, 3.0])
    assert m == 2.0 and h == pytest.approx(4.302653 * 1.0 / math.sqrt(3))
    assert math.isnan(mean_ci95([5.0])[1])
    # Student t's 97.5 % quantile with 11 degrees of freedom is 2.200985: the hand-typed table this replaced said
    # 2.1 for 11 to 30 seeds.
    twelve = np.arange(12.0)
    assert mean_ci95(twelve)[1] == pytest.approx(2.200985 * twelve.std(ddof=1) / math.sqrt(12), rel=1e-6)


def test_the_difference_of_two_grids_means_has_welchs_interval():
    # Equal spreads and sizes: Welch's degrees of freedom are 2 (n - 1) = 4, t = 2.776, se = sqrt(2 * (1/3) / 3).
    d, h = difference_ci95([64, 63, 64], [61, 62, 61])
    assert d == pytest.approx(7 / 3) and h == pytest.approx(2.7764 * math.sqrt(2 / 9), rel=1e-4)
    # One tight side: the degrees of freedom fall towards the other side's n - 1 = 2 (t = 4.303).
    d, h = difference_ci95([59, 57, 54], [60, 60, 60])
    assert d == pytest.approx(-3.3333, rel=1e-4) and h > 4.0 * math.sqrt(np.var([59, 57, 54], ddof=1) / 3)
    assert difference_ci95([64, 64], [64, 64, 64]) == (0.0, 0.0)
    assert math.isnan(difference_ci95([64], [60, 61])[1]) and math.isnan(difference_ci95([], [1, 2])[0])
