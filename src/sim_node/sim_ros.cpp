#include "drl_nav/sim/sim_ros.h"

#include "drl_nav/ros_geometry.h"
#include "drl_nav/ros_params.h"

#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "drl_nav/MovingObstacles.h"

#include <cstring>

namespace drl_nav {
namespace {

ros::Time stamp(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}

geometry_msgs::Quaternion toQuaternion(const Rot3& R) {
  const auto& m = R.m;
  geometry_msgs::Quaternion q;
  const double tr = m[0] + m[4] + m[8];
  if (tr > 0) {
    const double s = 0.5 / std::sqrt(tr + 1.0);
    q.w = 0.25 / s, q.x = (m[7] - m[5]) * s, q.y = (m[2] - m[6]) * s, q.z = (m[3] - m[1]) * s;
  } else if (m[0] > m[4] && m[0] > m[8]) {
    const double s = 2.0 * std::sqrt(1.0 + m[0] - m[4] - m[8]);
    q.w = (m[7] - m[5]) / s, q.x = 0.25 * s, q.y = (m[1] + m[3]) / s, q.z = (m[2] + m[6]) / s;
  } else if (m[4] > m[8]) {
    const double s = 2.0 * std::sqrt(1.0 + m[4] - m[0] - m[8]);
    q.w = (m[2] - m[6]) / s, q.x = (m[1] + m[3]) / s, q.y = 0.25 * s, q.z = (m[5] + m[7]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m[8] - m[0] - m[4]);
    q.w = (m[3] - m[1]) / s, q.x = (m[2] + m[6]) / s, q.y = (m[5] + m[7]) / s, q.z = 0.25 * s;
  }
  return q;
}

}  // namespace

void readParameters(const ros::NodeHandle& pnh, SimNodeOptions& o, SimConfig& c) {
  ParamReader p(pnh);
  p.get("world", o.world);
  o.worlds_dir = ros::package::getPath("drl_nav") + "/worlds";
  p.get("worlds_dir", o.worlds_dir);
  p.get("lockstep", o.lockstep);
  p.get("world_strict", o.world_strict);
  p.get("step_socket", o.step_socket);
  p.get("real_time_factor", o.real_time_factor);
  p.get("cmd_timeout", o.cmd_timeout);
  p.get("start", o.start);
  p.get("goal", o.goal);
  p.get("frames/world", o.world_frame);
  p.get("frames/odom", o.odom_frame);
  p.get("frames/base", o.base_frame);
  p.get("frames/sensor", o.sensor_frame);
  int seed = static_cast<int>(c.seed);
  p.get("seed", seed);
  if (seed < 0) throw std::invalid_argument(pnh.resolveName("seed") + " must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  p.get("control_period", c.control_period);
  p.get("physics/step_size", c.physics_step);
  p.get("robot/max_linear", c.robot.max_linear);
  p.get("robot/max_angular", c.robot.max_angular);
  p.get("robot/wheel_radius", c.robot.wheel_radius);
  p.get("robot/wheel_separation", c.robot.wheel_separation);
  p.get("robot/wheel_torque", c.robot.wheel_torque);
  p.get("robot/radius", c.robot.radius);
  p.get("odom/wheel_noise", c.odom.wheel_noise);
  p.get("odom/wheel_radius_bias", c.odom.wheel_radius_bias);
  p.get("lidar/rings", c.lidar.rings);
  p.getDegrees("lidar/vertical_fov_deg", c.lidar.vertical_fov);
  p.get("lidar/samples", c.lidar.samples);
  p.getDegrees("lidar/horizontal_fov_deg", c.lidar.horizontal_fov);
  p.get("lidar/min_range", c.lidar.min_range);
  p.get("lidar/max_range", c.lidar.max_range);
  p.get("lidar/noise_stddev", c.lidar.noise_stddev);
  p.get("lidar/state_sectors", c.lidar.state_sectors);
  p.get("lidar/publish_cloud", o.publish_cloud);
  double mount_x = c.lidar.mount.p.x, mount_z = c.lidar.mount.p.z;
  p.get("lidar/mount_x", mount_x);
  p.get("lidar/mount_z", mount_z);
  c.lidar.mount = Transform::planar(mount_x, 0.0, 0.0, mount_z);
  p.get("reset/min_goal_distance", c.reset.min_goal_distance);
  p.get("reset/max_goal_distance", c.reset.max_goal_distance);
  p.get("reset/margin", c.reset.margin);
  p.get("reset/max_tries", c.reset.max_tries);
  std::string source = "scan";
  p.get("state/source", source);
  if (source != "scan" && source != "cloud")
    throw std::invalid_argument(pnh.resolveName("state/source") + " must be scan or cloud, got '" + source + "'");
  c.state.source = source == "cloud" ? StateSource::Cloud : StateSource::Scan;
  // Domain randomisation (config/perturb.yaml; train.launch and evaluate.launch perturb:=): [lo, hi] per field.
  p.get("perturb/enabled", c.perturb.enabled);
  std::vector<std::string> range_errors;
  for (auto [name, range] : {std::pair<const char*, Range*>{"lidar_noise", &c.perturb.lidar_noise},
                             {"dropout", &c.perturb.dropout}, {"latency", &c.perturb.latency},
                             {"wheel_noise", &c.perturb.wheel_noise}, {"friction", &c.perturb.friction},
                             {"mass", &c.perturb.mass}, {"torque", &c.perturb.torque}}) {
    std::vector<double> v;
    p.get(std::string("perturb/") + name, v);
    if (v.size() == 2) {
      range->lo = v[0], range->hi = v[1];
    } else if (!v.empty()) {
      range_errors.push_back(std::string("perturb/") + name + " must be [lo, hi]");
    }
  }
  p.get("state/floor", c.state.floor);
  p.get("state/top", c.state.top);
  p.warnUnknown();

  std::vector<std::string> errors = c.validate();
  errors.insert(errors.end(), range_errors.begin(), range_errors.end());
  if (!(std::isfinite(o.real_time_factor) && o.real_time_factor >= 0 && o.real_time_factor <= 1e4))
    errors.push_back("real_time_factor must be in [0, 10000] (0: as fast as possible)");
  if (!(std::isfinite(o.cmd_timeout) && o.cmd_timeout > 0)) errors.push_back("cmd_timeout must be > 0 s");
  if (!o.start.empty() && o.start.size() != 3) errors.push_back("start must be [x, y, yaw]");
  if (!o.goal.empty() && o.goal.size() != 2) errors.push_back("goal must be [x, y]");
  throwIfInvalid(pnh, errors);
}

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  SimConfig config;
  readParameters(pnh_, options_, config);
  const std::string path = resolveWorldPath(options_.world, options_.worlds_dir);
  World world = loadWorld(path, config.robot.radius);
  if (options_.world_strict && !world.warnings.empty()) {
    std::string all;
    for (const auto& w : world.warnings) all += "\n  " + w;
    throw WorldError(pnh_.resolveName("world_strict") + " is true, and the world has elements the simulator skips:" +
                     all);
  }
  for (const auto& w : world.warnings) ROS_WARN("%s", w.c_str());
  std::size_t movers = world.actors.size();
  for (const auto& g : world.mover_groups) movers += g.count_max;
  ROS_INFO("world '%s' from %s: %zu obstacles, %zu fixed episodes%s, %zu moving obstacles at most", world.name.c_str(),
           path.c_str(), world.obstacles.size(), world.episodes.size(),
           world.randomizer.enabled ? ", randomised boxes" : "", movers);
  sim_ = std::make_unique<Simulator>(std::move(world), config);

  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
  cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("velodyne_points", 10);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
  joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  observation_pub_ = pnh_.advertise<StepObservation>("observation", 10);
  if (sim_->movers()) {
    obstacles_pub_ = nh_.advertise<MovingObstacles>("obstacles", 10);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("obstacles/markers", 10);
  }
  cmd_sub_ = nh_.subscribe("cmd_vel", 10, &SimNode::onCmdVel, this);
  step_srv_ = pnh_.advertiseService("step", &SimNode::onStep, this);
  reset_srv_ = pnh_.advertiseService("reset", &SimNode::onReset, this);

  geometry_msgs::TransformStamped mount;
  mount.header.frame_id = options_.base_frame;
  mount.child_frame_id = options_.sensor_frame;
  mount.transform.translation.x = config.lidar.mount.p.x;
  mount.transform.translation.z = config.lidar.mount.p.z;
  mount.transform.rotation.w = 1.0;
  static_tf_.sendTransform(mount);

  if (options_.lockstep && options_.step_socket) {
    step_socket_ = std::make_unique<StepSocket>([this](double v, double w) { return socketStep(v, w); });
    pnh_.setParam("step_socket_path", step_socket_->path());
    ROS_INFO("lockstep: %s also steps on the Unix socket %s", pnh_.resolveName("step").c_str(),
             step_socket_->path().c_str());
  }
}

void SimNode::initialReset() {
  ResetOptions req;
  const World& w = sim_->world();
  if (options_.start.size() == 3)
    req.start = Pose2D{options_.start[0], options_.start[1], options_.start[2]};
  else if (!w.episodes.empty())
    req.start = Pose2D{w.episodes[0].start_x, w.episodes[0].start_y, w.episodes[0].start_yaw};
  if (options_.goal.size() == 2)
    req.goal = std::array<double, 2>{options_.goal[0], options_.goal[1]};
  else if (!w.episodes.empty() && options_.start.empty())
    req.goal = std::array<double, 2>{w.episodes[0].goal_x, w.episodes[0].goal_y};
  publish(sim_->reset(req));
}

void SimNode::run() {
  if (options_.lockstep) {
    ROS_INFO("lockstep: call %s and %s", reset_srv_.getService().c_str(), step_srv_.getService().c_str());
    ros::spin();
    return;
  }
  initialReset();
  const double period = sim_->config().control_period;
  ROS_INFO("free-running at real-time factor %g", options_.real_time_factor);
  ros::WallTime next = ros::WallTime::now();
  while (ros::ok()) {
    ros::spinOnce();  // free-running has no socket thread: the simulator is this loop's alone
    const Observation& now = sim_->observation();
    const bool stale = cmd_time_ns_ < 0 || (now.time_ns - cmd_time_ns_) * 1e-9 > options_.cmd_timeout;
    try {
      publish(sim_->step(stale ? 0.0 : cmd_.linear.x, stale ? 0.0 : cmd_.angular.z));
    } catch (const SimError& e) {
      ROS_ERROR_THROTTLE(5.0, "%s", e.what());
    }
    if (options_.real_time_factor > 0) {
      next += ros::WallDuration(period / options_.real_time_factor);
      const ros::WallTime wall = ros::WallTime::now();
      if (next > wall)
        (next - wall).sleep();
      else if ((wall - next).toSec() > 1.0)
        next = wall;  // fell far behind (suspended?): do not race to catch up
    }
  }
}

void SimNode::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->angular.z)) {
    ++refused_cmd_vel_;
    if (countRefusal("cmd_vel"))
      ROS_WARN("cmd_vel (%g, %g) is not finite: ignored (logged once; later ones are counted in %s's "
               "refused_cmd_vel)", msg->linear.x, msg->angular.z, observation_pub_.getTopic().c_str());
    return;
  }
  cmd_ = *msg;
  cmd_time_ns_ = sim_->observation().time_ns;
}

