// The elevation map between the wire and the 400 Hz loop (issue #11, apps/common): the wire offsets of
// lcm_bounds.hpp against encoded messages, GridMap ↔ elevation_map_t (unwrapped from the circular
// buffer), MapHandoff (size check before decode, no allocation in receive + hand-over + acquire), and the
// lockstep map synchronisation of ControllerNode over memq:// (a state waits for the map it names).
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "app_util.hpp"
#include "channels.hpp"
#include "controller_node.hpp"
#include "lcm_bounds.hpp"
#include "map_handoff.hpp"

namespace {

namespace msgs = perceptive_lcm;
using perceptive::GridConfig;
using perceptive::GridIndex;
using perceptive::GridMap;
using perceptive::app::BoundCheck;
using perceptive::app::MapFit;
using perceptive::app::MapHandoff;

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

GridConfig smallGrid() {
  GridConfig g;
  g.length_x_m = 0.35;  // 10 x 8 cells of 0.035 m
  g.length_y_m = 0.28;
  g.resolution_m = 0.035;
  return g;
}

// A map message of `grid` centred on a lattice point near (cx, cy): elevation = f(x, y) at the cell
// centres, one invalid cell, the other layers distinct functions of the cell.
msgs::elevation_map_t makeMessage(const GridConfig& grid, std::int64_t utime, double cx, double cy) {
  GridMap geometry(grid, perceptive::app::messageMapLayers(), Eigen::Vector2d(cx, cy));
  msgs::elevation_map_t m{};
  const auto src = perceptive::app::MapMessageSource::ofMessageLayers(geometry);
  for (int ix = 0; ix < geometry.sizeX(); ++ix) {
    for (int iy = 0; iy < geometry.sizeY(); ++iy) {
      const GridIndex i{ix, iy};
      const Eigen::Vector2d p = geometry.position(i);
      geometry.at(src.elevation, i) = static_cast<float>(0.1 * p.x() - 0.05 * p.y() + 0.2);
      geometry.at(src.variance, i) = static_cast<float>(1e-4 * (1 + ix));
      geometry.at(src.score, i) = static_cast<float>(0.01 * iy);
      geometry.at(src.normal_x, i) = -0.1f;
      geometry.at(src.normal_y, i) = 0.05f;
      geometry.at(src.normal_z, i) = 0.99373f;
    }
  }
  geometry.at(src.elevation, GridIndex{3, 2}) = std::numeric_limits<float>::quiet_NaN();
  perceptive::app::gridMapToMessage(geometry, src, utime, m);
  return m;
}

TEST(LcmBounds, OffsetsAgreeWithEncodedMessages) {
  msgs::point_cloud_t c{};
  c.utime = 123456789;
  c.num_values = 3 * 1234;
  c.xyz.assign(static_cast<std::size_t>(c.num_values), 0.5f);
  const std::vector<std::uint8_t> cb = encode(c);
  std::int32_t n = 0;
  ASSERT_TRUE(perceptive::app::peekInt32(cb.data(), cb.size(), perceptive::app::kPointCloudNumValuesOffset, n));
  EXPECT_EQ(n, 3 * 1234);
  EXPECT_TRUE(perceptive::app::fingerprintIs(cb.data(), cb.size(), msgs::point_cloud_t::getHash()));
  EXPECT_FALSE(perceptive::app::fingerprintIs(cb.data(), cb.size(), msgs::elevation_map_t::getHash()));
  EXPECT_EQ(perceptive::app::checkPointCloud(cb.data(), cb.size(), 1234), BoundCheck::kOk);
  EXPECT_EQ(perceptive::app::checkPointCloud(cb.data(), cb.size(), 1233), BoundCheck::kOverBound);
  EXPECT_EQ(perceptive::app::checkPointCloud(cb.data(), 75, 1234), BoundCheck::kTruncated);

  const msgs::elevation_map_t m = makeMessage(smallGrid(), 987654321, 0.3, -0.2);
  const std::vector<std::uint8_t> mb = encode(m);
  std::int64_t utime = 0;
  std::int32_t rows = 0, cols = 0, cells = 0;
  ASSERT_TRUE(perceptive::app::peekInt64(mb.data(), mb.size(), perceptive::app::kElevationMapUtimeOffset, utime));
  ASSERT_TRUE(perceptive::app::peekInt32(mb.data(), mb.size(), perceptive::app::kElevationMapRowsOffset, rows));
  ASSERT_TRUE(perceptive::app::peekInt32(mb.data(), mb.size(), perceptive::app::kElevationMapColsOffset, cols));
  ASSERT_TRUE(perceptive::app::peekInt32(mb.data(), mb.size(), perceptive::app::kElevationMapNumCellsOffset, cells));
  EXPECT_EQ(utime, 987654321);
  EXPECT_EQ(rows, 10);
  EXPECT_EQ(cols, 8);
  EXPECT_EQ(cells, 80);
  EXPECT_EQ(perceptive::app::checkElevationMap(mb.data(), mb.size(), 10, 8), BoundCheck::kOk);
  EXPECT_EQ(perceptive::app::checkElevationMap(mb.data(), mb.size(), 8, 10), BoundCheck::kOverBound);
}

// GridMap → message → GridMap reproduces every cell at its world position, across a circular-buffer
// offset (the source map was moved, so its storage does not start at the corner).
TEST(MapConversion, RoundTripThroughTheMessageKeepsEveryCellAtItsPosition) {
  const GridConfig grid = smallGrid();
  GridMap src(grid, perceptive::app::messageMapLayers(), Eigen::Vector2d(0.0, 0.0));
  src.moveTo(Eigen::Vector2d(0.107, -0.071));  // 3 and -2 cells: storage wraps
  const int e = src.layerIndex("elevation");
  for (int ix = 0; ix < src.sizeX(); ++ix)
    for (int iy = 0; iy < src.sizeY(); ++iy) {
      const GridIndex i{ix, iy};
      // Distinct per cell and layer, and valid (messageToGridMap repairs invalid cells, issue #15).
      const float v = static_cast<float>(10 * ix + iy);
      src.at(0, i) = v;                    // elevation [m]
      src.at(1, i) = 1e-4f * (1.0f + v);   // variance > 0
      src.at(2, i) = 0.01f * v;            // score in [0, 1]
      const float a = 0.001f * v, b = -0.0005f * v;
      src.at(3, i) = a;                    // an upward unit normal
      src.at(4, i) = b;
      src.at(5, i) = std::sqrt(1.0f - a * a - b * b);
    }
  src.at(e, GridIndex{0, 5}) = std::numeric_limits<float>::quiet_NaN();
  perceptive::app::MapMessageSource s{e, e, 1, 2, 3, 4, 5, 0.01f};
  msgs::elevation_map_t m{};
  perceptive::app::gridMapToMessage(src, s, 42, m);
  ASSERT_EQ(m.rows, 10);
  ASSERT_EQ(m.cols, 8);
  // Unwrapped, row-major: element r * cols + c is map cell (ix = r, iy = c); x grows with r.
  EXPECT_EQ(m.elevation[static_cast<std::size_t>(2 * 8 + 7)], 27.0f);
  EXPECT_NEAR(m.center_x_W + m.resolution_m * (2 - 4.5), src.position(GridIndex{2, 7}).x(), 1e-12);
  EXPECT_NEAR(m.center_y_W + m.resolution_m * (7 - 3.5), src.position(GridIndex{2, 7}).y(), 1e-12);
  EXPECT_TRUE(std::isnan(m.score[5]));  // the NaN convention: every layer of an invalid cell

  GridMap dst(grid, perceptive::app::messageMapLayers(), Eigen::Vector2d(-1.0, 2.0));  // elsewhere
  perceptive::app::MessageMapLayers layers;
  ASSERT_TRUE(layers.resolve(dst));
  ASSERT_EQ(perceptive::app::messageToGridMap(m, layers, dst), MapFit::kOk);
  EXPECT_EQ(dst.cornerCellX(), src.cornerCellX());
  EXPECT_EQ(dst.cornerCellY(), src.cornerCellY());
  for (int ix = 0; ix < 10; ++ix)
    for (int iy = 0; iy < 8; ++iy) {
      const GridIndex i{ix, iy};
      if (ix == 0 && iy == 5) {
        EXPECT_TRUE(std::isnan(dst.at(layers.elevation, i)));
        continue;
      }
      for (int l = 0; l < 6; ++l) ASSERT_EQ(dst.at(l, i), src.at(l, i)) << ix << "," << iy << " layer " << l;
    }
  // Geometry that does not fit is refused without writing.
  msgs::elevation_map_t off = m;
  off.center_x_W += 0.01;
  EXPECT_EQ(perceptive::app::messageToGridMap(off, layers, dst), MapFit::kOffLattice);
  off = m;
  off.resolution_m = 0.04;
  EXPECT_EQ(perceptive::app::messageToGridMap(off, layers, dst), MapFit::kWrongResolution);
}

// Issue #15, bad input: cells from the wire are not trusted (the fuzzer found a downward normal reaching
// the terrain queries). A non-finite or absurd height or a bad variance makes the cell unknown; a bad
// score becomes 1 or is clamped; a bad normal is dropped and the map takes it from its heights. Each such
// cell is counted once; good cells are written as sent. An all-NaN map is handed over and nothing on it is
// valid (the controller then falls back to its blind footholds).
TEST(MapHandoff, CorruptCellsAreMadeUnknownOrRepairedAndCounted) {
  const GridConfig grid = smallGrid();
  msgs::elevation_map_t m = makeMessage(grid, 7000, 0.0, 0.0);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const auto cell = [&](int row, int col) { return static_cast<std::size_t>(row * m.cols + col); };
  m.elevation[cell(0, 0)] = inf;            // unknown
  m.elevation[cell(0, 1)] = 1e30f;          // unknown
  m.variance[cell(0, 2)] = nan;             // unknown
  m.variance[cell(0, 3)] = -1e-4f;          // unknown
  m.score[cell(1, 0)] = nan;                // score 1
  m.score[cell(1, 1)] = 7.0f;               // score 1
  m.score[cell(1, 2)] = -2.0f;              // score 0
  m.normal_z[cell(2, 0)] = -0.99373f;       // downward: dropped
  m.normal_x[cell(2, 1)] = m.normal_y[cell(2, 1)] = m.normal_z[cell(2, 1)] = 0.0f;  // zero: dropped
  m.normal_x[cell(2, 2)] = inf;             // dropped
  const std::vector<std::uint8_t> wire = encode(m);
  MapHandoff handoff(grid);
  ASSERT_TRUE(handoff.receive(wire.data(), wire.size()));
  ASSERT_TRUE(handoff.handOver());
  EXPECT_EQ(handoff.counters().cells_sanitized, 10u);
  const auto* map = static_cast<const GridMap*>(handoff.acquire());
  ASSERT_NE(map, nullptr);
  perceptive::app::MessageMapLayers layers;
  ASSERT_TRUE(layers.resolve(*map));
  const auto at = [&](int layer, int row, int col) { return map->at(layer, GridIndex{row, col}); };
  for (int col = 0; col < 4; ++col) {
    for (int l = 0; l < 6; ++l) EXPECT_TRUE(std::isnan(at(l, 0, col))) << "cell 0," << col << " layer " << l;
  }
  EXPECT_EQ(at(layers.score, 1, 0), 1.0f);
  EXPECT_EQ(at(layers.score, 1, 1), 1.0f);
  EXPECT_EQ(at(layers.score, 1, 2), 0.0f);
  for (int col = 0; col < 3; ++col) {
    EXPECT_TRUE(std::isnan(at(layers.normal_z, 2, col)));
    EXPECT_TRUE(std::isfinite(at(layers.elevation, 2, col)));
    const Eigen::Vector2d p = map->position(GridIndex{2, col});
    const Eigen::Vector3d n = map->normal(p);  // from the heights: elevation = 0.1 x - 0.05 y + 0.2
    EXPECT_NEAR(n.x(), -0.1 / std::sqrt(1.0125), 1e-5);
    EXPECT_NEAR(n.z(), 1.0 / std::sqrt(1.0125), 1e-5);
  }
  // A good cell as sent.
  EXPECT_EQ(at(layers.elevation, 5, 5), m.elevation[cell(5, 5)]);
  EXPECT_EQ(at(layers.normal_z, 5, 5), m.normal_z[cell(5, 5)]);

  // All NaN: handed over, nothing valid, nothing counted as corrupt (unknown is not corrupt).
  msgs::elevation_map_t blank = makeMessage(grid, 8000, 0.0, 0.0);
  for (std::vector<float>* l : {&blank.elevation, &blank.variance, &blank.score, &blank.normal_x, &blank.normal_y, &blank.normal_z}) {
    std::fill(l->begin(), l->end(), nan);
  }
  const std::vector<std::uint8_t> blank_wire = encode(blank);
  ASSERT_TRUE(handoff.receive(blank_wire.data(), blank_wire.size()));
  ASSERT_TRUE(handoff.handOver());
  EXPECT_EQ(handoff.counters().cells_sanitized, 10u);
  const perceptive::Terrain* t = handoff.acquire();
  ASSERT_NE(t, nullptr);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d p(-0.17 + 0.007 * k, 0.13 - 0.005 * k);
    EXPECT_FALSE(t->isValid(p));
    EXPECT_TRUE(std::isnan(t->height(p)));
  }
  EXPECT_EQ(t->maxHeightAlongSegment(Eigen::Vector2d(-0.2, 0.0), Eigen::Vector2d(0.2, 0.0)),
            -std::numeric_limits<double>::infinity());
}

