"""The rviz screenshot renders, headless, a picture of an evaluation bag."""
import subprocess

import numpy as np
import pytest
from test_evaluate_bag import write_bag


def test_screenshot_of_a_bag(tmp_path):
    write_bag(tmp_path / "eval.bag")
    png = tmp_path / "shot.png"
    p = subprocess.run(["rosrun", "drl_nav", "screenshot", str(tmp_path / "eval.bag"), "--out", str(png),
                        "--seconds", "8"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    import matplotlib.image

    img = matplotlib.image.imread(str(png))
    assert img.shape[0] >= 800 and img.shape[1] >= 1000
    # Not a blank window: rviz drew the panels, the grid and the trajectories.
    assert len(np.unique(img.reshape(-1, img.shape[-1])[:, :3], axis=0)) > 20
    # No display in error: rviz writes the name of one in red (the RobotModel's was, 290 such pixels here, while
    # the wheels' joint states went out unstamped and their transforms were unusable).
    names = img[85:230, 45:170, :3].reshape(-1, 3)
    assert ((names[:, 0] > 0.55) & (names[:, 1] < 0.3) & (names[:, 2] < 0.3)).sum() == 0


def test_the_screenshot_shows_the_movers(tmp_path):
    import rosbag
    import rospy
    from visualization_msgs.msg import Marker, MarkerArray

    write_bag(tmp_path / "eval.bag", complete=True, movers=True)
    # The markers the simulator publishes with /obstacles: one large mover, in the sim's orange.
    mover = Marker(type=Marker.CYLINDER, action=Marker.ADD, id=0, ns="movers")
    mover.header.frame_id = "world"
    mover.pose.position.x, mover.pose.position.y, mover.pose.position.z = 2.0, 3.0, 0.85
    mover.pose.orientation.w = 1.0
    mover.scale.x, mover.scale.y, mover.scale.z = 1.5, 1.5, 1.7
    mover.color.r, mover.color.g, mover.color.b, mover.color.a = 1.0, 0.45, 0.0, 0.9
    with rosbag.Bag(str(tmp_path / "eval.bag"), "a") as bag:
        bag.write("/obstacles/markers", MarkerArray(markers=[Marker(action=Marker.DELETEALL), mover]),
                  rospy.Time.from_sec(12.0))
    png = tmp_path / "shot.png"
    p = subprocess.run(["rosrun", "drl_nav", "screenshot", str(tmp_path / "eval.bag"), "--out", str(png),
                        "--seconds", "8"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    import matplotlib.image

    # The 3D view only (the panel's icons have orange in them), of the 1100 x 900 window.
    rgb = matplotlib.image.imread(str(png))[70:860, 370:1080, :3].reshape(-1, 3)
    orange = (rgb[:, 0] > 0.7) & (rgb[:, 1] > 0.2) & (rgb[:, 1] < 0.65) & (rgb[:, 2] < 0.25)
    assert orange.sum() > 1000, orange.sum()  # a disc of 1.5 m at 34 px/m; without it, under 100


def red_names(img):
    """Pixels of a display's name written in red in the Displays panel: rviz's mark of a display in error."""
    names = img[85:240, 45:170, :3].reshape(-1, 3)
    return int(((names[:, 0] > 0.55) & (names[:, 1] < 0.3) & (names[:, 2] < 0.3)).sum())


@pytest.mark.parametrize("launch", [["sim.launch", "world:=cluttered"],
                                    ["navigate.launch", "sim:=true", "mapper:=true", "world:=sparse"]])
def test_the_live_rviz_views_show_the_robot_without_an_error(launch, tmp_path):
    """sim.launch and navigate.launch with rviz:=true, as a user starts them: every display, the robot model
    among them, free of errors once the launch has run a while; navigate.rviz has the 2D Nav Goal tool."""
    png = tmp_path / "live.png"
    p = subprocess.run(["rosrun", "drl_nav", "screenshot", "--launch"] + launch + [
        "--out", str(png), "--seconds", "25", "--log", str(tmp_path / "launch.log")],
        capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stderr + (tmp_path / "launch.log").read_text()[-3000:]
    import matplotlib.image

    img = matplotlib.image.imread(str(png))
    colours = len(np.unique(img[70:760, 370:1080, :3].reshape(-1, 3), axis=0))
    assert colours > 20, colours  # the view drew something
    assert red_names(img) == 0, red_names(img)  # 290 with navigate.launch alone, no robot to show
    if launch[0] == "navigate.launch":
        # The toolbar's 2D Nav Goal: its magenta arrow, right of Select.
        icon = img[28:56, 200:240, :3].reshape(-1, 3)
        magenta = ((icon[:, 0] > 0.7) & (icon[:, 1] < 0.35) & (icon[:, 2] > 0.5)).sum()
        assert magenta > 10, magenta
