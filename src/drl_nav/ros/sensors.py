"""A robot's range sensors as the policies' sectors (drl_nav.rl.state): a LaserScan of any angular range and
resolution, or a PointCloud2 projected between the floor and the robot's height as pointcloud_to_laserscan
projects it, each brought into base_link through tf. Bad input is counted by kind and warned about once per
kind, and never reaches the state: a reading that is not a number is dropped, a message that cannot be used
(an empty cloud, one without x/y/z, a frame tf does not know) is skipped and so does not count as fresh, which
the safety layer turns into a stop once the input is older than its limit."""
import math

import numpy as np
import rospy
import tf2_ros

from drl_nav.rl import state as rules

FLOAT32 = 7  # sensor_msgs/PointField.FLOAT32
# What a tf lookup raises when it cannot place a frame (yet).
TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
             tf2_ros.TimeoutException)


def rotation_matrix(q):
    """The 3x3 rotation of a geometry_msgs quaternion."""
    x, y, z, w = q.x, q.y, q.z, q.w
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def cloud_xyz(msg):
    """(n, 3) float64 x, y, z of a PointCloud2 whose x, y, z are FLOAT32, and the names of its fields.
    Raises ValueError naming what is missing."""
    fields = {f.name: f for f in msg.fields}
    missing = [n for n in "xyz" if n not in fields or fields[n].datatype != FLOAT32]
    if missing:
        raise ValueError("no FLOAT32 field %s" % ", ".join(missing))
    count = msg.width * msg.height
    if count == 0 or msg.point_step == 0:
        return np.zeros((0, 3)), set(fields)
    dtype = np.dtype({"names": list("xyz"), "formats": [(">f4" if msg.is_bigendian else "<f4")] * 3,
                      "offsets": [fields[n].offset for n in "xyz"], "itemsize": msg.point_step})
    rows = []
    data = bytes(msg.data)
    for r in range(msg.height):  # a row may be padded past width * point_step
        rows.append(np.frombuffer(data, dtype, msg.width, r * msg.row_step))
    pts = np.concatenate(rows)
    return np.stack([pts["x"], pts["y"], pts["z"]], axis=1).astype(np.float64), set(fields)


class SectorInput:
    """The latest returns of one sensor in base_link, and when they were taken.

    kind: scan (sensor_msgs/LaserScan) or cloud (sensor_msgs/PointCloud2); floor, top, base_height: the cloud's
    band (config/navigate.yaml). A scan is used whole: it is planar, and training's scan state was."""

    def __init__(self, kind, base_frame, tf_buffer, floor=0.12, top=0.5, base_height=0.0, name="navigator"):
        if kind not in ("scan", "cloud"):
            raise ValueError("input '%s': expected scan or cloud" % kind)
        self.kind, self.base_frame, self.tf = kind, base_frame, tf_buffer
        self.floor, self.top, self.base_height, self.name = floor, top, base_height, name
        self.rule = rules.SectorRule()
        self.points = np.zeros((0, 3))
        self.stamp = None
        self.counts = {}
        self._mounts = {}  # frame -> its (rotation, translation) in base_link: a sensor's mount is static
        self._shapes = set()

    def problem(self, kind, text):
        """Counts a bad input of `kind`; warns the first time."""
        self.counts[kind] = self.counts.get(kind, 0) + 1
        if self.counts[kind] == 1:
            rospy.logwarn("%s: %s (warned once; later ones are counted)", self.name, text)

    def _mount(self, frame):
        """(rotation, translation) of `frame` in base_link, or None where tf does not know it yet."""
        if frame in self._mounts:
            return self._mounts[frame]
        if frame == self.base_frame:
            return np.eye(3), np.zeros(3)
        try:
            t = self.tf.lookup_transform(self.base_frame, frame, rospy.Time(0), rospy.Duration(0.05)).transform
        except TF_ERRORS as e:
            self.problem("frame:" + frame, "no transform %s -> %s (%s): its messages are skipped" % (
                frame, self.base_frame, e))
            return None
        mount = rotation_matrix(t.rotation), np.array([t.translation.x, t.translation.y, t.translation.z])
        self._mounts[frame] = mount
        return mount

    def on_scan(self, msg):
        mount = self._mount(msg.header.frame_id)
        if mount is None:
            return
        shape = (msg.header.frame_id, msg.angle_min, msg.angle_increment, len(msg.ranges))
        if shape not in self._shapes:  # a scan's geometry is checked once
            self._shapes.add(shape)
            uncovered = self.rule.uncovered(rules.beam_azimuths(msg.angle_min, msg.angle_increment,
                                                                len(msg.ranges), mount[0]))
            if uncovered:
                rospy.logwarn("%s: the scan in %s does not cover %d of the %d state sectors (%s): they read the "
                              "lidar's range, as open space does", self.name, msg.header.frame_id, len(uncovered),
                              self.rule.sectors, ", ".join(map(str, uncovered)))
        pts, nan = rules.scan_points(msg.ranges, msg.angle_min, msg.angle_increment, msg.range_min,
                                     msg.range_max)
        if nan:
            self.problem("nan", "a scan with %d readings that are not numbers: they are dropped" % nan)
        self.points = rules.to_base(pts, *mount)
        self.stamp = msg.header.stamp

    def on_cloud(self, msg):
        try:
            pts, fields = cloud_xyz(msg)
        except ValueError as e:
            self.problem("fields", "a cloud in %s with %s: skipped" % (msg.header.frame_id, e))
            return
        if "ring" not in fields:
            self.problem("ring", "a cloud without a ring field: every point is used, as pointcloud_to_laserscan "
                                 "uses them")
        finite = np.isfinite(pts).all(axis=1)
        if not finite.all():
            self.problem("nan", "a cloud with %d points that are not numbers: they are dropped"
                         % int((~finite).sum()))
            pts = pts[finite]
        if len(pts) == 0:
            self.problem("empty", "an empty cloud: skipped (it is not a view of open space)")
            return
        mount = self._mount(msg.header.frame_id)
        if mount is None:
            return
        base = rules.to_base(pts, *mount)
        self.points = rules.band(base, self.floor, self.top, ground=rules.ground_plane(base, self.base_height))
        self.stamp = msg.header.stamp

    def age(self, now):
        return None if self.stamp is None else (now - self.stamp).to_sec()

    def sectors(self):
        return self.rule.minima(*rules.planar(self.points))

    def planar_points(self):
        return self.points[:, :2]
