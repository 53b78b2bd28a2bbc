#pragma once
/// \file
/// Counting allocator for the no-allocation tests (Drake's LimitMalloc idea). Linking the object
/// library `perceptive_test_alloc` into a test executable counts every heap allocation (malloc family,
/// operator new, Eigen) made while a guard is armed, in any thread.
///
///   perceptive::test::AllocationCounter counter;   // arms counting
///   model.forwardKinematics(data, q);               // code under test
///   EXPECT_EQ(counter.count(), 0u);
#include <cstddef>

namespace perceptive::test {

/// Number of heap allocations (malloc family, hence also operator new and Eigen) made
/// while at least one AllocationCounter is alive.
std::size_t allocationsWhileArmed();

/// RAII guard: counts the heap allocations made during its lifetime.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace perceptive::test
