// Tests of the nominal footholds (src/foothold/nominal_foothold.cpp): eq. (12) with the thigh prediction
// of Sec. IV-A, the eq. (4) velocity feedback and the eq. (3) default foot vector.
// References: closed forms on flat ground, and an RK4 integration of the rigid planar motion for the
// turning prediction (independent of the closed form in predictThigh()).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "alloc_counter.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/foothold/nominal_foothold.hpp"
#include "perceptive/map/analytic_terrain.hpp"

namespace {

using perceptive::computeNominalFoothold;
using perceptive::NominalFootholdInput;
using perceptive::NominalFootholdParams;
using perceptive::predictThigh;

NominalFootholdParams params() {
  NominalFootholdParams p;
  p.l_nom_m = 0.52;
  p.kappa = 0.5;
  p.k_v_s = 0.1;
  return p;
}

NominalFootholdInput standingInput() {
  NominalFootholdInput in;
  in.p_W_thigh = Eigen::Vector3d(0.3, 0.2, 0.54);
  in.p_W_base = Eigen::Vector3d(0.0, 0.0, 0.54);
  in.t_liftoff_s = 0.5;
  in.t_touchdown_s = 0.2;
  return in;
}

TEST(NominalFootholdTest, ZeroVelocityFlatGroundIsBelowTheThighAtLnom) {
  const auto f = computeNominalFoothold(params(), standingInput(), nullptr);
  EXPECT_NEAR(f.p_W.x(), 0.3, 1e-15);
  EXPECT_NEAR(f.p_W.y(), 0.2, 1e-15);
  EXPECT_NEAR(f.p_W.z(), 0.54 - 0.52, 1e-15);  // eq. (3) on flat ground: −l_nom e_z for any κ
  EXPECT_FALSE(f.height_from_terrain);
  EXPECT_NEAR(f.e_W.norm(), 0.0, 1e-15);
  // κ does not matter on flat ground.
  NominalFootholdParams p = params();
  p.kappa = 0.0;
  EXPECT_NEAR((computeNominalFoothold(p, standingInput(), nullptr).p_W - f.p_W).norm(), 0.0, 1e-15);
}

TEST(NominalFootholdTest, TerrainSetsTheHeight) {
  const perceptive::FlatTerrain ground(0.07);
  const auto f = computeNominalFoothold(params(), standingInput(), &ground);
  EXPECT_TRUE(f.height_from_terrain);
  EXPECT_DOUBLE_EQ(f.p_W.z(), 0.07);
  EXPECT_NEAR(f.p_W.x(), 0.3, 1e-15);
}

TEST(NominalFootholdTest, ConstantVelocityMovesTheFootholdToTheMeanOfBothPredictions) {
  NominalFootholdInput in = standingInput();
  in.v_C_des = Eigen::Vector2d(0.4, -0.1);
  in.v_W_thigh = Eigen::Vector3d(0.4, -0.1, 0.0);  // measured = desired: no feedback
  const auto f = computeNominalFoothold(params(), in, nullptr);
  // eq. (12): ½ (p̂ + v t_lo + p̂ + v t_td) − l_nom e_z
  EXPECT_NEAR(f.p_W.x(), 0.3 + 0.4 * 0.5 * (0.5 + 0.2), 1e-14);
  EXPECT_NEAR(f.p_W.y(), 0.2 - 0.1 * 0.5 * (0.5 + 0.2), 1e-14);
  EXPECT_NEAR(f.p_W_thigh_liftoff.x(), 0.3 + 0.4 * 0.5, 1e-14);
  EXPECT_NEAR(f.p_W_thigh_touchdown.x(), 0.3 + 0.4 * 0.2, 1e-14);
  EXPECT_NEAR(f.e_W.norm(), 0.0, 1e-15);
}

TEST(NominalFootholdTest, VelocityFeedbackStepsIntoTheDisturbance) {
  // A lateral push: the thigh moves at +0.5 m/s in y while standing is commanded. Eq. (4) moves both
  // predictions, hence the foothold, by +k_v · 0.5 in y: the foot steps toward where the body goes.
  NominalFootholdInput in = standingInput();
  in.v_W_thigh = Eigen::Vector3d(0.0, 0.5, -0.3);  // the vertical part of the error is not fed back
  const auto f = computeNominalFoothold(params(), in, nullptr);
  EXPECT_NEAR(f.e_W.y(), 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(f.e_W.z(), 0.0);
  EXPECT_NEAR(f.p_W.y(), 0.2 + 0.1 * 0.5, 1e-15);
  EXPECT_NEAR(f.p_W.x(), 0.3, 1e-15);
  EXPECT_NEAR(f.p_W.z(), 0.54 - 0.52, 1e-15);
  // Slower than commanded (forward 0.3 commanded, 0.1 measured): the foothold moves back by k_v · 0.2.
  in.v_W_thigh = Eigen::Vector3d(0.1, 0.0, 0.0);
  in.v_C_des = Eigen::Vector2d(0.3, 0.0);
  const auto g = computeNominalFoothold(params(), in, nullptr);
  EXPECT_NEAR(g.e_W.x(), -0.2, 1e-15);
  EXPECT_NEAR(g.p_W.x(), 0.3 + 0.3 * 0.35 - 0.1 * 0.2, 1e-14);
}

TEST(NominalFootholdTest, DefaultFootVectorOnASlopeBlendsWorldZAndTheNormal) {
  NominalFootholdInput in = standingInput();
  const double th = 0.2;
  in.n_plane_W = Eigen::Vector3d(-std::sin(th), 0.0, std::cos(th));
  const auto f = computeNominalFoothold(params(), in, nullptr);
  // eq. (3) with κ = 0.5: −0.52 (0.5 e_z + 0.5 n)
  EXPECT_NEAR(f.p_thigh_to_foot.x(), 0.52 * 0.5 * std::sin(th), 1e-15);
  EXPECT_NEAR(f.p_thigh_to_foot.z(), -0.52 * (0.5 + 0.5 * std::cos(th)), 1e-15);
  EXPECT_NEAR(f.p_W.x(), 0.3 + 0.26 * std::sin(th), 1e-15);
}

// downhillWeight(): the clamped cosine between the heading and the fall line (kappaForHeading's weight;
// also torso.torso_plane_swing_blend_downhill_only's).
TEST(NominalFootholdTest, DownhillWeightIsTheClampedCosineBetweenHeadingAndFallLine) {
  const double th = 0.5;
  const Eigen::Vector3d n(std::sin(th), 0.0, std::cos(th));  // falls along +x
  EXPECT_DOUBLE_EQ(perceptive::downhillWeight(n, Eigen::Vector3d::UnitX()), 1.0);
  EXPECT_DOUBLE_EQ(perceptive::downhillWeight(n, -Eigen::Vector3d::UnitX()), 0.0);  // uphill
  EXPECT_NEAR(perceptive::downhillWeight(n, Eigen::Vector3d::UnitY()), 0.0, 1e-15);  // across
  EXPECT_NEAR(perceptive::downhillWeight(n, Eigen::Vector3d(0.5, std::sqrt(3.0) / 2.0, 0.0)), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(perceptive::downhillWeight(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()), 0.0);  // level
}

// downhillSlopeWeight(): downhillWeight() times min(1, sin(slope) / sin(full slope)) (torso.downhill_full_slope_deg:
// the weight of the downhill-only swing blend and damping feed-forward); a full slope <= 0 is no fade.
TEST(NominalFootholdTest, DownhillSlopeWeightFadesInWithTheSlope) {
  const double full = 15.0 * M_PI / 180.0;
  auto falling = [](double th) { return Eigen::Vector3d(std::sin(th), 0.0, std::cos(th)); };  // along +x
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_NEAR(perceptive::downhillSlopeWeight(falling(0.01), x, full), std::sin(0.01) / std::sin(full), 1e-12);
  EXPECT_DOUBLE_EQ(perceptive::downhillWeight(falling(0.01), x), 1.0);  // unfaded: any tilt counts fully
  EXPECT_NEAR(perceptive::downhillSlopeWeight(falling(0.5 * full), x, full), std::sin(0.5 * full) / std::sin(full),
              1e-12);
  EXPECT_DOUBLE_EQ(perceptive::downhillSlopeWeight(falling(full), x, full), 1.0);
  EXPECT_DOUBLE_EQ(perceptive::downhillSlopeWeight(falling(0.5), x, full), 1.0);  // steeper: full
  EXPECT_DOUBLE_EQ(perceptive::downhillSlopeWeight(falling(0.5), -x, full), 0.0);  // uphill
  EXPECT_DOUBLE_EQ(perceptive::downhillSlopeWeight(Eigen::Vector3d::UnitZ(), x, full), 0.0);  // level
  // 60° off the fall line, 7.5°: the cosine 0.5 times the fade
  const Eigen::Vector3d h(0.5, std::sqrt(3.0) / 2.0, 0.0);
  EXPECT_NEAR(perceptive::downhillSlopeWeight(falling(0.5 * full), h, full),
              0.5 * std::sin(0.5 * full) / std::sin(full), 1e-12);
  // the normal's length does not matter; no fade for a full slope of 0
  EXPECT_NEAR(perceptive::downhillSlopeWeight(3.0 * falling(0.5 * full), x, full),
              std::sin(0.5 * full) / std::sin(full), 1e-12);
  EXPECT_DOUBLE_EQ(perceptive::downhillSlopeWeight(falling(0.01), x, 0.0), 1.0);
}

TEST(NominalFootholdTest, APlaneFallingAlongTheHeadingTakesKappaDownhill) {
  // A plane falling along +x by 0.5 rad (the steep stairs, 0.17/0.29, fall by 0.53): n = (sin θ, 0, cos θ).
  NominalFootholdParams p = params();
  p.kappa = 0.3;
  p.kappa_downhill = 0.8;
  NominalFootholdInput in = standingInput();
  const double th = 0.5;
  in.n_plane_W = Eigen::Vector3d(std::sin(th), 0.0, std::cos(th));
  // Heading +x, downhill: κ_down = 0.8, the foot 0.52 · 0.2 · sin θ behind the thigh (κ = 0.3 would put
  // it 0.52 · 0.7 · sin θ = 0.17 m behind: the robot leaning forward down the stairs).
  auto f = computeNominalFoothold(p, in, nullptr);
  EXPECT_NEAR(f.p_thigh_to_foot.x(), -0.52 * 0.2 * std::sin(th), 1e-15);
  EXPECT_NEAR(f.p_thigh_to_foot.z(), -0.52 * (0.8 + 0.2 * std::cos(th)), 1e-15);
  // Heading −x on the same plane, uphill: κ = 0.3, the foot 0.52 · 0.7 · sin θ ahead of the thigh (−x).
  in.R_WC = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f = computeNominalFoothold(p, in, nullptr);
  EXPECT_NEAR(f.p_thigh_to_foot.x(), -0.52 * 0.7 * std::sin(th), 1e-15);
  EXPECT_NEAR(f.p_thigh_to_foot.z(), -0.52 * (0.3 + 0.7 * std::cos(th)), 1e-15);
  // Heading across the slope (+y): neither rises nor falls, κ applies; 60° off the fall line: half way.
  in.R_WC = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f = computeNominalFoothold(p, in, nullptr);
  EXPECT_NEAR(f.p_thigh_to_foot.x(), -0.52 * 0.7 * std::sin(th), 1e-12);
  in.R_WC = Eigen::AngleAxisd(M_PI / 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f = computeNominalFoothold(p, in, nullptr);
  EXPECT_NEAR(f.p_thigh_to_foot.x(), -0.52 * (1.0 - 0.55) * std::sin(th), 1e-12);
  p.kappa_downhill = 1.5;
  EXPECT_THROW(perceptive::validateNominalFootholdParams(p), perceptive::ConfigError);
}

TEST(NominalFootholdTest, UnboundedLiftoffIsClampedToTheMaximumPrediction) {
  NominalFootholdInput in = standingInput();
  in.v_C_des = Eigen::Vector2d(0.3, 0.0);
  in.v_W_thigh = Eigen::Vector3d(0.3, 0.0, 0.0);
  in.t_liftoff_s = std::numeric_limits<double>::infinity();
  const auto f = computeNominalFoothold(params(), in, nullptr);
  ASSERT_TRUE(f.p_W.allFinite());
  EXPECT_NEAR(f.p_W.x(), 0.3 + 0.3 * 0.5 * (1.0 + 0.2), 1e-14);  // max_prediction_s = 1
}

// RK4 of the planar rigid motion: base velocity R_z(ω t) v_W, point offset rotating at ω.
Eigen::Vector3d integrateRigidMotion(const Eigen::Vector3d& p_point, const Eigen::Vector3d& p_base,
                                     const Eigen::Vector3d& v_W, double wz, double T) {
  // State: base position b and offset r. ḃ = R_z(ω t) v_W, ṙ = ω e_z × r.
  Eigen::Matrix<double, 6, 1> x;
  x << p_base, p_point - p_base;
  auto f = [&](double t, const Eigen::Matrix<double, 6, 1>& s) {
    Eigen::Matrix<double, 6, 1> d;
    const double c = std::cos(wz * t), sn = std::sin(wz * t);
    d(0) = c * v_W.x() - sn * v_W.y();
    d(1) = sn * v_W.x() + c * v_W.y();
    d(2) = v_W.z();
    d(3) = -wz * s(4);
    d(4) = wz * s(3);
    d(5) = 0.0;
    return d;
  };
  const int n = 2000;
  const double h = T / n;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const auto k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2), k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x.head<3>() + x.tail<3>();
}

TEST(NominalFootholdTest, TurningPredictionMatchesIntegratedRigidMotion) {
  const Eigen::Vector3d p_point(0.35, 0.2, 0.5), p_base(0.05, -0.02, 0.5);
  const double yaw = 0.7;
  const Eigen::Matrix3d R_WC = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector2d v_C(0.4, 0.15);
  for (double wz : {0.5, -1.3}) {
    for (double T : {0.1, 0.45, 1.0}) {
      const Eigen::Vector3d v_W = R_WC.leftCols<2>() * v_C;
      const Eigen::Vector3d ref = integrateRigidMotion(p_point, p_base, v_W, wz, T);
      const Eigen::Vector3d got = predictThigh(p_point, p_base, R_WC, v_C, wz, T);
      EXPECT_NEAR((got - ref).norm(), 0.0, 1e-12) << "wz " << wz << " T " << T;
    }
  }
  // ω → 0 is continuous with the straight velocity projection of the paper.
  const Eigen::Vector3d straight = p_point + R_WC.leftCols<2>() * v_C * 0.4;
  EXPECT_NEAR((predictThigh(p_point, p_base, R_WC, v_C, 0.0, 0.4) - straight).norm(), 0.0, 1e-15);
  EXPECT_NEAR((predictThigh(p_point, p_base, R_WC, v_C, 1e-10, 0.4) - straight).norm(), 0.0, 1e-10);
  EXPECT_NEAR((predictThigh(p_point, p_base, R_WC, v_C, 1e-6, 0.4) -
               integrateRigidMotion(p_point, p_base, R_WC.leftCols<2>() * v_C, 1e-6, 0.4)).norm(), 0.0, 1e-12);
}

TEST(NominalFootholdTest, DesiredThighVelocityIncludesTheYawRate) {
  const Eigen::Vector3d v = perceptive::desiredPointVelocity(Eigen::Vector3d(0.3, 0.2, 0.5), Eigen::Vector3d::Zero(),
                                                             Eigen::Matrix3d::Identity(), Eigen::Vector2d(0.1, 0.0), 0.5);
  EXPECT_NEAR(v.x(), 0.1 - 0.5 * 0.2, 1e-15);
  EXPECT_NEAR(v.y(), 0.5 * 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(v.z(), 0.0);
}

TEST(NominalFootholdTest, InvalidParametersThrowNamingTheMember) {
  NominalFootholdParams p = params();
  p.kappa = 1.5;
  try {
    perceptive::validateNominalFootholdParams(p);
    FAIL() << "expected ConfigError";
  } catch (const perceptive::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("kappa: expected a number in [0, 1], got 1.5"), std::string::npos) << e.what();
  }
  p = params();
  p.l_nom_m = -0.1;
  EXPECT_THROW(perceptive::validateNominalFootholdParams(p), perceptive::ConfigError);
}

TEST(NominalFootholdTest, DoesNotAllocate) {
  const perceptive::FlatTerrain ground(0.0);
  NominalFootholdInput in = standingInput();
  in.wz_des_radps = 0.4;
  double sum = 0.0;
  {
    perceptive::test::AllocationCounter c;
    for (int k = 0; k < 100; ++k) {
      in.t_touchdown_s = 0.001 * k;
      sum += computeNominalFoothold(params(), in, &ground).p_W.x();
    }
    EXPECT_EQ(c.count(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
