#include "perceptive/common/errors.hpp"
#include "perceptive/common/legs.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "alloc_counter.hpp"

namespace perceptive {
namespace {

TEST(Legs, OrderAndNamesAreTheWireOrder) {
  EXPECT_EQ(index(Leg::LF), 0u);
  EXPECT_EQ(index(Leg::RF), 1u);
  EXPECT_EQ(index(Leg::LH), 2u);
  EXPECT_EQ(index(Leg::RH), 3u);
  EXPECT_EQ(kLegNames[index(Leg::RH)], "RH");
  EXPECT_EQ(kNumJoints, 12u);
  EXPECT_TRUE(isFront(Leg::RF));
  EXPECT_FALSE(isFront(Leg::LH));
  EXPECT_TRUE(isLeft(Leg::LH));
  EXPECT_FALSE(isLeft(Leg::RF));
}

TEST(Errors, ConfigErrorIsCaughtAcrossTheLibraryBoundaryByType) {
  try {
    throw ConfigError("config/robot.yaml: key 'a.b': expected a number, got 'x'");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "config/robot.yaml: key 'a.b': expected a number, got 'x'");
  }
}

// The counting allocator must see allocations, or every no-allocation test would pass vacuously.
TEST(AllocationCounter, CountsOperatorNewAndMalloc) {
  test::AllocationCounter counter;
  std::vector<double> v(100);
  v[3] = 1.0;
  // volatile: keeps the compiler from eliding the malloc/free pair.
  void* volatile p = std::malloc(64);
  std::free(p);
  EXPECT_EQ(counter.count(), 2u);
  EXPECT_EQ(v[3], 1.0);
}

}  // namespace
}  // namespace perceptive
