// Tests of ComPlan and ComPlanExchange (src/planning/com_plan.cpp).
#include "perceptive/planning/com_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace perceptive {
namespace {

ComPlan twoPhasePlan() {
  ComPlan plan;
  plan.reset(5.0, ComHeightModel{0.1, -0.2, 0.3, 0.5});
  ComPlan::Coefficients c0, c1;
  c0 << 1.0, -1.0, 0.5, 0.2, 0.3, 0.0, -0.4, 0.1, 0.2, 0.0, -0.1, 0.05;
  c1 << 2.0, 0.5, 0.1, -0.3, 0.0, 0.2, 0.1, 0.0, 0.0, 0.1, 0.3, 0.0;
  EXPECT_TRUE(plan.appendPhase(0.4, c0));
  EXPECT_TRUE(plan.appendPhase(0.6, c1));
  return plan;
}

TEST(ComPlan, EvaluatesThePolynomialsAndTheHeightModel) {
  const ComPlan plan = twoPhasePlan();
  EXPECT_DOUBLE_EQ(plan.startTime(), 5.0);
  EXPECT_DOUBLE_EQ(plan.endTime(), 6.0);
  EXPECT_DOUBLE_EQ(plan.phaseStart(1), 5.4);
  EXPECT_EQ(plan.phaseAt(5.39), 0u);
  EXPECT_EQ(plan.phaseAt(5.41), 1u);
  // Phase 1 at tau = 0.25 by Horner, written out independently.
  const double tau = 0.25;
  const ComPlan::Coefficients& c = plan.coefficients(1);
  const ComSample s = plan.evaluate(5.4 + tau);
  for (int a = 0; a < 2; ++a) {
    double p = 0, v = 0, acc = 0;
    for (int j = 5; j >= 0; --j) p = p * tau + c(j, a);
    for (int j = 5; j >= 1; --j) v = v * tau + j * c(j, a);
    for (int j = 5; j >= 2; --j) acc = acc * tau + j * (j - 1) * c(j, a);
    EXPECT_NEAR(s.p_W(a), p, 1e-14);
    EXPECT_NEAR(s.v_W(a), v, 1e-14);
    EXPECT_NEAR(s.a_W(a), acc, 1e-13);
  }
  EXPECT_NEAR(s.p_W.z(), 0.1 * s.p_W.x() - 0.2 * s.p_W.y() + 0.3 + 0.5, 1e-14);
  EXPECT_NEAR(s.v_W.z(), 0.1 * s.v_W.x() - 0.2 * s.v_W.y(), 1e-14);
  EXPECT_NEAR(s.a_W.z(), 0.1 * s.a_W.x() - 0.2 * s.a_W.y(), 1e-14);
  // Velocity is the derivative of position (central difference).
  const double h = 1e-6;
  const Eigen::Vector3d fd = (plan.evaluate(5.65 + h).p_W - plan.evaluate(5.65 - h).p_W) / (2 * h);
  EXPECT_LT((fd - plan.evaluate(5.65).v_W).norm(), 1e-8);
}

TEST(ComPlan, ClampsTimeToTheHorizonAndHasFixedCapacity) {
  ComPlan plan = twoPhasePlan();
  EXPECT_EQ(plan.evaluate(4.0).p_W, plan.evaluate(5.0).p_W);
  EXPECT_EQ(plan.evaluate(9.0).p_W, plan.evaluate(6.0).p_W);
  EXPECT_DOUBLE_EQ(plan.evaluate(5.0).p_W.x(), 1.0);  // c0 row 0 = (x, y) = (1, -1)
  EXPECT_DOUBLE_EQ(plan.evaluate(5.0).p_W.y(), -1.0);
  while (plan.numPhases() < ComPlan::kMaxPhases) {
    ASSERT_TRUE(plan.appendPhase(0.1, ComPlan::Coefficients::Zero()));
  }
  EXPECT_FALSE(plan.appendPhase(0.1, ComPlan::Coefficients::Zero()));
  EXPECT_EQ(plan.numPhases(), ComPlan::kMaxPhases);
  EXPECT_EQ(ComPlan{}.evaluate(1.0).p_W, Eigen::Vector3d::Zero());
}

TEST(ComPlanExchange, ServesTheNewestPublishedPlanAndKeepsItOtherwise) {
  ComPlanExchange ex;
  EXPECT_EQ(ex.latest(), nullptr);
  ComPlan a = twoPhasePlan();
  a.sequence = 1;
  ex.publish(a);
  const ComPlan* p = ex.latest();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->sequence, 1u);
  EXPECT_EQ(ex.latest()->sequence, 1u);  // nothing new: the same plan again
  a.sequence = 2;
  ex.publish(a);
  a.sequence = 3;
  ex.publish(a);  // two publishes before the consumer looks: it gets the newest
  EXPECT_EQ(ex.latest()->sequence, 3u);
  EXPECT_EQ(ex.latest()->sequence, 3u);
  EXPECT_EQ(ex.latest()->evaluate(5.2).p_W, a.evaluate(5.2).p_W);
}

}  // namespace
}  // namespace perceptive
