#include "drl_nav/mapper/mapper_ros.h"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/MapMetaData.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "drl_nav/MapGain.h"
#include "drl_nav/mapper/map_io.h"
#include "drl_nav/ros_geometry.h"
#include "drl_nav/ros_params.h"

namespace drl_nav {
namespace {

Pose2D planar(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  return {t.translation.x, t.translation.y, quaternionYaw(q.x, q.y, q.z, q.w)};
}

Transform full(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  return {Vec3(t.translation.x, t.translation.y, t.translation.z), Rot3::fromQuaternion(q.w, q.x, q.y, q.z)};
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

MapperSettings readParameters(const ros::NodeHandle& pnh) {
  MapperSettings s;
  MapperNodeOptions& o = s.node;
  MapperConfig& c = s.mapper;
  OctoConfig& octo = s.octo;
  ParamReader p(pnh);
  p.get("frames/map", o.map_frame);
  p.get("frames/odom", o.odom_frame);
  p.get("frames/base", o.base_frame);
  p.get("map_publish_interval", o.map_publish_interval);
  p.get("tf_timeout", o.tf_timeout);
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  p.get("save_dir", o.save_dir);
  if (o.save_dir.empty())
    o.save_dir = std::string(ros_home ? ros_home : std::string(home ? home : "/tmp") + "/.ros") + "/drl_nav_maps";
  p.get("resolution", c.grid.resolution);
  p.get("initial_size", c.grid.initial_size);
  p.get("grow_margin", c.grid.grow_margin);
  p.get("hit_guard", c.grid.hit_guard);
  p.get("log_odds/hit", c.grid.hit);
  p.get("log_odds/miss", c.grid.miss);
  p.get("log_odds/clamp_min", c.grid.clamp_min);
  p.get("log_odds/clamp_max", c.grid.clamp_max);
  p.get("log_odds/occupied_above", c.grid.occupied_above);
  p.get("log_odds/free_below", c.grid.free_below);
  p.get("no_return_clears", c.no_return_clears);
  p.get("max_odom_jump", c.max_odom_jump);
  p.get("matcher/enabled", c.matcher.enabled);
  p.get("matcher/ndt_resolution", c.matcher.ndt.resolution);
  p.get("matcher/ndt_min_points", c.matcher.ndt.min_points);
  p.get("matcher/ndt_min_stddev", c.matcher.ndt.min_stddev);
  p.get("matcher/iterations", c.matcher.ndt.iterations);
  p.get("matcher/max_correction", c.matcher.max_correction);
  p.get("matcher/min_points", c.matcher.min_points);
  p.get("octomap/enabled", o.octomap_enabled);
  p.get("octomap/resolution", octo.resolution);
  p.get("octomap/max_range", octo.max_range);
  p.get("octomap/insert_every", o.octomap_insert_every);
  p.get("octomap/publish_interval", o.octomap_publish_interval);
  p.get("octomap/project_min_z", octo.project_min_z);
  p.get("octomap/project_max_z", octo.project_max_z);
  p.warnUnknown();
  std::vector<std::string> errors = c.validate();
  if (!(o.map_publish_interval >= 0)) errors.push_back("map_publish_interval must be >= 0 s");
  if (!(o.tf_timeout > 0)) errors.push_back("tf_timeout must be > 0 s");
  if (!(octo.resolution >= 0.01 && octo.resolution <= 2)) errors.push_back("octomap/resolution must be in [0.01, 2] m");
  if (!(octo.max_range > 0)) errors.push_back("octomap/max_range must be > 0");
  if (o.octomap_insert_every < 1) errors.push_back("octomap/insert_every must be >= 1");
  if (!(octo.project_min_z < octo.project_max_z)) errors.push_back("octomap/project_min_z must be below project_max_z");
  throwIfInvalid(pnh, errors);
  return s;
}

MapperNode::MapperNode(ros::NodeHandle nh, ros::NodeHandle pnh, const MapperSettings& settings)
    : nh_(nh),
      pnh_(pnh),
      options_(settings.node),
      mapper_(settings.mapper),
      octo_(settings.octo),
      tf_buffer_(ros::Duration(30.0)),
      tf_listener_(tf_buffer_, nh_) {
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  gain_pub_ = pnh_.advertise<MapGain>("gain", 100);
  pose_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("pose", 10);
  projection_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("octomap_projected_map", 1, true);
  reset_srv_ = pnh_.advertiseService("reset", &MapperNode::onReset, this);
  save_map_srv_ = pnh_.advertiseService("save_map", &MapperNode::onSaveMap, this);
  save_octomap_srv_ = pnh_.advertiseService("save_octomap", &MapperNode::onSaveOctomap, this);
  dynamic_map_srv_ = nh_.advertiseService("dynamic_map", &MapperNode::onGetMap, this);  // as gmapping offers

  // The gates hold each message until its tf is there: in lockstep the scan and the
  // tf of one step travel on different connections and may arrive in either order.
  scan_gate_ = std::make_unique<TfGate<sensor_msgs::LaserScan>>(
      tf_buffer_, options_.odom_frame, options_.tf_timeout, [this](const auto& m) { onScan(m); },
      [this](const auto&) { onDropped("scan"); });
  scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>("scan", 100, [this](const auto& m) { scan_gate_->add(m); },
                                                    ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  if (options_.octomap_enabled) {
    cloud_gate_ = std::make_unique<TfGate<sensor_msgs::PointCloud2>>(
        tf_buffer_, options_.odom_frame, options_.tf_timeout, [this](const auto& m) { onCloud(m); },
        [this](const auto&) { onDropped("velodyne_points"); });
    cloud_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>("velodyne_points", 10,
                                                         [this](const auto& m) { cloud_gate_->add(m); });
  }
  gate_timer_ = nh_.createWallTimer(ros::WallDuration(0.002), [this](const ros::WallTimerEvent&) {
    scan_gate_->drain();
    if (cloud_gate_) cloud_gate_->drain();
  });
  publishMap(ros::Time(0));
  pnh_.setParam("save_dir_resolved", options_.save_dir);  // where a client finds what it saved
  ROS_INFO("mapper: %.3f m grid, frames %s -> %s -> %s%s", mapper_.config().grid.resolution,
           options_.map_frame.c_str(), options_.odom_frame.c_str(), options_.base_frame.c_str(),
           options_.octomap_enabled ? ", OctoMap on" : "");
}

void MapperNode::warnOnce(const std::string& key, const std::string& text) {
  if (counters_[key]++ == 0) ROS_WARN("%s (warned once; later ones are counted)", text.c_str());
}

void MapperNode::onDropped(const std::string& topic) {
  warnOnce("dropped_" + topic, "a " + topic + " message was dropped: no tf for its frame and stamp within tf_timeout");
}

void MapperNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  const auto t0 = std::chrono::steady_clock::now();
  Pose2D odom_base, base_sensor;
  try {
    odom_base = planar(tf_buffer_.lookupTransform(options_.odom_frame, options_.base_frame, msg->header.stamp).transform);
    base_sensor = planar(tf_buffer_.lookupTransform(options_.base_frame, msg->header.frame_id, msg->header.stamp).transform);
  } catch (const tf2::TransformException& e) {
    warnOnce("scan_tf", std::string("scan skipped: ") + e.what());
    return;
  }
  if (msg->ranges.empty() || !std::isfinite(msg->angle_increment) || !(msg->range_max > msg->range_min)) {
    warnOnce("scan_malformed", "scan skipped: no ranges, or a bad angle_increment or range_min/range_max");
    return;
  }
  PlanarScan scan;
  scan.ranges = msg->ranges;
  scan.angle_min = msg->angle_min;
  scan.angle_increment = msg->angle_increment;
  scan.range_min = msg->range_min;
  scan.range_max = msg->range_max;
  const MapperUpdate u = mapper_.update(scan, odom_base, base_sensor);
  if (u.restarted) {
    octo_.clear();
    ROS_WARN("odometry jumped by more than %.2f m between two scans (was the robot re-placed?): a new map begins",
             mapper_.config().max_odom_jump);
  }
  if (u.invalid_readings > 0)
    warnOnce("readings", std::to_string(u.invalid_readings) +
                             " NaN, -inf or out-of-range readings in one scan; they are not written into the map");

  const ros::Time& stamp = msg->header.stamp;
  last_scan_stamp_ = stamp;
  const Pose2D m2o = mapper_.mapToOdom();
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = options_.map_frame;
  tf.child_frame_id = options_.odom_frame;
  tf.transform.translation.x = m2o.x;
  tf.transform.translation.y = m2o.y;
  tf.transform.rotation = yawQuaternion(m2o.yaw);
  tf_broadcaster_.sendTransform(tf);

  if (pose_pub_.getNumSubscribers() > 0) {
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = stamp;
    pose.header.frame_id = options_.map_frame;
    pose.pose.position.x = u.pose.x;
    pose.pose.position.y = u.pose.y;
    pose.pose.orientation = yawQuaternion(u.pose.yaw);
    pose_pub_.publish(pose);
  }
  if (last_map_publish_.isZero() || (stamp - last_map_publish_).toSec() >= options_.map_publish_interval)
    publishMap(stamp);

  MapGain gain;
  gain.stamp = stamp;
  gain.gain = u.gain;
  gain.known = u.known;
  gain.occupied = u.occupied;
  gain.free = u.free;
  gain.pose.x = u.pose.x, gain.pose.y = u.pose.y, gain.pose.theta = u.pose.yaw;
  gain.matched = u.matched;
  gain.invalid_readings = static_cast<std::uint32_t>(u.invalid_readings);
  gain.update_ms = static_cast<float>(msSince(t0));
  gain_pub_.publish(gain);
}

void MapperNode::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  if (clouds_seen_++ % options_.octomap_insert_every != 0) return;
  if (!mapper_.initialized()) {
    warnOnce("cloud_pose", "a cloud was skipped: no scan has placed the map yet");
    return;
  }
  int ox = -1, oy = -1, oz = -1;
  for (const auto& f : msg->fields) {
    if (f.datatype != sensor_msgs::PointField::FLOAT32) continue;
    if (f.name == "x") ox = f.offset;
    if (f.name == "y") oy = f.offset;
    if (f.name == "z") oz = f.offset;
  }
  if (ox < 0 || oy < 0 || oz < 0) {
    warnOnce("cloud_fields", "a cloud was skipped: it lacks float32 x, y and z fields");
    return;
  }
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(msg->width) * msg->height);
  std::size_t bad = 0;
  const std::size_t n = static_cast<std::size_t>(msg->width) * msg->height;
  if (msg->data.size() < n * msg->point_step) {
    warnOnce("cloud_truncated", "a cloud was skipped: its data is shorter than width x height x point_step");
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* d = &msg->data[i * msg->point_step];
    float x, y, z;
    std::memcpy(&x, d + ox, 4), std::memcpy(&y, d + oy, 4), std::memcpy(&z, d + oz, 4);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++bad;
      continue;
    }
    points.emplace_back(x, y, z);
  }
  if (bad) warnOnce("cloud_points", "NaN or infinite cloud points are skipped");
  if (points.empty()) {
    warnOnce("cloud_empty", "an empty cloud was skipped");
    return;
  }
  // The cloud's pose: the latest map -> odom correction and the odometry at the cloud's time,
  // so a cloud handled before the scan of the same instant is placed as well.
  Transform odom_sensor;
  try {
    odom_sensor = full(tf_buffer_.lookupTransform(options_.odom_frame, msg->header.frame_id, msg->header.stamp).transform);
  } catch (const tf2::TransformException& e) {
    warnOnce("cloud_tf", std::string("a cloud was skipped: ") + e.what());
    return;
  }
  const Pose2D m2o = mapper_.mapToOdom();
  octo_.insert(points, Transform::planar(m2o.x, m2o.y, m2o.yaw) * odom_sensor);
  if (last_projection_publish_.isZero() ||
      (msg->header.stamp - last_projection_publish_).toSec() >= options_.octomap_publish_interval)
    publishProjection(msg->header.stamp);
}