// The controller's hand-off: receive (size check, decode into the staging message), hand over (convert
// into the triple buffer's write slot, publish) and the tick's acquire allocate nothing, from the first
// map on; the acquired terrain holds the message's heights and its utime.
// Issue #15 (ThreadSanitizer, ./run.sh tsan): the real-time hand-off. The LCM thread receives and hands
// over maps (every cell of map k holds k) while the tick's thread acquires and reads whole maps: a map the
// tick holds is never written (all its cells hold one k, the one of its utime), and k never goes back.
TEST(MapHandoff, TickThreadNeverSeesAMapBeingWritten) {
  const GridConfig grid = smallGrid();
  MapHandoff handoff(grid);
  constexpr int kMaps = 400;
  std::vector<std::vector<std::uint8_t>> wire;
  for (int k = 1; k <= kMaps; ++k) {
    msgs::elevation_map_t m = makeMessage(grid, 1000 * k, 0.0, 0.0);
    std::fill(m.elevation.begin(), m.elevation.end(), static_cast<float>(k));
    std::fill(m.variance.begin(), m.variance.end(), 1e-4f);  // also in makeMessage's unknown cell
    wire.push_back(encode(m));
  }
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (const auto& b : wire) {
      handoff.receive(b.data(), b.size());
      handoff.handOver();
    }
    done.store(true);
  });
  int last = 0, reads = 0, torn = 0;
  while (!done.load() || reads < 10) {
    const auto* map = static_cast<const GridMap*>(handoff.acquire());
    if (map == nullptr) continue;
    ++reads;
    const int e = map->layerIndex("elevation");
    const float k = map->at(e, GridIndex{0, 0});
    for (int ix = 0; ix < map->sizeX(); ++ix)
      for (int iy = 0; iy < map->sizeY(); ++iy) torn += map->at(e, GridIndex{ix, iy}) != k ? 1 : 0;
    EXPECT_EQ(handoff.acquiredUtime(), 1000 * static_cast<std::int64_t>(k));
    EXPECT_GE(static_cast<int>(k), last);
    last = static_cast<int>(k);
  }
  producer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_EQ(handoff.counters().handed_over, static_cast<std::uint64_t>(kMaps));
  const auto* final_map = static_cast<const GridMap*>(handoff.acquire());
  ASSERT_NE(final_map, nullptr);
  EXPECT_EQ(final_map->at(final_map->layerIndex("elevation"), GridIndex{4, 4}), static_cast<float>(kMaps));
}

