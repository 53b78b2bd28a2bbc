#include "plots.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace perceptive::app {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(220, 220, 220), kOurs(200, 120, 40),
    kEmpty(235, 235, 235);
constexpr int kRowH = 26, kTop = 70, kLeft = 300, kBarW = 500, kRight = 260;

// BGR colours of the cause categories: goal green, then a fixed palette in order of first use.
cv::Scalar categoryColour(const std::string& category, const std::vector<std::string>& order) {
  if (category == "goal") return cv::Scalar(60, 170, 60);
  static const cv::Scalar palette[] = {cv::Scalar(40, 40, 210),  cv::Scalar(0, 140, 240),   cv::Scalar(170, 60, 150),
                                       cv::Scalar(200, 150, 40), cv::Scalar(90, 90, 90),    cv::Scalar(30, 200, 220),
                                       cv::Scalar(140, 90, 40),  cv::Scalar(180, 180, 250), cv::Scalar(60, 110, 0)};
  const auto it = std::find(order.begin(), order.end(), category);
  const std::size_t k = static_cast<std::size_t>(it - order.begin());
  return palette[k % (sizeof palette / sizeof palette[0])];
}

cv::Mat canvas(const Campaign& campaign, const std::string& title) {
  const int rows = static_cast<int>(campaign.cells.size());
  cv::Mat img(kTop + rows * kRowH + 40, kLeft + kBarW + kRight, CV_8UC3, kWhite);
  cv::putText(img, title, {10, 28}, kFont, 0.7, kBlack, 2, cv::LINE_AA);
  return img;
}

void rowLabel(cv::Mat& img, int row, const std::string& text) {
  const int y = kTop + row * kRowH;
  cv::putText(img, text, {10, y + 18}, kFont, 0.45, kBlack, 1, cv::LINE_AA);
}

void percentAxis(cv::Mat& img, int rows) {
  for (int p = 0; p <= 100; p += 25) {
    const int x = kLeft + kBarW * p / 100;
    cv::line(img, {x, kTop - 6}, {x, kTop + rows * kRowH}, kGrid, 1);
    char buf[16];
    std::snprintf(buf, sizeof buf, "%d%%", p);
    cv::putText(img, buf, {x - 14, kTop - 10}, kFont, 0.4, kBlack, 1, cv::LINE_AA);
  }
}

void save(const std::string& path, const cv::Mat& img) {
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write the PNG");
}

}  // namespace

cv::Mat drawSuccessRates(const Campaign& campaign, const CampaignResults& results) {
  cv::Mat img = canvas(campaign, "Success rate per cell: " + campaign.name + "   (bar: ours, black mark: paper)");
  const int rows = static_cast<int>(campaign.cells.size());
  percentAxis(img, rows);
  for (int r = 0; r < rows; ++r) {
    const CampaignCell& cell = campaign.cells[static_cast<std::size_t>(r)];
    const CellStats& s = results.cells[static_cast<std::size_t>(r)];
    const int y = kTop + r * kRowH;
    rowLabel(img, r, cell.name);
    cv::rectangle(img, {kLeft, y + 4}, {kLeft + kBarW, y + kRowH - 4}, kEmpty, cv::FILLED);
    if (s.recorded > 0) {
      const int w = kBarW * s.success / s.recorded;
      if (w > 0) cv::rectangle(img, {kLeft, y + 4}, {kLeft + w, y + kRowH - 4}, kOurs, cv::FILLED);
    }
    if (cell.paper.success >= 0 && cell.paper.trials > 0) {
      const int x = kLeft + kBarW * cell.paper.success / cell.paper.trials;
      cv::line(img, {x, y + 1}, {x, y + kRowH - 1}, kBlack, 3);
    }
    std::string t = s.recorded > 0 ? std::to_string(s.success) + "/" + std::to_string(s.recorded) : "not run";
    if (cell.paper.present()) t += "   paper " + cell.paper.describe();
    cv::putText(img, t, {kLeft + kBarW + 10, y + 18}, kFont, 0.45, kBlack, 1, cv::LINE_AA);
  }
  return img;
}

cv::Mat drawFailureCauses(const Campaign& campaign, const CampaignResults& results) {
  std::vector<std::string> order;  // categories other than goal, in order of first use
  for (const CellStats& s : results.cells) {
    for (const auto& [cat, n] : s.categories) {
      if (cat != "goal" && std::find(order.begin(), order.end(), cat) == order.end()) order.push_back(cat);
    }
  }
  cv::Mat img = canvas(campaign, "Outcome of the trials per cell: " + campaign.name);
  // Legend under the title.
  int lx = 10;
  std::vector<std::string> legend = {"goal"};
  legend.insert(legend.end(), order.begin(), order.end());
  for (const std::string& cat : legend) {
    cv::rectangle(img, {lx, 40}, {lx + 12, 52}, categoryColour(cat, order), cv::FILLED);
    cv::putText(img, cat, {lx + 16, 51}, kFont, 0.42, kBlack, 1, cv::LINE_AA);
    int base = 0;
    lx += 16 + cv::getTextSize(cat, kFont, 0.42, 1, &base).width + 18;
  }
  const int rows = static_cast<int>(campaign.cells.size());
  for (int r = 0; r < rows; ++r) {
    const CellStats& s = results.cells[static_cast<std::size_t>(r)];
    const int y = kTop + r * kRowH;
    rowLabel(img, r, campaign.cells[static_cast<std::size_t>(r)].name);
    cv::rectangle(img, {kLeft, y + 4}, {kLeft + kBarW, y + kRowH - 4}, kEmpty, cv::FILLED);
    if (s.recorded == 0) continue;
    int x = kLeft, done = 0;
    std::string text;
    for (const std::string& cat : legend) {
      const auto it = s.categories.find(cat);
      if (it == s.categories.end()) continue;
      done += it->second;
      const int x1 = kLeft + kBarW * done / s.recorded;
      cv::rectangle(img, {x, y + 4}, {x1, y + kRowH - 4}, categoryColour(cat, order), cv::FILLED);
      x = x1;
      if (cat != "goal") text += (text.empty() ? "" : ", ") + cat + " " + std::to_string(it->second);
    }
    if (text.empty()) text = "all goal";
    cv::putText(img, text, {kLeft + kBarW + 10, y + 18}, kFont, 0.42, kBlack, 1, cv::LINE_AA);
  }
  return img;
}

void writeSummaryPlots(const Campaign& campaign, const CampaignResults& results, const std::string& plots_dir) {
  save(plots_dir + "/success_rate.png", drawSuccessRates(campaign, results));
  save(plots_dir + "/failure_causes.png", drawFailureCauses(campaign, results));
}

}  // namespace perceptive::app
