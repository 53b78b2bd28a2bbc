#pragma once
/// \file
/// Fixed-capacity latency statistics for the 400 Hz loop: a linear histogram sized once at construction,
/// so add() never allocates, plus the exact count, sum and maximum. Percentiles are nearest-rank
/// (the smallest recorded value v with at least ⌈p·N⌉ samples <= v), quantised to the bin width.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace perceptive::app {

/// Histogram of durations in microseconds.
class LatencyHistogram {
 public:
  /// Bins of width `resolution_us` centred on 0, r, 2r, … up to `range_us`; samples beyond it go to an
  /// overflow count (a percentile that falls there reports the exact maximum). Allocates
  /// ⌈range/resolution⌉ + 1 counters here and never again.
  /// Preconditions: resolution_us > 0, range_us >= resolution_us.
  explicit LatencyHistogram(double resolution_us = 0.1, double range_us = 20000.0);

  /// Records one sample [µs]; negative or NaN samples count as 0. Never allocates.
  void add(double us) noexcept;
  /// Forgets all samples.
  void clear() noexcept;

  std::uint64_t count() const { return count_; }
  /// Exact largest sample [µs], 0 when empty.
  double max() const { return max_; }
  /// Exact mean [µs], 0 when empty.
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  /// Samples above range_us.
  std::uint64_t overflowCount() const { return overflow_; }
  double resolution() const { return resolution_; }

  /// Nearest-rank percentile, p in [0, 100] [µs]: the bin value k·resolution of the smallest bin whose
  /// cumulative count reaches max(1, ⌈p/100 · N⌉); the exact max if that rank lies in the overflow;
  /// 0 when empty. Linear in the number of bins (call it at report time, not per tick).
  double percentile(double p) const;

 private:
  double resolution_;
  double inv_resolution_;
  double range_;
  std::vector<std::uint32_t> bins_;
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

}  // namespace perceptive::app
