// ROS wrapper of the mapper core, with gmapping's interface: /scan and the
// odom -> base_link tf in, /map, /map_metadata and map -> odom out; plus the
// per-scan gain, the OctoMap of /velodyne_points and the save/reset services.
#pragma once

#include <nav_msgs/GetMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <functional>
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
  double tf_timeout = 1.0;            // s (wall) a message waits for its tf before it is dropped
  std::string save_dir;               // the only folder ~save_map and ~save_octomap write in ($ROS_HOME/drl_nav_maps)
};

// Holds messages, in arrival order, until tf can place them; a message whose tf
// has not come within `timeout` (wall time: in lockstep sim time stands still) is
// dropped. tf2_ros::MessageFilter does this too, but on this ROS release it now and
// then never delivered a scan whose tf came at the same instant, which stalls lockstep.
template <typename M>
class TfGate {
 public:
  using Ptr = typename M::ConstPtr;
  TfGate(tf2_ros::Buffer& tf, std::string target, double timeout, std::function<void(const Ptr&)> deliver,
         std::function<void(const Ptr&)> drop)
      : tf_(tf), target_(std::move(target)), timeout_(timeout), deliver_(std::move(deliver)), drop_(std::move(drop)) {}
  void add(const Ptr& msg) {
    pending_.emplace_back(msg, ros::WallTime::now());
    drain();
  }
  void drain() {
    while (!pending_.empty()) {
      const Ptr msg = pending_.front().first;
      if (tf_.canTransform(target_, msg->header.frame_id, msg->header.stamp)) {
        pending_.pop_front();
        deliver_(msg);
      } else if ((ros::WallTime::now() - pending_.front().second).toSec() > timeout_ || msg->header.frame_id.empty()) {
        pending_.pop_front();
        drop_(msg);
      } else {
        return;  // later messages wait behind it: the map is built in stamp order
      }
    }
  }

 private:
  tf2_ros::Buffer& tf_;
  std::string target_;
  double timeout_;
  std::function<void(const Ptr&)> deliver_, drop_;
  std::deque<std::pair<Ptr, ros::WallTime>> pending_;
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
  void onDropped(const std::string& topic);
  bool onReset(ResetMapper::Request& req, ResetMapper::Response& res);
  bool onSaveMap(SaveMap::Request& req, SaveMap::Response& res);
  bool onSaveOctomap(SaveMap::Request& req, SaveMap::Response& res);
  bool onGetMap(nav_msgs::GetMap::Request& req, nav_msgs::GetMap::Response& res);
  void fillMap(const ros::Time& stamp);  // map_msg_ from the grid as it is now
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
  std::unique_ptr<TfGate<sensor_msgs::LaserScan>> scan_gate_;
  std::unique_ptr<TfGate<sensor_msgs::PointCloud2>> cloud_gate_;
  ros::Subscriber scan_sub_, cloud_sub_;
  ros::WallTimer gate_timer_;
  ros::Publisher map_pub_, metadata_pub_, gain_pub_, projection_pub_, pose_pub_;
  ros::ServiceServer reset_srv_, save_map_srv_, save_octomap_srv_, dynamic_map_srv_;
  nav_msgs::OccupancyGrid map_msg_;
  ros::Time last_map_publish_, last_projection_publish_, last_scan_stamp_;
  std::size_t clouds_seen_ = 0;
  std::map<std::string, std::size_t> counters_;  // refused input, by kind; each kind is warned once
};

}  // namespace drl_nav
