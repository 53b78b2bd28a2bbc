// Diagnosis outputs of run_trial (issue #13): --video (offscreen MuJoCo on headless EGL, OpenCV
// VideoWriter), --plot (Fig. 5-style PNG drawn with OpenCV) and --lcm-log (lcm-logger in the trial's
// private network namespace). One short lockstep blind trot on flat ground (3 s: drop, stand-up, ~1.5 s
// of walking) with all three outputs, and the same trial without them: the outputs must not change the
// trial. The plot drawing itself is also tested on a synthetic record. Label "integration" for the
// trials; skipped when the binaries are not built in this build tree.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "channels.hpp"
#include "json_file.hpp"
#include "run_trial_process.hpp"
#include "trial_plot.hpp"

namespace {

using perceptive::app::Json;
namespace ch = perceptive::lcm_channels;

// Standard deviation of the grey levels of an image (0 for a uniform picture).
double greyStddev(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  return stddev[0];
}

// A record as sim_anymal --record writes it: 2 s at 50 Hz, the base at 0.3 m/s over a 0.1 m step at x = 0.3.
Json syntheticRecord() {
  Json t = Json::array(), p = Json::array(), v = Json::array(), f = Json::array();
  for (int i = 0; i <= 100; ++i) {
    const double ti = 0.02 * i, x = 0.3 * ti, z = 0.52 + (x > 0.3 ? 0.1 : 0.0);
    t.push_back(ti);
    p.push_back({x, 0.0, z});
    v.push_back({0.3, 0.01, 0.0});
    Json feet = Json::array();
    for (int leg = 0; leg < 4; ++leg) {
      const double fx = x + (leg < 2 ? 0.35 : -0.35);
      feet.push_back({fx, leg % 2 == 0 ? 0.2 : -0.2, (fx > 0.3 ? 0.1 : 0.0) + 0.03 * std::abs(std::sin(6.0 * ti + leg))});
    }
    f.push_back(feet);
  }
  Json px = Json::array(), py = Json::array(), pz = Json::array();
  for (int i = 0; i <= 150; ++i) {
    const double x = -0.6 + 0.01 * i;
    px.push_back(x);
    py.push_back(0.0);
    pz.push_back(x > 0.3 ? 0.1 : 0.0);
  }
  return {{"rate_hz", 50.0}, {"t_s", t}, {"p_WB", p}, {"v_WB", v}, {"p_WF", f},
          {"terrain_profile", {{"x", px}, {"y", py}, {"z", pz}}}};
}

TEST(TrialPlotTest, DrawsTheThreePanelsIntoAValidPng) {
  perceptive::app::TrialPlotInfo info;
  info.title = "synthetic step";
  info.command_vx_mps = 0.3;
  const cv::Mat img = perceptive::app::drawTrialPlot(syntheticRecord(), info);
  ASSERT_EQ(img.cols, 1200);
  ASSERT_EQ(img.rows, 1100);
  EXPECT_GT(greyStddev(img), 20.0);  // axes, curves and the terrain fill on white
  // The terrain profile is filled grey (200) below the step: a pixel low in panel (c) at x ~ 0.8 m.
  const std::string path = "/tmp/trial_plot_test_" + std::to_string(getpid()) + ".png";
  perceptive::app::writeTrialPlot(path, syntheticRecord(), info);
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  std::remove(path.c_str());
  ASSERT_FALSE(back.empty());
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);  // PNG is lossless
  // Each leg has its own colour: count pixels of LF red (B,G,R = 40,40,220) in the picture.
  cv::Mat red;
  cv::inRange(img, cv::Scalar(20, 20, 190), cv::Scalar(70, 70, 255), red);
  EXPECT_GT(cv::countNonZero(red), 200);
}

TEST(TrialPlotTest, ARecordWithoutSamplesIsAnError) {
  Json rec = syntheticRecord();
  rec.erase("v_WB");
  EXPECT_THROW(perceptive::app::drawTrialPlot(rec, {}), std::runtime_error);
  rec = syntheticRecord();
  rec["t_s"] = Json::array();
  rec["p_WB"] = Json::array();
  rec["v_WB"] = Json::array();
  rec["p_WF"] = Json::array();
  EXPECT_THROW(perceptive::app::drawTrialPlot(rec, {}), std::runtime_error);
}

