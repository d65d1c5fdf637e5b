#pragma once
// Problem files (DESIGN.md, contract keys): name, description, plant, initial_state, reference,
// disturbance, simulation, controllers, report. `--set path=value` overrides are applied to the
// JSON before anything is read; everything is validated (and the selected controllers built)
// before a command writes any output.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/control/factory.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/sim/disturbance.hpp"
#include "koopctl/sim/reference.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::io {

struct NamedController {
  std::string name;
  std::unique_ptr<control::Controller> controller;
};

struct Problem {
  std::string source;               ///< the file, for messages
  std::filesystem::path base_dir;   ///< relative paths inside the problem resolve here
  Json json;                        ///< the effective problem (after overrides), for the report
  std::string name, description;
  std::shared_ptr<const model::ManipulatorPlant> plant;
  sim::InitialState initial_state;
  std::unique_ptr<sim::Reference> reference;
  std::unique_ptr<sim::Disturbance> disturbance;
  sim::SimOptions simulation;
  double record_period = 1e-3;       ///< trajectory CSV row spacing [s] (>= control period)
  std::vector<double> error_times{4.0};
  std::vector<NamedController> controllers;
};

/// Applies one `path=value` override (dotted path; value parsed as JSON, else taken as a string).
/// Throws InputError for a malformed override or a path through a non-object.
void ApplyOverride(Json& problem, const std::string& assignment);

struct LoadOptions {
  /// Controllers to run, by name, in that order; empty = all. An unknown name is an error
  /// listing the available ones. Only the selected controllers are built (and validated).
  std::vector<std::string> only;
  /// Builds inline KFOSMC model recipes (control::ControllerContext::build_model), given the
  /// problem's simulation options so that a recipe collects with the problem's integrator.
  std::function<std::shared_ptr<const koopman::KoopmanModel>(
      ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration)>
      build_model;
  /// False: read everything but the controllers (for `collect`).
  bool build_controllers = true;
};

/// The files a problem reads: the problem itself, a piecewise-linear reference's `file`, and
/// model files named by controllers (for io::GuardOutputs).
std::vector<std::filesystem::path> ProblemFiles(const Problem& problem);

/// Loads, overrides and validates.
Problem LoadProblem(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                    const LoadOptions& options = {});

/// As LoadProblem, on a problem already read and overridden (`koopctl tune` builds one per
/// evaluation without re-reading the file). `path` names it in messages and anchors its relative
/// paths, as if the JSON had been read from there.
Problem LoadProblemJson(Json json, const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace koopctl::io
