// elevation_mapper's node (apps/elevation_mapper/mapper_node.hpp, issue #11), without LCM traffic: the
// raw-buffer handlers are called directly. The bound on point_cloud_t is checked before decoding (an
// oversized or hostile count is dropped and counted, nothing allocated); a cloud within the bound is
// decoded into a reused slot without allocating; latest cloud wins (superseded clouds counted); the feet
// and knees computed from a robot state with the library's kinematics agree with MuJoCo's foot geoms and
// points on the feet are not mapped; the published message carries the cloud's capture time.
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "channels.hpp"
#include "lcm_bounds.hpp"
#include "mapper_node.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "scene.hpp"
#include "sim_core.hpp"

namespace {

namespace msgs = perceptive_lcm;
using perceptive::app::MapperNode;
const std::string kRepo = PERCEPTIVE_SOURCE_DIR;

struct Fixture {
  perceptive::MappingConfig mapping = perceptive::loadMappingConfig(kRepo + "/config/mapping.yaml");
  perceptive::FootholdConfig foothold = perceptive::loadFootholdConfig(kRepo + "/config/foothold.yaml");
  perceptive::RobotConfig robot = perceptive::loadRobotConfig(kRepo + "/config/robot.yaml");
  perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(kRepo + "/" + robot.urdf);
  lcm::LCM lcm{"memq://"};
};

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

// A cloud of `n` points on the ground plane z = 0 ahead of a sensor at (0, 0, 1) looking down (S = W
// rotated by 180° about x: z_S = −z_W), in the sensor frame.
msgs::point_cloud_t groundCloud(std::int64_t utime, int n) {
  msgs::point_cloud_t c{};
  c.utime = utime;
  c.p_WS[2] = 1.0;
  c.quat_WS[1] = 1.0;  // (w, x, y, z) = (0, 1, 0, 0): R_WS = diag(1, −1, −1)
  c.num_values = 3 * n;
  c.xyz.resize(static_cast<std::size_t>(3 * n));
  for (int k = 0; k < n; ++k) {
    const double x = -0.6 + 1.2 * ((k * 37) % n) / n, y = -0.6 + 1.2 * ((k * 91) % n) / n;
    c.xyz[static_cast<std::size_t>(3 * k)] = static_cast<float>(x);
    c.xyz[static_cast<std::size_t>(3 * k + 1)] = static_cast<float>(-y);
    c.xyz[static_cast<std::size_t>(3 * k + 2)] = 1.0f;  // z_S = 1 − z_W
  }
  return c;
}

TEST(MapperNode, OversizedCloudIsDroppedBeforeDecodingAndCounted) {
  Fixture f;
  MapperNode node(f.lcm, f.mapping, f.foothold, f.model, 1000);
  const std::vector<std::uint8_t> over = encode(groundCloud(0, 1001));
  // A hostile count: the header of a small cloud claiming 10^8 points, the buffer ending there.
  std::vector<std::uint8_t> hostile = encode(groundCloud(0, 1));
  const std::int32_t huge = 300000000;
  for (int b = 0; b < 4; ++b)
    hostile[perceptive::app::kPointCloudNumValuesOffset + static_cast<std::size_t>(b)] =
        static_cast<std::uint8_t>(huge >> (24 - 8 * b));
  std::size_t allocations = 0;
  {
    perceptive::test::AllocationCounter counter;
    node.receiveCloud(over.data(), over.size());
    node.receiveCloud(hostile.data(), hostile.size());
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);  // a decode would have resized a vector to the count
  const perceptive::app::MapperCounters c = node.counters();
  EXPECT_EQ(c.clouds_received, 2u);
  EXPECT_EQ(c.clouds_over_bound, 2u);
  EXPECT_EQ(c.clouds_decode_errors, 0u);
  EXPECT_FALSE(node.mapLatest());  // nothing reached the mapping thread
  EXPECT_EQ(node.counters().map_updates, 0u);
  // The bound is inclusive: exactly 1000 points pass.
  const std::vector<std::uint8_t> at_bound = encode(groundCloud(0, 1000));
  node.receiveCloud(at_bound.data(), at_bound.size());
  EXPECT_TRUE(node.mapLatest());
  EXPECT_EQ(node.counters().clouds_over_bound, 2u);
}

// Decoding into the node's slots never allocates (they reserve max_points points), whatever the size of
// the cloud within the bound; the mapping thread takes only the latest, counting the others.
TEST(MapperNode, CloudsWithinTheBoundDecodeWithoutAllocatingAndTheLatestWins) {
  Fixture f;
  MapperNode node(f.lcm, f.mapping, f.foothold, f.model, 20000);
  std::vector<std::vector<std::uint8_t>> wire;
  for (int k = 0; k < 6; ++k) wire.push_back(encode(groundCloud(100000 * k, 8000 + 2000 * k)));
  std::size_t allocations = 0;
  {
    perceptive::test::AllocationCounter counter;
    for (const auto& b : wire) node.receiveCloud(b.data(), b.size());
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  const perceptive::app::MapperCounters c = node.counters();
  EXPECT_EQ(c.clouds_received, 6u);
  EXPECT_EQ(c.clouds_over_bound, 0u);
  EXPECT_EQ(c.state_none, 6u);  // no state received: the map is centred at the sensor, nothing rejected
  ASSERT_TRUE(node.mapLatest());
  EXPECT_FALSE(node.mapLatest());
  EXPECT_EQ(node.counters().map_updates, 1u);
  EXPECT_EQ(node.counters().clouds_superseded, 5u);  // only the last of the six was mapped
  EXPECT_EQ(node.lastMessage().utime, 500000);       // the capture time of the mapped cloud
  // The ground plane z = 0 is mapped: every valid cell of the message at height 0 (float points).
  const msgs::elevation_map_t& m = node.lastMessage();
  int valid = 0;
  for (std::size_t i = 0; i < m.elevation.size(); ++i) {
    if (!std::isfinite(m.elevation[i])) continue;
    ++valid;
    ASSERT_NEAR(m.elevation[i], 0.0f, 1e-4f) << i;
  }
  EXPECT_EQ(valid, m.num_cells);  // the cloud covers the whole 1.6 m map's centre; in-painting fills the rest
}

// The eight body points from a robot state (RobotModel forwardKinematics) agree with MuJoCo's foot
// geoms in the simulator's state, and points on the feet are rejected (paper Sec. III).
TEST(MapperNode, FeetFromTheStateAgreeWithMujocoAndFootPointsAreNotMapped) {
  Fixture f;
  perceptive::SceneConfig flat;
  perceptive::sim::StartPose start;
  start.p_WB = Eigen::Vector3d(0.3, -0.2, 0.56);
  start.yaw = 0.4;
  perceptive::sim::SimCoreConfig core_cfg;
  perceptive::sim::SimCore core(perceptive::sim::loadScene(flat, kRepo), start, core_cfg);
  msgs::robot_state_t state{};
  core.fillRobotState(state);
  perceptive::app::BodyPoints body(f.model);
  const auto& p = body.compute(state);
  const std::array<Eigen::Vector3d, 4> feet = core.footPositions();
  const char* shanks[4] = {"LF_SHANK", "RF_SHANK", "LH_SHANK", "RH_SHANK"};
  for (std::size_t leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d d = p[leg] - feet[leg];
    std::printf("[ info ] leg %zu: FK foot - MuJoCo foot geom = (%.4f, %.4f, %.4f) m\n", leg, d.x(), d.y(), d.z());
    // models/anymal_c/anymal_c.urdf: the FOOT frame (the foot point) lies 0.0225 m from the contact
    // sphere's centre (MuJoCo's foot geom), along the shank.
    EXPECT_NEAR(d.norm(), 0.0225, 1e-4) << leg;
    // The knee: the KFE joint, the origin of MuJoCo's shank body.
    const int shank = mj_name2id(&core.model(), mjOBJ_BODY, shanks[leg]);
    ASSERT_GE(shank, 0) << shanks[leg];
    const Eigen::Vector3d knee_mj = Eigen::Map<const Eigen::Vector3d>(core.data().xpos + 3 * shank);
    EXPECT_LT((p[4 + leg] - knee_mj).norm(), 1e-6) << leg;
  }

  // The thigh and shank capsules in W: each centred on its MuJoCo collision geom (the MJCF's shapes are
  // the URDF's), in the order of LegGeometry: thigh hfe_flange, link, kfe_drive; shank kfe_flange, link,
  // adapter.
  ASSERT_EQ(body.numCapsules(), 24u);
  const char* legs[4] = {"LF", "RF", "LH", "RH"};
  const char* shapes[6] = {"thigh_hfe_flange", "thigh_link", "thigh_kfe_drive", "shank_kfe_flange", "shank_link",
                           "shank_adapter"};
  for (std::size_t leg = 0; leg < 4; ++leg) {
    for (std::size_t k = 0; k < 6; ++k) {
      const std::string name = std::string(legs[leg]) + "_" + shapes[k];
      const int g = mj_name2id(&core.model(), mjOBJ_GEOM, name.c_str());
      ASSERT_GE(g, 0) << name;
      const perceptive::BodyCapsule& c = body.capsules()[6 * leg + k];
      const Eigen::Vector3d mid = 0.5 * (c.a + c.b);
      const Eigen::Vector3d geom = Eigen::Map<const Eigen::Vector3d>(core.data().geom_xpos + 3 * g);
      EXPECT_LT((mid - geom).norm(), 1e-6) << name;
    }
  }
  const auto distanceToSegment = [](const Eigen::Vector3d& q, const perceptive::BodyCapsule& c) {
    const Eigen::Vector3d ab = c.b - c.a;
    const double t = ab.squaredNorm() > 0.0 ? std::clamp((q - c.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (q - c.a - t * ab).norm();
  };

  // A cloud of the ground plus a blob of points on each foot: the blob is rejected, the ground kept.
  MapperNode node(f.lcm, f.mapping, f.foothold, f.model, 100000);
  msgs::point_cloud_t c = groundCloud(state.utime, 4000);
  const Eigen::Matrix3d R_SW = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Vector3d p_WS(c.p_WS[0], c.p_WS[1], c.p_WS[2]);
  int foot_points = 0;
  for (std::size_t leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 25; ++k) {
      const Eigen::Vector3d d(0.01 * (k % 5 - 2), 0.01 * (k / 5 - 2), 0.02);
      const Eigen::Vector3d p_S = R_SW * (feet[leg] + d - p_WS);
      for (int a = 0; a < 3; ++a) c.xyz.push_back(static_cast<float>(p_S(a)));
      ++foot_points;
    }
  }
  c.num_values = static_cast<std::int32_t>(c.xyz.size());
  const std::vector<std::uint8_t> sb = encode(state);
  const std::vector<std::uint8_t> cb = encode(c);
  node.receiveState(sb.data(), sb.size());
  node.receiveCloud(cb.data(), cb.size());
  ASSERT_TRUE(node.mapLatest());
  EXPECT_EQ(node.counters().state_exact, 1u);
  // Rejected: exactly the points within foot_rejection_radius_m of one of the eight body points or within
  // body_margin_m of a capsule (brute force here): the blobs on the feet and the ground right below them.
  int near_body = 0, blob_near = 0;
  for (std::size_t k = 0; 3 * k < c.xyz.size(); ++k) {
    const Eigen::Vector3d p_S(c.xyz[3 * k], c.xyz[3 * k + 1], c.xyz[3 * k + 2]);
    const Eigen::Vector3d p_W = p_WS + R_SW.transpose() * p_S;
    bool near = false;
    for (const Eigen::Vector3d& b : p) near = near || (p_W - b).norm() <= f.mapping.sensor.foot_rejection_radius_m;
    for (std::size_t b = 0; b < body.numCapsules(); ++b) {
      const perceptive::BodyCapsule& cap = body.capsules()[b];
      near = near || distanceToSegment(p_W, cap) < cap.radius + f.mapping.sensor.body_margin_m;
    }
    near_body += near ? 1 : 0;
    if (near && 3 * k >= 3 * 4000) ++blob_near;
  }
  EXPECT_EQ(blob_near, foot_points);  // every blob point is within the radius of its foot point
  const perceptive::app::Json j = node.summaryJson();
  EXPECT_EQ(j.at("points").at("rejected_body").get<int>(), near_body);
  std::printf("[ info ] %d of %zu points rejected near the feet, knees and leg links (%d on the feet)\n", near_body,
              c.xyz.size() / 3, foot_points);
  // Every cell near a foot holds the ground (0), not the foot (~0.02 m above it, foot radius up).
  const perceptive::GridMap& map = node.map();
  const int e = map.layerIndex("elevation");
  for (std::size_t leg = 0; leg < 4; ++leg) {
    perceptive::GridIndex i;
    ASSERT_TRUE(map.index(feet[leg].head<2>(), i)) << leg;
    const float h = map.at(e, i);
    if (std::isfinite(h)) {
      EXPECT_NEAR(h, 0.0f, 1e-4f) << leg;
    }
  }
}

}  // namespace

namespace {

// Issue #15 (ThreadSanitizer, ./run.sh tsan): the node's own mapping thread. Clouds go over memq:// and are
// dispatched by lcm.handle() on this thread (the node's LCM thread in the app); the mapping thread takes
// them from the lock-free slot, maps and publishes. Every cloud is mapped or counted as superseded, and the
// maps published carry the clouds' capture times.
TEST(MapperNode, MappingThreadMapsTheCloudsOfTheLcmThread) {
  Fixture f;
  MapperNode node(f.lcm, f.mapping, f.foothold, f.model, 4000);
  std::vector<std::int64_t> map_utimes;
  struct Sink {
    std::vector<std::int64_t>* utimes;
    void onMap(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::elevation_map_t* m) {
      utimes->push_back(m->utime);
    }
  } sink{&map_utimes};
  lcm::Subscription* sub = f.lcm.subscribe(perceptive::lcm_channels::ELEVATION_MAP, &Sink::onMap, &sink);
  node.start();
  constexpr int kClouds = 30;
  for (int k = 0; k < kClouds; ++k) {
    const msgs::point_cloud_t c = groundCloud(100000 * (k + 1), 2000);
    f.lcm.publish(perceptive::lcm_channels::POINT_CLOUD, &c);
    while (f.lcm.handleTimeout(0) > 0) {
    }
    if (k % 3 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Wait (bounded) for the mapping thread to drain the last slot, then collect its maps.
  for (int i = 0; i < 400; ++i) {
    const perceptive::app::MapperCounters c = node.counters();
    if (c.map_updates + c.clouds_superseded >= static_cast<std::uint64_t>(kClouds)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  node.stop();
  while (f.lcm.handleTimeout(0) > 0) {
  }
  f.lcm.unsubscribe(sub);
  const perceptive::app::MapperCounters c = node.counters();
  EXPECT_EQ(c.clouds_received, static_cast<std::uint64_t>(kClouds));
  EXPECT_EQ(c.map_updates + c.clouds_superseded, static_cast<std::uint64_t>(kClouds));
  EXPECT_GT(c.map_updates, 0u);
  EXPECT_EQ(c.maps_published, c.map_updates);
  ASSERT_EQ(map_utimes.size(), c.maps_published);
  EXPECT_TRUE(std::is_sorted(map_utimes.begin(), map_utimes.end()));
  EXPECT_EQ(map_utimes.back(), 100000 * kClouds);  // the last cloud is never superseded
}

}  // namespace
