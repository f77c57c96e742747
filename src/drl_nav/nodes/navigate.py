"""The navigator node of navigate.launch: a trained policy driving a robot (or the free-running simulator standing
in for one) to goals from rviz's 2D Nav Goal (/move_base_simple/goal) and from a move_base action server.

At every control period: the robot's pose from tf (map -> base_link where a mapper runs, else odom ->
base_link), the goal relative to it (with path guidance, the goal along the plan on the mapper's grid), the 21
sectors from the latest scan or cloud (drl_nav.ros.sensors), the state as in training (drl_nav.rl.state), the
deterministic policy's action, the safety layer (drl_nav.planning.safety), cmd_vel. The goal ends reached,
or aborted with its reason (drl_nav.planning.safety.GoalMonitor)."""
import math

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionGoal, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan, PointCloud2
from std_msgs.msg import String

from drl_nav.agents import CheckpointError, load_agent
from drl_nav.common.config import ConfigError
from drl_nav.common.geometry import quaternion_to_yaw, wrap
from drl_nav.common.paths import package_path
from drl_nav.common.rundir import RunDir
from drl_nav.planning.guide import PathGuide
from drl_nav.planning.params import load_planner_params
from drl_nav.planning.safety import GoalMonitor, SafetyLayer, load_navigate_config
from drl_nav.rl.actions import to_velocity
from drl_nav.rl.config import INITIAL_ACTIONS
from drl_nav.rl.env import ACT_DIM, OBS_DIM
from drl_nav.rl.rewards import load_config
from drl_nav.rl.state import build_state
from drl_nav.ros.guide import check_guidance
from drl_nav.ros.mapper_client import MapReader
from drl_nav.ros.sensors import TF_ERRORS, SectorInput


