#include "trial_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "perceptive/common/errors.hpp"
#include "scene.hpp"

namespace perceptive::sim {

TrialRecorder::TrialRecorder(double rate_hz, double expected_duration_s) : rate_hz_(rate_hz) {
  if (!(rate_hz > 0.0)) throw ConfigError("trial recorder: rate_hz: expected > 0, got " + std::to_string(rate_hz));
  samples_.reserve(static_cast<std::size_t>(std::max(0.0, expected_duration_s) * rate_hz + 2.0));
}

void TrialRecorder::onState(const SimCore& core, const DebugInputs& /*debug*/) {
  if (core.time() + 1e-9 < static_cast<double>(next_) / rate_hz_) return;
  ++next_;
  TrialSample s;
  s.t_s = core.time();
  s.p_WB = core.basePosition();
  s.v_WB = Eigen::Map<const Eigen::Vector3d>(core.data().qvel);  // free joint: linear velocity in W
  s.p_WF = core.footPositions();
  s.contact = core.footContacts();
  samples_.push_back(s);
}

std::vector<ProfilePoint> TrialRecorder::terrainProfile(const SimCore& core, double step_m, double margin_m) const {
  std::vector<ProfilePoint> out;
  if (samples_.empty() || !(step_m > 0.0)) return out;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, z_top = -x_min;
  for (const TrialSample& s : samples_) {
    x_min = std::min(x_min, s.p_WB.x());
    x_max = std::max(x_max, s.p_WB.x());
    z_top = std::max(z_top, s.p_WB.z());
    for (const Eigen::Vector3d& f : s.p_WF) {
      x_min = std::min(x_min, f.x());
      x_max = std::max(x_max, f.x());
    }
  }
  x_min -= margin_m;
  x_max += margin_m;
  // Samples sorted by x, to find the base y nearest in x.
  std::vector<std::pair<double, double>> xy;
  xy.reserve(samples_.size());
  for (const TrialSample& s : samples_) xy.emplace_back(s.p_WB.x(), s.p_WB.y());
  std::sort(xy.begin(), xy.end());
  const int n = static_cast<int>(std::floor((x_max - x_min) / step_m)) + 1;
  out.reserve(static_cast<std::size_t>(n));
  const double vec[3] = {0.0, 0.0, -1.0};
  for (int i = 0; i < n; ++i) {
    ProfilePoint p;
    p.x = x_min + step_m * i;
    auto it = std::lower_bound(xy.begin(), xy.end(), std::make_pair(p.x, -std::numeric_limits<double>::infinity()));
    if (it == xy.end()) --it;
    if (it != xy.begin() && std::abs(std::prev(it)->first - p.x) < std::abs(it->first - p.x)) --it;
    p.y = it->second;
    const double from[3] = {p.x, p.y, z_top + 2.0};
    const double t = castRay(core.model(), core.data(), core.index().terrain_collision_geoms, from, vec);
    p.z = t >= 0.0 ? from[2] - t : std::numeric_limits<double>::quiet_NaN();
    out.push_back(p);
  }
  return out;
}

app::Json TrialRecorder::toJson(const SimCore& core) const {
  using app::Json;
  const auto vec = [](const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); };
  Json t = Json::array(), p_WB = Json::array(), v_WB = Json::array(), p_WF = Json::array(), contact = Json::array();
  for (const TrialSample& s : samples_) {
    t.push_back(s.t_s);
    p_WB.push_back(vec(s.p_WB));
    v_WB.push_back(vec(s.v_WB));
    Json feet = Json::array(), c = Json::array();
    for (std::size_t i = 0; i < 4; ++i) {
      feet.push_back(vec(s.p_WF[i]));
      c.push_back(s.contact[i]);
    }
    p_WF.push_back(std::move(feet));
    contact.push_back(std::move(c));
  }
  Json px = Json::array(), py = Json::array(), pz = Json::array();
  for (const ProfilePoint& p : terrainProfile(core)) {
    px.push_back(p.x);
    py.push_back(p.y);
    pz.push_back(std::isfinite(p.z) ? Json(p.z) : Json(nullptr));
  }
  Json j = Json::object();
  j["rate_hz"] = rate_hz_;
  j["legs"] = Json::array({"LF", "RF", "LH", "RH"});
  j["t_s"] = std::move(t);
  j["p_WB"] = std::move(p_WB);
  j["v_WB"] = std::move(v_WB);
  j["p_WF"] = std::move(p_WF);
  j["contact"] = std::move(contact);
  j["terrain_profile"] = {{"x", std::move(px)}, {"y", std::move(py)}, {"z", std::move(pz)}};
  return j;
}

}  // namespace perceptive::sim
