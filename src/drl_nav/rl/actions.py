"""The agents act in [-1, 1]^2; the robot takes v in [0, 1] m/s and w in [-pi/2, pi/2] rad/s (thesis §3.1)."""
import math

import numpy as np

MAX_LINEAR, MAX_ANGULAR = 1.0, math.pi / 2


def to_velocity(action, max_linear=MAX_LINEAR, max_angular=MAX_ANGULAR):
    a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    return float((a[0] + 1.0) * 0.5 * max_linear), float(a[1] * max_angular)


def from_velocity(linear, angular, max_linear=MAX_LINEAR, max_angular=MAX_ANGULAR):
    """The action that to_velocity maps to (linear, angular), for controllers that think in velocities."""
    return np.clip(np.array([2.0 * linear / max_linear - 1.0, angular / max_angular], np.float32), -1.0, 1.0)
