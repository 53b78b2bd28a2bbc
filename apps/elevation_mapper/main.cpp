// elevation_mapper: the robot-centric elevation map (paper Sec. III) from the simulator's (or a robot's)
// point clouds, over LCM: POINT_CLOUD and ROBOT_STATE in, ELEVATION_MAP out (mapper_node.hpp).
//
//   elevation_mapper [--lcm-url URL] [--summary FILE] [--config-dir DIR] [--max-points N]
// `elevation_mapper --help` lists every option with its default. Run it only inside run_trial's private
// network namespace (the task's networking rule): run_trial starts it with --controller perceptive.
//
// Exit status: 0 after a clean stop (SIGINT/SIGTERM) or --help, 2 on a usage error, 3 if the
// configuration, the model or LCM cannot be loaded/started.
#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "app_config.hpp"
#include "app_util.hpp"
#include "cli.hpp"
#include "json_file.hpp"
#include "mapper_node.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::app;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

// Port of a udpm:// URL ("udpm://239.255.76.67:7667?ttl=0" -> 7667; LCM's default 7667 if none).
int urlPort(const std::string& url) {
  const std::size_t scheme = url.find("://");
  const std::size_t host = scheme == std::string::npos ? 0 : scheme + 3;
  const std::size_t end = url.find('?', host);
  const std::string net = url.substr(host, end == std::string::npos ? std::string::npos : end - host);
  const std::size_t colon = net.rfind(':');
  return colon == std::string::npos ? 7667 : std::atoi(net.c_str() + colon + 1);
}

