"""Per-episode metrics of thesis §4.1–4.3 from ground-truth samples.

Jerk: from the body velocities v_t and w_t sampled at the control period dt,
j_t = (x_t - 2 x_{t-1} + x_{t-2}) / dt^2, reported as the mean of |j_t| over
the episode (divided by dt^2: leaving it out is a known mistake elsewhere).
"""
import math

import numpy as np
from scipy.stats import t as student_t


def jerk(values, dt):
    x = np.asarray(values, dtype=np.float64)
    if len(x) < 3:
        return 0.0
    return float(np.mean(np.abs(x[2:] - 2 * x[1:-1] + x[:-2]) / dt ** 2))


def path_length(xs, ys):
    x, y = np.asarray(xs, np.float64), np.asarray(ys, np.float64)
    return float(np.sum(np.hypot(np.diff(x), np.diff(y))))


def episode_metrics(t, x, y, v, w, dt):
    """t, x, y, v, w: the ground-truth samples of one episode, one per control period."""
    return {"steps": max(len(t) - 1, 0), "path_length": path_length(x, y),
            "time": float(t[-1] - t[0]) if len(t) else 0.0,
            "linear_jerk": jerk(v, dt), "angular_jerk": jerk(w, dt)}


def mean_ci95(values):
    """Mean and the half-width of a 95 % confidence interval (Student t) across seeds."""
    x = np.asarray(values, np.float64)
    if len(x) == 0:
        return math.nan, math.nan
    if len(x) == 1:
        return float(x[0]), math.nan
    q = student_t.ppf(0.975, len(x) - 1)
    return float(x.mean()), float(q * x.std(ddof=1) / math.sqrt(len(x)))


def difference_ci95(a, b):
    """mean(a) - mean(b) and the half-width of its 95 % confidence interval (Welch's t, unequal variances):
    two grids' seeds compared. The half-width is nan with fewer than two values on a side, and 0 when
    neither side varies."""
    x, y = np.asarray(a, np.float64), np.asarray(b, np.float64)
    if len(x) == 0 or len(y) == 0:
        return math.nan, math.nan
    diff = float(x.mean() - y.mean())
    if len(x) < 2 or len(y) < 2:
        return diff, math.nan
    vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    if vx + vy == 0:
        return diff, 0.0
    df = (vx + vy) ** 2 / (vx ** 2 / (len(x) - 1) + vy ** 2 / (len(y) - 1))
    return diff, float(student_t.ppf(0.975, df) * math.sqrt(vx + vy))
