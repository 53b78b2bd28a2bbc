#pragma once
/// \file
/// Terrain-aware contact schedule (paper Sec. V-A, eq. (1), eqs. (13)-(14), Fig. 4).
///
/// The schedule keeps, per leg, absolute times [s] of its upcoming events on the schedule clock t
/// (advanced by advance(dt)): a grounded leg knows its next lift-off and the touch-down that ends
/// the following swing; a swinging leg knows its touch-down and the lift-off that ends the
/// following stance. Events are generated periodically from a GaitPattern: a leg's next lift-off is
/// its previous lift-off plus cycle_s, its touch-down is its lift-off plus swing_fraction * cycle_s
/// plus the swing extension of eq. (14).
///
/// Swing adaptation rule (eq. (14), Fig. 4), applied by adaptSwing(i, h_stance, h_star) while leg i
/// swings. The extension of the current swing is e_i = min(k_o * max(0, h_stance + h_star),
/// max_extension_s); it never decreases during one swing (a ratchet: a later, lower foothold does not
/// shorten the swing, which keeps every shift >= 0 and therefore the lift-off order intact).
/// Let T = t_touchdown_i - e_i(old) be i's unextended touch-down. Think of the gait clock as pausing
/// at T for P(T) = max e_k over the swinging legs k whose unextended touch-down is T (within 1e-9 s):
///  1. i touches down at T + e_i (swing duration t_swing + e_i, eq. (14));
///  2. every scheduled lift-off, of any leg including i's own next one, at time >= T - 1e-9 waits for
///     the pause: when P(T) grows by Delta, those lift-offs are delayed by Delta, and a grounded leg's
///     following touch-down moves with its lift-off (its swing keeps its duration, its stance grows);
///  3. touch-downs of other swinging legs are not moved: they land on time, so in a trot with only LF
///     extended, [T, T + e_LF] is a three-leg support phase (the paper prefers phases with three
///     supporting legs over one-leg phases) and RF, LH lift off e_LF late (Fig. 4); with LF and RH
///     both extended, RF and LH wait for the later of the two (max, not sum).
/// Lift-offs before T are not waited for and keep their times. Every later event is generated
/// relative to a shifted one, so the whole gait after T runs P(T) later (Fig. 4, bottom).
///
/// Transitions: start(pattern) from standing starts the gait at the lift-off phase of a leg at
/// which the fewest swings are in progress (for trot, walk and pace: none), so the first lift-offs
/// occur in the gait's order and no leg starts mid-swing; a leg whose swing would be in progress
/// waits in stance for its next lift-off. stop() cancels every future lift-off: swinging legs finish
/// their swing, then all legs stand. start() while a gait runs stops first and starts the new gait
/// once all legs are down.
///
/// advance(), adaptSwing() and all queries never allocate and never throw.
#include <array>
#include <limits>

#include "perceptive/common/legs.hpp"
#include "perceptive/gait/gait_pattern.hpp"

namespace perceptive {

/// Parameters of the contact schedule (immutable "model").
struct ContactScheduleParams {
  double obstacle_gain_s_per_m = 0.8;  ///< k_o of eq. (14) [s/m], >= 0
  double max_extension_s = 0.4;        ///< cap of the eq. (14) extension per swing [s], >= 0
  /// Time from start() (or, after a stop, from the last touch-down) to the first lift-off [s]; it is
  /// also the shortest stance of a leg that touched down last before a gait change.
  double start_delay_s = 0.1;
};

/// Throws ConfigError naming `source` (e.g. "config/gaits.yaml") and the gait if the pattern is
/// invalid: cycle_s <= 0 or not finite, liftoff_phase outside [0, 1), swing_fraction outside [0, 1).
void validateGaitPattern(const GaitPattern& pattern, const char* source = "GaitPattern");

/// Throws ConfigError if a parameter is negative or not finite.
void validateContactScheduleParams(const ContactScheduleParams& params);

/// Status of the real-time schedule calls (they never throw).
enum class ScheduleStatus {
  kOk,
  kInvalidPattern,  ///< start(): pattern rejected (see validateGaitPattern); nothing changed
  kNotSwinging,     ///< adaptSwing(): the leg is grounded; nothing changed
  kInvalidInput,    ///< non-finite argument; nothing changed
};

/// Per-leg contact timing of a periodic gait with terrain-aware swing extension (see the file
/// comment). Holds a copy of its parameters and its fixed-size state; no heap memory at all.
class ContactSchedule {
 public:
  /// Time value of an event that will not happen (standing, stopped). Equal to +infinity.
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  /// Starts standing (all legs grounded, no events) at schedule time t = t0_s.
  /// \throws ConfigError if params are invalid (see validateContactScheduleParams).
  explicit ContactSchedule(const ContactScheduleParams& params = {}, double t0_s = 0.0);

  /// Requests the gait. From standing it starts now (first lift-off at t + start_delay_s); while a
  /// gait runs it calls stop() and starts `pattern` once all legs are grounded. A pattern with all
  /// swing fractions 0 ("stand") is equivalent to stop(). Copies only the numbers of the pattern
  /// (no allocation). Returns kInvalidPattern, changing nothing, if the pattern is invalid.
  ScheduleStatus start(const GaitPattern& pattern);