class Navigator:
    def __init__(self, agent, run, config, input_kind, guidance, base_frame="base_link", odom_frame="odom",
                 map_frame="map", control_period=0.1, baseline_config=None):
        self.agent, self.config, self.period = agent, config, float(control_period)
        self.base_frame, self.odom_frame, self.map_frame = base_frame, odom_frame, map_frame
        self.initial_action = np.array(INITIAL_ACTIONS[run.initial_action()], np.float32)
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.input = SectorInput(input_kind, base_frame, self.tf, config.floor, config.top, config.base_height)
        self.safety = SafetyLayer(config.safety)
        self.monitor = GoalMonitor(config.goal, load_config()["goal_radius"])
        self.guide = self._guide(guidance, baseline_config)
        self.odom_stamp = None
        self.cmd = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        self.status = rospy.Publisher("~status", String, queue_size=10)
        self.current_goal = rospy.Publisher("move_base/current_goal", PoseStamped, queue_size=1, latch=True)
        if input_kind == "scan":
            rospy.Subscriber("scan", LaserScan, self.input.on_scan, queue_size=1)
        else:
            rospy.Subscriber("velodyne_points", PointCloud2, self.input.on_cloud, queue_size=1, buff_size=2 ** 22)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=1)
        self.server = actionlib.SimpleActionServer("move_base", MoveBaseAction, self.execute, auto_start=False)
        self.server.start()
        # As move_base does: a goal from rviz's 2D Nav Goal becomes a goal of the action server, so that one
        # loop serves both and a new goal from either preempts the last.
        self.simple = rospy.Publisher("move_base/goal", MoveBaseActionGoal, queue_size=1)
        rospy.Subscriber("move_base_simple/goal", PoseStamped, self._on_simple_goal, queue_size=1)
        rospy.loginfo("navigator: %s from %s, guidance %s, control every %.2f s; goals on %s and the %s action",
                      run.path, input_kind, "path" if self.guide else "direct", self.period,
                      rospy.resolve_name("move_base_simple/goal"), rospy.resolve_name("move_base"))

    def _guide(self, guidance, baseline_config):
        """The path guide on the mapper's grid, where the run was trained with it and a mapper runs; else the
        policy sees the goal itself, as a run trained without guidance does (said once)."""
        if guidance != "path":
            return None
        try:
            self.map = MapReader(timeout=10.0)
        except rospy.ROSException:
            rospy.logwarn("navigator: the run was trained with path guidance, but no mapper serves /dynamic_map "
                          "(roslaunch drl_nav navigate.launch mapper:=true): the policy sees the goal itself")
            return None
        return PathGuide(load_planner_params(baseline_config or package_path("config", "baseline.yaml")))

    def _on_odom(self, msg):
        self.odom_stamp = msg.header.stamp

    def _on_simple_goal(self, msg):
        goal = MoveBaseActionGoal()
        goal.header.stamp = rospy.Time.now()
        goal.goal.target_pose = msg
        self.simple.publish(goal)

    # The robot and its goal ------------------------------------------------------------------------------------
    def global_frame(self):
        """map where a mapper publishes map -> odom, else odom. The path guide plans on the mapper's grid, in map:
        with it the node waits for that frame."""
        wait = rospy.Duration(5.0 if self.guide is not None else 0.2)
        ok = self.tf.can_transform(self.map_frame, self.base_frame, rospy.Time(0), wait)
        return self.map_frame if ok or self.guide is not None else self.odom_frame

    def pose(self, frame):
        """(x, y, yaw) of base_link in `frame`, the latest tf has."""
        t = self.tf.lookup_transform(frame, self.base_frame, rospy.Time(0), rospy.Duration(0.2)).transform
        return t.translation.x, t.translation.y, quaternion_to_yaw(t.rotation.z, t.rotation.w, t.rotation.x,
                                                                   t.rotation.y)

    def goal_in(self, target, frame):
        """The goal's (x, y) in `frame`."""
        if target.header.frame_id in ("", frame):
            return target.pose.position.x, target.pose.position.y
        t = self.tf.lookup_transform(frame, target.header.frame_id, rospy.Time(0), rospy.Duration(1.0)).transform
        yaw = quaternion_to_yaw(t.rotation.z, t.rotation.w, t.rotation.x, t.rotation.y)
        x, y = target.pose.position.x, target.pose.position.y
        return (t.translation.x + x * math.cos(yaw) - y * math.sin(yaw),
                t.translation.y + x * math.sin(yaw) + y * math.cos(yaw))

    # The loop ---------------------------------------------------------------------------------------------------
    def execute(self, goal):
        frame = self.global_frame()
        try:
            gx, gy = self.goal_in(goal.target_pose, frame)
            pose = self.pose(frame)
        except TF_ERRORS as e:
            return self.finish(False, "no transform for the goal: %s" % e)
        if not (math.isfinite(gx) and math.isfinite(gy)):
            return self.finish(False, "the goal (%r, %r) is not finite" % (gx, gy))
        rospy.loginfo("navigator: goal (%.2f, %.2f) in %s, %.2f m away", gx, gy, frame,
                      math.hypot(gx - pose[0], gy - pose[1]))
        shown = PoseStamped()
        shown.header.stamp, shown.header.frame_id = rospy.Time.now(), frame
        shown.pose.position.x, shown.pose.position.y, shown.pose.orientation.w = gx, gy, 1.0
        self.current_goal.publish(shown)
        self.agent.reset()  # a policy with memory starts each goal afresh
        self.safety.reset()
        prev_action = self.initial_action.copy()
        distance, heading = self.relative(pose, gx, gy)
        if self.guide is not None:
            self.guide.begin(pose, distance, heading)
        self.monitor.begin(rospy.Time.now().to_sec(), distance)
        rate = rospy.Rate(1.0 / self.period)
        while not rospy.is_shutdown():
            if self.server.is_preempt_requested():
                self.stop()
                self.server.set_preempted(MoveBaseResult(), "preempted")
                return
            now = rospy.Time.now()
            try:
                pose = self.pose(frame)
            except TF_ERRORS as e:
                self.stop()
                return self.finish(False, "lost the robot's pose in %s: %s" % (frame, e))
            distance, heading = self.relative(pose, gx, gy)
            verdict = self.monitor.verdict(now.to_sec(), distance, self.safety.reason)
            if verdict:
                self.stop()
                return self.finish(verdict == "reached", verdict)
            if self.guide is not None:
                distance, heading = self.guide.relative_goal(pose, distance, heading, self.map.grid)
            state = build_state(self.input.sectors(), distance, heading, prev_action)
            action = np.clip(self.agent.act(state, deterministic=True), -1.0, 1.0)
            scan_age = self.input.age(now)
            v, w = self.safety.filter(*to_velocity(action), self.period, scan_age,
                                      None if self.odom_stamp is None else (now - self.odom_stamp).to_sec(),
                                      self.input.planar_points())
            self.send(v, w)
            prev_action = np.asarray(action, np.float32)
            self.report(pose, frame, now, v, w, scan_age)
            rate.sleep()
        self.stop()

    @staticmethod
    def relative(pose, gx, gy):
        """(distance, heading error) of the goal from the pose: the simulator's definition (thesis eq. 2)."""
        return math.hypot(gx - pose[0], gy - pose[1]), wrap(math.atan2(gy - pose[1], gx - pose[0]) - pose[2])

    def report(self, pose, frame, now, v, w, age):
        feedback = MoveBaseFeedback()
        feedback.base_position.header.stamp, feedback.base_position.header.frame_id = now, frame
        feedback.base_position.pose.position.x, feedback.base_position.pose.position.y = pose[0], pose[1]
        feedback.base_position.pose.orientation.z = math.sin(pose[2] / 2)
        feedback.base_position.pose.orientation.w = math.cos(pose[2] / 2)
        self.server.publish_feedback(feedback)
        # What the safety layer did with this period's command, and the input's age: how a test (or a user)
        # tells that the robot never drove on a stale scan.
        self.status.publish(String("%.3f %s v=%.3f w=%.3f scan_age=%s" % (
            now.to_sec(), self.safety.reason or "ok", v, w, "none" if age is None else "%.3f" % age)))

    def send(self, v, w):
        t = Twist()
        t.linear.x, t.angular.z = v, w
        self.cmd.publish(t)

    def stop(self):
        self.safety.reset()
        self.send(0.0, 0.0)

    def finish(self, reached, text):
        rospy.loginfo("navigator: %s", text)
        if reached:
            self.server.set_succeeded(MoveBaseResult(), text)
        else:
            self.server.set_aborted(MoveBaseResult(), text)


