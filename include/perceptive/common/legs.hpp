#pragma once
/// \file
/// Leg naming and ordering shared by every stage. The order LF, RF, LH, RH is used for all per-leg
/// arrays, for joint blocks in q/v (3 joints per leg: HAA, HFE, KFE) and on the LCM wire.
#include <array>
#include <cstddef>
#include <string_view>

namespace perceptive {

inline constexpr std::size_t kNumLegs = 4;
inline constexpr std::size_t kJointsPerLeg = 3;
inline constexpr std::size_t kNumJoints = kNumLegs * kJointsPerLeg;

enum class Leg : std::size_t { LF = 0, RF = 1, LH = 2, RH = 3 };

inline constexpr std::array<std::string_view, kNumLegs> kLegNames = {"LF", "RF", "LH", "RH"};
inline constexpr std::array<std::string_view, kJointsPerLeg> kJointSuffixes = {"HAA", "HFE", "KFE"};

constexpr std::size_t index(Leg leg) { return static_cast<std::size_t>(leg); }
constexpr bool isFront(Leg leg) { return leg == Leg::LF || leg == Leg::RF; }
constexpr bool isLeft(Leg leg) { return leg == Leg::LF || leg == Leg::LH; }

}  // namespace perceptive
