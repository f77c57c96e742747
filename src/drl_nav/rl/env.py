"""The navigation environment over ROS (thesis §3.1): reset()/step(action) on
the simulator's lockstep services, with the mapper's per-step gain for the
SLAM-based rewards.

State (25 numbers): the 21 sector minima of the front 180° scan divided by the
lidar's range, the goal distance divided by 10 m, the heading error normalised
by eq. 3, and the previous action (at a reset, env/initial_action's). With
guidance:=path the goal is the one along the plan on the mapper's grid
(drl_nav.planning.guide.PathGuide). Actions in [-1, 1]^2 map to v in [0, 1] m/s and w
in [-pi/2, pi/2] rad/s.
"""
import math

import numpy as np

from drl_nav.common.episodes import load_episodes
from drl_nav.rl.actions import to_velocity
from drl_nav.rl.config import INITIAL_ACTIONS
from drl_nav.rl.state import SECTORS, build_state

OBS_DIM, ACT_DIM = SECTORS + 4, 2
STATE_NAMES = ["sector_%02d" % i for i in range(SECTORS)] + ["goal_distance", "goal_heading", "prev_action_linear",
                                                             "prev_action_angular"]


class ObservationError(RuntimeError):
    """The simulator answered with something that cannot enter the network (NaN, wrong size)."""


class NavEnv:
    def __init__(self, sim, reward, mapper=None, max_steps=300, eval_episodes_file=None, eval_seed=10 ** 6,
                 curriculum_start=0.0, curriculum_steps=0, cell_area=0.0025, guide=None, initial_action="zero",
                 state_source="", drawn_eval_episodes=0, extra_rewards=None):
        # extra_rewards {label: Reward}: also computed at every step, from the same inputs, into info's
        # "extra_rewards" (the evaluator's yardstick beside a policy's own training reward).
        self.extra_rewards = dict(extra_rewards or {})
        for r in [reward] + list(self.extra_rewards.values()):
            if r.needs_gain and mapper is None:
                raise ValueError("the %s reward needs the mapper's gain" % r.name)
        if guide is not None and mapper is None:
            raise ValueError("the path guide needs the mapper's pose estimate")
        if initial_action not in INITIAL_ACTIONS:
            raise ValueError("env/initial_action: unknown '%s' (choose from %s)" % (initial_action,
                                                                                   ", ".join(INITIAL_ACTIONS)))
        self.initial_action = np.array(INITIAL_ACTIONS[initial_action], np.float32)
        # scan or cloud: told to the simulator at each reset, so that a policy sees what it was trained on
        # whatever the simulator was started with; "": as it is.
        self.state = {"state_source": state_source} if state_source else {}
        # guide (guidance:=path): begin(obs, pose) at each reset and goal(obs, pose) -> (distance,
        # heading error) at each step replace the state's goal with one along the plan on the map.
        self.sim, self.reward, self.mapper, self.guide = sim, reward, mapper, guide
        self.max_steps, self.eval_seed, self.cell_area = int(max_steps), int(eval_seed), float(cell_area)
        self.curriculum_start, self.curriculum_steps = float(curriculum_start), int(curriculum_steps)
        # A world without fixed episodes (no .episodes.yaml) is evaluated on drawn_eval_episodes episodes that the
        # simulator draws from the seeds eval_seed + i: the same episodes at every evaluation.
        self.fixed = load_episodes(eval_episodes_file) if eval_episodes_file else []
        self.eval_episodes = len(self.fixed) or int(drawn_eval_episodes)
        self.total_steps = 0  # training steps, for the curriculum
        self._evaluating = False

    def goal_limit(self):
        """Curriculum: drawn goals start within curriculum_start m and reach the whole world."""
        if self.curriculum_start <= 0 or self.curriculum_steps <= 0 or self.total_steps >= self.curriculum_steps:
            return 0.0
        return self.curriculum_start + (30.0 - self.curriculum_start) * self.total_steps / self.curriculum_steps

    def _begin(self, obs):
        self.last_obs = obs
        # The first scan's gain is the initial map, not a reward; its pose places the map frame.
        self.last_gain = self.mapper.gain(obs.stamp) if self.mapper is not None else None
        if self.guide is not None:
            self.guide.begin(obs, self.last_gain.pose)
        self.steps, self.d_total, self.d_prev = 0, max(obs.goal_distance, 1e-6), obs.goal_distance
        self.prev_action = self.initial_action.copy()
        self.prev_v = self.prev_w = 0.0
        return self._state(obs)

    def reset(self, seed=None):
        self._evaluating = False
        if self.mapper is not None:
            self.mapper.reset()
        obs = self.sim.reset(seed=seed, max_goal_distance=self.goal_limit(), **self.state)
        return self._begin(obs)

    def reset_eval(self, index):
        """Fixed episode `index` of the world, its boxes placed by the seed eval_seed + index (in a world without
        fixed episodes, its start and goal drawn from that seed too)."""
        self._evaluating = True
        start, goal = self.fixed[index] if self.fixed else (None, None)
        if self.mapper is not None:
            self.mapper.reset()
        return self._begin(self.sim.reset(start=start, goal=goal, seed=self.eval_seed + index, **self.state))

    def _state(self, obs):
        sectors = np.asarray(obs.sectors, np.float32)
        if sectors.shape != (SECTORS,):
            raise ObservationError("the simulator sent %d sectors; the state needs %d (lidar/state_sectors)"
                                   % (sectors.size, SECTORS))
        goal = (obs.goal_distance, obs.heading_error) if self.guide is None else \
            self.guide.goal(obs, self.last_gain.pose)
        state = build_state(sectors, goal[0], goal[1], self.prev_action)
        if not np.all(np.isfinite(state)):
            bad = ["sectors"] * (not np.all(np.isfinite(sectors))) + \
                  ["goal_distance"] * (not math.isfinite(obs.goal_distance)) + \
                  ["heading_error"] * (not math.isfinite(obs.heading_error))
            raise ObservationError("observation at step %d has non-finite %s" % (obs.step, ", ".join(bad) or "values"))
        return state

    def step(self, action):
        action = np.clip(np.asarray(action, np.float32), -1.0, 1.0)
        if not np.all(np.isfinite(action)):
            raise ObservationError("the agent produced a non-finite action %s" % action)
        v, w = to_velocity(action)
        obs = self.sim.step(v, w)
        self.last_obs = obs
        self.last_gain = self.mapper.gain(obs.stamp) if self.mapper is not None else None
        gain = self.last_gain.gain if self.last_gain is not None else 0
        self.steps += 1
        if not self._evaluating:
            self.total_steps += 1
        outcome = "goal" if obs.goal_distance < self.reward.goal_radius else ("collision" if obs.collision else "")
        inputs = (outcome, obs.command_linear, obs.command_angular, self.prev_v, self.prev_w, self.d_prev,
                  obs.goal_distance, self.d_total, obs.min_range, gain * self.cell_area)
        reward, terms = self.reward(*inputs)
        extra = {label: r(*inputs)[0] for label, r in self.extra_rewards.items()}
        self.d_prev, self.prev_v, self.prev_w = obs.goal_distance, obs.command_linear, obs.command_angular
        self.prev_action = action
        truncated = not outcome and self.steps >= self.max_steps
        info = {"terms": terms, "extra_rewards": extra, "outcome": outcome or ("timeout" if truncated else ""),
                "gain": gain,
                "collision_with": obs.collision_with, "collision_moving": bool(obs.collision_moving)}
        return self._state(obs), reward, bool(outcome), truncated, info
