"""Planar poses: the package's one conversion between a yaw and a quaternion about z."""
import math


def wrap(angle):
    """angle brought into [-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def yaw_to_quaternion(yaw):
    """(x, y, z, w) of the rotation by yaw about z."""
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


def quaternion_to_yaw(z, w, x=0.0, y=0.0):
    """The yaw of a quaternion (x, y, z, w); exact for rotations about z, the heading otherwise."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
