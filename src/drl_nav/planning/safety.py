"""What stands between a policy and a robot's motors (navigate.launch), and what ends a goal: the safety layer
and the goal monitor, with their configuration (config/navigate.yaml holds the same values with the reasons).
No ROS: the node hands in the clock, the latest returns in base_link and the policy's command."""
import math
from dataclasses import dataclass, field, fields

import numpy as np

from drl_nav.common.config import load_file, positive


@dataclass
class SafetyConfig:
    stale_after: float = 0.3        # s: a scan or odometry older than this stops the robot
    stop_distance: float = 0.2      # m of free floor the chassis keeps ahead of it along its arc
    side_margin: float = 0.05       # m each side of the chassis the arc's corridor is wider
    linear_accel: float = 2.5       # m/s^2, as the baseline's dynamic window
    linear_decel: float = 4.0       # m/s^2: the P3-DX's motors brake harder than they speed up
    angular_accel: float = 6.0      # rad/s^2
    max_linear: float = 1.0         # m/s, the policies' range (thesis §3.1)
    max_angular: float = math.pi / 2
    chassis_length: float = 0.455   # m, the P3-DX chassis (as config/baseline.yaml)
    chassis_width: float = 0.381
    chassis_behind: float = 0.05    # m its centre lies behind base_link (the axle)

    def validate(self):
        return positive(self, [f.name for f in fields(self)])

    @property
    def front(self):
        """How far the chassis reaches ahead of base_link."""
        return 0.5 * self.chassis_length - self.chassis_behind


@dataclass
class GoalConfig:
    time_limit: float = 120.0       # s before a goal is aborted (timeout); the test worlds' episodes take < 50
    progress_window: float = 30.0   # s within which the goal must come progress_distance closer ...
    progress_distance: float = 0.5  # m ... or the goal is aborted (no progress)
    blocked_limit: float = 10.0     # s of the safety layer holding the robot before the goal is aborted
    sensor_limit: float = 5.0       # s without a fresh scan or odometry before the goal is aborted

    def validate(self):
        return positive(self, [f.name for f in fields(self)])


@dataclass
class NavigateConfig:
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    goal: GoalConfig = field(default_factory=GoalConfig)
    # Height of base_link above the ground (m): the cloud state's band is measured from the ground; the
    # simulator's base_link lies on it, as REP 105's base_footprint does.
    base_height: float = 0.0
    floor: float = 0.12             # m: cloud points lower than this are the floor (config/sim.yaml state/floor)
    top: float = 0.5                # m: the robot drives under anything higher (state/top)

    def validate(self):
        if not (0 <= self.floor < self.top and math.isfinite(self.top) and math.isfinite(self.base_height)):
            return "need 0 <= floor < top, finite base_height (floor %r, top %r, base_height %r)" % (
                self.floor, self.top, self.base_height)
        return None


def load_navigate_config(path):
    """config/navigate.yaml, or another file of the fields it changes."""
    return load_file(NavigateConfig, path)


