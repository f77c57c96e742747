#include "drl_nav/ros_params.h"

namespace drl_nav {
namespace {

bool convert(const XmlRpc::XmlRpcValue& v, double& out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return out = static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v)), true;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return out = static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v)), true;
  return false;
}
bool convert(const XmlRpc::XmlRpcValue& v, int& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) return false;
  out = static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v));
  return true;
}
bool convert(const XmlRpc::XmlRpcValue& v, bool& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
  out = static_cast<bool>(const_cast<XmlRpc::XmlRpcValue&>(v));
  return true;
}
bool convert(const XmlRpc::XmlRpcValue& v, std::string& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) return false;
  out = static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v));
  return true;
}
bool convert(const XmlRpc::XmlRpcValue& v, std::vector<double>& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  out.clear();
  for (int i = 0; i < v.size(); ++i) {
    double d;
    if (!convert(v[i], d)) return false;
    out.push_back(d);
  }
  return true;
}
const char* typeName(double) { return "number"; }
const char* typeName(int) { return "integer"; }
const char* typeName(bool) { return "boolean"; }
const char* typeName(const std::string&) { return "string"; }
const char* typeName(const std::vector<double>&) { return "list of numbers"; }
std::string describe(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString: return "the string '" + static_cast<std::string>(v) + "'";
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return "the integer " + std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return "the number " + std::to_string(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "a value of another type";
  }
}
template <typename T>
const char* article(const T& v) {
  return typeName(v)[0] == 'i' ? "an" : "a";
}

}  // namespace

template <typename T>
void ParamReader::read(const std::string& name, T& value) {
  known_.insert(nh_.resolveName(name));
  XmlRpc::XmlRpcValue v;
  if (!nh_.getParam(name, v)) return;
  if (!convert(v, value))
    throw std::invalid_argument(nh_.resolveName(name) + ": expected " + std::string(article(value)) + " " +
                                typeName(value) + ", got " + describe(v));
}

void ParamReader::get(const std::string& name, double& value) { read(name, value); }
void ParamReader::get(const std::string& name, int& value) { read(name, value); }
void ParamReader::get(const std::string& name, bool& value) { read(name, value); }
void ParamReader::get(const std::string& name, std::string& value) { read(name, value); }
void ParamReader::get(const std::string& name, std::vector<double>& value) { read(name, value); }
void ParamReader::get(const std::string& name, float& value) {
  double d = value;
  read(name, d);
  value = static_cast<float>(d);
}

void ParamReader::getDegrees(const std::string& name, double& radians) {
  double deg = radians * 180.0 / M_PI;
  read(name, deg);
  radians = deg * M_PI / 180.0;
}

void ParamReader::warnUnknown() const {
  std::vector<std::string> names;
  nh_.getParamNames(names);
  const std::string prefix = nh_.getNamespace() + "/";
  for (const auto& n : names)
    if (n.rfind(prefix, 0) == 0 && !known_.count(n)) ROS_WARN("unknown parameter %s is ignored", n.c_str());
}

void throwIfInvalid(const ros::NodeHandle& pnh, const std::vector<std::string>& errors) {
  if (errors.empty()) return;
  std::string msg = "invalid parameters of " + pnh.getNamespace() + ":";
  for (const auto& e : errors) msg += "\n  ~" + e;
  throw std::invalid_argument(msg);
}

}  // namespace drl_nav