def main():
    rospy.init_node("navigator")
    policy = rospy.get_param("~policy", "")
    if not policy:
        rospy.logfatal("navigator: ~policy is not set (a run directory or a checkpoint); navigate.launch sets it")
        return 2
    try:
        run = RunDir.of_policy(policy)
        agent = load_agent(RunDir.resolve_policy(policy))
        if (agent.obs_dim, agent.act_dim) != (OBS_DIM, ACT_DIM):
            raise CheckpointError("%s: a policy for %d observations and %d actions; the robot has %d and %d" % (
                policy, agent.obs_dim, agent.act_dim, OBS_DIM, ACT_DIM))
        config = load_navigate_config(rospy.get_param("~config", package_path("config", "navigate.yaml")))
        input_kind = rospy.get_param("~input", "") or run.state_source()
        if input_kind not in ("scan", "cloud"):
            raise ConfigError("input:=%s: expected scan or cloud (or empty: the run's state source, %s)" % (
                input_kind, run.state_source()))
        guidance = check_guidance(rospy.get_param("~guidance", "") or run.guidance())
        period = float(rospy.get_param("~control_period", 0.1))
        if not (period > 0 and math.isfinite(period)):
            raise ConfigError("control_period:=%r: expected a positive number of seconds" % period)
    except (CheckpointError, ConfigError, OSError, ValueError) as e:
        rospy.logfatal("navigator: %s", e)
        return 2
    Navigator(agent, run, config, input_kind, guidance, rospy.get_param("~base_frame", "base_link"),
              rospy.get_param("~odom_frame", "odom"), rospy.get_param("~map_frame", "map"), period,
              rospy.get_param("~baseline_config", ""))
    rospy.spin()
    return 0
