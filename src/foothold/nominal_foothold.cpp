#include "perceptive/foothold/nominal_foothold.hpp"

#include <cmath>
#include <sstream>

#include "perceptive/common/errors.hpp"

namespace perceptive {

NominalFootholdParams makeNominalFootholdParams(const TorsoConfig& torso) {
  NominalFootholdParams p;
  p.l_nom_m = torso.l_nom_m;
  p.kappa = torso.kappa;
  p.kappa_downhill = torso.kappa_downhill;
  p.k_v_s = torso.k_v;
  return p;
}

void validateNominalFootholdParams(const NominalFootholdParams& params) {
  auto fail = [](const char* name, const char* expected, double found) {
    std::ostringstream os;
    os << "NominalFootholdParams." << name << ": expected " << expected << ", got " << found;
    throw ConfigError(os.str());
  };
  if (!(std::isfinite(params.l_nom_m) && params.l_nom_m > 0.0)) fail("l_nom_m", "a finite number > 0", params.l_nom_m);
  if (!(params.kappa >= 0.0 && params.kappa <= 1.0)) fail("kappa", "a number in [0, 1]", params.kappa);
  if (!(params.kappa_downhill >= 0.0 && params.kappa_downhill <= 1.0)) {
    fail("kappa_downhill", "a number in [0, 1]", params.kappa_downhill);
  }
  if (!(std::isfinite(params.k_v_s) && params.k_v_s >= 0.0)) fail("k_v_s", "a finite number >= 0", params.k_v_s);
  if (!(std::isfinite(params.max_prediction_s) && params.max_prediction_s > 0.0)) {
    fail("max_prediction_s", "a finite number > 0", params.max_prediction_s);
  }
}

Eigen::Vector3d predictThigh(const Eigen::Vector3d& p_W_point, const Eigen::Vector3d& p_W_base,
                             const Eigen::Matrix3d& R_WC, const Eigen::Vector2d& v_C_des,
                             double wz_des_radps, double t_s) {
  const Eigen::Vector3d v_W = R_WC.leftCols<2>() * v_C_des;
  const Eigen::Vector3d r = p_W_point - p_W_base;
  const double phi = wz_des_radps * t_s;
  const double s = std::sin(phi), c = std::cos(phi);
  // ∫_0^t Rz(ω τ) dτ on the horizontal components: [[S, −K], [K, S]] with S = sin(φ)/ω, K = (1 − cos φ)/ω.
  double S = t_s, K = 0.0;
  if (std::abs(phi) >= 1e-9) {
    const double sh = std::sin(0.5 * phi);
    S = s / wz_des_radps;
    K = 2.0 * sh * sh / wz_des_radps;  // (1 − cos φ)/ω without the cancellation of 1 − cos φ
  } else {
    K = 0.5 * wz_des_radps * t_s * t_s;  // first-order term of (1 − cos φ)/ω
  }
  Eigen::Vector3d p = p_W_base;
  p.x() += S * v_W.x() - K * v_W.y() + c * r.x() - s * r.y();
  p.y() += K * v_W.x() + S * v_W.y() + s * r.x() + c * r.y();
  p.z() += v_W.z() * t_s + r.z();
  return p;
}

Eigen::Vector3d desiredPointVelocity(const Eigen::Vector3d& p_W_point, const Eigen::Vector3d& p_W_base,
                                     const Eigen::Matrix3d& R_WC, const Eigen::Vector2d& v_C_des,
                                     double wz_des_radps) {
  const Eigen::Vector3d r = p_W_point - p_W_base;
  Eigen::Vector3d v = R_WC.leftCols<2>() * v_C_des;
  v.x() -= wz_des_radps * r.y();
  v.y() += wz_des_radps * r.x();
  return v;
}

NominalFoothold computeNominalFoothold(const NominalFootholdParams& params, const NominalFootholdInput& in,
                                       const Terrain* terrain) {
  NominalFoothold out;
  const double t_lo = std::fmin(std::fmax(in.t_liftoff_s, 0.0), params.max_prediction_s);
  const double t_td = std::fmin(std::fmax(in.t_touchdown_s, 0.0), params.max_prediction_s);
  // Eq. (4): thigh velocity error, horizontal part only.
  out.v_W_thigh_measured = in.v_W_thigh;
  out.v_W_thigh_desired = desiredPointVelocity(in.p_W_thigh, in.p_W_base, in.R_WC, in.v_C_des, in.wz_des_radps);
  Eigen::Vector3d e = out.v_W_thigh_measured - out.v_W_thigh_desired;
  e.z() = 0.0;
  out.e_W = e;
  // Sec. IV-A prediction with eq. (1) times, then eq. (4).
  out.p_W_thigh_liftoff_predicted = predictThigh(in.p_W_thigh, in.p_W_base, in.R_WC, in.v_C_des, in.wz_des_radps, t_lo);
  out.p_W_thigh_touchdown_predicted =
      predictThigh(in.p_W_thigh, in.p_W_base, in.R_WC, in.v_C_des, in.wz_des_radps, t_td);
  out.p_W_thigh_liftoff = out.p_W_thigh_liftoff_predicted + params.k_v_s * e;
  out.p_W_thigh_touchdown = out.p_W_thigh_touchdown_predicted + params.k_v_s * e;
  const double kappa = kappaForHeading(params.kappa, params.kappa_downhill, in.n_plane_W, in.R_WC.col(0));
  out.p_thigh_to_foot = defaultFootVector(params.l_nom_m, kappa, in.n_plane_W);  // eq. (3)
  out.p_W = 0.5 * (out.p_W_thigh_liftoff + out.p_W_thigh_touchdown) + out.p_thigh_to_foot;  // eq. (12)
  if (terrain != nullptr) {
    const Eigen::Vector2d xy = out.p_W.head<2>();
    if (xy.allFinite() && terrain->isValid(xy)) {
      const double h = terrain->height(xy);
      if (std::isfinite(h)) {
        out.p_W.z() = h;
        out.height_from_terrain = true;
      }
    }
  }
  return out;
}

}  // namespace perceptive