void MapperNode::fillMap(const ros::Time& stamp) {
  const Grid& g = mapper_.grid();
  map_msg_.header.stamp = stamp;
  map_msg_.header.frame_id = options_.map_frame;
  map_msg_.info.map_load_time = stamp;
  map_msg_.info.resolution = static_cast<float>(g.resolution());
  map_msg_.info.width = static_cast<std::uint32_t>(g.width());
  map_msg_.info.height = static_cast<std::uint32_t>(g.height());
  map_msg_.info.origin.position.x = g.originX();
  map_msg_.info.origin.position.y = g.originY();
  map_msg_.info.origin.orientation.w = 1.0;
  map_msg_.data.resize(static_cast<std::size_t>(g.width()) * g.height());
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) map_msg_.data[static_cast<std::size_t>(y) * g.width() + x] = g.value(x, y);
}

void MapperNode::publishMap(const ros::Time& stamp) {
  fillMap(stamp);
  map_pub_.publish(map_msg_);
  metadata_pub_.publish(map_msg_.info);
  last_map_publish_ = stamp;
}

void MapperNode::publishProjection(const ros::Time& stamp) {
  const auto p = octo_.project();
  nav_msgs::OccupancyGrid msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = options_.map_frame;
  msg.info.resolution = static_cast<float>(p.resolution);
  msg.info.width = static_cast<std::uint32_t>(p.width);
  msg.info.height = static_cast<std::uint32_t>(p.height);
  msg.info.origin.position.x = p.origin_x;
  msg.info.origin.position.y = p.origin_y;
  msg.info.origin.orientation.w = 1.0;
  msg.data = p.cells;
  projection_pub_.publish(msg);
  last_projection_publish_ = stamp;
}

