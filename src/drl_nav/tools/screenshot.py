"""A PNG of rviz under Xvfb with Mesa's software GL:
- render(): an evaluation bag: the map, the robot model, the scan, the goals and all trajectories of a bag, and in
  a world with moving obstacles the movers where the bag last saw them and their paths through the last episode,
  from the shipped rviz/evaluation.rviz (which opens in an interactive rviz too);
- render_launch(): a launch running live with its own rviz (rviz:=true), as a user starts it: sim.launch with
  rviz/sim.rviz, navigate.launch with rviz/navigate.rviz."""
import os
import shutil
import subprocess
import threading
import time

import rosbag
import rospy
from geometry_msgs.msg import Point, TransformStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from tf2_ros import StaticTransformBroadcaster
from visualization_msgs.msg import Marker, MarkerArray

from drl_nav.analysis.bags import score_bag
from drl_nav.common import files
from drl_nav.common.geometry import quaternion_to_yaw, yaw_to_quaternion
from drl_nav.ros import launch as rosenv

COLOURS = {"goal": (0.2, 0.8, 0.3), "collision": (0.9, 0.2, 0.2), "timeout": (1.0, 0.6, 0.1)}


def _tf(parent, child, x, y, yaw, z=0.0):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = yaw_to_quaternion(yaw)
    return t


def _last(bag_path, topic):
    last = None
    with rosbag.Bag(bag_path) as bag:
        for _, msg, _ in bag.read_messages(topics=[topic]):
            last = msg
    return last


def markers(trajectories):
    arr = MarkerArray()
    for i, (traj, outcome, start, goal, _) in enumerate(trajectories):
        line = Marker(type=Marker.LINE_STRIP, action=Marker.ADD, id=i, ns="trajectories")
        line.header.frame_id = "world"
        line.scale.x = 0.04
        line.pose.orientation.w = 1.0
        line.color = ColorRGBA(*COLOURS.get(outcome, (0.3, 0.5, 1.0)), 0.9)
        line.points = [Point(float(x), float(y), 0.02) for x, y in traj[::2]]
        arr.markers.append(line)
        for ns, (x, y), rgb, size in (("goals", goal, (0.7, 0.3, 1.0), 0.25), ("starts", start, (1, 1, 1), 0.15)):
            m = Marker(type=Marker.SPHERE, action=Marker.ADD, id=i, ns=ns)
            m.header.frame_id = "world"
            m.pose.position = Point(x, y, 0.05)
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = m.scale.z = size
            m.color = ColorRGBA(*rgb, 1.0)
            arr.markers.append(m)
    # The movers' paths through the last episode only: every episode's would cover the world.
    for j, path in enumerate(trajectories[-1].movers.values() if trajectories else ()):
        line = Marker(type=Marker.LINE_STRIP, action=Marker.ADD, id=j, ns="mover_paths")
        line.header.frame_id = "world"
        line.scale.x = 0.03
        line.pose.orientation.w = 1.0
        line.color = ColorRGBA(0.8, 0.5, 0.2, 0.6)
        line.points = [Point(float(x), float(y), 0.02) for x, y in path[::2]]
        arr.markers.append(line)
    return arr


def _xvfb(display):
    """(display, process) of an Xvfb that is ready for clients. Without `display` Xvfb picks a free one and says
    which once it listens (-displayfd): a fixed number can be held by another X server, or by one still going
    down, and rviz started before the server listens dies at once."""
    for tool in ("Xvfb", "rviz", "import"):
        if not shutil.which(tool):
            raise RuntimeError("%s is not installed (apt-get install xvfb rviz imagemagick)" % tool)
    screen = ["-screen", "0", "1100x900x24"]
    if display:
        return display, subprocess.Popen(["Xvfb", display] + screen, stdout=subprocess.DEVNULL,
                                         stderr=subprocess.DEVNULL, start_new_session=True)
    read, write = os.pipe()
    proc = subprocess.Popen(["Xvfb", "-displayfd", str(write)] + screen, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True, pass_fds=(write,))
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()  # written once the server accepts connections; empty if it died
    if not number.isdigit():
        rosenv.stop(proc)
        raise RuntimeError("Xvfb did not start (exit %s)" % proc.poll())
    return ":" + number, proc


