#include "latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace perceptive::app {

LatencyHistogram::LatencyHistogram(double resolution_us, double range_us)
    : resolution_(resolution_us),
      inv_resolution_(1.0 / resolution_us),
      range_(range_us),
      bins_(static_cast<std::size_t>(std::ceil(range_us / resolution_us)) + 1, 0u) {}

void LatencyHistogram::add(double us) noexcept {
  if (!(us > 0.0)) us = 0.0;  // also NaN
  ++count_;
  sum_ += us;
  max_ = std::max(max_, us);
  // Round to the nearest bin, so a sample k·r lands in bin k despite floating-point division.
  const double k = std::round(us * inv_resolution_);
  if (us > range_ || k >= static_cast<double>(bins_.size())) {
    ++overflow_;
    return;
  }
  ++bins_[static_cast<std::size_t>(k)];
}

void LatencyHistogram::clear() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0u);
  overflow_ = count_ = 0;
  sum_ = max_ = 0.0;
}

double LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0.0;
  p = std::clamp(p, 0.0, 100.0);
  // Integer rank: p/100·N rounded up, computed so that e.g. 50 % of 10 is exactly 5.
  const double exact = p * static_cast<double>(count_) / 100.0;
  auto rank = static_cast<std::uint64_t>(std::ceil(exact - 1e-9 * std::max(1.0, exact)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t cumulative = 0;
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    cumulative += bins_[k];
    if (cumulative >= rank) return std::min(static_cast<double>(k) / inv_resolution_, max_);  // 3/10 = 0.3 exactly
  }
  return max_;
}

}  // namespace perceptive::app