bool SimNode::onStep(Step::Request& req, Step::Response& res) {
  if (!options_.lockstep) {
    res.success = false;
    res.message = "step is served in lockstep mode only (~lockstep: true); this simulator is free-running";
    ROS_WARN_ONCE("%s", res.message.c_str());
    return true;
  }
  std::lock_guard<std::mutex> lock(sim_mutex_);
  try {
    const Observation& obs = sim_->step(req.linear, req.angular);
    publish(obs);
    fill(obs, res.observation);
    res.success = true;
  } catch (const SimError& e) {
    res.success = false;
    res.message = e.what();
    ++refused_steps_;
    if (countRefusal(e.kind()))
      ROS_WARN("step refused: %s (logged once for %s; later ones are counted in %s's refused_steps)", e.what(),
               e.kind().c_str(), observation_pub_.getTopic().c_str());
  }
  return true;
}

std::pair<bool, std::vector<std::uint8_t>> SimNode::socketStep(double linear, double angular) {
  Step::Request req;
  Step::Response res;
  req.linear = linear, req.angular = angular;
  onStep(req, res);
  if (!res.success) return {false, std::vector<std::uint8_t>(res.message.begin(), res.message.end())};
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(res.observation));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, res.observation);
  return {true, std::move(bytes)};
}

