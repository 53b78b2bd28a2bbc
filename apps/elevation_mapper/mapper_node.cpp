#include "mapper_node.hpp"

#include <lcm/lcm.h>
#include <time.h>

#include <cerrno>
#include <chrono>
#include <cmath>

#include "app_util.hpp"
#include "channels.hpp"
#include "lcm_bounds.hpp"

namespace perceptive::app {

namespace {

void onCloudRaw(const lcm::ReceiveBuffer* rbuf, const std::string&, MapperNode* node) {
  node->receiveCloud(rbuf->data, rbuf->data_size);
}
void onStateRaw(const lcm::ReceiveBuffer* rbuf, const std::string&, MapperNode* node) {
  node->receiveState(rbuf->data, rbuf->data_size);
}

Json percentiles(const LatencyHistogram& h) {
  if (h.count() == 0) return Json(nullptr);
  return Json{{"p50", 1e-3 * h.percentile(50.0)}, {"max", 1e-3 * h.max()}};
}

}  // namespace

BodyPoints::BodyPoints(const RobotModel& model) : model_(model), data_(model) {}

const std::array<Eigen::Vector3d, BodyPoints::kCount>& BodyPoints::compute(
    const perceptive_lcm::robot_state_t& s) noexcept {
  for (int i = 0; i < 3; ++i) q_(i) = s.p_WB[i];
  const Eigen::Quaterniond quat = Eigen::Quaterniond(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]).normalized();
  q_(3) = quat.w();
  q_(4) = quat.x();
  q_(5) = quat.y();
  q_(6) = quat.z();
  for (int j = 0; j < static_cast<int>(kNumJoints); ++j) q_(7 + j) = s.q[j];
  forwardKinematics(model_, data_, q_);
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    p_W_[leg] = data_.p_WF[leg];
    p_W_[kNumLegs + leg] = data_.p_WL[bodyIndex(static_cast<Leg>(leg), 2)];  // KFE joint: the knee
  }
  num_capsules_ = 0;
  for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
    const LegGeometry& g = model_.legGeometry(static_cast<Leg>(leg));
    const auto add = [&](std::size_t body, const ShankCapsule* caps, std::size_t n) {
      const Eigen::Matrix3d& R = data_.R_WL[body];
      const Eigen::Vector3d& p = data_.p_WL[body];
      for (std::size_t c = 0; c < n; ++c) capsules_[num_capsules_++] = {p + R * caps[c].a, p + R * caps[c].b, caps[c].radius};
    };
    add(bodyIndex(static_cast<Leg>(leg), 1), g.thigh_capsules.data(), g.num_thigh_capsules);
    add(bodyIndex(static_cast<Leg>(leg), 2), g.shank_capsules.data(), g.num_shank_capsules);
  }
  return p_W_;
}

MapperNode::CloudSlot MapperNode::makeSlot(std::int64_t max_points) {
  CloudSlot slot;
  // Sized (not only reserved): the triple buffer copies the prototype into its slots, and a copy keeps
  // the size. Decoding a smaller cloud shrinks the size, never the capacity.
  slot.cloud.xyz.assign(static_cast<std::size_t>(3 * max_points), 0.0f);
  slot.cloud.num_values = static_cast<std::int32_t>(3 * max_points);
  return slot;
}

MapperNode::MapperNode(lcm::LCM& lcm, const MappingConfig& mapping, const FootholdConfig& foothold,
                       const RobotModel& model, std::int64_t max_points)
    : lcm_(lcm),
      max_points_(max_points),
      mapping_(mapping),
      layers_(mapping_.map(), foothold, mapping.edge_sharpening, mapping.normals),
      center_ahead_m_(mapping.grid.center_ahead_m),
      body_(model),
      clouds_(makeSlot(max_points)) {
  const GridMap& map = mapping_.map();
  source_.elevation = map.layerIndex("elevation_inpainted");
  source_.measured = map.layerIndex(ElevationMapping::kElevation);
  source_.variance = map.layerIndex(ElevationMapping::kVariance);
  source_.score = map.layerIndex("score");
  source_.normal_x = map.layerIndex("normal_x");
  source_.normal_y = map.layerIndex("normal_y");
  source_.normal_z = map.layerIndex("normal_z");
  source_.inpainted_variance_m2 = static_cast<float>(mapping.variance.max_m2);
  gridMapToMessage(map, source_, -1, out_);  // sizes the message once
  out_buffer_.resize(static_cast<std::size_t>(out_.getEncodedSize()));
  (void)perceptive_lcm::point_cloud_t::getHash();  // cached fingerprints, computed now
  (void)perceptive_lcm::robot_state_t::getHash();
  sem_init(&wake_, 0, 0);
}

MapperNode::~MapperNode() {
  stop();
  sem_destroy(&wake_);
}

void MapperNode::start() {
  cloud_sub_ = lcm_.subscribeFunction(lcm_channels::POINT_CLOUD, &onCloudRaw, this);
  state_sub_ = lcm_.subscribeFunction(lcm_channels::ROBOT_STATE, &onStateRaw, this);
  thread_ = std::thread([this] { run(); });
}