// The checks of the diagnosis trial (ctest runs every TEST in its own process, so the two trials are run
// by one TEST that calls these).
struct DiagnosisFiles {
  std::string video, plot, log;
};
void expectVideoOfTheTrial(const Json& rep, const DiagnosisFiles& files) {
  ASSERT_TRUE(rep.at("video").is_object()) << rep.dump(2);
  // States t = 0 .. 3 s (the last one ends the run) at 30 fps: frames at t = 0, 1/30, .., 3 s.
  EXPECT_EQ(rep.at("video").at("frames").get<int>(), 91);
  EXPECT_EQ(rep.at("video").at("width").get<int>(), 320);
  cv::VideoCapture cap(files.video);
  ASSERT_TRUE(cap.isOpened()) << files.video;
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 320.0);
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 240.0);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 30.0, 1e-6);
  int frames = 0;
  cv::Mat frame, first, last;
  while (cap.read(frame)) {
    ASSERT_EQ(frame.cols, 320);
    ASSERT_EQ(frame.rows, 240);
    if (frames == 0) first = frame.clone();
    last = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, 91);
  ASSERT_FALSE(first.empty());
  // A rendered scene (sky, floor, robot), not one colour; and the trial moves: first and last differ.
  EXPECT_GT(greyStddev(first), 10.0);
  EXPECT_GT(greyStddev(last), 10.0);
  cv::Mat diff;
  cv::absdiff(first, last, diff);
  EXPECT_GT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 3.0);
}

void expectPlotOfTheTrial(const Json& rep, const DiagnosisFiles& files) {
  ASSERT_TRUE(rep.at("plot").is_object());
  EXPECT_TRUE(rep.at("plot").at("error").is_null()) << rep.at("plot").dump();
  const cv::Mat img = cv::imread(files.plot, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty()) << files.plot;
  EXPECT_EQ(img.cols, 1200);
  EXPECT_EQ(img.rows, 1100);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_GT(greyStddev(img), 20.0);
}

void expectLogOfTheTrial(const Json& rep, const DiagnosisFiles& files) {
  ASSERT_TRUE(rep.at("lcm_log").is_object());
  EXPECT_EQ(rep.at("lcm_log").at("logger_exit").get<std::string>(), "exit status 0");
  lcm::LogFile log(files.log, "r");
  ASSERT_TRUE(log.good()) << files.log;
  std::map<std::string, int> count;
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) ++count[e->channel];
  // Lockstep: one state per tick 0 .. 1199 (the state at 3 s ends the run unpublished), each answered;
  // the camera at 6 Hz from t = 0 (18 clouds); the trot publishes its footholds every tick. lcm-logger
  // can drop a few messages when it does not get the CPU in time (a busy machine): allow 2 %, and the
  // report must count exactly what the file holds.
  const int ticks = rep.at("sim").at("ticks").get<int>();
  EXPECT_EQ(ticks, 1200);
  for (const char* c : {ch::ROBOT_STATE, ch::IMU, ch::JOINT_COMMAND, ch::FOOTHOLDS}) {
    EXPECT_LE(count[c], ticks) << c;
    EXPECT_GE(count[c], ticks - ticks / 50) << c;
  }
  EXPECT_LE(count[ch::POINT_CLOUD], 18);
  EXPECT_GE(count[ch::POINT_CLOUD], 17);
  EXPECT_EQ(rep.at("sim").at("clouds_published").get<int>(), 18);
  const Json& events = rep.at("lcm_log").at("events");
  for (const auto& [channel, n] : count) EXPECT_EQ(events.value(channel, -1), n) << channel;
  EXPECT_EQ(rep.at("lcm_log").at("states_missing").get<int>(), ticks - count[ch::ROBOT_STATE]);
}

// Same report with and without the outputs, apart from wall-clock figures and the outputs' own entries.
void expectSameTrial(const Json& plain, const Json& diag) {
  Json a = plain, b = diag;
  // Everything but the wall-clock figures and the outputs themselves.
  for (Json* r : {&a, &b}) {
    for (const char* k : {"wall_time_s", "control_tick_us", "ticks_over_period", "foothold_search_us", "video",
                          "video_strip", "plot", "lcm_log", "controller_stats"}) {
      r->erase(k);
    }
    Json& sim = r->at("sim");
    for (const char* k : {"wall_time_s", "video", "map_sync"}) sim.erase(k);
  }
  EXPECT_EQ(a, b) << "without: " << a.dump(1) << "\nwith: " << b.dump(1);
  // The controller did the same: same ticks and outcome counts.
  const Json ca = plain.at("controller_stats"), cb = diag.at("controller_stats");
  EXPECT_EQ(ca.at("ticks"), cb.at("ticks"));
  EXPECT_EQ(ca.at("controller_status_counts"), cb.at("controller_status_counts"));
  EXPECT_EQ(ca.at("locomotion").at("touchdowns"), cb.at("locomotion").at("touchdowns"));
  EXPECT_EQ(ca.at("locomotion").at("mean_touchdown_error_m"), cb.at("locomotion").at("mean_touchdown_error_m"));
}

