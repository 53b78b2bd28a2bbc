// Tests of LatestValue<T> (include/perceptive/common/latest_value.hpp), the one lock-free latest-value
// hand-off of the project (plan requests and plans, terrain snapshots, robot states): newest value wins,
// freshness, in-place filling from a prototype, and no torn or out-of-order reads across two threads.
#include "perceptive/common/latest_value.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"

namespace {

using perceptive::LatestValue;

TEST(LatestValueTest, ServesTheNewestValueAndTellsFreshness) {
  LatestValue<int> x;
  bool fresh = true;
  EXPECT_EQ(x.latest(&fresh), nullptr);
  EXPECT_FALSE(fresh);
  EXPECT_FALSE(x.hasValue());
  x.publish(1);
  x.publish(2);
  const int* v = x.latest(&fresh);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(*v, 2);  // latest, not oldest
  EXPECT_TRUE(fresh);
  v = x.latest(&fresh);
  EXPECT_EQ(*v, 2);  // kept while nothing new arrives
  EXPECT_FALSE(fresh);
  x.publish(3);
  EXPECT_EQ(*x.latest(&fresh), 3);
  EXPECT_TRUE(fresh);
  EXPECT_FALSE(x.fetch());
  EXPECT_EQ(x.read(), 3);
}

TEST(LatestValueTest, SlotsStartFromThePrototypeAndFillInPlaceWithoutAllocation) {
  const std::vector<double> prototype(1000, -1.0);
  LatestValue<std::vector<double>> x(prototype);
  std::size_t allocations = 0;
  for (int i = 0; i < 10; ++i) {
    perceptive::test::AllocationCounter counter;
    std::vector<double>& slot = x.writeSlot();
    for (double& d : slot) d = i;  // in place: the capacity is the prototype's
    x.publish();
    ASSERT_TRUE(x.fetch());
    allocations += counter.count();
    EXPECT_EQ(x.read().size(), 1000u);
    EXPECT_EQ(x.read()[999], i);
  }
  EXPECT_EQ(allocations, 0u);
}

TEST(LatestValueTest, ConsumerSeesLatestCompleteValueAcrossThreads) {
  struct Pair {
    std::int64_t a = 0, b = 0;  // always written equal: a torn read would differ
  };
  LatestValue<Pair> tb;
  EXPECT_FALSE(tb.fetch());
  tb.writeSlot() = {5, 5};
  tb.publish();
  tb.writeSlot() = {6, 6};
  tb.publish();
  ASSERT_TRUE(tb.fetch());
  EXPECT_EQ(tb.read().a, 6);
  EXPECT_FALSE(tb.fetch());
  EXPECT_EQ(tb.read().a, 6);

  std::atomic<bool> done{false};
  const std::int64_t n = 200000;
  std::thread producer([&] {
    for (std::int64_t i = 7; i <= n; ++i) {  // above the 6 the consumer holds: the order is checkable
      tb.writeSlot() = {i, i};
      tb.publish();
    }
    done = true;
  });
  std::int64_t last = 0;
  bool monotone = true, consistent = true;
  while (!done.load()) {
    tb.fetch();
    const Pair p = tb.read();
    consistent = consistent && p.a == p.b;
    monotone = monotone && p.a >= last;
    last = p.a;
  }
  producer.join();
  tb.fetch();
  EXPECT_TRUE(consistent);
  EXPECT_TRUE(monotone);
  EXPECT_EQ(tb.read().a, n);
}

}  // namespace
