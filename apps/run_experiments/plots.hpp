#pragma once
/// \file
/// The campaign's summary plots (OpenCV, PNG): success rate per cell with the paper's rate beside it,
/// and the failure causes per cell (stacked by cause category). The per-cell Fig. 5-style traces are
/// run_trial's own `--plot` of the first trial of each cell.
#include <string>

#include <opencv2/core.hpp>

#include "campaign.hpp"
#include "results.hpp"

namespace perceptive::app {

/// One row per cell: our success rate as a bar (of the trials run), the paper's as a black mark.
cv::Mat drawSuccessRates(const Campaign& campaign, const CampaignResults& results);
/// One row per cell: the trials run split by cause category (goal first), with a legend.
cv::Mat drawFailureCauses(const Campaign& campaign, const CampaignResults& results);

/// Writes `plots_dir`/success_rate.png and failure_causes.png. \throws std::runtime_error if writing fails.
void writeSummaryPlots(const Campaign& campaign, const CampaignResults& results, const std::string& plots_dir);

}  // namespace perceptive::app
