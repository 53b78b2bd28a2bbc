// Writes the seed inputs of the LCM fuzz targets into test/fuzz/corpus/<target>/ (issue #15): valid
// encoded messages of every type, a 10 x 8 elevation map of the fuzz_map_handoff grid, and for
// fuzz_mapper_node a record sequence [state, cloud, map] of a standing robot looking at a floor and a step.
// Run by hand when a message type changes (./run.sh fuzz-seeds); the seeds are committed. The fuzzers'
// own finds are merged into the same folders with ./run.sh fuzz-merge.
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/footholds_t.hpp>
#include <perceptive_lcm/gait_debug_t.hpp>
#include <perceptive_lcm/imu_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "map_handoff.hpp"

namespace {

namespace msgs = perceptive_lcm;
using Bytes = std::vector<std::uint8_t>;

template <class Msg>
Bytes encode(const Msg& m) {
  Bytes b(static_cast<std::size_t>(m.getEncodedSize()));
  if (m.encode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size())) std::abort();
  return b;
}

void write(const std::filesystem::path& dir, const std::string& name, const Bytes& b) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

Bytes prefixed(std::uint8_t selector, const Bytes& b) {
  Bytes out{selector};
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

msgs::robot_state_t standingState() {
  msgs::robot_state_t s{};
  s.utime = 1000000;
  s.seq = 400;
  s.p_WB[2] = 0.52;
  s.quat_WB[0] = 1.0;
  const double haa = 0.0, hfe = 0.6, kfe = -1.2;  // LF, RF front knees back; LH, RH mirrored
  const double q[12] = {haa, hfe, kfe, -haa, hfe, kfe, haa, -hfe, -kfe, -haa, -hfe, -kfe};
  for (int j = 0; j < 12; ++j) s.q[j] = q[j];
  for (int l = 0; l < 4; ++l) s.contact[l] = true;
  return s;
}

// A camera 0.6 m up looking down and forward (its z axis along the view, OpenCV convention), seeing a
// floor at z = 0 and a 0.1 m step at x = 0.6 m.
msgs::point_cloud_t floorCloud() {
  msgs::point_cloud_t c{};
  c.utime = 1000000;
  c.p_WS[0] = 0.3;
  c.p_WS[2] = 0.6;
  const double pitch = 0.9;  // rotation about y taking S to W: z_S points forward and down
  c.quat_WS[0] = std::cos(0.5 * (M_PI / 2 + pitch));
  c.quat_WS[2] = std::sin(0.5 * (M_PI / 2 + pitch));
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      const double x = 0.35 + 0.05 * i, y = -0.3 + 0.05 * j, z = x > 0.6 ? 0.1 : 0.0;
      c.xyz.push_back(static_cast<float>(x));  // written in W, rotated into S below
      c.xyz.push_back(static_cast<float>(y));
      c.xyz.push_back(static_cast<float>(z));
    }
  }
  const Eigen::Quaterniond q(c.quat_WS[0], c.quat_WS[1], c.quat_WS[2], c.quat_WS[3]);
  const Eigen::Vector3d p(c.p_WS[0], c.p_WS[1], c.p_WS[2]);
  for (std::size_t k = 0; k < c.xyz.size(); k += 3) {
    const Eigen::Vector3d s = q.conjugate() * (Eigen::Vector3d(c.xyz[k], c.xyz[k + 1], c.xyz[k + 2]) - p);
    for (int a = 0; a < 3; ++a) c.xyz[k + a] = static_cast<float>(s(a));
  }
  c.num_values = static_cast<std::int32_t>(c.xyz.size());
  return c;
}

msgs::elevation_map_t smallMap() {
  perceptive::GridConfig g;
  g.length_x_m = 0.35;
  g.length_y_m = 0.28;
  g.resolution_m = 0.035;
  perceptive::GridMap map(g, perceptive::app::messageMapLayers(), Eigen::Vector2d(0.0, 0.0));
  const auto src = perceptive::app::MapMessageSource::ofMessageLayers(map);
  for (int ix = 0; ix < map.sizeX(); ++ix) {
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      const perceptive::GridIndex i{ix, iy};
      map.at(src.elevation, i) = ix >= 5 ? 0.1f : 0.0f;
      map.at(src.variance, i) = 1e-4f;
      map.at(src.score, i) = ix == 4 || ix == 5 ? 0.8f : 0.0f;
      map.at(src.normal_x, i) = 0.0f;
      map.at(src.normal_y, i) = 0.0f;
      map.at(src.normal_z, i) = 1.0f;
    }
  }
  map.at(src.elevation, perceptive::GridIndex{2, 3}) = std::numeric_limits<float>::quiet_NaN();
  msgs::elevation_map_t m{};
  perceptive::app::gridMapToMessage(map, src, 2000000, m);
  return m;
}

Bytes record(std::uint8_t kind, const Bytes& payload) {
  Bytes r{kind, static_cast<std::uint8_t>(payload.size() >> 8), static_cast<std::uint8_t>(payload.size() & 0xff)};
  r.insert(r.end(), payload.begin(), payload.end());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds CORPUS_DIR (test/fuzz/corpus)\n");
    return 2;
  }
  const std::filesystem::path root = argv[1];
  const msgs::robot_state_t state = standingState();
  const msgs::point_cloud_t cloud = floorCloud();
  const msgs::elevation_map_t map = smallMap();
  msgs::joint_command_t cmd{};
  cmd.state_seq = 400;
  for (int j = 0; j < 12; ++j) cmd.kd[j] = 5.0;
  msgs::imu_t imu{};
  imu.quat_WI[0] = 1.0;
  msgs::footholds_t footholds{};
  msgs::gait_debug_t gait{};

  const auto lcm = root / "fuzz_lcm_decode";
  write(lcm, "seed_robot_state", prefixed(0, encode(state)));
  write(lcm, "seed_joint_command", prefixed(1, encode(cmd)));
  write(lcm, "seed_imu", prefixed(2, encode(imu)));
  write(lcm, "seed_footholds", prefixed(3, encode(footholds)));
  write(lcm, "seed_gait_debug", prefixed(4, encode(gait)));
  write(lcm, "seed_point_cloud", prefixed(5, encode(cloud)));
  write(lcm, "seed_elevation_map", prefixed(6, encode(map)));

  write(root / "fuzz_map_handoff", "seed_step_map", encode(map));

  Bytes seq = record(1, encode(state));
  const Bytes c = encode(cloud);
  seq.insert(seq.end(), {0, static_cast<std::uint8_t>(c.size() >> 8), static_cast<std::uint8_t>(c.size() & 0xff)});
  seq.insert(seq.end(), c.begin(), c.end());
  seq.insert(seq.end(), {2, 0, 0});
  write(root / "fuzz_mapper_node", "seed_state_cloud_map", seq);
  return 0;
}
