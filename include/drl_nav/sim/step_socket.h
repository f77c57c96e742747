// The lockstep step over a Unix domain socket, beside the ~step service: the same step, the same
// StepObservation bytes, without what a rospy service call costs around it (the request and response built in
// Python, a TCPROS round trip, roscpp's callback queue and its thread switch). That cost was 0.3 ms against a
// 0.1 ms simulator step, so that a quarter of the core's rate got through ROS.
//
// ROS-free: the caller gives the handler that steps and serialises. The socket lies in a folder of its own,
// created mode 0700, so only the user that started the node can connect; nothing listens on the network.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace drl_nav {

// The wire format, little-endian as the hosts it runs on: a request is two float64, the command (linear m/s,
// angular rad/s); a reply is one uint8 (1: stepped, 0: refused), a uint32 length and that many bytes (the
// serialised observation, or the refusal's message).
constexpr std::size_t kStepRequestBytes = 16;

class StepSocket {
 public:
  // handler(linear, angular) -> (stepped, payload). It runs on the socket's own thread.
  using Handler = std::function<std::pair<bool, std::vector<std::uint8_t>>(double, double)>;

  explicit StepSocket(Handler handler, const std::string& parent_dir = "/tmp");
  ~StepSocket();
  StepSocket(const StepSocket&) = delete;
  StepSocket& operator=(const StepSocket&) = delete;

  const std::string& path() const { return path_; }

 private:
  void serve();
  void serveClient(int fd);

  Handler handler_;
  std::string dir_, path_;
  int listen_fd_ = -1;
  std::vector<std::uint8_t> frame_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace drl_nav
