#include "video_recorder.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "perceptive/common/errors.hpp"

namespace perceptive::sim {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string eglError(const char* what) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

// Leg colours (RGBA): LF red, RF green, LH blue, RH yellow.
constexpr float kLegRgba[4][4] = {{0.9f, 0.15f, 0.15f, 1.0f}, {0.15f, 0.8f, 0.2f, 1.0f},
                                  {0.2f, 0.35f, 0.95f, 1.0f}, {0.95f, 0.85f, 0.1f, 1.0f}};

}  // namespace

// What one frame shows: the state and the debug inputs at its time.
struct VideoRecorder::Snapshot {
  std::int64_t frame = 0;  // index: t >= frame / fps
  double time = 0.0;
  std::vector<double> qpos, qvel;
  bool have_footholds = false;
  perceptive_lcm::footholds_t footholds{};
  bool have_map = false;
  perceptive_lcm::elevation_map_t map{};
  void take(const mjData& d, const mjModel& m, const DebugInputs& debug) {
    time = d.time;
    qpos.assign(d.qpos, d.qpos + m.nq);  // sized once: no allocation after the first frame
    qvel.assign(d.qvel, d.qvel + m.nv);
    have_footholds = debug.footholds != nullptr;
    if (have_footholds) footholds = *debug.footholds;
    // A map is copied only when a newer one arrived (same size: no allocation).
    if (debug.map != nullptr && (!have_map || debug.map->utime != map.utime)) map = *debug.map;
    have_map = debug.map != nullptr;
  }
};

struct VideoRecorder::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjModel* m = nullptr;  // own copy: offscreen buffer of the video's size
  mjData* d = nullptr;
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  bool gl_made = false;
  cv::VideoWriter writer;
  std::vector<unsigned char> rgb;
  cv::Mat bgr;
  int base_body = -1;
  bool have_lookat = false;
  double lookat[3] = {0, 0, 0};
  std::int64_t frames_written = 0;
  VideoStats stats;

  // Real time: the render thread and the snapshot it renders (filled by the physics thread).
  bool threaded = false;
  std::thread thread;
  std::mutex mutex;
  std::condition_variable cv;
  bool pending = false, busy = false, quit = false;
  Snapshot slot;      // guarded by mutex
  Snapshot working;   // the render thread's copy
  std::string setup_error;
  bool setup_done = false;

  Impl() {
    mjv_defaultScene(&scn);
    mjr_defaultContext(&con);
  }
  // Frees the GL objects; on the thread whose context is current.
  void releaseGl() {
    if (gl_made) mjr_freeContext(&con);
    gl_made = false;
    // The EGL display and context are left to the process exit: eglTerminate unloads Mesa's driver,
    // whose few small allocations LeakSanitizer then reports as leaks without symbols (ASan CI).
    if (display != EGL_NO_DISPLAY) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  ~Impl() {
    mjv_freeScene(&scn);
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
  void setup(const mjModel& model, const SceneIndex& index, const VideoConfig& config);
  void render(const Snapshot& snap, const VideoConfig& config);
  void run(const mjModel& model, const SceneIndex& index, const VideoConfig& config);

  void initEgl() {
    // Mesa's surfaceless platform: no display server, no GPU (llvmpipe).
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) {
      throw std::runtime_error("video: eglGetPlatformDisplayEXT is not available (libEGL without "
                               "EGL_EXT_platform_base?)");
    }
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) throw std::runtime_error("video: " + eglError("eglGetPlatformDisplayEXT(surfaceless)"));
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
      display = EGL_NO_DISPLAY;
      throw std::runtime_error("video: " + eglError("eglInitialize") +
                               ": no usable GL driver (install libegl-mesa0 and libgl1-mesa-dri: ./setup.sh)");
    }
    // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which the surfaceless platform has no config for.
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                              EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    if (eglChooseConfig(display, attribs, &cfg, 1, &n) != EGL_TRUE || n < 1) {
      throw std::runtime_error("video: " + eglError("eglChooseConfig (pbuffer, RGBA8, depth 24, desktop OpenGL)") + ", " + std::to_string(n) + " configs");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw std::runtime_error("video: " + eglError("eglBindAPI(EGL_OPENGL_API)"));
    context = eglCreateContext(display, cfg, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) throw std::runtime_error("video: " + eglError("eglCreateContext"));
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
      throw std::runtime_error("video: " + eglError("eglMakeCurrent(EGL_NO_SURFACE)"));
    }
  }
};