bool SimNode::onReset(Reset::Request& req, Reset::Response& res) {
  std::lock_guard<std::mutex> lock(sim_mutex_);
  ResetOptions r;
  if (!req.random_start) r.start = Pose2D{req.start.x, req.start.y, req.start.theta};
  if (!req.random_goal) r.goal = std::array<double, 2>{req.goal_x, req.goal_y};
  if (req.reseed) r.seed = req.seed;
  r.max_goal_distance = req.max_goal_distance;
  if (req.state_source == "scan" || req.state_source == "cloud") {
    r.state_source = req.state_source == "cloud" ? StateSource::Cloud : StateSource::Scan;
  } else if (!req.state_source.empty()) {
    res.success = false;
    res.message = "state_source '" + req.state_source + "': expected scan or cloud (or empty: as it was)";
    ++refused_resets_;
    ROS_WARN("reset refused: %s", res.message.c_str());
    return true;
  }
  try {
    const Observation& obs = sim_->reset(r);
    cmd_time_ns_ = -1;
    publish(obs);
    fill(obs, res.observation);
    res.start.x = obs.pose.x;
    res.start.y = obs.pose.y;
    res.start.theta = obs.pose.yaw;
    res.success = true;
  } catch (const SimError& e) {
    res.success = false;
    res.message = e.what();
    ++refused_resets_;
    countRefusal(e.kind());
    ROS_WARN("reset refused: %s", e.what());  // rare, and each names what to change: every one is logged
  }
  return true;
}

