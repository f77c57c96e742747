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

    def validate(self):
        problem = positive(self, [f.name for f in fields(self)])
        if problem:
            return problem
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
