#include <ros/ros.h>

#include "drl_nav/mapper/mapper_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mapper");
  // Outlive the node: the last NodeHandle to go shuts ROS down, and with it the log.
  ros::NodeHandle nh, pnh("~");
  try {
    drl_nav::MapperNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 2;
  }
  return 0;
}