bool SimNode::countRefusal(const std::string& kind) { return refusals_[kind]++ == 0; }

void SimNode::fill(const Observation& obs, StepObservation& out) const {
  out.stamp = stamp(obs.time_ns);
  out.step = static_cast<std::uint32_t>(obs.step);
  out.sectors = obs.sectors;
  out.min_range = static_cast<float>(sim_->config().lidar.max_range);
  // The nearest return the state sees: the scan's, or with the cloud state its sectors' (max range at most).
  for (float r : sim_->config().state.source == StateSource::Cloud ? obs.sectors : obs.scan)
    if (r < out.min_range) out.min_range = r;
  out.pose.x = obs.pose.x, out.pose.y = obs.pose.y, out.pose.theta = obs.pose.yaw;
  out.odom_pose.x = obs.odom.x, out.odom_pose.y = obs.odom.y, out.odom_pose.theta = obs.odom.yaw;
  out.linear_velocity = obs.linear_velocity;
  out.angular_velocity = obs.angular_velocity;
  out.command_linear = obs.command_linear;
  out.command_angular = obs.command_angular;
  out.command_clamped = obs.command_clamped;
  out.collision = obs.collision;
  out.collision_with = obs.collision_with;
  out.collision_moving = obs.collision_moving;
  out.mover_distance = obs.mover_distance;
  out.goal_x = obs.goal_x, out.goal_y = obs.goal_y;
  out.goal_distance = obs.goal_distance;
  out.heading_error = obs.heading_error;
  out.refused_cmd_vel = refused_cmd_vel_;
  out.refused_steps = refused_steps_;
  out.refused_resets = refused_resets_;
}