void VideoRecorder::Impl::setup(const mjModel& model, const SceneIndex& index, const VideoConfig& config) {
  mjv_defaultOption(&opt);
  mjv_defaultFreeCamera(&model, &cam);
  base_body = index.base_body;
  initEgl();
  m = mj_copyModel(nullptr, &model);
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, config.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, config.height);
  m->vis.quality.offsamples = 0;
  // A brighter headlight than MuJoCo's default (ambient 0.1, diffuse 0.4): with shadows off, the
  // step edges and the robot's dark legs stay readable.
  for (int k = 0; k < 3; ++k) {
    m->vis.headlight.ambient[k] = 0.3f;
    m->vis.headlight.diffuse[k] = 0.6f;
  }
  d = mj_makeData(m);
  // Room for the model's geoms plus the markers (a 1.6 m map at 0.035 m: 46 x 46 cells).
  mjv_makeScene(m, &scn, m->ngeom + 4096);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  gl_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (con.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("video: the MuJoCo offscreen buffer is not available");
  // Cheap settings (notes: 7-11 ms a 640x480 frame instead of 70-80 ms with shadows and reflections).
  scn.flags[mjRND_SHADOW] = 0;
  scn.flags[mjRND_REFLECTION] = 0;
  cam.type = mjCAMERA_FREE;
  cam.azimuth = config.azimuth_deg;
  cam.elevation = config.elevation_deg;
  cam.distance = config.distance_m;
  rgb.resize(static_cast<std::size_t>(3 * config.width * config.height));

  const cv::Size size(config.width, config.height);
  for (const char* code : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
    if (writer.open(config.path, cv::CAP_FFMPEG, fourcc, config.fps, size, true) && writer.isOpened()) {
      stats.fourcc = code;
      break;
    }
  }
  if (!writer.isOpened()) {
    throw std::runtime_error("video: cv::VideoWriter cannot open '" + config.path +
                             "' with 'avc1' or 'mp4v' (OpenCV's FFmpeg backend)");
  }
}

