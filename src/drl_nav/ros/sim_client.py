"""A thin client of the simulator's lockstep services."""
import rospy
from geometry_msgs.msg import Pose2D

from drl_nav.srv import Reset, ResetRequest, Step


class SimRefused(RuntimeError):
    """The simulator refused a step or reset; the message says why."""


class SimClient:
    def __init__(self, ns="/sim", timeout=30.0):
        rospy.wait_for_service(ns + "/step", timeout)
        rospy.wait_for_service(ns + "/reset", timeout)
        # Persistent connections: a fresh TCP connection per call would cost more than the step.
        self._step = rospy.ServiceProxy(ns + "/step", Step, persistent=True)
        self._reset = rospy.ServiceProxy(ns + "/reset", Reset, persistent=True)

    def reset(self, start=None, goal=None, seed=None, max_goal_distance=0.0):
        """start: (x, y, yaw) or None to draw; goal: (x, y) or None, drawn within max_goal_distance
        when > 0; seed: reseeds every stream."""
        req = ResetRequest()
        req.max_goal_distance = float(max_goal_distance)
        req.random_start = start is None
        if start is not None:
            req.start = Pose2D(*start)
        req.random_goal = goal is None
        if goal is not None:
            req.goal_x, req.goal_y = goal
        req.reseed = seed is not None
        req.seed = seed or 0
        res = self._reset(req)
        if not res.success:
            raise SimRefused(res.message)
        return res.observation

    def step(self, linear, angular):
        res = self._step(float(linear), float(angular))
        if not res.success:
            raise SimRefused(res.message)
        return res.observation

    def close(self):
        self._step.close()
        self._reset.close()