def _capture(display, png_path):
    with files.atomic_path(png_path, suffix=".png") as tmp:
        subprocess.run(["import", "-display", display, "-window", "root", tmp], check=True, timeout=60)


def render_launch(launch_args, png_path, seconds=20.0, display=None, log_path=None):
    """`roslaunch drl_nav <launch_args> rviz:=true` on a private master and an Xvfb display, captured after
    `seconds`; the launch is stopped then. Raises when it ends before the capture (a node that died), naming its
    log."""
    display, xvfb = _xvfb(display)
    log = open(log_path, "w") if log_path else subprocess.DEVNULL
    launch = None
    try:
        launch = rosenv.start_launch(list(launch_args) + ["rviz:=true"], log,
                                     extra_env={"DISPLAY": display, "LIBGL_ALWAYS_SOFTWARE": "1"})
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if launch.poll() is not None:
                raise RuntimeError("roslaunch %s ended (exit %d) before the capture%s" % (
                    " ".join(launch_args), launch.returncode, "; see " + log_path if log_path else ""))
            time.sleep(0.5)
        _capture(display, png_path)
    finally:
        rosenv.stop(launch, grace=20.0)
        rosenv.stop(xvfb)
        if log_path:
            log.close()
    return png_path


def render(bag_path, png_path, rviz_config, urdf, seconds=10.0, display=None):
    summary, trajectories = score_bag(bag_path)
    if not trajectories:
        raise RuntimeError("%s: no complete episode to draw" % bag_path)
    grid, scan, truth = _last(bag_path, "/map"), _last(bag_path, "/scan"), _last(bag_path, "/ground_truth/odom")
    movers = _last(bag_path, "/obstacles/markers")
    last_start = trajectories[-1].start
    # The map of the last episode is anchored at that episode's start (the odometry origin).
    start_yaw = summary["episodes"][-1].get("start_yaw", 0.0)
    display, xvfb = _xvfb(display)
    procs = [xvfb]
    try:
        with rosenv.ros_master():
            rospy.set_param("/robot_description", open(urdf).read())
            rospy.init_node("drl_nav_screenshot", anonymous=True, disable_signals=True)
            static = StaticTransformBroadcaster()
            pose = truth.pose.pose
            q = pose.orientation
            yaw = quaternion_to_yaw(q.z, q.w, q.x, q.y)
            static.sendTransform([_tf("world", "map", last_start[0], last_start[1], start_yaw),
                                  _tf("world", "base_link", pose.position.x, pose.position.y, yaw),
                                  _tf("base_link", "velodyne", 0.0, 0.0, 0.0, 0.32)])
            pubs = []
            for topic, cls, msg in (("/map", type(grid), grid), ("/scan", type(scan), scan),
                                    ("/evaluation/markers", MarkerArray, markers(trajectories)),
                                    ("/obstacles/markers", MarkerArray, movers)):
                if msg is None:
                    continue
                if hasattr(msg, "header"):
                    msg.header.stamp = rospy.Time(0)
                for m in getattr(msg, "markers", ()):  # drawn now, not at the bag's sim time
                    m.header.stamp = rospy.Time(0)
                p = rospy.Publisher(topic, cls, queue_size=1, latch=True)
                p.publish(msg)
                pubs.append(p)
            joints = rospy.Publisher("/joint_states", JointState, queue_size=1)
            stop = threading.Event()

            def spin_joints():
                while not stop.is_set():
                    state = JointState(name=["left_wheel_joint", "right_wheel_joint"], position=[0.0, 0.0])
                    # Stamped: robot_state_publisher gives the wheels' transforms the joint states' stamp, and
                    # rviz's RobotModel reported an error on transforms stamped zero.
                    state.header.stamp = rospy.Time.now()
                    joints.publish(state)
                    time.sleep(0.1)

            threading.Thread(target=spin_joints, daemon=True).start()
            env = rosenv.loopback_env(int(os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1]),
                                      {"DISPLAY": display, "LIBGL_ALWAYS_SOFTWARE": "1"})
            procs.append(subprocess.Popen(["rosrun", "robot_state_publisher", "robot_state_publisher"], env=env,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True))
            procs.append(subprocess.Popen(["rviz", "-d", rviz_config], env=env, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, start_new_session=True))
            time.sleep(seconds)
            _capture(display, png_path)
            stop.set()
    finally:
        for p in reversed(procs):
            rosenv.stop(p)
    return png_path
