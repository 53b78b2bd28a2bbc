// Tests of the map pictures (apps/map_render/render.hpp) and of the map_render tool:
//  - a synthetic map with known heights: the picture has the documented size, a cell of height h shows
//    the colour map's entry round(255 (h − lo) / (hi − lo)) (checked against cv::applyColorMap of that
//    level, and the ends of the range), unknown cells are grey, the colour bar shows the same colour at
//    the row of h, footholds are drawn where they are;
//  - the score picture uses the fixed range [0, 1]; the normal picture encodes (0, 0, 1) as (128, 128, 255);
//  - the executable, run on the staircase scenario in-process (no LCM), writes three decodable PNGs of
//    the expected size and exits 0; a bad option exits 2, an unknown scenario 3 with a message;
//  - the map file (map_file.hpp): write → read gives the same geometry and every value bit for bit (NaN
//    kept), malformed files fail naming the file and key; the tool renders a saved map.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "map_file.hpp"
#include "perceptive/common/errors.hpp"
#include "render.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::maptool;
namespace fs = std::filesystem;

const std::string kTool = std::string(PERCEPTIVE_BINARY_DIR) + "/apps/map_render/map_render";
const std::string kRepo = PERCEPTIVE_SOURCE_DIR;

cv::Vec3b tableEntry(int level, int colormap) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(level)), out;
  cv::applyColorMap(one, out, colormap);
  return out.at<cv::Vec3b>(0, 0);
}

// 10 × 6 cells of 0.1 m: height 0.1 · ix (0 … 0.9 m), cell (3, 2) unknown.
GridMap rampMap() {
  GridMap m(1.0, 0.6, 0.1, {"elevation", "score", "normal_x", "normal_y", "normal_z"}, Eigen::Vector2d(2.0, 1.0));
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) {
      m.at(0, {ix, iy}) = 0.1f * static_cast<float>(ix);
      m.at(1, {ix, iy}) = 0.25f;
      m.at(2, {ix, iy}) = 0.0f;
      m.at(3, {ix, iy}) = 0.0f;
      m.at(4, {ix, iy}) = 1.0f;
    }
  }
  m.at(0, {3, 2}) = std::nanf("");
  return m;
}

TEST(MapRender, ElevationColoursFollowTheColourMapAndTheBar) {
  const GridMap m = rampMap();
  RenderOptions o;
  o.px_per_cell = 10;
  o.footholds_W = {Eigen::Vector2d(2.05, 1.05)};  // centre of cell (5, 3)
  RenderLayout L;
  const cv::Mat img = renderLayer(m, LayerKind::kElevation, o, "elevation", &L);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 10 * 10 + 106);
  EXPECT_EQ(img.rows, 6 * 10 + 80);
  EXPECT_NEAR(L.lo, 0.0, 1e-7);
  EXPECT_NEAR(L.hi, 0.9, 1e-6);
  // Known heights → table entries: ix = 0 → level 0, ix = 9 → 255, ix = 4 (0.4 m) → round(255 · 4/9) = 113.
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({0, 0})), tableEntry(0, cv::COLORMAP_VIRIDIS));
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({9, 5})), tableEntry(255, cv::COLORMAP_VIRIDIS));
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({4, 1})), tableEntry(113, cv::COLORMAP_VIRIDIS));
  EXPECT_EQ(colourOf(0.4, 0.0, 0.9, cv::COLORMAP_VIRIDIS), tableEntry(113, cv::COLORMAP_VIRIDIS));
  // World y up: cell (4, 0) is in the bottom row of the panel.
  EXPECT_EQ(L.cellCentre({4, 0}).y, L.panel.y + L.panel.height - 5);
  // Unknown cell: grey.
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({3, 2})), cv::Vec3b(150, 150, 150));
  // The bar at the row of 0.4 m shows (about) the same colour: its rows are quantised to the bar height.
  const cv::Vec3b bar = img.at<cv::Vec3b>(L.barRow(0.4), L.bar.x + L.bar.width / 2);
  const cv::Vec3b cell = tableEntry(113, cv::COLORMAP_VIRIDIS);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(bar[c], cell[c], 6) << c;
  // The foothold: a white ring around a black dot at the cell centre.
  const cv::Point f = L.pixelOf(m, Eigen::Vector2d(2.05, 1.05));
  EXPECT_EQ(f, L.cellCentre({5, 3}));
  EXPECT_EQ(img.at<cv::Vec3b>(f), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(f + cv::Point(15, 0)), cv::Vec3b(255, 255, 255));  // ring radius 15 px
}