void SimNode::publish(const Observation& obs) {
  const ros::Time t = stamp(obs.time_ns);
  rosgraph_msgs::Clock clock;
  clock.clock = t;
  clock_pub_.publish(clock);

  geometry_msgs::TransformStamped odom_tf;
  odom_tf.header.stamp = t;
  odom_tf.header.frame_id = options_.odom_frame;
  odom_tf.child_frame_id = options_.base_frame;
  odom_tf.transform.translation.x = obs.odom.x;
  odom_tf.transform.translation.y = obs.odom.y;
  odom_tf.transform.rotation = yawQuaternion(obs.odom.yaw);
  tf_.sendTransform(odom_tf);

  if (odom_pub_.getNumSubscribers() > 0) {
    nav_msgs::Odometry odom;
    odom.header = odom_tf.header;
    odom.child_frame_id = options_.base_frame;
    odom.pose.pose.position.x = obs.odom.x;
    odom.pose.pose.position.y = obs.odom.y;
    odom.pose.pose.orientation = odom_tf.transform.rotation;
    odom.twist.twist.linear.x = obs.odom_linear;
    odom.twist.twist.angular.z = obs.odom_angular;
    const double var_xy = std::pow(sim_->config().odom.wheel_noise * 0.1 + 1e-3, 2);
    for (int i : {0, 7}) odom.pose.covariance[i] = var_xy;
    for (int i : {14, 21, 28}) odom.pose.covariance[i] = 1e6;  // not measured in the plane
    odom.pose.covariance[35] = var_xy * 4;
    odom_pub_.publish(odom);
  }
  if (truth_pub_.getNumSubscribers() > 0) {
    nav_msgs::Odometry truth;
    truth.header.stamp = t;
    truth.header.frame_id = options_.world_frame;
    truth.child_frame_id = options_.base_frame;
    truth.pose.pose.position.x = obs.base.p.x;
    truth.pose.pose.position.y = obs.base.p.y;
    truth.pose.pose.position.z = obs.base.p.z;
    truth.pose.pose.orientation = toQuaternion(obs.base.R);
    truth.twist.twist.linear.x = obs.linear_velocity;
    truth.twist.twist.angular.z = obs.angular_velocity;
    truth_pub_.publish(truth);
  }
  if (joints_pub_.getNumSubscribers() > 0) {
    sensor_msgs::JointState js;
    js.header.stamp = t;
    js.name = {"left_wheel_joint", "right_wheel_joint"};
    js.position = {obs.wheel_angle_left, obs.wheel_angle_right};
    joints_pub_.publish(js);
  }
  if (observation_pub_.getNumSubscribers() > 0) {
    StepObservation msg;
    fill(obs, msg);
    observation_pub_.publish(msg);
  }
  if (sim_->movers()) publishMovers(t);
  const LidarConfig& lc = sim_->config().lidar;
  if (scan_pub_.getNumSubscribers() > 0) {
    sensor_msgs::LaserScan scan;
    scan.header.stamp = t;
    scan.header.frame_id = options_.sensor_frame;
    scan.angle_min = static_cast<float>(lc.sampleAzimuth(0));
    scan.angle_max = static_cast<float>(lc.sampleAzimuth(lc.samples - 1));
    scan.angle_increment = static_cast<float>(lc.horizontal_fov / (lc.samples - 1));
    scan.scan_time = static_cast<float>(sim_->config().control_period);
    scan.range_min = static_cast<float>(lc.min_range);
    scan.range_max = static_cast<float>(lc.max_range);
    // What the state sees: with the cloud state, the projected cloud, so that the mapper, the path guide and the
    // baseline's costmap see what the policy sees.
    scan.ranges = sim_->stateScan();
    scan_pub_.publish(scan);
  }
  if (options_.publish_cloud && cloud_pub_.getNumSubscribers() > 0) {
    sim_->cloud(cloud_);
    sensor_msgs::PointCloud2 pc;
    pc.header.stamp = t;
    pc.header.frame_id = options_.sensor_frame;
    pc.height = 1;
    pc.width = static_cast<std::uint32_t>(cloud_.size());
    const std::pair<const char*, std::uint8_t> fields[] = {{"x", sensor_msgs::PointField::FLOAT32},
                                                           {"y", sensor_msgs::PointField::FLOAT32},
                                                           {"z", sensor_msgs::PointField::FLOAT32},
                                                           {"intensity", sensor_msgs::PointField::FLOAT32},
                                                           {"ring", sensor_msgs::PointField::UINT16}};
    std::uint32_t offset = 0;
    for (const auto& [name, type] : fields) {
      sensor_msgs::PointField f;
      f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
      pc.fields.push_back(f);
      offset += type == sensor_msgs::PointField::FLOAT32 ? 4 : 2;
    }
    pc.point_step = 20;  // 18 bytes of fields, padded to keep floats aligned
    pc.row_step = pc.point_step * pc.width;
    pc.is_dense = true;
    pc.is_bigendian = false;
    pc.data.assign(pc.row_step, 0);
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
      std::uint8_t* d = &pc.data[i * pc.point_step];
      std::memcpy(d, &cloud_[i].x, 4);
      std::memcpy(d + 4, &cloud_[i].y, 4);
      std::memcpy(d + 8, &cloud_[i].z, 4);
      std::memcpy(d + 12, &cloud_[i].intensity, 4);
      std::memcpy(d + 16, &cloud_[i].ring, 2);
    }
    cloud_pub_.publish(pc);
  }
}

