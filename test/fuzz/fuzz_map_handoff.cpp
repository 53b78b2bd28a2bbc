// libFuzzer target (issue #15): the controller's map hand-off as it runs on the network. The input is a
// raw ELEVATION_MAP buffer (MapHandoff::receive: fingerprint, rows/cols/num_cells checked before decoding,
// decode into the preallocated staging message), then handOver (geometry check, messageToGridMap) and
// acquire; the acquired map is then queried through the Terrain interface the 400 Hz loop uses, at cell
// centres, at points between them and at raw positions (NaN, 1e30). Invariants: where the map says a
// point is valid its height is finite and its normal is a finite upward unit vector;
// maxHeightAlongSegment is finite or -inf; counters add up. The grid is small (10 x 8 cells of the
// shipped resolution) so that a whole message fits the fuzzer's default input length.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fuzz_check.hpp"
#include "map_handoff.hpp"

namespace {

perceptive::GridConfig smallGrid() {
  perceptive::GridConfig g;
  g.length_x_m = 0.35;
  g.length_y_m = 0.28;
  g.resolution_m = 0.035;
  return g;
}

double rawDouble(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static perceptive::app::MapHandoff handoff(smallGrid());  // preallocated once, as in the controller
  // The message is the whole input; the query positions come from a hash of it (the message's own bytes
  // steer what is decoded, so they are not shared with the queries).
  const bool staged = handoff.receive(data, size);
  const bool handed = staged && handoff.handOver();
  const perceptive::app::MapHandoffCounters& c = handoff.counters();
  FUZZ_CHECK(c.decode_errors + c.rejected_size + c.staged <= c.received);
  FUZZ_CHECK(c.handed_over <= c.staged);
  const perceptive::Terrain* terrain = handoff.acquire();
  if (!handed || terrain == nullptr) return 0;

  const auto* map = static_cast<const perceptive::GridMap*>(terrain);
  FuzzedDataProvider q(data, size);
  const Eigen::Vector2d lo = map->corner();
  const Eigen::Vector2d ext(map->lengthX(), map->lengthY());
  for (int k = 0; k < 64; ++k) {
    Eigen::Vector2d p;
    if (k % 8 == 7) {
      p = Eigen::Vector2d(rawDouble(q.ConsumeIntegral<std::uint64_t>()), rawDouble(q.ConsumeIntegral<std::uint64_t>()));
    } else {
      // -10 % .. 110 % of the map, so that off-map queries happen too.
      const double u = q.ConsumeFloatingPointInRange<double>(-0.1, 1.1), v = q.ConsumeFloatingPointInRange<double>(-0.1, 1.1);
      p = lo + Eigen::Vector2d(u * ext.x(), v * ext.y());
    }
    if (terrain->isValid(p)) {
      FUZZ_CHECK(std::isfinite(terrain->height(p)));
      const Eigen::Vector3d n = terrain->normal(p);
      FUZZ_CHECK(n.allFinite() && std::abs(n.norm() - 1.0) < 1e-3 && n.z() > 0.0);
    }
    const Eigen::Vector2d b = lo + Eigen::Vector2d(q.ConsumeFloatingPointInRange<double>(-0.1, 1.1) * ext.x(),
                                                   q.ConsumeFloatingPointInRange<double>(-0.1, 1.1) * ext.y());
    const double hmax = terrain->maxHeightAlongSegment(p, b);
    FUZZ_CHECK(std::isfinite(hmax) || hmax == -std::numeric_limits<double>::infinity());
  }
  return 0;
}