bool MapperNode::onReset(ResetMapper::Request&, ResetMapper::Response& res) {
  const auto t0 = std::chrono::steady_clock::now();
  mapper_.reset();
  octo_.clear();
  res.duration_ms = msSince(t0);
  last_map_publish_ = ros::Time();
  res.success = true;
  res.message = "grid, matcher map and OctoMap cleared";
  return true;
}

bool MapperNode::onGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  // Answers with the grid as of the last scan and publishes nothing: a planner that asks every
  // step must not fill /map (and every bag recording it) with a copy per step.
  fillMap(last_scan_stamp_);
  res.map = map_msg_;
  return true;
}

bool MapperNode::onSaveMap(SaveMap::Request& req, SaveMap::Response& res) {
  std::string error, prefix;
  try {
    std::filesystem::create_directories(options_.save_dir);
    prefix = savePathInside(options_.save_dir, req.path, {".pgm", ".yaml"}, req.overwrite);
    res.success = saveMapPgm(mapper_.grid(), prefix, &error);
  } catch (const std::exception& e) {
    res.success = false, error = e.what();
  }
  res.message = res.success ? "wrote " + prefix + ".pgm and " + prefix + ".yaml" : error;
  if (!res.success) ROS_ERROR("save_map: %s; the map is kept", error.c_str());
  return true;
}

bool MapperNode::onSaveOctomap(SaveMap::Request& req, SaveMap::Response& res) {
  std::string error, path;
  try {
    std::filesystem::create_directories(options_.save_dir);
    path = savePathInside(options_.save_dir, req.path, {""}, req.overwrite);
    res.success = octo_.saveBinary(path, &error);
  } catch (const std::exception& e) {
    res.success = false, error = e.what();
  }
  res.message = res.success ? "wrote " + path : error;
  if (!res.success) ROS_ERROR("save_octomap: %s; the OctoMap is kept", error.c_str());
  return true;
}

}  // namespace drl_nav
