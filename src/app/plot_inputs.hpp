#pragma once
// Internal to `koopctl plot`: what it reads of the reports it draws, declared once
// (core/schema.hpp). A report carries much more than plot uses (metrics, the problem), so these
// objects are open: the keys they do not declare are left alone.

#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/error.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::app::internal {

/// One run of a simulate, tune or reproduce report (report.json's runs[i]).
struct PlotRun {
  static constexpr bool kOpen = true;
  std::string name;
  std::string trajectory;
  std::string acts_on = "arm";
  sim::SimStatus status = sim::SimStatus::kOk;
  std::optional<double> t_end;
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("name", &name, "the run's name, in the legends").Required());
    a->Visit(Nvp("trajectory", &trajectory, "its trajectory CSV, relative to the report").Required());
    a->Visit(Nvp("acts_on", &acts_on, "the arm, or the KFOSMC model space").OneOf({"arm", "model"}));
    a->Visit(Nvp("status", &status, "a diverged run is drawn up to t_end and labelled so"));
    a->Visit(Nvp("t_end", &t_end, "the last sample time [s]; absent: the trajectory's last t"));
  }
  /// Non-empty name and trajectory; InputError names `where`.key.
  void Validate(const std::string& where) const {
    KOOPCTL_THROW_UNLESS(!name.empty(), where << ".name: expected a non-empty string");
    KOOPCTL_THROW_UNLESS(!trajectory.empty(), where << ".trajectory: expected a non-empty string");
  }
};

struct PlotRunReport {
  static constexpr bool kOpen = true;
  std::vector<PlotRun> runs;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("runs", &runs, "the runs, in the report's order").Required());
  }
};

/// One horizon of a validate report.
struct PlotHorizon {
  static constexpr bool kOpen = true;
  long horizon = 0;
  Json nrmse;  ///< one number per state; null where the prediction was not finite
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("horizon", &horizon, "prediction horizon [samples]").In(Range::Closed(1, 1e9)).Required());
    a->Visit(Nvp("nrmse", &nrmse, "rmse / std per state; null: not finite")
                 .Required()
                 .Schema(R"({"type": "array", "items": {"type": ["number", "null"]}})"));
  }
};

/// A validate report (command "validate").
struct PlotValidationReport {
  static constexpr bool kOpen = true;
  std::vector<std::string> names;
  std::vector<PlotHorizon> per_horizon;
  std::optional<std::string> predictions;
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("names", &names, "the state names").Required());
    a->Visit(Nvp("per_horizon", &per_horizon, "the error at each horizon").Required());
    a->Visit(Nvp("predictions", &predictions, "the predictions CSV, relative to the report"));
  }
};

}  // namespace koopctl::app::internal
