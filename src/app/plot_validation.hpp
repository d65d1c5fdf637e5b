#pragma once
// Internal to `koopctl plot`: the figures of a validate report (command "validate").
//   nrmse_horizon      nrmse per state against the horizon (log axis past a decade); the numbers
//                      are in the script, taken from the report's per_horizon
//   prediction_episode predicted (at the longest horizon) and true states of the first episode,
//                      one panel per state, read from the report's predictions CSV (drawn only
//                      when the report names one)

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "plot_inputs.hpp"

namespace koopctl::app::internal {

struct FigureScript {
  std::string name, script, caption;
};

/// `csv_path(file)` names a file as the scripts in DIR reach it. Throws InputError for a report
/// without horizons, with an nrmse that does not match the names, or with a missing predictions
/// file.
std::vector<FigureScript> ValidationFigures(const std::filesystem::path& report_path, const PlotValidationReport& report,
                                            const std::string& terminal,
                                            const std::function<std::string(const std::filesystem::path&)>& csv_path);

}  // namespace koopctl::app::internal
