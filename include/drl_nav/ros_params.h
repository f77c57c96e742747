// Reading a node's private parameters in one place: defaults stay when a
// parameter is absent, a wrong type is an error naming the parameter, and a
// name nobody reads is warned about (a typo would otherwise pass silently).
#pragma once

#include <ros/ros.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace drl_nav {

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  // Throws std::invalid_argument when the parameter exists with another type.
  void get(const std::string& name, double& value);
  void get(const std::string& name, float& value);
  void get(const std::string& name, int& value);
  void get(const std::string& name, bool& value);
  void get(const std::string& name, std::string& value);
  void get(const std::string& name, std::vector<double>& value);
  void getDegrees(const std::string& name, double& radians);
  void warnUnknown() const;

 private:
  template <typename T>
  void read(const std::string& name, T& value);

  const ros::NodeHandle& nh_;
  std::set<std::string> known_;
};

// Throws std::invalid_argument listing every problem, each prefixed with the node's namespace.
void throwIfInvalid(const ros::NodeHandle& pnh, const std::vector<std::string>& errors);

}  // namespace drl_nav
