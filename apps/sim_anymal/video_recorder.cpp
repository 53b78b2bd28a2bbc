#include "video_recorder.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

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

  ~Impl() {
    if (gl_made) mjr_freeContext(&con);
    mjv_freeScene(&scn);
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
    // The EGL display and context are left to the process exit: eglTerminate unloads Mesa's driver,
    // whose few small allocations LeakSanitizer then reports as leaks without symbols (ASan CI).
    if (display != EGL_NO_DISPLAY) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }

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

VideoRecorder::VideoRecorder(const mjModel& model, const SceneIndex& index, const VideoConfig& config)
    : config_(config), impl_(std::make_unique<Impl>()) {
  if (config.width < 16 || config.height < 16 || config.width % 2 != 0 || config.height % 2 != 0) {
    throw ConfigError("video: size: expected even width and height >= 16 px, got " + std::to_string(config.width) +
                      "x" + std::to_string(config.height));
  }
  if (!(config.fps > 0.0 && config.fps <= 400.0)) {
    throw ConfigError("video: fps: expected a value in (0, 400], got " + std::to_string(config.fps));
  }
  Impl& r = *impl_;
  mjv_defaultScene(&r.scn);
  mjr_defaultContext(&r.con);
  mjv_defaultOption(&r.opt);
  mjv_defaultFreeCamera(&model, &r.cam);
  r.base_body = index.base_body;
  r.initEgl();
  r.m = mj_copyModel(nullptr, &model);
  r.m->vis.global.offwidth = std::max(r.m->vis.global.offwidth, config.width);
  r.m->vis.global.offheight = std::max(r.m->vis.global.offheight, config.height);
  r.m->vis.quality.offsamples = 0;
  // A brighter headlight than MuJoCo's default (ambient 0.1, diffuse 0.4): with shadows off, the
  // step edges and the robot's dark legs stay readable.
  for (int k = 0; k < 3; ++k) {
    r.m->vis.headlight.ambient[k] = 0.3f;
    r.m->vis.headlight.diffuse[k] = 0.6f;
  }
  r.d = mj_makeData(r.m);
  // Room for the model's geoms plus the markers (a 1.6 m map at 0.035 m: 46 x 46 cells).
  mjv_makeScene(r.m, &r.scn, r.m->ngeom + 4096);
  mjr_makeContext(r.m, &r.con, mjFONTSCALE_100);
  r.gl_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("video: the MuJoCo offscreen buffer is not available");
  // Cheap settings (notes: 7-11 ms a 640x480 frame instead of 70-80 ms with shadows and reflections).
  r.scn.flags[mjRND_SHADOW] = 0;
  r.scn.flags[mjRND_REFLECTION] = 0;
  r.cam.type = mjCAMERA_FREE;
  r.cam.azimuth = config.azimuth_deg;
  r.cam.elevation = config.elevation_deg;
  r.cam.distance = config.distance_m;
  r.rgb.resize(static_cast<std::size_t>(3 * config.width * config.height));

  const cv::Size size(config.width, config.height);
  for (const char* code : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
    if (r.writer.open(config.path, cv::CAP_FFMPEG, fourcc, config.fps, size, true) && r.writer.isOpened()) {
      stats_.fourcc = code;
      break;
    }
  }
  if (!r.writer.isOpened()) {
    throw std::runtime_error("video: cv::VideoWriter cannot open '" + config.path +
                             "' with 'avc1' or 'mp4v' (OpenCV's FFmpeg backend)");
  }
}

VideoRecorder::~VideoRecorder() { close(); }

void VideoRecorder::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