void MapperNode::stop() {
  stop_.store(true);
  sem_post(&wake_);
  if (thread_.joinable()) thread_.join();
  if (cloud_sub_ != nullptr) lcm_.unsubscribe(cloud_sub_);
  if (state_sub_ != nullptr) lcm_.unsubscribe(state_sub_);
  cloud_sub_ = state_sub_ = nullptr;
}

void MapperNode::receiveState(const void* data, std::size_t size) noexcept {
  perceptive_lcm::robot_state_t& slot = states_[state_count_ % kStateRing];
  if (state_scratch_.decode(data, 0, static_cast<int>(size)) < 0) return;  // fixed size: no allocation
  slot = state_scratch_;
  ++state_count_;
  states_received_.fetch_add(1, std::memory_order_relaxed);
}

void MapperNode::receiveCloud(const void* data, std::size_t size) noexcept {
  clouds_received_.fetch_add(1, std::memory_order_relaxed);
  if (!fingerprintIs(data, size, perceptive_lcm::point_cloud_t::getHash())) {
    clouds_decode_errors_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  switch (checkPointCloud(data, size, max_points_)) {
    case BoundCheck::kOk:
      break;
    case BoundCheck::kTruncated:
      clouds_decode_errors_.fetch_add(1, std::memory_order_relaxed);
      return;
    case BoundCheck::kOverBound:
      clouds_over_bound_.fetch_add(1, std::memory_order_relaxed);  // dropped before decoding
      return;
  }
  CloudSlot& slot = clouds_.writeSlot();
  // Within the slot's capacity (max_points): no allocation.
  if (slot.cloud.decode(data, 0, static_cast<int>(size)) < 0) {
    clouds_decode_errors_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // The state of the capture time (the simulator publishes it just before the cloud), else the newest
  // older one still in the ring.
  slot.have_state = false;
  const std::size_t n = std::min(state_count_, kStateRing);
  const perceptive_lcm::robot_state_t* best = nullptr;
  for (std::size_t i = 0; i < n; ++i) {
    const perceptive_lcm::robot_state_t& s = states_[(state_count_ - 1 - i) % kStateRing];  // newest first
    if (s.utime <= slot.cloud.utime && (best == nullptr || s.utime > best->utime)) best = &s;
    if (s.utime == slot.cloud.utime) break;
  }
  if (best != nullptr) {
    slot.state = *best;
    slot.have_state = true;
    (best->utime == slot.cloud.utime ? state_exact_ : state_older_).fetch_add(1, std::memory_order_relaxed);
  } else {
    state_none_.fetch_add(1, std::memory_order_relaxed);
  }
  slot.seq = ++cloud_seq_;
  clouds_.publish();
  sem_post(&wake_);  // never blocks
}

bool MapperNode::mapLatest() noexcept {
  if (!clouds_.fetch()) return false;
  const CloudSlot& slot = clouds_.read();
  if (slot.seq > mapped_seq_ + 1) clouds_superseded_.fetch_add(slot.seq - mapped_seq_ - 1, std::memory_order_relaxed);
  mapped_seq_ = slot.seq;
  const perceptive_lcm::point_cloud_t& c = slot.cloud;

  const std::int64_t t0 = monotonicNs();
  PointCloudInput in;
  in.t_s = 1e-6 * static_cast<double>(c.utime);
  in.p_WS = Eigen::Vector3d(c.p_WS[0], c.p_WS[1], c.p_WS[2]);
  in.q_WS = Eigen::Quaterniond(c.quat_WS[0], c.quat_WS[1], c.quat_WS[2], c.quat_WS[3]).normalized();
  in.points_S = c.xyz.data();
  in.num_points = static_cast<std::size_t>(c.num_values / 3);
  if (slot.have_state) {
    const auto& body = body_.compute(slot.state);
    in.p_W_body = body.data();
    in.num_body = body.size();
    in.body_capsules = body_.capsules();
    in.num_body_capsules = body_.numCapsules();
    // Robot-centric, center_ahead_m ahead of the base along its heading.
    const Eigen::Quaterniond q_WB(slot.state.quat_WB[0], slot.state.quat_WB[1], slot.state.quat_WB[2],
                                  slot.state.quat_WB[3]);
    const Eigen::Vector3d x_B = q_WB.normalized() * Eigen::Vector3d::UnitX();
    const Eigen::Vector2d heading = x_B.head<2>().norm() > 1e-6 ? Eigen::Vector2d(x_B.head<2>().normalized())
                                                                 : Eigen::Vector2d(1.0, 0.0);
    mapping_.recenter(Eigen::Vector2d(slot.state.p_WB[0], slot.state.p_WB[1]) + center_ahead_m_ * heading);
  } else {
    mapping_.recenter(in.p_WS.head<2>());
  }
  const ElevationUpdateStats st = mapping_.update(in);
  layers_.compute(mapping_.map());  // in-painting, normals, slope, eq. (5) score
  const std::int64_t t1 = monotonicNs();
  update_us_.add(1e-3 * static_cast<double>(t1 - t0));
  constexpr auto kRelaxed = std::memory_order_relaxed;
  points_received_.fetch_add(st.points, kRelaxed);
  points_used_.fetch_add(st.used, kRelaxed);
  points_body_.fetch_add(st.rejected_body, kRelaxed);
  points_range_.fetch_add(st.rejected_range, kRelaxed);
  points_invalid_.fetch_add(st.rejected_invalid, kRelaxed);
  points_off_map_.fetch_add(st.off_map, kRelaxed);
  // One writer (this thread): load + store is exact.
  drift_offset_abs_max_m_.store(std::max(drift_offset_abs_max_m_.load(kRelaxed), std::abs(st.drift_offset_m)), kRelaxed);
  drift_offset_sum_m_.store(drift_offset_sum_m_.load(kRelaxed) + st.drift_offset_m, kRelaxed);
  drift_correction_sum_m_.store(drift_correction_sum_m_.load(kRelaxed) + st.drift_correction_m, kRelaxed);
  if (st.drift_rejected) drift_rejected_.fetch_add(1, kRelaxed);
  map_updates_.fetch_add(1, kRelaxed);

  gridMapToMessage(mapping_.map(), source_, c.utime, out_);  // same size every time: no allocation
  const int size = out_.encode(out_buffer_.data(), 0, static_cast<int>(out_buffer_.size()));
  if (size < 0 || lcm_publish(lcm_.getUnderlyingLCM(), lcm_channels::ELEVATION_MAP, out_buffer_.data(),
                              static_cast<unsigned int>(size)) != 0) {
    publish_errors_.fetch_add(1, std::memory_order_relaxed);
  } else {
    maps_published_.fetch_add(1, std::memory_order_relaxed);
  }
  cycle_us_.add(1e-3 * static_cast<double>(monotonicNs() - t0));
  return true;
}

void MapperNode::run() {
  while (!stop_.load()) {
    timespec deadline{};
    clock_gettime(CLOCK_REALTIME, &deadline);
    deadline.tv_nsec += 100000000L;  // wake at least every 100 ms to see stop_
    if (deadline.tv_nsec >= 1000000000L) {
      deadline.tv_nsec -= 1000000000L;
      ++deadline.tv_sec;
    }
    if (sem_timedwait(&wake_, &deadline) != 0 && errno != ETIMEDOUT && errno != EINTR) continue;
    while (!stop_.load() && mapLatest()) {
    }
  }
}

MapperCounters MapperNode::counters() const {
  MapperCounters c;
  c.clouds_received = clouds_received_.load();
  c.clouds_over_bound = clouds_over_bound_.load();
  c.clouds_decode_errors = clouds_decode_errors_.load();
  c.clouds_superseded = clouds_superseded_.load();
  c.map_updates = map_updates_.load();
  c.maps_published = maps_published_.load();
  c.publish_errors = publish_errors_.load();
  c.states_received = states_received_.load();
  c.state_exact = state_exact_.load();
  c.state_older = state_older_.load();
  c.state_none = state_none_.load();
  c.drift_offset_abs_max_m = drift_offset_abs_max_m_.load();
  c.drift_offset_sum_m = drift_offset_sum_m_.load();
  c.drift_correction_sum_m = drift_correction_sum_m_.load();
  c.drift_rejected = drift_rejected_.load();
  return c;
}

Json MapperNode::summaryJson() const {
  const MapperCounters c = counters();
  Json j = Json::object();
  j["clouds_received"] = c.clouds_received;
  j["clouds_over_bound"] = c.clouds_over_bound;
  j["clouds_decode_errors"] = c.clouds_decode_errors;
  j["clouds_superseded"] = c.clouds_superseded;
  j["map_updates"] = c.map_updates;
  j["maps_published"] = c.maps_published;
  j["publish_errors"] = c.publish_errors;
  j["states_received"] = c.states_received;
  j["cloud_state"] = {{"exact", c.state_exact}, {"older", c.state_older}, {"none", c.state_none}};
  j["max_point_cloud_points"] = max_points_;
  j["map_update_ms"] = percentiles(update_us_);
  j["map_cycle_ms"] = percentiles(cycle_us_);
  j["points"] = {{"received", points_received_.load()},       {"used", points_used_.load()},
                 {"rejected_body", points_body_.load()},       {"rejected_range", points_range_.load()},
                 {"rejected_invalid", points_invalid_.load()}, {"off_map", points_off_map_.load()}};
  j["drift"] = {{"offset_abs_max_m", c.drift_offset_abs_max_m},
                {"offset_mean_m", c.map_updates > 0 ? Json(c.drift_offset_sum_m / static_cast<double>(c.map_updates))
                                                    : Json(nullptr)},
                {"correction_sum_m", c.drift_correction_sum_m},
                {"rejected", c.drift_rejected}};
  const GridMap& m = mapping_.map();
  j["grid"] = {{"rows", m.sizeX()}, {"cols", m.sizeY()}, {"resolution_m", m.resolution()}};
  return j;
}

}  // namespace perceptive::app
