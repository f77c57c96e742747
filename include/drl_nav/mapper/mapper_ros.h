// ROS wrapper of the mapper core, with gmapping's interface: /scan and the
// odom -> base_link tf in, /map, /map_metadata and map -> odom out; plus the
// per-scan gain, the OctoMap of /velodyne_points and the save/reset services.
#pragma once

#include <message_filters/subscriber.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <memory>
#include <string>

#include "drl_nav/ResetMapper.h"
#include "drl_nav/SaveMap.h"
#include "drl_nav/mapper/mapper.h"
#include "drl_nav/mapper/octo.h"

namespace drl_nav {

struct MapperNodeOptions {
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_link";
  double map_publish_interval = 1.0;  // s of message time between /map updates
  bool octomap_enabled = true;
  int octomap_insert_every = 1;       // insert every n-th cloud
  double octomap_publish_interval = 2.0;
};

struct MapperSettings {
  MapperNodeOptions node;
  MapperConfig mapper;
  OctoConfig octo;
};

// Every parameter of the node, with defaults; throws naming the parameter on a bad value.
MapperSettings readParameters(const ros::NodeHandle& pnh);

class MapperNode {
 public:
  MapperNode(ros::NodeHandle nh, ros::NodeHandle pnh) : MapperNode(nh, pnh, readParameters(pnh)) {}
  MapperNode(ros::NodeHandle nh, ros::NodeHandle pnh, const MapperSettings& settings);

 private:
  void onScan(const sensor_msgs::LaserScan::ConstPtr& scan);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& cloud);
  void onDropped(const std::string& topic, tf2_ros::filter_failure_reasons::FilterFailureReason reason);
  bool onReset(ResetMapper::Request& req, ResetMapper::Response& res);
  bool onSaveMap(SaveMap::Request& req, SaveMap::Response& res);
  bool onSaveOctomap(SaveMap::Request& req, SaveMap::Response& res);
  bool onGetMap(nav_msgs::GetMap::Request& req, nav_msgs::GetMap::Response& res);
  void publishMap(const ros::Time& stamp);
  void publishProjection(const ros::Time& stamp);
  void warnOnce(const std::string& key, const std::string& text);

  ros::NodeHandle nh_, pnh_;
  MapperNodeOptions options_;
  Mapper mapper_;
  OctoMapper octo_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  message_filters::Subscriber<sensor_msgs::LaserScan> scan_sub_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> cloud_filter_;
  ros::Publisher map_pub_, metadata_pub_, gain_pub_, projection_pub_, pose_pub_;
  ros::ServiceServer reset_srv_, save_map_srv_, save_octomap_srv_, dynamic_map_srv_;
  nav_msgs::OccupancyGrid map_msg_;
  ros::Time last_map_publish_, last_projection_publish_;
  std::size_t clouds_seen_ = 0;
  std::map<std::string, std::size_t> counters_;  // refused input, by kind; each kind is warned once
};

}  // namespace drl_nav
