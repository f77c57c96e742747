// ROS wrapper of the simulator core: parameters, topics, tf, /clock and the
// lockstep step/reset services. main() only constructs it and runs it.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "drl_nav/Reset.h"
#include "drl_nav/Step.h"
#include "drl_nav/sim/simulator.h"
#include "drl_nav/sim/step_socket.h"

namespace drl_nav {

struct SimNodeOptions {
  std::string world = "cluttered";
  std::string worlds_dir;
  bool lockstep = false;
  bool step_socket = true;        // lockstep: also serve ~step on a Unix socket (~step_socket_path)
  double real_time_factor = 1.0;  // free-running only; 0 runs as fast as possible
  bool publish_cloud = true;
  bool world_strict = false;      // every element the loader skips (a mesh, a dynamic model) stops the node
  double cmd_timeout = 0.5;       // s of sim time without cmd_vel before the robot stops
  std::string world_frame = "world", odom_frame = "odom", base_frame = "base_link", sensor_frame = "velodyne";
  std::vector<double> start, goal;  // free-running initial placement; empty: first episode, else drawn
};

// Reads every parameter of the node from `pnh`, with defaults, and refuses
// values of the wrong type or range with a message naming the parameter.
void readParameters(const ros::NodeHandle& pnh, SimNodeOptions& options, SimConfig& config);

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  // Lockstep: serves step/reset until shutdown. Free-running: steps on the wall clock.
  void run();

 private:
  bool onStep(Step::Request& req, Step::Response& res);
  // The socket's step: the service's, serialised as the service's StepObservation.
  std::pair<bool, std::vector<std::uint8_t>> socketStep(double linear, double angular);
  bool onReset(Reset::Request& req, Reset::Response& res);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void publish(const Observation& obs);
  void publishMovers(const ros::Time& t);
  void fill(const Observation& obs, StepObservation& out) const;
  void initialReset();

  ros::NodeHandle nh_, pnh_;
  SimNodeOptions options_;
  std::unique_ptr<Simulator> sim_;
  ros::Publisher clock_pub_, scan_pub_, cloud_pub_, odom_pub_, truth_pub_, joints_pub_, observation_pub_;
  ros::Publisher obstacles_pub_, markers_pub_;  // the moving obstacles, in a world that has any
  ros::Subscriber cmd_sub_;
  ros::ServiceServer step_srv_, reset_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  geometry_msgs::Twist cmd_;
  std::int64_t cmd_time_ns_ = -1;
  std::vector<CloudPoint> cloud_;
  // Counts of refused requests by SimError kind ("cmd_vel", "nonfinite_command", ...): each kind is logged the
  // first time, and the totals travel in every StepObservation, so later refusals are seen, not lost.
  bool countRefusal(const std::string& kind);
  std::map<std::string, std::uint32_t> refusals_;
  std::uint32_t refused_cmd_vel_ = 0, refused_steps_ = 0, refused_resets_ = 0;
  // The socket steps on a thread of its own; this keeps it and the ROS callbacks from touching the simulator
  // at once.
  std::mutex sim_mutex_;
  std::unique_ptr<StepSocket> step_socket_;
};

}  // namespace drl_nav
