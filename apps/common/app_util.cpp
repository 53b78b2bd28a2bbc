#include "app_util.hpp"

#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <csignal>

#include <climits>
#include <cstdio>
#include <cstdlib>

namespace perceptive::app {

std::string defaultLcmUrl() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env != nullptr && *env != '\0') return env;
  return "udpm://239.255.76.67:7667?ttl=0";
}

std::string executablePath() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string dirName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

bool isExecutableFile(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

bool pathExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

std::string findRepoRoot(const std::string& start_dir) {
  if (start_dir.empty()) return "";
  char resolved[PATH_MAX];
  if (realpath(start_dir.c_str(), resolved) == nullptr) return "";
  std::string dir = resolved;
  for (;;) {
    if (pathExists(dir + "/config/robot.yaml") && pathExists(dir + "/models/anymal_c")) return dir;
    if (dir == "/" || dir.empty()) return "";
    dir = dirName(dir);
  }
}

std::string defaultRepoRoot() {
  const std::string exe = executablePath();
  std::string root = exe.empty() ? "" : findRepoRoot(dirName(exe));
  if (root.empty()) root = findRepoRoot(".");
  return root;
}

std::string repoPath(const std::string& repo, const std::string& path) {
  return (!path.empty() && path[0] == '/') ? path : repo + "/" + path;
}

void installStopHandler(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void reportFirst(bool& reported, std::uint64_t count, const std::string& line) {
  if (reported || count == 0) return;
  reported = true;
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace perceptive::app
