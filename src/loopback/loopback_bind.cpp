// LD_PRELOAD=libdrl_nav_loopback.so: every socket a process binds to the wildcard address (0.0.0.0 or ::) is
// bound to the loopback address instead. roscpp binds its XML-RPC server to the wildcard whatever ROS_IP or
// ROS_HOSTNAME say (TCPROS and UDPROS follow them), and that server takes `shutdown` and parameter calls from
// anyone who can reach the port: a training run was stopped from another machine that way. The launches preload
// this into every node they start (their `loopback` argument); a robot that must be reached from another machine
// is started with loopback:=false, behind a firewall (README, Security).
#include <dlfcn.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstring>

extern "C" int bind(int fd, const struct sockaddr* addr, socklen_t len) {
  using BindFn = int (*)(int, const struct sockaddr*, socklen_t);
  static BindFn real = reinterpret_cast<BindFn>(dlsym(RTLD_NEXT, "bind"));
  if (addr != nullptr && addr->sa_family == AF_INET && len >= sizeof(sockaddr_in)) {
    sockaddr_in a;
    std::memcpy(&a, addr, sizeof(a));
    if (a.sin_addr.s_addr == htonl(INADDR_ANY)) {
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      return real(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
    }
  } else if (addr != nullptr && addr->sa_family == AF_INET6 && len >= sizeof(sockaddr_in6)) {
    sockaddr_in6 a;
    std::memcpy(&a, addr, sizeof(a));
    if (std::memcmp(&a.sin6_addr, &in6addr_any, sizeof(a.sin6_addr)) == 0) {
      a.sin6_addr = in6addr_loopback;
      return real(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
    }
  }
  return real(fd, addr, len);
}