TEST(MapHandoff, ReceiveHandOverAndAcquireDoNotAllocate) {
  const GridConfig grid = smallGrid();
  MapHandoff handoff(grid);
  EXPECT_EQ(handoff.acquire(), nullptr);
  EXPECT_EQ(handoff.acquiredUtime(), -1);
  std::vector<std::vector<std::uint8_t>> wire;
  for (int k = 0; k < 5; ++k) wire.push_back(encode(makeMessage(grid, 1000 * (k + 1), 0.1 * k, -0.05 * k)));
  const msgs::elevation_map_t last = makeMessage(grid, 5000, 0.4, -0.2);

  std::size_t allocations = 0;
  const perceptive::Terrain* terrain = nullptr;
  {
    perceptive::test::AllocationCounter counter;
    for (const auto& b : wire) {
      ASSERT_TRUE(handoff.receive(b.data(), b.size()));
      ASSERT_TRUE(handoff.handOver());
      terrain = handoff.acquire();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  ASSERT_NE(terrain, nullptr);
  EXPECT_EQ(handoff.acquiredUtime(), 5000);
  EXPECT_EQ(handoff.counters().handed_over, 5u);
  // Heights at the cell centres of the last message: elevation = 0.1 x − 0.05 y + 0.2; the NaN cell invalid.
  const double r = last.resolution_m;
  for (int row = 0; row < last.rows; ++row)
    for (int col = 0; col < last.cols; ++col) {
      const Eigen::Vector2d p(last.center_x_W + r * (row - 0.5 * (last.rows - 1)),
                              last.center_y_W + r * (col - 0.5 * (last.cols - 1)));
      if (row == 3 && col == 2) {
        EXPECT_FALSE(terrain->isValid(p));
        continue;
      }
      ASSERT_TRUE(terrain->isValid(p)) << row << "," << col;
      EXPECT_NEAR(terrain->height(p), 0.1 * p.x() - 0.05 * p.y() + 0.2, 1e-6);
    }
}

// A map of another grid size is rejected from its counts, before decoding, and counted; the terrain in
// use stays the previous one.
TEST(MapHandoff, MapOfAnotherSizeIsRejectedBeforeDecodeAndCounted) {
  const GridConfig grid = smallGrid();
  MapHandoff handoff(grid);
  const std::vector<std::uint8_t> good = encode(makeMessage(grid, 1000, 0.0, 0.0));
  ASSERT_TRUE(handoff.receive(good.data(), good.size()));
  ASSERT_TRUE(handoff.handOver());
  GridConfig big = grid;
  big.length_x_m = 0.7;  // 20 x 8
  const std::vector<std::uint8_t> wrong = encode(makeMessage(big, 2000, 0.0, 0.0));
  // Claims a huge grid but is cut short after its header: decoding would have to resize to 10^9 cells.
  std::vector<std::uint8_t> hostile(good.begin(), good.begin() + 52);
  const std::int32_t huge = 1000000000;
  for (std::size_t off : {perceptive::app::kElevationMapNumCellsOffset}) {
    for (int b = 0; b < 4; ++b) hostile[off + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(huge >> (24 - 8 * b));
  }
  std::size_t allocations = 0;
  {
    perceptive::test::AllocationCounter counter;
    EXPECT_FALSE(handoff.receive(wrong.data(), wrong.size()));
    EXPECT_FALSE(handoff.receive(hostile.data(), hostile.size()));
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(handoff.counters().received, 3u);
  EXPECT_EQ(handoff.counters().rejected_size, 2u);
  EXPECT_EQ(handoff.counters().decode_errors, 0u);
  EXPECT_FALSE(handoff.hasStaged());
  EXPECT_FALSE(handoff.handOver());
  ASSERT_NE(handoff.acquire(), nullptr);
  EXPECT_EQ(handoff.acquiredUtime(), 1000);
}

// ---- lockstep map synchronisation of the controller node ----

// A controller that takes the terrain of every tick from its source and records what it got.
class TerrainProbe final : public perceptive::Controller {
 public:
  explicit TerrainProbe(MapHandoff& source) : source_(source) {}
  void reset(const perceptive::RobotState&) noexcept override {}
  perceptive::ControlStatus update(const perceptive::RobotState&, const perceptive::OperatorCommand&,
                                   perceptive::JointCommand& out) noexcept override {
    source_.acquire();
    seen.push_back(source_.acquiredUtime());
    out.mode = perceptive::JointCommand::Mode::kDamping;
    return perceptive::ControlStatus::kOk;
  }
  std::vector<std::int64_t> seen;  // map utime per tick (-1: none)

 private:
  MapHandoff& source_;
};

msgs::robot_state_t stateAt(std::int64_t seq, std::int64_t map_utime) {
  msgs::robot_state_t s{};
  s.seq = seq;
  s.utime = 2500 * seq;
  s.p_WB[2] = 0.5;
  s.quat_WB[0] = 1.0;
  s.map_utime = map_utime;
  return s;
}

struct CommandLog {
  std::vector<std::int64_t> seqs;
  void on(const lcm::ReceiveBuffer*, const std::string&, const msgs::joint_command_t* m) { seqs.push_back(m->state_seq); }
};

// Every message published is handled (memq delivers synchronously into a queue).
void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {
  }
}

// A lockstep ControllerNode over memq:// with a MapHandoff, the TerrainProbe as its controller and the
// commands it publishes logged; map_timeout_s as ControllerNode::setMapHandoff.
struct LockstepNode {
  explicit LockstepNode(double map_timeout_s)
      : node(lcm, probe, perceptive::OperatorCommand{}, 0.0025, perceptive::app::TimeMode::kLockstep) {
    node.setMapHandoff(&handoff, map_timeout_s);
    node.startLockstep();
    lcm.subscribe(perceptive::lcm_channels::JOINT_COMMAND, &CommandLog::on, &log);
  }
  lcm::LCM lcm{"memq://"};
  MapHandoff handoff{smallGrid()};
  TerrainProbe probe{handoff};
  perceptive::app::ControllerNode node;
  CommandLog log;
};

// A state naming a map the controller does not have yet is held (no command) until the map arrives;
// then that very state's tick uses it. A map that arrives early is kept and used only from the state that
// names it. Staleness is the tick time minus the map utime.
TEST(ControllerNodeMapSync, LockstepStateWaitsForTheMapItNamesAndTheTickUsesIt) {
  LockstepNode f(10.0);
  ASSERT_TRUE(f.lcm.good());
  namespace ch = perceptive::lcm_channels;

  for (std::int64_t k = 0; k < 3; ++k) {  // no map yet
    const msgs::robot_state_t s = stateAt(k, -1);
    f.lcm.publish(ch::ROBOT_STATE, &s);
    drain(f.lcm);
  }
  // The map of the cloud at t = 0 arrives early (tick 3): not used before the state that names it.
  const msgs::elevation_map_t map0 = makeMessage(smallGrid(), 0, 0.0, 0.0);
  f.lcm.publish(ch::ELEVATION_MAP, &map0);
  drain(f.lcm);
  const msgs::robot_state_t s3 = stateAt(3, -1);
  f.lcm.publish(ch::ROBOT_STATE, &s3);
  drain(f.lcm);
  for (std::int64_t k = 4; k < 6; ++k) {  // tick 4 names the map of t = 0
    const msgs::robot_state_t s = stateAt(k, 0);
    f.lcm.publish(ch::ROBOT_STATE, &s);
    drain(f.lcm);
  }
  // Tick 6 names the map of t = 10 ms, which has not arrived: held, no command.
  const msgs::robot_state_t s6 = stateAt(6, 10000);
  f.lcm.publish(ch::ROBOT_STATE, &s6);
  drain(f.lcm);
  f.node.poll();  // well within the 10 s timeout: still held
  EXPECT_EQ(f.log.seqs.size(), 6u);
  const msgs::elevation_map_t map1 = makeMessage(smallGrid(), 10000, 0.035, 0.0);
  f.lcm.publish(ch::ELEVATION_MAP, &map1);
  drain(f.lcm);  // the map handler runs the held tick and publishes its command
  f.node.stop();

  ASSERT_EQ(f.log.seqs, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(f.probe.seen, (std::vector<std::int64_t>{-1, -1, -1, -1, 0, 0, 10000}));
  EXPECT_EQ(f.node.mapsMissing(), 0u);
  EXPECT_EQ(f.node.mapWaits(), 1u);
  // Staleness at ticks 4, 5, 6: 10 ms, 12.5 ms, 5 ms.
  EXPECT_EQ(f.node.mapStaleness().count(), 3u);
  EXPECT_DOUBLE_EQ(f.node.mapStaleness().max(), 12500.0);
  EXPECT_DOUBLE_EQ(f.node.mapStaleness().percentile(50.0), 10000.0);
  const perceptive::app::Json j = f.node.mapJson();
  EXPECT_EQ(j.at("handed_over").get<int>(), 2);
  EXPECT_DOUBLE_EQ(j.at("staleness_s").at("max").get<double>(), 0.0125);
}

// A map that never comes: the held tick runs from poll() once map_timeout_s has passed, without that map
// (counted), and later states naming the same map do not wait again.
TEST(ControllerNodeMapSync, LockstepMapThatNeverComesIsCountedAndTheTickRunsWithoutIt) {
  LockstepNode f(0.02);
  ASSERT_TRUE(f.lcm.good());
  const msgs::robot_state_t s0 = stateAt(0, 7000);
  f.lcm.publish(perceptive::lcm_channels::ROBOT_STATE, &s0);
  drain(f.lcm);
  EXPECT_TRUE(f.log.seqs.empty());
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // > the 20 ms timeout
  f.node.poll();
  drain(f.lcm);
  const msgs::robot_state_t s1 = stateAt(1, 7000);
  f.lcm.publish(perceptive::lcm_channels::ROBOT_STATE, &s1);
  drain(f.lcm);
  f.node.stop();
  EXPECT_EQ(f.log.seqs, (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(f.probe.seen, (std::vector<std::int64_t>{-1, -1}));
  EXPECT_EQ(f.node.mapsMissing(), 1u);
  EXPECT_EQ(f.node.mapStaleness().count(), 0u);
}

// The apps' first-bad-input report (the controller's bad maps, the mapper's bad clouds): nothing while
// the count is 0, the line once when it turns positive, nothing after.
TEST(AppUtil, ReportFirstPrintsItsLineOnceWhenTheCountTurnsPositive) {
  bool reported = false;
  testing::internal::CaptureStderr();
  perceptive::app::reportFirst(reported, 0, "bad thing");
  EXPECT_FALSE(reported);
  perceptive::app::reportFirst(reported, 1, "bad thing");
  perceptive::app::reportFirst(reported, 5, "bad thing");
  EXPECT_TRUE(reported);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "bad thing\n");
}

// Issue #15: bad maps reaching the controller node are handled (repaired, dropped) and each kind is
// reported once, from poll() on the node's own thread, never from the tick.
TEST(ControllerNodeMapSync, BadMapsAreReportedOncePerKind) {
  LockstepNode f(0.02);
  ASSERT_TRUE(f.lcm.good());
  namespace ch = perceptive::lcm_channels;
  msgs::elevation_map_t bad = makeMessage(smallGrid(), 0, 0.0, 0.0);
  bad.normal_z[0] = -1.0f;  // a downward normal: repaired
  msgs::elevation_map_t other = makeMessage(GridConfig{0.7, 0.7, 0.035, 0.0}, 0, 0.0, 0.0);  // another grid
  testing::internal::CaptureStderr();
  for (int k = 0; k < 3; ++k) {
    f.lcm.publish(ch::ELEVATION_MAP, &bad);
    f.lcm.publish(ch::ELEVATION_MAP, &other);
    const msgs::robot_state_t s = stateAt(k, 0);
    f.lcm.publish(ch::ROBOT_STATE, &s);
    drain(f.lcm);
    f.node.poll();
  }
  const std::string out = testing::internal::GetCapturedStderr();
  f.node.stop();
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = out.find(what); at != std::string::npos; at = out.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("corrupt cells"), 1u) << out;
  EXPECT_EQ(count("not of the configured grid"), 1u) << out;
  EXPECT_EQ(count("truncated or foreign"), 0u) << out;
  EXPECT_GE(f.handoff.counters().cells_sanitized, 1u);
  EXPECT_EQ(f.handoff.counters().rejected_size, 3u);
}

}  // namespace