void SimNode::publishMovers(const ros::Time& t) {
  const bool poses = obstacles_pub_.getNumSubscribers() > 0, markers = markers_pub_.getNumSubscribers() > 0;
  if (!poses && !markers) return;
  MovingObstacles msg;
  msg.header.stamp = t;
  msg.header.frame_id = options_.world_frame;
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;  // this period's movers replace the last period's
  array.markers.push_back(clear);
  const auto& states = sim_->movers()->states();
  for (std::size_t i = 0; i < states.size(); ++i) {
    const MoverState& m = states[i];
    if (!m.active) continue;
    MovingObstacle o;
    o.name = m.name;
    o.shape = m.shape == ShapeType::Box ? "box" : "cylinder";
    o.behaviour = behaviourName(m.behaviour);
    o.size.x = m.size.x, o.size.y = m.size.y, o.size.z = m.size.z;
    o.pose.x = m.x, o.pose.y = m.y, o.pose.theta = m.yaw;
    o.velocity.x = m.vx, o.velocity.y = m.vy;
    msg.obstacles.push_back(o);
    visualization_msgs::Marker mk;
    mk.header = msg.header;
    mk.ns = "movers";
    mk.id = static_cast<int>(i);
    mk.type = m.shape == ShapeType::Box ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.position.x = m.x, mk.pose.position.y = m.y, mk.pose.position.z = 0.5 * m.size.z;
    mk.pose.orientation = yawQuaternion(m.yaw);
    const bool box = m.shape == ShapeType::Box;
    mk.scale.x = box ? m.size.x : 2 * m.size.x, mk.scale.y = box ? m.size.y : 2 * m.size.y, mk.scale.z = m.size.z;
    mk.color.r = 1.0f, mk.color.g = 0.45f, mk.color.b = 0.0f, mk.color.a = 0.9f;
    array.markers.push_back(mk);
  }
  if (poses) obstacles_pub_.publish(msg);
  if (markers) markers_pub_.publish(array);
}

}  // namespace drl_nav
