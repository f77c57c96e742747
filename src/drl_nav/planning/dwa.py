"""The local controller: the dynamic window approach (Fox et al.) over the costmap and the global potential."""
import math

import numpy as np

from drl_nav.planning.costmap import body_clearance


class DWA:
    """Samples the velocities reachable within one control period, holds each
    for the horizon, drops those that pass too close to an obstacle, and takes
    the one whose end lies lowest on the potential, facing downhill."""

    def __init__(self, params):
        self.p = params

    def window(self, v0, w0):
        p, dt = self.p, self.p.control_period
        vs = np.linspace(max(0.0, v0 - p.linear_accel * dt), min(p.max_linear, v0 + p.linear_accel * dt),
                         p.linear_samples)
        ws = np.linspace(max(-p.max_angular, w0 - p.angular_accel * dt), min(p.max_angular, w0 + p.angular_accel * dt),
                         p.angular_samples)
        V, W = np.meshgrid(vs, ws)
        return V.ravel(), W.ravel()

    def rollout(self, pose, v, w):
        """Poses (n, k, 3) of each sampled (v, w) held for the horizon, in closed form."""
        p = self.p
        t = p.control_period * np.arange(1, int(round(p.horizon / p.control_period)) + 1)
        x0, y0, th0 = pose
        th = th0 + np.outer(w, t)
        straight = np.abs(w) < 1e-6
        ws = np.where(straight, 1.0, w)[:, None]
        vv = v[:, None]
        x = np.where(straight[:, None], x0 + vv * t * math.cos(th0), x0 + vv / ws * (np.sin(th) - math.sin(th0)))
        y = np.where(straight[:, None], y0 + vv * t * math.sin(th0), y0 - vv / ws * (np.cos(th) - math.cos(th0)))
        return np.stack([x, y, th], axis=-1)

    def mover_clearance(self, poses, movers):
        """Gap between the chassis at each of poses (n, k, 3), taken k control periods ahead, and each mover (x, y,
        vx, vy, radius) where it will be then at constant velocity: the centre's gap (n, k) and the chassis's."""
        t = self.p.control_period * np.arange(1, poses.shape[1] + 1)
        mx = movers[None, None, :, 0] + movers[None, None, :, 2] * t[None, :, None]
        my = movers[None, None, :, 1] + movers[None, None, :, 3] * t[None, :, None]
        radius = movers[None, None, :, 4]

        def gap(x, y):
            return (np.hypot(x[..., None] - mx, y[..., None] - my) - radius).min(axis=-1)

        x, y, th = poses[..., 0], poses[..., 1], poses[..., 2]
        body = np.minimum.reduce([gap(x + d * np.cos(th), y + d * np.sin(th)) for d in self.p.footprint_offsets])
        return gap(x, y), body

    def choose(self, pose, v0, w0, costmap, potential, movers=None):
        """(v, w) to command, and whether any sampled trajectory was admissible. movers: tracked movers (x, y,
        vx, vy, radius), whose predicted positions each trajectory must keep clear of over its whole horizon."""
        p = self.p
        v, w = self.window(v0, w0)
        traj = self.rollout(pose, v, w)
        clearance = costmap.clearance(traj[..., 0], traj[..., 1])
        body = body_clearance(costmap, p, traj[..., 0], traj[..., 1], traj[..., 2])
        here = float(body_clearance(costmap, p, *[np.array([c]) for c in pose])[0])
        meets = None
        if movers is not None and len(movers):
            # Each point of a trajectory against where each mover will be when the robot gets there, not where
            # the map saw it last: the map keeps a mover's old cells for about a second and knows no velocity.
            centre, chassis = self.mover_clearance(traj, movers)
            clearance = np.minimum(clearance, centre)
            hit = chassis < p.footprint_radius
            meets = np.where(hit.any(axis=1), hit.argmax(axis=1), hit.shape[1])
        # Already closer than the footprint (the map grew a wall next to the robot): moves that
        # do not bring it closer still are allowed, so it can back out of the situation.
        limit = min(p.footprint_radius, here - 1e-3)
        # Admissible (Fox et al.'s DWA): the robot can brake before the first point that comes too
        # close. An arc that would meet the wall only late in the horizon still counts, up to there,
        # so the robot can turn into a door that a whole 2 s arc would overrun.
        blocked = body < limit
        steps = blocked.shape[1]
        first_blocked = np.where(blocked.any(axis=1), blocked.argmax(axis=1), steps)
        free_run = v * p.control_period * first_blocked
        stopping = v ** 2 / (2 * p.linear_accel) + v * p.control_period  # braking, plus a period to react
        ok = (first_blocked == steps) | ((first_blocked > 0) & (free_run >= stopping))
        valid = np.arange(steps)[None, :] < first_blocked[:, None]
        if meets is not None and ok.any():
            # Braking short of a mover does not keep it off: clear of the movers is a trajectory that meets none
            # within the horizon; with none such, those that meet one latest, which leave the most time.
            clear = ok & (meets == steps)
            ok = clear if clear.any() else ok & (meets == meets[ok].max())
        if not ok.any():
            return 0.0, self._turn_downhill(pose, potential), False
        # Each trajectory is judged at its lowest point, so one that passes the goal within the
        # horizon is not taken for one that overshoots it.
        along = potential.estimate(traj[..., 0], traj[..., 1])
        along = np.where(np.isfinite(along) & valid, along, np.inf)
        # The last of the lowest points: where a turn in place ties everywhere, its final heading counts.
        near_lowest = along <= along.min(axis=1, keepdims=True) + 1e-3
        lowest = along.shape[1] - 1 - np.argmax(near_lowest[:, ::-1], axis=1)
        end = traj[np.arange(len(v)), lowest]
        at_end = along[np.arange(len(v)), lowest]
        ahead_x = end[:, 0] + p.lookahead * np.cos(end[:, 2])
        ahead_y = end[:, 1] + p.lookahead * np.sin(end[:, 2])
        at_ahead = potential.estimate(ahead_x, ahead_y)
        at_ahead = np.where(np.isfinite(at_ahead), at_ahead, at_end + 2 * p.lookahead)
        crowding = np.where(valid, costmap.inflation_cost(clearance), 0.0).max(axis=1)
        cost = at_end + at_ahead + p.clearance_weight * crowding \
            + p.speed_weight * (p.max_linear - v)
        # dwa_local_planner's path distance: stay near the next metres of the global plan, which
        # runs down the middle of doors and gaps; the potential alone lets arcs cut in at a jamb.
        path = potential.path(pose)[: int(p.path_window / potential.res)] if potential.reachable_from_robot else ()
        if len(path):
            off_path = np.hypot(end[:, None, 0] - path[None, :, 0], end[:, None, 1] - path[None, :, 1]).min(axis=1)
            cost = cost + p.path_weight * off_path
        # A trajectory that reaches the goal beats every other; the sooner, the better.
        to_goal = np.hypot(traj[..., 0] - potential.goal[0], traj[..., 1] - potential.goal[1])
        reaches = np.where(valid, to_goal, np.inf).min(axis=1) <= p.goal_tolerance
        cost = np.where(reaches, -100.0 + np.argmax(to_goal <= p.goal_tolerance, axis=1), cost)
        cost = np.where(ok & np.isfinite(at_end), cost, np.inf)
        if not np.isfinite(cost).any():
            return 0.0, self._turn_downhill(pose, potential), False
        best = int(np.argmin(cost))
        return float(v[best]), float(w[best]), True

    def _turn_downhill(self, pose, potential):
        """Rotation in place toward the lowest potential around the robot."""
        angles = np.linspace(-math.pi, math.pi, 36, endpoint=False)
        x = pose[0] + 0.5 * np.cos(pose[2] + angles)
        y = pose[1] + 0.5 * np.sin(pose[2] + angles)
        values = potential.estimate(x, y)
        if not np.isfinite(values).any():
            return self.p.max_angular
        turn = angles[int(np.nanargmin(np.where(np.isfinite(values), values, np.nan)))]
        return float(math.copysign(self.p.max_angular, turn)) if abs(turn) > 1e-6 else 0.0