// The kernel receive buffer LCM obtained for its multicast socket: the UDP socket of this process bound
// to the URL's port (LCM does not expose it). If it is below `wanted` (the kernel capped the request at
// net.core.rmem_max), SO_RCVBUFFORCE (CAP_NET_ADMIN) raises it. Fills the summary's "recv_buf".
Json checkReceiveBuffer(int port, int wanted) {
  Json j = {{"requested", wanted}, {"granted", nullptr}, {"forced", false}};
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return j;
  while (dirent* e = readdir(dir)) {
    const int fd = std::atoi(e->d_name);
    struct stat st {};
    if (fd <= 2 || fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    int type = 0;
    socklen_t len = sizeof type;
    sockaddr_in addr{};
    socklen_t alen = sizeof addr;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) != 0 || addr.sin_family != AF_INET ||
        ntohs(addr.sin_port) != port) {
      continue;
    }
    int got = 0;
    len = sizeof got;
    getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got, &len);
    // Linux reports twice the usable size it granted (bookkeeping overhead): compare with 2 x wanted.
    if (got < 2 * static_cast<long long>(wanted) && setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &wanted, sizeof wanted) == 0) {
      j["forced"] = true;
      len = sizeof got;
      getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got, &len);
    }
    j["granted"] = got;
    break;
  }
  closedir(dir);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string lcm_url = defaultLcmUrl();
  std::string config_dir, repo, summary_path;
  long long max_points = 0;
  int ready_fd = -1;
  int recv_buf_check = 0;
  CLI::App app("elevation_mapper: elevation map (paper Sec. III, eq. (5) score) from POINT_CLOUD and ROBOT_STATE, "
               "published on ELEVATION_MAP.",
               "elevation_mapper");
  app.option_defaults()->always_capture_default();
  app.add_option("--lcm-url", lcm_url, "LCM URL ($LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0); run_trial "
                                       "adds recv_buf_size from config/apps.yaml");
  app.add_option("--config-dir", config_dir, "configuration directory (mapping.yaml, foothold.yaml, robot.yaml, "
                                             "apps.yaml)")
      ->default_str("<repo>/config");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable or the cwd");
  app.add_option("--max-points", max_points, "drop clouds with more points before decoding")
      ->check(CLI::Range(1LL, 715827882LL))
      ->default_str("config/apps.yaml message_bounds.max_point_cloud_points");
  app.add_option("--recv-buf-check", recv_buf_check, "ensure the LCM socket's kernel receive buffer is at least "
                                                     "this many bytes (SO_RCVBUFFORCE if needed; 0: no check)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  app.add_option("--summary", summary_path, "write the summary as JSON at exit")->default_str("none");
  app.add_option("--ready-fd", ready_fd, "write one byte to this file descriptor once subscribed, then close it")
      ->check(CLI::Range(-1, std::numeric_limits<int>::max()));
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (repo.empty()) repo = defaultRepoRoot();
  if (config_dir.empty()) {
    if (repo.empty()) {
      std::cerr << "elevation_mapper: cannot find the repository root; pass --repo DIR or --config-dir DIR\n";
      return 3;
    }
    config_dir = repo + "/config";
  }

  std::unique_ptr<RobotModel> model;
  MappingConfig mapping;
  FootholdConfig foothold;
  try {
    mapping = loadMappingConfig(config_dir + "/mapping.yaml");
    foothold = loadFootholdConfig(config_dir + "/foothold.yaml");
    const AppConfig apps = loadAppConfig(config_dir + "/apps.yaml");
    if (max_points == 0) max_points = apps.max_point_cloud_points;
    const RobotConfig robot = loadRobotConfig(config_dir + "/robot.yaml");
    const std::string urdf = repoPath(repo, robot.urdf);
    model = std::make_unique<RobotModel>(RobotModel::fromUrdfFile(urdf));
  } catch (const std::exception& e) {
    std::cerr << "elevation_mapper: " << e.what() << "\n";
    return 3;
  }
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    std::cerr << "elevation_mapper: cannot start LCM on '" << lcm_url << "'\n";
    return 3;
  }
  installStopHandler(onSignal);

  MapperNode node(lcm, mapping, foothold, *model, max_points);
  node.start();
  lcm.handleTimeout(0);  // LCM creates its receive socket with the first subscription
  Json recv_buf = recv_buf_check > 0 ? checkReceiveBuffer(urlPort(lcm_url), recv_buf_check) : Json(nullptr);
  std::cerr << "elevation_mapper: " << node.map().sizeX() << " x " << node.map().sizeY() << " cells of "
            << node.map().resolution() << " m, clouds up to " << max_points << " points, lcm " << lcm_url
            << (recv_buf.is_null() ? "" : ", receive buffer " + recv_buf.dump()) << "\n";
  if (ready_fd >= 0) {
    const char byte = 'R';
    if (write(ready_fd, &byte, 1) != 1) std::cerr << "elevation_mapper: --ready-fd: " << std::strerror(errno) << "\n";
    close(ready_fd);
  }
  bool reported_over_bound = false, reported_decode = false;  // bad clouds: logged once each (issue #15)
  while (!g_stop.load()) {
    if (lcm.handleTimeout(50) < 0) {
      if (g_stop.load() || errno == EINTR) continue;
      std::cerr << "elevation_mapper: LCM handle failed, stopping\n";
      break;
    }
    const MapperCounters seen = node.counters();  // atomics: safe beside the mapping thread
    reportFirst(reported_over_bound, seen.clouds_over_bound,
                "elevation_mapper: POINT_CLOUD over the bound of " + std::to_string(max_points) +
                    " points, dropped before decoding (further ones are only counted)");
    reportFirst(reported_decode, seen.clouds_decode_errors,
                "elevation_mapper: a truncated or foreign POINT_CLOUD, dropped (further ones are only counted)");
  }
  node.stop();
  Json j = node.summaryJson();
  j["recv_buf"] = recv_buf;
  j["lcm_url"] = lcm_url;
  const MapperCounters c = node.counters();
  std::cerr << "elevation_mapper: " << c.clouds_received << " clouds received (" << c.clouds_over_bound
            << " over the bound, " << c.clouds_superseded << " superseded), " << c.map_updates << " map updates, "
            << c.maps_published << " maps published\n";
  if (!summary_path.empty()) {
    try {
      writeJsonFile(summary_path, j);
    } catch (const std::exception& e) {
      std::cerr << "elevation_mapper: " << e.what() << "\n";
      return 3;
    }
  }
  return 0;
}
