// The one conversion between a planar yaw and a geometry_msgs quaternion that the ROS wrappers share (the
// Python half's is drl_nav.common.geometry).
#pragma once

#include <geometry_msgs/Quaternion.h>

#include <cmath>

namespace drl_nav {

inline geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

// The yaw of a quaternion: exact for rotations about z, the heading of any other.
inline double quaternionYaw(double x, double y, double z, double w) {
  return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

}  // namespace drl_nav