void VideoRecorder::onState(const SimCore& core, const DebugInputs& debug) {
  if (core.time() + 1e-9 < static_cast<double>(next_) / config_.fps) return;
  ++next_;
  Impl& r = *impl_;
  if (!r.writer.isOpened()) return;
  const Clock::time_point t0 = Clock::now();
  const mjData& src = core.data();
  for (int i = 0; i < r.m->nq; ++i) r.d->qpos[i] = src.qpos[i];
  for (int i = 0; i < r.m->nv; ++i) r.d->qvel[i] = src.qvel[i];
  r.d->time = src.time;
  mj_kinematics(r.m, r.d);

  // Chase camera: the look-at point follows the base, low-pass filtered so the gait's sway does not
  // shake the picture (time constant ~0.3 s at 30 fps).
  const double* p_B = r.d->xpos + 3 * r.base_body;
  const double target[3] = {p_B[0], p_B[1], p_B[2] - 0.15};
  const double alpha = r.have_lookat ? std::min(1.0, 1.0 / (0.3 * config_.fps)) : 1.0;
  for (int k = 0; k < 3; ++k) r.lookat[k] += alpha * (target[k] - r.lookat[k]);
  r.have_lookat = true;
  for (int k = 0; k < 3; ++k) r.cam.lookat[k] = r.lookat[k];

  mjv_updateScene(r.m, r.d, &r.opt, nullptr, &r.cam, mjCAT_ALL, &r.scn);
  const auto addGeom = [&](int type, const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) {
    if (r.scn.ngeom >= r.scn.maxgeom) return;
    mjvGeom* g = r.scn.geoms + r.scn.ngeom;
    mjv_initGeom(g, type, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
    ++r.scn.ngeom;
  };
  if (config_.map && debug.map != nullptr) {
    // A flat box every second cell in both directions (a quarter of the cells: rendering ~2000 boxes
    // took ~100 ms a frame on llvmpipe) at the cell's height, coloured by the foothold score (green 0 ..
    // red 1).
    const perceptive_lcm::elevation_map_t& map = *debug.map;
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
  if (config_.footholds && debug.footholds != nullptr) {
    // Footholds in use: spheres of the leg's colour (opaque when the search chose them, pale when the
    // nominal foothold is used); nominal footholds: small grey spheres.
    const perceptive_lcm::footholds_t& f = *debug.footholds;
    for (int leg = 0; leg < 4; ++leg) {
      const mjtNum big[3] = {0.03, 0.03, 0.03}, small[3] = {0.015, 0.015, 0.015};
      float rgba[4] = {kLegRgba[leg][0], kLegRgba[leg][1], kLegRgba[leg][2], f.valid[leg] ? 0.95f : 0.45f};
      addGeom(mjGEOM_SPHERE, big, f.p_WF_optimal[leg], rgba);
      const float grey[4] = {0.6f, 0.6f, 0.6f, 0.8f};
      addGeom(mjGEOM_SPHERE, small, f.p_WF_nominal[leg], grey);
    }
  }
  const mjrRect viewport{0, 0, config_.width, config_.height};
  mjr_render(viewport, &r.scn, &r.con);
  char label[64];
  std::snprintf(label, sizeof label, "t = %.2f s", src.time);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label, nullptr, &r.con);
  mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.con);
  const double render_ms = msSince(t0);

  const Clock::time_point t1 = Clock::now();
  const cv::Mat rgb(config_.height, config_.width, CV_8UC3, r.rgb.data());
  cv::cvtColor(rgb, r.bgr, cv::COLOR_RGB2BGR);
  cv::flip(r.bgr, r.bgr, 0);  // glReadPixels rows are bottom-up
  r.writer.write(r.bgr);
  const double encode_ms = msSince(t1);

  const double n = static_cast<double>(++stats_.frames);
  stats_.render_ms_mean += (render_ms - stats_.render_ms_mean) / n;
  stats_.render_ms_max = std::max(stats_.render_ms_max, render_ms);
  stats_.encode_ms_mean += (encode_ms - stats_.encode_ms_mean) / n;
}

app::Json videoJson(const VideoConfig& c, const VideoStats& s) {
  return {{"path", c.path},           {"frames", s.frames},
          {"width", c.width},         {"height", c.height},
          {"fps", c.fps},             {"fourcc", s.fourcc},
          {"render_ms_mean", s.render_ms_mean}, {"render_ms_max", s.render_ms_max},
          {"encode_ms_mean", s.encode_ms_mean}};
}

}  // namespace perceptive::sim