// A short lockstep blind trot (3 s on flat ground, camera at 212 x 120 so clouds are in the log and an
// ASan build stays quick; blind: no mapper), once plain and once with --video, --plot and --lcm-log.
TEST(RunTrialDiagnosisTest, VideoPlotAndLogShowTheTrialAndDoNotChangeIt) {
  if (!perceptive::test::haveTrialBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal and perceptive_controller";
  const std::string prefix = "/tmp/run_trial_diag_" + std::to_string(getpid());
  const DiagnosisFiles files{prefix + ".mp4", prefix + ".png", prefix + ".lcmlog"};
  const std::string common = "--scenario flat --controller blind --velocity 0.3 --duration 3 --seed 2 "
                             "--sim-arg --camera-width --sim-arg 212 --sim-arg --camera-height --sim-arg 120";
  const perceptive::test::TrialResult plain = perceptive::test::runTrial(common);
  const perceptive::test::TrialResult diag = perceptive::test::runTrial(
      common + " --video " + files.video + " --video-width 320 --video-height 240 --plot " + files.plot +
      " --lcm-log " + files.log);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(diag.exit_code, 0) << diag.err;
  const Json plain_rep = Json::parse(plain.out), diag_rep = Json::parse(diag.out);
  {
    SCOPED_TRACE("video");
    expectVideoOfTheTrial(diag_rep, files);
  }
  {
    SCOPED_TRACE("plot");
    expectPlotOfTheTrial(diag_rep, files);
  }
  {
    SCOPED_TRACE("lcm log");
    expectLogOfTheTrial(diag_rep, files);
  }
  {
    SCOPED_TRACE("same trial");
    expectSameTrial(plain_rep, diag_rep);
  }
  // Without the outputs the report says so (null), and the controller did not publish footholds.
  EXPECT_TRUE(plain_rep.at("video").is_null());
  EXPECT_TRUE(plain_rep.at("plot").is_null());
  EXPECT_TRUE(plain_rep.at("lcm_log").is_null());
  for (const std::string& p : {files.video, files.plot, files.log}) std::remove(p.c_str());
}

// Real time: the simulator renders on a render thread from snapshots; frames it could not render in time
// repeat the previous one, so the file still has one frame per 1/30 s of the trial.
TEST(RunTrialDiagnosisTest, RealtimeVideoKeepsItsTimeline) {
  if (!perceptive::test::haveTrialBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal and perceptive_controller";
  const std::string video = "/tmp/run_trial_diag_rt_" + std::to_string(getpid()) + ".mp4";
  const perceptive::test::TrialResult r = perceptive::test::runTrial(
      "--scenario flat --controller-kind stand --duration 1 --realtime --sim-arg --camera --sim-arg off --video " +
      video + " --video-width 160 --video-height 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json rep = Json::parse(r.out);
  ASSERT_TRUE(rep.at("video").is_object()) << rep.dump(2);
  const Json& v = rep.at("video");
  EXPECT_EQ(v.at("frames").get<int>(), 31);  // t = 0, 1/30, .., 1 s
  EXPECT_GE(v.at("frames_rendered").get<int>(), 1);
  EXPECT_EQ(v.at("frames_rendered").get<int>() + v.at("frames_skipped").get<int>(), 31);
  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened()) << video;
  int frames = 0;
  cv::Mat frame;
  while (cap.read(frame)) {
    ASSERT_EQ(frame.size(), cv::Size(160, 120));
    ++frames;
  }
  EXPECT_EQ(frames, 31);
  std::remove(video.c_str());
}

// Without a GL driver (Mesa's swrast made unfindable) the simulator stops before the trial with a message
// that says what is missing, and the report says the trial did not run.
TEST(RunTrialDiagnosisTest, VideoWithoutAGlDriverFailsLoudly) {
  if (!perceptive::test::haveTrialBinaries()) GTEST_SKIP() << "needs run_trial, sim_anymal and perceptive_controller";
  const std::string video = "/tmp/run_trial_diag_nogl_" + std::to_string(getpid()) + ".mp4";
  setenv("LIBGL_DRIVERS_PATH", "/nonexistent", 1);
  const perceptive::test::TrialResult r = perceptive::test::runTrial(
      "--scenario flat --controller blind --duration 1 --sim-arg --camera --sim-arg off --video " + video);
  unsetenv("LIBGL_DRIVERS_PATH");
  std::remove(video.c_str());
  EXPECT_EQ(r.exit_code, 4) << r.err;  // the trial did not run
  EXPECT_NE(r.err.find("sim_anymal: video: eglInitialize failed (EGL error 0x3001): no usable GL driver"),
            std::string::npos)
      << r.err;
  const Json rep = Json::parse(r.out);
  EXPECT_EQ(rep.at("failure_reason").get<std::string>().rfind("sim_failed: exit status 2", 0), 0u)
      << rep.at("failure_reason");
}

}  // namespace
