"""The classical planner's parameters (config/baseline.yaml): the defaults live here; the YAML file holds the
same values with the reasons for them (a test checks that they agree)."""
import math
from dataclasses import dataclass, fields

from drl_nav.common.config import load, load_file, positive

@dataclass
class PlannerParams:
    max_linear: float = 1.0          # m/s, the policies' range (thesis §3.1)
    max_angular: float = math.pi / 2  # rad/s
    linear_accel: float = 2.5        # m/s^2 of the dynamic window
    angular_accel: float = 6.0       # rad/s^2
    control_period: float = 0.1      # s
    chassis_length: float = 0.455    # m, the P3-DX chassis the simulator drives ...
    chassis_width: float = 0.381
    chassis_behind: float = 0.05     # m its centre lies behind base_link (the axle)
    footprint_margin: float = 0.04   # m added to the circles: map cells are 5 cm, the SLAM pose is ~1 cm off
    lethal_radius: float = 0.36      # m: the global plan does not pass closer
    inflation_radius: float = 1.0    # m: cost decays to zero at this distance
    inflation_weight: float = 3.0    # extra cost per metre at lethal_radius
    plan_resolution: float = 0.1     # m per cell of the Dijkstra grid (the map's cells pooled)
    replan_every: int = 10           # control steps between global plans
    stall_steps: int = 10            # control steps standing still before turning onto the plan
    horizon: float = 2.0             # s a sampled velocity is held
    linear_samples: int = 7
    angular_samples: int = 15
    goal_tolerance: float = 0.2      # m: a trajectory passing this close to the goal is taken at once
    lookahead: float = 0.6           # m ahead of a trajectory's end where its heading is judged
    path_weight: float = 1.0         # cost per m between a trajectory and the global plan
    path_window: float = 3.0         # m of the plan ahead of the robot that count
    clearance_weight: float = 0.5    # cost per unit of inflation cost along the trajectory
    speed_weight: float = 0.3        # cost per m/s below max_linear
    # The velocity-aware variant (policy:=astar_dwa_tracked, drl_nav.planning.tracker): movers tracked in the scan.
    track_gap: float = 0.25          # m between consecutive returns that ends a segment
    track_max_width: float = 1.0     # m: a wider segment is a wall, never a mover
    track_min_radius: float = 0.15   # m: a mover's radius is at least this, however few beams it spans
    track_gate: float = 0.6          # m from a track's prediction within which a segment is that track
    track_alpha: float = 0.5         # alpha-beta filter: the share of the position's residual taken
    track_beta: float = 0.3          # ... and of the residual per second added to the velocity
    track_min_speed: float = 0.2     # m/s: a slower track is a static obstacle, left to the map
    track_max_speed: float = 2.5     # m/s: a faster one is a wrong match; its velocity starts afresh
    track_confirm: int = 3           # scans a track is seen before it counts as a mover
    track_forget: int = 5            # scans a track goes unseen before it is dropped
    track_margin: float = 0.05       # m added to a mover's radius

    def validate(self):
        problem = positive(self, [f.name for f in fields(self)])
        if problem:
            return problem
        if self.track_alpha > 1 or self.track_beta > 1:
            return "track_alpha and track_beta are shares: at most 1, not %r and %r" % (self.track_alpha,
                                                                                        self.track_beta)
        if self.footprint_radius > self.lethal_radius or self.lethal_radius >= self.inflation_radius:
            return "need the footprint's circles (%.3f m) <= lethal_radius < inflation_radius" % self.footprint_radius
        return None

    @classmethod
    def from_dict(cls, values, source="planner parameters"):
        return load(cls, values, source)

    @property
    def footprint_radius(self):
        """Radius of the two circles that cover the chassis, one on each half of its length."""
        return math.hypot(self.chassis_length / 4, self.chassis_width / 2) + self.footprint_margin

    @property
    def footprint_offsets(self):
        """The circles' centres ahead of base_link (m)."""
        return (-self.chassis_behind + self.chassis_length / 4, -self.chassis_behind - self.chassis_length / 4)


def load_planner_params(path):
    """config/baseline.yaml, or another file of the parameters it changes."""
    return load_file(PlannerParams, path)
