#pragma once
/// \file
/// LatestValue<T>: the one lock-free single-producer / single-consumer "latest value" hand-off of the
/// project (a triple buffer). The producer never waits for the consumer and vice versa; the consumer always
/// sees the most recent complete value. No locks, no syscalls and, once constructed, no allocation (as long
/// as assigning a T into a slot does not allocate: fixed-size types, or preallocated ones filled in place
/// through writeSlot()).
///
/// Uses: plan requests from the 400 Hz tick to the planner thread and plans back (control/, planning/),
/// the terrain snapshot from the mapping thread to the tick (map/terrain_source.hpp), robot states from
/// the LCM thread to the real-time loop (apps/common/controller_node.hpp).
///
/// Three slots: the producer owns `back`, the consumer owns `front`, and `middle` (an atomic index plus a
/// "fresh" bit) is the one exchanged. publish() swaps back ↔ middle and marks it fresh; fetch() swaps
/// front ↔ middle if it is fresh. Exactly one producer thread and one consumer thread.
#include <array>
#include <atomic>
#include <cstdint>

namespace perceptive {

template <typename T>
class LatestValue {
 public:
  LatestValue() = default;
  /// Every slot starts as a copy of `prototype` (e.g. a preallocated grid map, so that filling a slot in
  /// place later never allocates).
  explicit LatestValue(const T& prototype) : slots_{{prototype, prototype, prototype}} {}
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  // ---- producer ----
  /// The producer's slot, to fill before publish(). It holds an older value (or the prototype): fill all
  /// of it. Producer thread only.
  T& writeSlot() noexcept { return slots_[back_]; }
  /// Makes the filled write slot the latest value. Never blocks.
  void publish() noexcept {
    back_ = static_cast<std::uint8_t>(middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh),
                                                       std::memory_order_acq_rel) &
                                      kIndex);
  }
  /// Copies `value` into the write slot and publishes it.
  void publish(const T& value) noexcept {
    writeSlot() = value;
    publish();
  }

  // ---- consumer ----
  /// Takes the latest value if one was published since the last fetch; returns whether it did.
  bool fetch() noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = static_cast<std::uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndex);
    has_ = true;
    return true;
  }
  /// True once a fetch() took a value.
  bool hasValue() const noexcept { return has_; }
  /// The value taken by the last successful fetch() (the prototype before any). It stays valid and
  /// unchanged until the consumer's next fetch().
  const T& read() const noexcept { return slots_[front_]; }
  /// fetch(), then the latest value or nullptr if none was ever published. `fresh` (optional) tells
  /// whether the value was published since the previous call.
  const T* latest(bool* fresh = nullptr) noexcept {
    const bool is_fresh = fetch();
    if (fresh != nullptr) *fresh = is_fresh;
    return has_ ? &slots_[front_] : nullptr;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free, "the exchange must be lock-free");
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // producer's slot
  std::uint8_t front_ = 2;  // consumer's slot
  bool has_ = false;        // consumer side: front_ holds a published value
};

}  // namespace perceptive
