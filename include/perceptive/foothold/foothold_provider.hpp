#pragma once
/// \file
/// The foothold seam: what the controller hands to a foothold optimiser once per tick, for all four legs
/// together, and what it gets back. The batch search of the paper (Sec. IV-B..IV-F, eqs. (2)–(11))
/// implements FootholdProvider; the LocomotionController calls it from its "footholds" stage and falls
/// back to the nominal foothold of eq. (12) for every leg whose status is not kOk.
///
/// Everything a search needs is in the query, per leg (world frame W):
///  - the nominal foothold p_nom of eq. (12) with its parts: the predicted thigh positions at lift-off and
///    touch-down with the eq. (4) feedback (p̃_thigh,lift-off, p̃_thigh,touch-down: eqs. (2), (9)) and the
///    eq. (3) default foot vector; the search space S_i is the disc about p_nom (Sec. IV-B);
///  - the measured feet p̂_j (eqs. (7), (11)), the current or previous stance foot p_i,stance (eq. (10)),
///    the previous optimum p*_i,prev (eqs. (6), (8)) and whether the leg swings (eq. (6));
///  - the eq. (1) times, the terrain-plane normal n_plane (eq. (3)) and the terrain (grid map) itself.
/// A provider must not allocate, block or throw (it runs in the 400 Hz loop).
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "perceptive/common/legs.hpp"
#include "perceptive/foothold/nominal_foothold.hpp"
#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// The batch query of one tick (see the file comment). Legs in the order of common/legs.hpp.
struct FootholdBatchQuery {
  double t_s = 0.0;  ///< controller time [s]
  /// The controller wants a foothold for this leg (false: it has landed or is landing, its foothold is
  /// fixed; the provider must leave it alone and report kNotRequested).
  std::array<bool, kNumLegs> requested{};
  /// The leg swings now (else the foothold is the one of its next swing); the two cases of eqs. (1), (6).
  std::array<bool, kNumLegs> swinging{};
  std::array<NominalFoothold, kNumLegs> nominal{};  ///< eq. (12) and its parts (eqs. (3), (4))
  std::array<double, kNumLegs> t_liftoff_s{};       ///< eq. (1) t_lift-off used for the prediction [s]
  std::array<double, kNumLegs> t_touchdown_s{};     ///< eq. (1) t_touch-down [s]
  std::array<Eigen::Vector3d, kNumLegs> p_W_foot_measured{};  ///< measured feet p̂_j [m]
  std::array<Eigen::Vector3d, kNumLegs> p_W_stance{};         ///< current / previous stance feet [m]
  /// Previous optimum p*_i,prev [m] (the foothold used on the previous tick), valid if has_previous.
  std::array<Eigen::Vector3d, kNumLegs> p_W_previous{};
  std::array<bool, kNumLegs> has_previous{};
  /// Predicted base pose at each leg's touch-down (the desired twist applied for t_touchdown_s) and the
  /// measured joint angles of each leg (HAA, HFE, KFE) [rad]: the optional IK constraints of the search.
  std::array<Eigen::Vector3d, kNumLegs> p_W_base_touchdown{};
  std::array<Eigen::Matrix3d, kNumLegs> R_W_base_touchdown{};
  std::array<Eigen::Vector3d, kNumLegs> q_leg{};
  Eigen::Vector3d n_plane_W = Eigen::Vector3d::UnitZ();  ///< unit normal of the local terrain plane
  Eigen::Vector3d heading_W = Eigen::Vector3d::UnitX();  ///< horizontal heading (x axis of the control frame C)
  const Terrain* terrain = nullptr;  ///< the terrain snapshot of this tick; null: no map (blind)
};

/// Outcome of one leg's search.
enum class FootholdStatus : std::uint8_t {
  kOk = 0,            ///< p_W holds the foothold to use
  kNotRequested,      ///< query.requested was false; p_W untouched
  kNoTerrain,         ///< no terrain, or the search space is off the map: the nominal foothold is used
  kNoFeasibleCell,    ///< every candidate violated a constraint: the nominal foothold is used
  kFailed,            ///< any other failure (e.g. non-finite input): the nominal foothold is used
};

/// Number of FootholdStatus values (for counters indexed by status).
inline constexpr std::size_t kNumFootholdStatus = 5;

/// Name of a status for reports: "ok", "not_requested", "no_terrain", "no_feasible_cell", "failed"
/// ("unknown" for a value out of range).
inline const char* footholdStatusName(FootholdStatus status) noexcept {
  constexpr const char* kNames[kNumFootholdStatus] = {"ok", "not_requested", "no_terrain", "no_feasible_cell",
                                                      "failed"};
  const auto k = static_cast<std::size_t>(status);
  return k < kNumFootholdStatus ? kNames[k] : "unknown";
}

/// What the provider returns per leg.
struct FootholdBatchResult {
  std::array<Eigen::Vector3d, kNumLegs> p_W{};  ///< foothold (foot point in W [m]) where status == kOk
  std::array<FootholdStatus, kNumLegs> status{};
  /// kOk and p_W is the previous optimum p*_i,prev, kept because no candidate was feasible (the late-swing
  /// commitment of config/foothold.yaml: a swing near touch-down keeps the foothold it swings to rather
  /// than falling back to the nominal). For the reports only; the caller sets it false before each call,
  /// a provider without such a rule leaves it alone.
  std::array<bool, kNumLegs> kept_previous{};
};

/// The foothold optimiser seam (see the file comment).
class FootholdProvider {
 public:
  virtual ~FootholdProvider() = default;
  /// Chooses the footholds of the requested legs. Writes result.status for every leg and result.p_W for
  /// every leg reported kOk. Must not allocate, block or throw.
  virtual void selectFootholds(const FootholdBatchQuery& query, FootholdBatchResult& result) noexcept = 0;
};

}  // namespace perceptive
