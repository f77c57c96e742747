#include <ros/ros.h>

#include "drl_nav/sim/sim_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim");
  try {
    drl_nav::SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 2;
  }
  return 0;
}
