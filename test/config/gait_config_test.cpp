// config/gaits.yaml loads into GaitPatterns whose timing has the structure each gait is named for, and
// malformed copies (duplicate name, unknown or missing leg, bad phase, wrong type) fail with exact messages.
#include "perceptive/config/gait_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config_test_util.hpp"

namespace perceptive {
namespace {

using test::configError;
using test::mutatedConfig;

constexpr std::size_t LF = 0, RF = 1, LH = 2, RH = 3;

const GaitPattern& find(const std::vector<GaitPattern>& gaits, const std::string& name) {
  for (const auto& g : gaits) {
    if (g.name == name) return g;
  }
  throw std::runtime_error("no gait " + name);
}

// Is leg `i` in swing at phase s in [0, 1)? Swing covers [liftoff, liftoff + swing_fraction) modulo 1.
bool swinging(const GaitPattern& g, std::size_t i, double s) {
  const double since_liftoff = s - g.liftoff_phase[i] - std::floor(s - g.liftoff_phase[i]);
  return since_liftoff < g.swing_fraction[i];
}

// Phase distance on the unit circle.
double phaseGap(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

TEST(Gaits, ShippedFileLoadsInFileOrder) {
  const std::vector<GaitPattern> gaits = loadGaits(test::repoPath("config/gaits.yaml"));
  ASSERT_EQ(gaits.size(), 4u);
  EXPECT_EQ(gaits[0].name, "stand");
  EXPECT_EQ(gaits[1].name, "static_walk");
  EXPECT_EQ(gaits[2].name, "trot");
  EXPECT_EQ(gaits[3].name, "pace");
  const GaitPattern& trot = gaits[2];
  EXPECT_EQ(trot.cycle_s, 0.8);
  EXPECT_EQ(trot.liftoff_phase, (std::array<double, 4>{0.0, 0.5, 0.5, 0.0}));
  EXPECT_EQ(trot.swing_fraction, (std::array<double, 4>{0.45, 0.45, 0.45, 0.45}));
  // The file lists static_walk's legs as LH, LF, RH, RF: they land in LF, RF, LH, RH order.
  EXPECT_EQ(gaits[1].liftoff_phase, (std::array<double, 4>{0.25, 0.75, 0.0, 0.5}));
}

TEST(Gaits, ShippedGaitsHaveTheirNamedStructure) {
  const std::vector<GaitPattern> gaits = loadGaits(test::repoPath("config/gaits.yaml"));
  const GaitPattern& stand = find(gaits, "stand");
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(stand.swing_fraction[i], 0.0);

  // Trot: diagonal pairs move together, the pairs half a cycle apart.
  const GaitPattern& trot = find(gaits, "trot");
  EXPECT_EQ(trot.liftoff_phase[LF], trot.liftoff_phase[RH]);
  EXPECT_EQ(trot.liftoff_phase[RF], trot.liftoff_phase[LH]);
  EXPECT_NEAR(phaseGap(trot.liftoff_phase[LF], trot.liftoff_phase[RF]), 0.5, 1e-12);

  // Pace: lateral pairs move together, half a cycle apart.
  const GaitPattern& pace = find(gaits, "pace");
  EXPECT_EQ(pace.liftoff_phase[LF], pace.liftoff_phase[LH]);
  EXPECT_EQ(pace.liftoff_phase[RF], pace.liftoff_phase[RH]);
  EXPECT_NEAR(phaseGap(pace.liftoff_phase[LF], pace.liftoff_phase[RF]), 0.5, 1e-12);

  // Static walk: every leg swings, never two at once (three feet always down); trot and pace never swing
  // more than two legs. Checked on a dense phase grid.
  const GaitPattern& walk = find(gaits, "static_walk");
  std::array<bool, 4> walk_leg_swung{};
  for (int k = 0; k < 10000; ++k) {
    const double s = (k + 0.5) / 10000.0;
    int n_walk = 0, n_trot = 0, n_pace = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      if (swinging(walk, i, s)) {
        ++n_walk;
        walk_leg_swung[i] = true;
      }
      n_trot += swinging(trot, i, s);
      n_pace += swinging(pace, i, s);
    }
    EXPECT_LE(n_walk, 1) << "phase " << s;
    EXPECT_LE(n_trot, 2) << "phase " << s;
    EXPECT_LE(n_pace, 2) << "phase " << s;
  }
  EXPECT_EQ(walk_leg_swung, (std::array<bool, 4>{true, true, true, true}));
}

TEST(Gaits, DuplicateGaitName) {
  const std::string p = mutatedConfig("gaits.yaml", "\npace:\n", "\ntrot:\n");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": key 'trot': duplicate key (expected each key once per map)");
}

TEST(Gaits, UnknownLeg) {
  const std::string p = mutatedConfig("gaits.yaml", "    RH: {liftoff_phase: 0.0, swing_fraction: 0.45}",
                                      "    RX: {liftoff_phase: 0.0, swing_fraction: 0.45}");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": key 'trot.legs.RX': unknown key (allowed: LF, RF, LH, RH)");
}

TEST(Gaits, MissingLeg) {
  const std::string p = mutatedConfig("gaits.yaml", "    LH: {liftoff_phase: 0.0,  swing_fraction: 0.25}\n",
                                      "");
  EXPECT_EQ(configError([&] { loadGaits(p); }), p + ": key 'static_walk.legs.LH': missing (expected a map)");
}

TEST(Gaits, CycleOfWrongType) {
  const std::string p = mutatedConfig("gaits.yaml", "  cycle_s: 0.8\n", "  cycle_s: fast\n");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": key 'trot.cycle_s': expected a number > 0, got 'fast'");
}

TEST(Gaits, SwingFractionMustBeBelowOne) {
  const std::string p = mutatedConfig("gaits.yaml", "LF: {liftoff_phase: 0.25, swing_fraction: 0.25}",
                                      "LF: {liftoff_phase: 0.25, swing_fraction: 1.0}");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": key 'static_walk.legs.LF.swing_fraction': expected a number in [0, 1), got 1.0");
}

TEST(Gaits, UnknownKeyInGait) {
  const std::string p = mutatedConfig("gaits.yaml", "  cycle_s: 0.6\n", "  cycle_s: 0.6\n  duty: 0.5\n");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": key 'pace.duty': unknown key (allowed: cycle_s, legs)");
}

TEST(Gaits, EmptyFileHasNoGait) {
  const std::string p = test::writeFixture("gaits.yaml", "{}\n");
  EXPECT_EQ(configError([&] { loadGaits(p); }),
            p + ": top level: expected at least one gait, got an empty map");
}

}  // namespace
}  // namespace perceptive