void VideoRecorder::Impl::render(const Snapshot& snap, const VideoConfig& config) {
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = snap.qpos[static_cast<std::size_t>(i)];
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = snap.qvel[static_cast<std::size_t>(i)];
  d->time = snap.time;
  mj_kinematics(m, d);

  // Chase camera: the look-at point follows the base, low-pass filtered so the gait's sway does not
  // shake the picture (time constant ~0.3 s at 30 fps).
  const double* p_B = d->xpos + 3 * base_body;
  const double target[3] = {p_B[0], p_B[1], p_B[2] - 0.15};
  const double alpha = have_lookat ? std::min(1.0, 1.0 / (0.3 * config.fps)) : 1.0;
  for (int k = 0; k < 3; ++k) lookat[k] += alpha * (target[k] - lookat[k]);
  have_lookat = true;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = lookat[k];

  mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
  const auto addGeom = [&](int type, const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) {
    if (scn.ngeom >= scn.maxgeom) return;
    mjvGeom* g = scn.geoms + scn.ngeom;
    mjv_initGeom(g, type, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
    ++scn.ngeom;
  };
  if (config.map && snap.have_map) {
    // A flat box every second cell in both directions (a quarter of the cells: rendering ~2000 boxes
    // took ~100 ms a frame on llvmpipe) at the cell's height, coloured by the foothold score (green 0 ..
    // red 1).
    const perceptive_lcm::elevation_map_t& map = snap.map;
    const double res = map.resolution_m;
    const mjtNum size[3] = {0.9 * res, 0.9 * res, 0.004};
    for (int row = 0; row < map.rows; row += 2) {
      for (int col = 0; col < map.cols; col += 2) {
        const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(map.cols) + col;
        if (i >= map.elevation.size() || !std::isfinite(map.elevation[i])) continue;
        const double s = std::clamp(static_cast<double>(map.score[i]), 0.0, 1.0);
        const mjtNum pos[3] = {map.center_x_W + res * (row + 0.5 - 0.5 * (map.rows - 1)),
                               map.center_y_W + res * (col + 0.5 - 0.5 * (map.cols - 1)), map.elevation[i] + 0.006};
        const float rgba[4] = {static_cast<float>(0.1 + 0.9 * s), static_cast<float>(0.9 - 0.8 * s), 0.15f, 0.5f};
        addGeom(mjGEOM_BOX, size, pos, rgba);
      }
    }
  }
  if (config.footholds && snap.have_footholds) {
    // Footholds in use: spheres of the leg's colour (opaque when the search chose them, pale when the
    // nominal foothold is used); nominal footholds: small grey spheres.
    const perceptive_lcm::footholds_t& f = snap.footholds;
    for (int leg = 0; leg < 4; ++leg) {
      const mjtNum big[3] = {0.03, 0.03, 0.03}, small[3] = {0.015, 0.015, 0.015};
      float rgba[4] = {kLegRgba[leg][0], kLegRgba[leg][1], kLegRgba[leg][2], f.valid[leg] ? 0.95f : 0.45f};
      addGeom(mjGEOM_SPHERE, big, f.p_WF_optimal[leg], rgba);
      const float grey[4] = {0.6f, 0.6f, 0.6f, 0.8f};
      addGeom(mjGEOM_SPHERE, small, f.p_WF_nominal[leg], grey);
    }
  }
  const mjrRect viewport{0, 0, config.width, config.height};
  mjr_render(viewport, &scn, &con);
  char label[64];
  std::snprintf(label, sizeof label, "t = %.2f s", snap.time);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label, nullptr, &con);
  mjr_readPixels(rgb.data(), nullptr, viewport, &con);
  const double render_ms = msSince(t0);

  const Clock::time_point t1 = Clock::now();
  const cv::Mat rgb_mat(config.height, config.width, CV_8UC3, rgb.data());
  cv::cvtColor(rgb_mat, bgr, cv::COLOR_RGB2BGR);
  cv::flip(bgr, bgr, 0);  // glReadPixels rows are bottom-up
  // Frames skipped in real time (the thread was still busy) repeat this one: the file keeps its timeline.
  const std::int64_t copies = std::max<std::int64_t>(1, snap.frame + 1 - frames_written);
  for (std::int64_t c = 0; c < copies; ++c) writer.write(bgr);
  frames_written += copies;
  const double encode_ms = msSince(t1);

  const double n = static_cast<double>(++stats.frames_rendered);
  stats.frames = static_cast<int>(frames_written);
  stats.render_ms_mean += (render_ms - stats.render_ms_mean) / n;
  stats.render_ms_max = std::max(stats.render_ms_max, render_ms);
  stats.encode_ms_mean += (encode_ms - stats.encode_ms_mean) / n;
}

void VideoRecorder::Impl::run(const mjModel& model, const SceneIndex& index, const VideoConfig& config) {
  // The render thread owns the GL context (EGL contexts are current per thread). Lowest CPU weight, as
  // the camera worker: on a busy machine a frame is repeated rather than a physics period late.
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
  sched_param idle{};
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);  // below nice 19 where permitted; threads it starts inherit it
  try {
    setup(model, index, config);
  } catch (const std::exception& e) {
    setup_error = e.what();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    setup_done = true;
  }
  cv.notify_all();
  if (!setup_error.empty()) {
    releaseGl();
    return;
  }
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [this] { return pending || quit; });
      if (quit && !pending) break;
      std::swap(working, slot);
      pending = false;
      busy = true;
    }
    render(working, config);
    std::lock_guard<std::mutex> lock(mutex);
    busy = false;
  }
  releaseGl();
}

