#include "app_util.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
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

}  // namespace perceptive::app