class SafetyLayer:
    """Filters the policy's (v, w) before it reaches the motors:
    - stale input: a scan or odometry older than stale_after stops the robot at once (no ramp: it is not known
      what is ahead);
    - obstacles: a return inside the corridor the chassis sweeps along the commanded arc over its braking
      distance plus stop_distance takes the forward speed to zero; turning in place stays allowed, so the
      policy can turn away from what it faces;
    - acceleration limits on both speeds, braking at linear_decel.
    It remembers the last command it let through (the ramp's start) and why it last held the robot."""

    def __init__(self, config):
        self.c = config
        self.v = self.w = 0.0
        self.reason = ""

    def reset(self):
        self.v = self.w = 0.0
        self.reason = ""

    def filter(self, v, w, dt, scan_age, odom_age, points_xy):
        """The command to send: v, w the policy's; dt the control period; ages in s (None: never received);
        points_xy (n, 2) the latest returns in base_link. Sets self.reason: '' when the command passed as it
        was (ramped), else stale_scan, stale_odom or obstacle."""
        c = self.c
        if not (math.isfinite(v) and math.isfinite(w)):
            raise ValueError("the policy's command (%r, %r) is not finite" % (v, w))
        v = min(max(v, 0.0), c.max_linear)
        w = min(max(w, -c.max_angular), c.max_angular)
        for name, age in (("stale_scan", scan_age), ("stale_odom", odom_age)):
            if age is None or age > c.stale_after:
                self.v = self.w = 0.0
                self.reason = name
                return 0.0, 0.0
        self.reason = ""
        dv_up, dv_down, dw = c.linear_accel * dt, c.linear_decel * dt, c.angular_accel * dt
        v = min(max(v, self.v - dv_down), self.v + dv_up)
        w = min(max(w, self.w - dw), self.w + dw)
        if v > 0 and self.blocked(v, w, points_xy):
            v, self.reason = 0.0, "obstacle"
        self.v, self.w = v, w
        return v, w

    def blocked(self, v, w, points_xy):
        """Whether a return lies in the chassis's corridor along the arc of (v, w) over the braking distance at
        v plus stop_distance."""
        pts = np.asarray(points_xy, np.float64).reshape(-1, 2)
        c = self.c
        reach = v * v / (2 * c.linear_decel) + c.stop_distance
        if pts.size == 0:
            return False
        # Poses along the arc every 5 cm; at each the part of the chassis ahead of its axle, widened by the side
        # margin, and the reach beyond its front: a point inside any of them is in the way.
        s = np.arange(0.0, reach + 0.05, 0.05)
        k = w / v if v > 1e-6 else 0.0
        th = k * s
        if abs(k) > 1e-9:
            x0, y0 = np.sin(th) / k, (1 - np.cos(th)) / k
        else:
            x0, y0 = s, np.zeros_like(s)
        dx, dy = pts[None, :, 0] - x0[:, None], pts[None, :, 1] - y0[:, None]
        cos, sin = np.cos(th)[:, None], np.sin(th)[:, None]
        ahead, across = dx * cos + dy * sin, -dx * sin + dy * cos
        half = 0.5 * c.chassis_width + c.side_margin
        inside = (ahead > 0) & (ahead <= c.front + 0.05) & (np.abs(across) <= half)
        return bool(inside.any())


class GoalMonitor:
    """Why a goal should end, from the clock, the distance to it and the safety layer's verdicts: reached,
    or aborted with the reason (timeout, no progress, collision risk, no sensor data)."""

    def __init__(self, config, goal_radius):
        self.c, self.goal_radius = config, float(goal_radius)

    def begin(self, now, distance):
        self.start = self.best_at = now
        self.best = distance
        self.held_since = self.stale_since = None

    def verdict(self, now, distance, reason):
        """'' to go on, 'reached', or an abort's reason in words; reason: the safety layer's last one."""
        c = self.c
        if distance < self.goal_radius:
            return "reached"
        if distance < self.best - c.progress_distance:
            self.best, self.best_at = distance, now
        stale = reason.startswith("stale")
        self.stale_since = (self.stale_since if self.stale_since is not None else now) if stale else None
        self.held_since = (self.held_since if self.held_since is not None else now) if reason == "obstacle" else None
        if now - self.start > c.time_limit:
            return "timeout: %.0f s without reaching the goal (goal/time_limit)" % c.time_limit
        if self.stale_since is not None and now - self.stale_since > c.sensor_limit:
            return "no sensor data: %s for %.0f s (goal/sensor_limit)" % (reason.replace("_", " "), c.sensor_limit)
        if self.held_since is not None and now - self.held_since > c.blocked_limit:
            return "collision risk: an obstacle in the way for %.0f s (goal/blocked_limit)" % c.blocked_limit
        if now - self.best_at > c.progress_window:
            return "no progress: not %.1f m closer in %.0f s (goal/progress_window)" % (c.progress_distance,
                                                                                      c.progress_window)
        return ""
