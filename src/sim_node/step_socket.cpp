#include "drl_nav/sim/step_socket.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace drl_nav {
namespace {

std::runtime_error sysError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

// Blocking full reads and writes; false when the peer has gone.
bool readAll(int fd, void* data, std::size_t n) {
  auto* p = static_cast<std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t got = ::recv(fd, p, n, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got, n -= static_cast<std::size_t>(got);
  }
  return true;
}

bool writeAll(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (n > 0) {
    const ssize_t put = ::send(fd, p, n, MSG_NOSIGNAL);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) return false;
    p += put, n -= static_cast<std::size_t>(put);
  }
  return true;
}

}  // namespace

StepSocket::StepSocket(Handler handler, const std::string& parent_dir) : handler_(std::move(handler)) {
  std::string templ = parent_dir + "/drl_nav_sim_XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) throw sysError("step socket: cannot create a folder in " + parent_dir);
  dir_ = buf.data();
  path_ = dir_ + "/step.sock";
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path_.size() >= sizeof(addr.sun_path)) throw std::runtime_error("step socket: path too long: " + path_);
  std::strncpy(addr.sun_path, path_.c_str(), sizeof(addr.sun_path) - 1);
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw sysError("step socket: socket()");
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(listen_fd_, 4) != 0) {
    const auto e = sysError("step socket: cannot listen on " + path_);
    ::close(listen_fd_);
    ::rmdir(dir_.c_str());
    throw e;
  }
  thread_ = std::thread(&StepSocket::serve, this);
}

StepSocket::~StepSocket() {
  stopping_ = true;
  ::shutdown(listen_fd_, SHUT_RDWR);
  if (thread_.joinable()) thread_.join();
  ::close(listen_fd_);
  ::unlink(path_.c_str());
  ::rmdir(dir_.c_str());
}

void StepSocket::serve() {
  // One client at a time, as one trainer steps one simulator; the poll timeout lets the destructor stop it.
  while (!stopping_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0 || !(p.revents & POLLIN)) continue;
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    serveClient(fd);
    ::close(fd);
  }
}

void StepSocket::serveClient(int fd) {
  double command[2];
  static_assert(sizeof(command) == kStepRequestBytes, "two float64");
  while (!stopping_ && readAll(fd, command, sizeof(command))) {
    std::pair<bool, std::vector<std::uint8_t>> reply;
    try {
      reply = handler_(command[0], command[1]);
    } catch (const std::exception& e) {
      reply = {false, std::vector<std::uint8_t>(e.what(), e.what() + std::strlen(e.what()))};
    }
    // One write of head and payload: two would wake the client twice.
    const auto n = static_cast<std::uint32_t>(reply.second.size());
    frame_.resize(5 + n);
    frame_[0] = reply.first ? 1 : 0;
    std::memcpy(frame_.data() + 1, &n, sizeof(n));
    std::memcpy(frame_.data() + 5, reply.second.data(), n);
    if (!writeAll(fd, frame_.data(), frame_.size())) return;
  }
}

}  // namespace drl_nav
