#include "guard.hpp"

#include <algorithm>

#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"

namespace koopctl::app::internal {
namespace fs = std::filesystem;

namespace {

void RefuseDuplicates(const std::vector<std::string>& names) {
  for (size_t i = 0; i < names.size(); ++i) {
    KOOPCTL_THROW_UNLESS(std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) ==
                             names.begin() + static_cast<long>(i),
                         "--controllers: \"" << Echo(names[i]) << "\" is named twice; expected each controller once");
  }
}

// The controllers `simulate` will run: --controllers, else every block of the problem.
std::vector<std::string> Selected(const Json& problem, const std::vector<std::string>& only) {
  if (!only.empty()) return only;
  std::vector<std::string> names;
  if (problem.contains("controllers") && problem["controllers"].is_object()) {
    for (const auto& item : problem["controllers"].items()) names.push_back(item.key());
  }
  return names;
}

// The problem's files with `sets` applied on top (skipping entries the loader will refuse).
void AddFilesUnder(const Json& problem, const Json& sets, const fs::path& path, std::vector<fs::path>* files) {
  if (!sets.is_array()) return;
  Json variant = problem;
  for (const auto& entry : sets) {
    if (!entry.is_string()) continue;
    try {
      io::ApplyOverride(variant, entry.get<std::string>());
    } catch (const InputError&) {
    }
  }
  for (const auto& f : io::ProblemFiles(variant, path)) files->push_back(f);
}

}  // namespace

void GuardSimulate(const SimulateArgs& args) {
  RefuseDuplicates(args.controllers);
  if (args.out.empty()) return;  // the Python module: nothing is written
  Json problem = args.problem_json.is_null() ? ReadJsonFile(args.problem) : args.problem_json;
  for (const auto& o : args.overrides) io::ApplyOverride(problem, o);
  std::vector<io::OutputPath> outputs{args.out, args.out / "report.json"};
  for (const auto& name : Selected(problem, args.controllers)) {
    outputs.emplace_back(args.out / (name + ".csv"));
    const Json* block = problem.contains("controllers") && problem["controllers"].is_object() &&
                                problem["controllers"].contains(name)
                            ? &problem["controllers"][name]
                            : nullptr;
    if (block && block->is_object() && block->contains("model") && (*block)["model"].is_object()) {
      const fs::path data = args.out / (name + "_data.csv");
      outputs.emplace_back(data);
      outputs.push_back(io::SidecarOutput(data, "--out"));
      outputs.emplace_back(args.out / (name + "_model.json"));
    }
  }
  io::GuardOutputs(io::ProblemFiles(problem, args.problem), outputs);
}

void GuardTune(const TuneArgs& args) {
  if (args.out.empty()) return;
  Json problem = ReadJsonFile(args.problem);
  for (const auto& o : args.overrides) io::ApplyOverride(problem, o);
  std::vector<fs::path> inputs = io::ProblemFiles(problem, args.problem);
  // A tuning block's `set` (of `tuning.<controller>`, or of `tuning` itself for one controller)
  // and each scenario's `set` may point the reference or a model elsewhere.
  if (problem.contains("tuning") && problem["tuning"].is_object()) {
    const Json& tuning = problem["tuning"];
    if (tuning.contains("set")) AddFilesUnder(problem, tuning["set"], args.problem, &inputs);
    if (tuning.contains(args.controller) && tuning[args.controller].is_object() &&
        tuning[args.controller].contains("set")) {
      AddFilesUnder(problem, tuning[args.controller]["set"], args.problem, &inputs);
    }
  }
  if (problem.contains("scenarios")) {
    const Json& scenarios = problem["scenarios"];
    const Json& list = scenarios.is_object() && scenarios.contains("list") ? scenarios["list"] : scenarios;
    if (list.is_array()) {
      for (const auto& s : list) {
        if (s.is_object() && s.contains("set")) AddFilesUnder(problem, s["set"], args.problem, &inputs);
      }
    }
  }
  io::GuardOutputs(inputs, {args.out});
}

void GuardSweep(const Json& problem, const fs::path& path, const fs::path& out) {
  std::vector<fs::path> inputs = io::ProblemFiles(problem, path);
  if (problem.contains("scenarios")) {
    const Json& scenarios = problem["scenarios"];
    const Json& list = scenarios.is_object() && scenarios.contains("list") ? scenarios["list"] : scenarios;
    if (list.is_array()) {
      for (const auto& s : list) {
        if (s.is_object() && s.contains("set")) AddFilesUnder(problem, s["set"], path, &inputs);
      }
    }
  }
  io::GuardOutputs(inputs, {out});
}

}  // namespace koopctl::app::internal
