#pragma once
/// \file
/// Lock-free single-producer single-consumer "latest value" hand-off (triple buffering): the producer
/// (the LCM thread) never waits for the consumer (the 400 Hz thread) and vice versa, and the consumer
/// always sees the most recent complete value. No allocation, no locks, no syscalls.
#include <array>
#include <atomic>

namespace perceptive::app {

template <class T>
class TripleBuffer {
 public:
  /// Producer: the slot to fill before publish(). Only the producer thread may call this.
  T& writeSlot() { return slots_[back_]; }
  /// Producer: makes the filled slot the latest value.
  void publish() noexcept {
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }
  /// Consumer: takes the latest value if a newer one was published since the last call; returns
  /// whether it did. Only the consumer thread may call this.
  bool fetch() noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  /// Consumer: the value taken by the last successful fetch().
  const T& read() const { return slots_[front_]; }

 private:
  static constexpr unsigned kIndex = 3u;
  static constexpr unsigned kFresh = 4u;
  std::array<T, 3> slots_{};
  unsigned back_ = 0;   // producer's slot
  unsigned front_ = 2;  // consumer's slot
  std::atomic<unsigned> middle_{1u};
};

}  // namespace perceptive::app