VideoRecorder::VideoRecorder(const mjModel& model, const SceneIndex& index, const VideoConfig& config, bool threaded)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (config.width < 16 || config.height < 16 || config.width % 2 != 0 || config.height % 2 != 0) {
    throw ConfigError("video: size: expected even width and height >= 16 px, got " + std::to_string(config.width) +
                      "x" + std::to_string(config.height));
  }
  if (!(config.fps > 0.0 && config.fps <= 400.0)) {
    throw ConfigError("video: fps: expected a value in (0, 400], got " + std::to_string(config.fps));
  }
  Impl& r = *impl_;
  r.threaded = threaded;
  if (!threaded) {
    try {
      r.setup(model, index, config);
    } catch (...) {
      r.releaseGl();
      throw;
    }
    return;
  }
  r.thread = std::thread([this, &model, &index] { impl_->run(model, index, config_); });
  std::unique_lock<std::mutex> lock(r.mutex);
  r.cv.wait(lock, [&r] { return r.setup_done; });
  if (!r.setup_error.empty()) {
    lock.unlock();
    r.thread.join();
    throw std::runtime_error(r.setup_error);
  }
}

VideoRecorder::~VideoRecorder() { close(); }

void VideoRecorder::close() {
  if (!impl_) return;
  Impl& r = *impl_;
  if (r.thread.joinable()) {
    {
      std::lock_guard<std::mutex> lock(r.mutex);
      r.quit = true;
    }
    r.cv.notify_all();
    r.thread.join();  // renders a pending frame first
    // Frames due after the last one rendered repeat it, so the file lasts as long as the trial.
    if (r.writer.isOpened() && !r.bgr.empty()) {
      for (; r.frames_written < next_; ++r.frames_written) r.writer.write(r.bgr);
      r.stats.frames = static_cast<int>(r.frames_written);
    }
  } else if (!r.threaded) {
    r.releaseGl();
  }
  if (r.writer.isOpened()) r.writer.release();
}

const VideoStats& VideoRecorder::stats() const {
  impl_->stats.frames_skipped = skipped_;
  return impl_->stats;
}

void VideoRecorder::onState(const SimCore& core, const DebugInputs& debug) {
  if (core.time() + 1e-9 < static_cast<double>(next_) / config_.fps) return;
  const std::int64_t frame = next_++;
  Impl& r = *impl_;
  if (!r.threaded) {
    if (!r.writer.isOpened()) return;
    r.working.frame = frame;
    r.working.take(core.data(), core.model(), debug);
    r.render(r.working, config_);
    return;
  }
  // Real time: hand a snapshot to the render thread unless it is still busy (then the frame is skipped
  // and the next rendered frame is repeated in its place).
  std::unique_lock<std::mutex> lock(r.mutex, std::try_to_lock);
  if (!lock.owns_lock() || r.pending || r.busy || r.quit) {
    ++skipped_;
    return;
  }
  r.slot.frame = frame;
  r.slot.take(core.data(), core.model(), debug);
  r.pending = true;
  lock.unlock();
  r.cv.notify_one();
}

app::Json videoJson(const VideoConfig& c, const VideoStats& s) {
  return {{"path", c.path},           {"frames", s.frames},
          {"width", c.width},         {"height", c.height},
          {"fps", c.fps},             {"fourcc", s.fourcc},
          {"render_ms_mean", s.render_ms_mean}, {"render_ms_max", s.render_ms_max},
          {"encode_ms_mean", s.encode_ms_mean}, {"frames_rendered", s.frames_rendered},
          {"frames_skipped", s.frames_skipped}};
}

}  // namespace perceptive::sim
