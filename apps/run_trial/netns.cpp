#include "netns.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace perceptive::app {

namespace {

std::string errnoText(const std::string& what) { return what + ": " + std::strerror(errno); }

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) return false;
  f << text;
  f.flush();
  return static_cast<bool>(f);
}

std::string unshareNetwork() {
  if (unshare(CLONE_NEWNET) == 0) return "";
  const int first_errno = errno;
  const uid_t uid = geteuid();
  const gid_t gid = getegid();
  // Unprivileged fallback: own user namespace (we become root there), then the network namespace.
  if (unshare(CLONE_NEWUSER | CLONE_NEWNET) == 0) {
    writeFile("/proc/self/setgroups", "deny");
    if (writeFile("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1\n") &&
        writeFile("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1\n")) {
      return "";
    }
    return "unshare(CLONE_NEWUSER | CLONE_NEWNET) succeeded but writing /proc/self/uid_map failed";
  }
  const int second_errno = errno;
  return std::string("cannot create a private network namespace: unshare(CLONE_NEWNET): ") +
         std::strerror(first_errno) + (geteuid() == 0 ? "" : " (not root)") +
         "; unshare(CLONE_NEWUSER | CLONE_NEWNET): " + std::strerror(second_errno) +
         " (unprivileged user namespaces disabled?). Run as root.";
}

}  // namespace

RmemMaxResult setNamespaceRmemMax(long long bytes) {
  constexpr const char* kPath = "/proc/sys/net/core/rmem_max";
  const auto readValue = [&]() -> long long {
    std::ifstream f(kPath);
    long long v = -1;
    if (!(f >> v)) return -1;
    return v;
  };
  RmemMaxResult r;
  r.before = readValue();
  const int fd = open(kPath, O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    r.error = errnoText(std::string("open(") + kPath + ", O_WRONLY)");
  } else {
    const std::string text = std::to_string(bytes) + "\n";
    if (write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
      r.error = errnoText(std::string("write(") + kPath + ")");
    } else {
      r.written = true;
    }
    close(fd);
  }
  r.after = readValue();
  return r;
}

std::string enterPrivateNetworkNamespace() {
  std::string err = unshareNetwork();
  if (!err.empty()) return err;

  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return errnoText("socket(AF_INET) in the new namespace");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) {
    err = errnoText("ioctl(SIOCGIFFLAGS, lo)");
  } else {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_RUNNING | IFF_MULTICAST);
    if (ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) err = errnoText("ioctl(SIOCSIFFLAGS, lo up multicast)");
  }
  if (err.empty()) {
    // ip route add 224.0.0.0/4 dev lo
    rtentry rt{};
    auto* dst = reinterpret_cast<sockaddr_in*>(&rt.rt_dst);
    dst->sin_family = AF_INET;
    dst->sin_addr.s_addr = htonl(0xE0000000u);
    auto* mask = reinterpret_cast<sockaddr_in*>(&rt.rt_genmask);
    mask->sin_family = AF_INET;
    mask->sin_addr.s_addr = htonl(0xF0000000u);
    auto* gw = reinterpret_cast<sockaddr_in*>(&rt.rt_gateway);
    gw->sin_family = AF_INET;
    rt.rt_flags = RTF_UP;
    char dev[] = "lo";
    rt.rt_dev = dev;
    if (ioctl(fd, SIOCADDRT, &rt) != 0 && errno != EEXIST) err = errnoText("ioctl(SIOCADDRT, 224.0.0.0/4 dev lo)");
  }
  close(fd);
  return err;
}

}  // namespace perceptive::app
