// libperceptive example: one four-leg foothold search (Jenelten et al. 2020, Sec. IV) on a map read from a
// 16-bit PNG height image, as a controller that links the installed library would run it.
//
//   foothold_search_example <heights.png> [resolution_m=0.035] [metres_per_unit=0.001] [foothold.yaml]
//
// Image layout: column c is x = (c + 0.5) r, row r counts down from the top, y = (rows - 1 - row + 0.5) r,
// pixel value v is the height v * metres_per_unit; 0xFFFF marks an unknown cell. The robot stands at the
// map's centre facing +x and trots at 0.3 m/s; every leg swings with its previous foothold 12 cm ahead.
// Prints per leg the status, the foothold, its distance from the nominal, the weighted cost of each
// objective, the cells visited and pruned, and the median time of the search over 1000 calls.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <perceptive/config/foothold_config.hpp>
#include <perceptive/foothold/foothold_optimizer.hpp>
#include <perceptive/map/terrain_layers.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <heights.png> [resolution_m] [metres_per_unit] [foothold.yaml]\n", argv[0]);
    return 2;
  }
  const double res = argc > 2 ? std::atof(argv[2]) : 0.035;
  const double scale = argc > 3 ? std::atof(argv[3]) : 0.001;
  const cv::Mat img = cv::imread(argv[1], cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (img.empty() || img.type() != CV_16UC1 || !(res > 0.0)) {
    std::fprintf(stderr, "%s: not a 16-bit grayscale PNG (or bad resolution)\n", argv[1]);
    return 1;
  }
  perceptive::FootholdConfig fc;  // the library's defaults, or a config file of the layout of config/foothold.yaml
  if (argc > 4) fc = perceptive::loadFootholdConfig(argv[4]);
  // This example has no leg model: the constraints that need one (reachability, the shank clearance of
  // the shipped config, checked with RobotModel::legGeometry's collision capsules) are switched off.
  fc.constraints.reachability = false;
  fc.constraints.shank_clearance = false;

  // The map: one cell per pixel, its lower corner at the origin.
  const Eigen::Vector2d center(0.5 * img.cols * res, 0.5 * img.rows * res);
  perceptive::GridMap map(img.cols * res, img.rows * res, res, {"elevation"}, center);
  const int e = map.layerIndex("elevation");
  for (int row = 0; row < img.rows; ++row) {
    for (int col = 0; col < img.cols; ++col) {
      const std::uint16_t v = img.at<std::uint16_t>(row, col);
      const Eigen::Vector2d p((col + 0.5) * res, (img.rows - 1 - row + 0.5) * res);
      perceptive::GridIndex i;
      if (map.index(p, i)) map.at(e, i) = v == 0xFFFF ? NAN : static_cast<float>(v * scale);
    }
  }
  perceptive::TerrainLayers layers(map, fc);  // in-painting, normals, slope, foothold score (eq. (5))
  layers.compute(map);

  // The query: what a controller knows at this tick (world frame).
  perceptive::FootholdOptimizerParams params;
  params.foothold = fc;
  const perceptive::FootholdOptimizer optimizer(params, res);
  perceptive::FootholdQuery q;
  const double sx[4] = {0.35, 0.35, -0.35, -0.35}, sy[4] = {0.2, -0.2, 0.2, -0.2}, vx = 0.3;
  for (std::size_t i = 0; i < perceptive::kNumLegs; ++i) {
    perceptive::FootholdLegQuery& l = q.legs[i];
    const Eigen::Vector2d xy = center + Eigen::Vector2d(sx[i], sy[i]);
    const double ground = map.isValid(xy) ? map.height(xy) : 0.0;
    l.search = true;
    l.swinging = true;
    l.p_thigh_touchdown = Eigen::Vector3d(xy.x() + vx * 0.2, xy.y(), ground + 0.55);
    l.p_thigh_liftoff = Eigen::Vector3d(xy.x() + vx * 0.6, xy.y(), ground + 0.55);
    l.v_thigh_measured = Eigen::Vector3d(vx, 0.0, 0.0);
    l.v_thigh_desired = Eigen::Vector3d(vx, 0.0, 0.0);
    l.p_stance = Eigen::Vector3d(xy.x(), xy.y(), ground);
    l.has_previous = true;
    l.p_previous = Eigen::Vector3d(xy.x() + 0.12, xy.y(), ground);
    q.p_feet_measured[i] = l.p_stance;
  }

  perceptive::FootholdSearchResult r;
  std::vector<double> us;
  for (int k = 0; k < 1000; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    optimizer.search(q, map, r);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());

  const char* names[4] = {"LF", "RF", "LH", "RH"};
  std::printf("leg status            x       y       z   |p-p_nom|  dlc    score  push   support prev   ext    total  visited pruned\n");
  for (std::size_t i = 0; i < perceptive::kNumLegs; ++i) {
    const perceptive::FootholdLegResult& l = r.legs[i];
    const perceptive::FootholdCost& c = l.cost;
    std::printf("%-3s %-16s %7.3f %7.3f %7.3f %8.3f  %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %6.3f %7u %6u\n", names[i],
                perceptive::footholdStatusName(l.status), l.p.x(), l.p.y(), l.p.z(), (l.p - l.p_nom).head<2>().norm(),
                c.default_leg_configuration, c.foothold_score, c.push_over, c.support_area, c.previous_foothold,
                c.leg_over_extension, c.total(), l.cells_visited, l.cells_pruned);
  }
  std::printf("search (four legs): median %.2f us over %zu calls\n", us[us.size() / 2], us.size());
  return 0;
}
