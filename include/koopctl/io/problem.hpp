#pragma once
// Problem files (DESIGN.md, contract keys): name, description, plant, initial_state, reference,
// disturbance, simulation, controllers, report. `--set path=value` overrides are applied to the
// JSON before anything is read; everything is validated (and every controller built) before a
// command writes any output.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/config.hpp"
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

/// Loads, overrides and validates. `only` (if non-empty) selects controllers by name, in that
/// order; an unknown name is an error listing the available ones.
Problem LoadProblem(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                    const std::vector<std::string>& only = {});

}  // namespace koopctl::io