  /// Cancels all future lift-offs (and a pending start): swinging legs touch down as scheduled.
  void stop();

  /// Advances the clock by dt_s >= 0 [s] and processes every event in (t, t + dt] in time order.
  /// Negative or non-finite dt is ignored.
  void advance(double dt_s);

  /// Eq. (14) swing adaptation of swinging leg `leg` with h_stance, h_star of eq. (13) [m];
  /// see the file comment for the exact rule. Call it whenever the foothold changes (every tick is
  /// fine: the extension is set, not accumulated).
  ScheduleStatus adaptSwing(Leg leg, double h_stance_m, double h_star_m);

  // ---- queries (at the current time t) ----
  double time() const { return t_; }
  bool isStanding() const { return mode_ == Mode::kStanding; }
  bool inContact(Leg leg) const { return legs_[index(leg)].in_contact; }
  /// True if `leg` lifted off / touched down during the last advance().
  bool liftedOff(Leg leg) const { return legs_[index(leg)].lifted_off; }
  bool touchedDown(Leg leg) const { return legs_[index(leg)].touched_down; }
  /// Progress in [0, 1] of the current swing (0 when grounded).
  double swingPhase(Leg leg) const;
  /// Progress in [0, 1] of the current stance (0 when grounded without a scheduled lift-off).
  double stancePhase(Leg leg) const;
  /// "t until swing" [s]: 0 if swinging, else time to the next lift-off (kNever if none).
  double timeUntilSwing(Leg leg) const;
  /// "t until stance" [s]: time to the next touch-down (kNever if none; grounded legs: the
  /// touch-down that ends their next swing).
  double timeUntilStance(Leg leg) const;
  /// Duration [s] of the current swing if swinging, else of the next one (0 if none), including
  /// the eq. (14) extension.
  double swingDuration(Leg leg) const;
  /// Duration [s] of the current stance if grounded, else of the stance after this swing (kNever if
  /// that stance has no scheduled end).
  double stanceDuration(Leg leg) const;
  /// Eq. (1): t_lift-off = t until swing (grounded) or t until stance + stance duration (swinging).
  double timeToLiftoff(Leg leg) const;
  /// Eq. (1): t_touch-down = t until stance.
  double timeToTouchdown(Leg leg) const { return timeUntilStance(leg); }
  /// Absolute time [s] of the last lift-off / touch-down of `leg` (-kNever if none yet).
  double lastLiftoffTime(Leg leg) const { return legs_[index(leg)].t_last_liftoff; }
  double lastTouchdownTime(Leg leg) const { return legs_[index(leg)].t_last_touchdown; }
  /// Absolute time [s] of the next lift-off / touch-down (kNever if none).
  double nextLiftoffTime(Leg leg) const { return legs_[index(leg)].t_liftoff; }
  double nextTouchdownTime(Leg leg) const { return legs_[index(leg)].t_touchdown; }
  /// Eq. (14) extension [s] applied to the current swing of `leg` (0 when grounded).
  double swingExtension(Leg leg) const { return legs_[index(leg)].extension; }
  /// Number of grounded legs.
  int numContacts() const;
  /// Stride period [s] of the running (or stopping) gait; 0 when standing. Later cycles repeat the
  /// current events every cycleDuration() plus any future eq. (14) pauses.
  double cycleDuration() const { return mode_ == Mode::kStanding ? 0.0 : gait_.cycle_s; }
  /// Unextended swing duration swing_fraction * cycle_s [s] of `leg` in the running (or stopping)
  /// gait; 0 when standing. A future swing starting at lift-off L ends at L + this (before eq. (14)).
  double nominalSwingDuration(Leg leg) const {
    return mode_ == Mode::kStanding ? 0.0 : gait_.swing_s[index(leg)];
  }
  const ContactScheduleParams& params() const { return params_; }

 private:
  enum class Mode { kStanding, kWalking, kStopping };
  struct GaitTiming {
    double cycle_s = 1.0;
    std::array<double, kNumLegs> liftoff_phase{};
    std::array<double, kNumLegs> swing_s{};  // swing_fraction * cycle_s
  };
  struct LegState {
    bool in_contact = true;
    bool lifted_off = false;
    bool touched_down = false;
    double t_liftoff = kNever;    // grounded: next lift-off; swinging: lift-off after touch-down
    double t_touchdown = kNever;  // grounded: touch-down after next lift-off; swinging: next
    double extension = 0.0;       // eq. (14) extension of the current swing
    double t_last_liftoff = -kNever;
    double t_last_touchdown = -kNever;
    double t_segment_start = 0.0;  // start of the current stance/swing (or of the gait)
  };

  void beginGait(const GaitTiming& gait, double t_begin);
  // Earliest pending event time over all legs (kNever if none).
  double nextEventTime() const;

  ContactScheduleParams params_;
  double t_ = 0.0;
  Mode mode_ = Mode::kStanding;
  GaitTiming gait_;
  GaitTiming pending_gait_;
  bool has_pending_ = false;
  std::array<LegState, kNumLegs> legs_{};
};

}  // namespace perceptive