TEST(MapRender, FixedRangeClampsAndScoreUsesZeroToOne) {
  const GridMap m = rampMap();
  RenderOptions o;
  o.px_per_cell = 4;
  o.fixed_range = true;
  o.range_lo = 0.2;
  o.range_hi = 0.6;
  RenderLayout L;
  const cv::Mat img = renderLayer(m, LayerKind::kElevation, o, "elevation", &L);
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({0, 0})), tableEntry(0, cv::COLORMAP_VIRIDIS));    // 0 < lo
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({9, 0})), tableEntry(255, cv::COLORMAP_VIRIDIS));  // 0.9 > hi
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentre({4, 0})), tableEntry(128, cv::COLORMAP_VIRIDIS));  // 0.4: middle
  const cv::Mat score = renderLayer(m, LayerKind::kScore, o, "elevation", &L);
  EXPECT_EQ(L.lo, 0.0);
  EXPECT_EQ(L.hi, 1.0);
  EXPECT_EQ(score.at<cv::Vec3b>(L.cellCentre({3, 2})), tableEntry(64, cv::COLORMAP_TURBO));  // 0.25 → 63.75
  const cv::Mat normal = renderLayer(m, LayerKind::kNormal, o, "elevation", &L);
  EXPECT_EQ(normal.at<cv::Vec3b>(L.cellCentre({1, 1})), cv::Vec3b(255, 128, 128));  // BGR of (0, 0, 1)
  EXPECT_EQ(normal.size(), img.size());
  EXPECT_THROW(renderLayer(GridMap(1.0, 1.0, 0.1, {"elevation"}), LayerKind::kScore, o), std::invalid_argument);
}

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("map_render_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void writeText(const std::string& path, const std::string& text) {
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

TEST(MapFile, RoundTripKeepsGeometryAndEveryValue) {
  GridMap m = rampMap();
  m.moveTo(Eigen::Vector2d(-3.27, 5.1));  // a corner far from the origin, storage rotated
  for (int iy = 0; iy < m.sizeY(); ++iy) {
    for (int ix = 0; ix < m.sizeX(); ++ix) m.at(0, {ix, iy}) = 0.123456789f * static_cast<float>(ix - 2 * iy);
  }
  m.at(0, {1, 4}) = std::nanf("");
  const std::string p = tempPath("roundtrip.json");
  writeMapFile(p, m);
  const GridMap r = readMapFile(p);
  std::remove(p.c_str());
  EXPECT_EQ(r.sizeX(), m.sizeX());
  EXPECT_EQ(r.sizeY(), m.sizeY());
  EXPECT_EQ(r.resolution(), m.resolution());
  EXPECT_EQ(r.cornerCellX(), m.cornerCellX());
  EXPECT_EQ(r.cornerCellY(), m.cornerCellY());
  ASSERT_EQ(r.layerNames(), m.layerNames());
  int compared = 0;
  for (int l = 0; l < static_cast<int>(m.layerNames().size()); ++l) {
    for (int iy = 0; iy < m.sizeY(); ++iy) {
      for (int ix = 0; ix < m.sizeX(); ++ix) {
        const float a = m.at(l, {ix, iy}), b = r.at(l, {ix, iy});
        if (std::isnan(a)) {
          EXPECT_TRUE(std::isnan(b));
        } else {
          EXPECT_EQ(a, b) << l << " " << ix << " " << iy;  // bit for bit
        }
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 5 * 60);
  EXPECT_TRUE(std::isnan(r.at(0, {1, 4})));
}

std::string mapFileError(const std::string& text) {
  const std::string p = tempPath("bad.json");
  writeText(p, text);
  std::string msg;
  try {
    readMapFile(p);
  } catch (const ConfigError& e) {
    msg = e.what();
  }
  std::remove(p.c_str());
  const std::size_t colon = msg.find(": ");
  return colon == std::string::npos ? "(no error: " + msg + ")" : msg.substr(colon + 2);
}

TEST(MapFile, MalformedFilesNameTheKey) {
  const std::string head = R"({"format": "perceptive_grid_map", "version": 1, "resolution_m": 0.1, "size": [2, 1], )";
  EXPECT_EQ(mapFileError(head + R"("corner_cell": [0, 0], "layers": {"elevation": [0.1, null]}})"), "(no error: )");
  EXPECT_EQ(mapFileError(head + R"("corner_cell": [0, 0], "layers": {"elevation": [0.1]}})"),
            "key 'layers.elevation': expected 2 values (2 x 1), got an array of 1");
  EXPECT_EQ(mapFileError(head + R"("corner_cell": [0, 0], "layers": {"elevation": [0.1, "x"]}})"),
            "key 'layers.elevation[1]': expected a number or null, got the string \"x\"");
  EXPECT_EQ(mapFileError(head + R"("layers": {"elevation": [0.1, 0.2]}})"),
            "key 'corner_cell': expected a value, got none (missing)");
  EXPECT_EQ(mapFileError(head + R"("corner_cell": [0, 0], "layers": {}, "colour": 1})"),
            "key 'colour': expected no such key (allowed: format, version, resolution_m, size, corner_cell, layers), got it");
  EXPECT_EQ(mapFileError(R"({"format": "grid", "version": 1})"),
            "key 'format': expected \"perceptive_grid_map\", got the string \"grid\"");
  EXPECT_EQ(mapFileError(R"({"format": "perceptive_grid_map", "version": 1, "resolution_m": 0.1, "size": [0, 1], "corner_cell": [0, 0], "layers": {}})"),
            "key 'size': expected two integers >= 1, got [0,1]");
}

int run(const std::string& args, std::string* output = nullptr) {
  const std::string log = (fs::temp_directory_path() / ("map_render_test_" + std::to_string(::getpid()) + ".log")).string();
  const int status = std::system((kTool + " " + args + " > " + log + " 2>&1").c_str());
  if (output != nullptr) {
    FILE* f = std::fopen(log.c_str(), "r");
    char buf[4096];
    std::size_t n = f ? std::fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[n] = 0;
    if (f) std::fclose(f);
    *output = buf;
  }
  std::remove(log.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(MapRender, ToolWritesThreeDecodablePngsOfTheStaircase) {
  const fs::path dir = fs::temp_directory_path() / ("map_render_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string prefix = (dir / "stairs").string();
  std::string out;
  ASSERT_EQ(run("--repo " + kRepo + " --scenario staircase --pose 0,0,0 --frames 2 --px-per-cell 6 "
                "--footholds '1.1,0.1;1.4,-0.1' --out " + prefix, &out), 0) << out;
  EXPECT_NE(out.find("elevation vs true heights"), std::string::npos) << out;
  // The 1.6 m map of 0.035 m cells: 46 × 46 cells of 6 px.
  for (const char* name : {"elevation", "score", "normal"}) {
    const cv::Mat img = cv::imread(prefix + "_" + name + ".png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.type(), CV_8UC3) << name;
    EXPECT_EQ(img.cols, 46 * 6 + 106) << name;
    EXPECT_EQ(img.rows, 46 * 6 + 80) << name;
  }
  // A saved map renders again to pictures of the same size.
  ASSERT_EQ(run("--repo " + kRepo + " --scenario step_up --frames 1 --px-per-cell 5 --save-map " + prefix +
                ".json --out " + prefix, &out), 0) << out;
  ASSERT_EQ(run("--repo " + kRepo + " --map " + prefix + ".json --px-per-cell 5 --out " + prefix + "_again", &out), 0) << out;
  const cv::Mat first = cv::imread(prefix + "_elevation.png"), again = cv::imread(prefix + "_again_elevation.png");
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again.size(), first.size());
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0.0);  // the same map, the same picture
  fs::remove_all(dir);
  EXPECT_EQ(run("--repo " + kRepo + " --scenario staircase --frames 0 --out " + prefix), 2);
  EXPECT_EQ(run("--repo " + kRepo + " --out " + prefix), 2);  // neither --scenario nor --map
  EXPECT_EQ(run("--repo " + kRepo + " --scenario nowhere --out " + prefix, &out), 3);
  EXPECT_NE(out.find("no scenario 'nowhere'"), std::string::npos) << out;
}

}  // namespace
