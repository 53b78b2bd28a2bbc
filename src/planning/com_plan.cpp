#include "perceptive/planning/com_plan.hpp"

#include <algorithm>

namespace perceptive {

void ComPlan::reset(double t_start_s, const ComHeightModel& height) noexcept {
  num_phases_ = 0;
  t_start_s_ = t_start_s;
  t_end_s_ = t_start_s;
  height_ = height;
}

bool ComPlan::appendPhase(double duration_s, const Coefficients& coefficients) noexcept {
  if (num_phases_ >= kMaxPhases) return false;
  Phase& phase = phases_[num_phases_++];
  phase.t_start_s = t_end_s_;
  phase.duration_s = duration_s;
  phase.coefficients = coefficients;
  t_end_s_ += duration_s;
  return true;
}

std::size_t ComPlan::phaseAt(double t_s) const noexcept {
  std::size_t k = 0;
  while (k + 1 < num_phases_ && t_s >= phases_[k + 1].t_start_s) ++k;
  return k;
}

ComSample ComPlan::evaluate(double t_s) const noexcept {
  ComSample s;
  if (num_phases_ == 0) return s;
  const double t = std::clamp(t_s, t_start_s_, t_end_s_);
  const Phase& phase = phases_[phaseAt(t)];
  const double tau = std::clamp(t - phase.t_start_s, 0.0, phase.duration_s);
  // Basis tau^j and its first two derivatives.
  Eigen::Matrix<double, 6, 1> b0, b1, b2;
  double pw = 1.0;  // tau^j
  std::array<double, 6> powers{};
  for (int j = 0; j < 6; ++j) {
    powers[j] = pw;
    pw *= tau;
  }
  for (int j = 0; j < 6; ++j) {
    b0(j) = powers[j];
    b1(j) = j >= 1 ? j * powers[j - 1] : 0.0;
    b2(j) = j >= 2 ? j * (j - 1) * powers[j - 2] : 0.0;
  }
  const Coefficients& c = phase.coefficients;
  s.p_W.head<2>() = c.transpose() * b0;
  s.v_W.head<2>() = c.transpose() * b1;
  s.a_W.head<2>() = c.transpose() * b2;
  // z = a x + b y + c + h and its time derivatives (the plane is fixed over the horizon).
  s.p_W.z() = height_.a * s.p_W.x() + height_.b * s.p_W.y() + height_.c + height_.height_m;
  s.v_W.z() = height_.a * s.v_W.x() + height_.b * s.v_W.y();
  s.a_W.z() = height_.a * s.a_W.x() + height_.b * s.a_W.y();
  return s;
}

}  // namespace perceptive
