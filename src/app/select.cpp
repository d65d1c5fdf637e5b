#include "koopctl/app/select.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <thread>

#include "koopctl/app/identify.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/json_text.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/koopman/validate.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

struct Grid {
  std::string text, path;
  Json::json_pointer pointer;
  Json values;
};

// "a.b[2].c" -> /a/b/2/c, refusing empty keys and malformed indices.
Json::json_pointer Pointer(const std::string& path, const std::string& where) {
  Json::json_pointer p;
  size_t i = 0;
  while (i < path.size()) {
    const size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? end : end - i);
    KOOPCTL_THROW_UNLESS(!key.empty(), where << ": empty key in '" << Echo(path) << "'");
    p /= key;
    i = end == std::string::npos ? path.size() : end;
    while (i < path.size() && path[i] == '[') {
      const size_t close = path.find(']', i);
      const std::string index = path.substr(i + 1, close == std::string::npos ? close : close - i - 1);
      // Nine digits at most: an index is into a config's list, and std::stoul must not overflow.
      KOOPCTL_THROW_UNLESS(close != std::string::npos && !index.empty() && index.size() <= 9 &&
                               index.find_first_not_of("0123456789") == std::string::npos,
                           where << ": expected [index] (a list index of at most 9 digits) in '" << Echo(path) << "'");
      p /= static_cast<size_t>(std::stoul(index));
      i = close + 1;
    }
    if (i < path.size()) {
      KOOPCTL_THROW_UNLESS(path[i] == '.', where << ": expected '.' or '[' in '" << Echo(path) << "'");
      ++i;
    }
  }
  return p;
}

// The key's parent must be in the config, and be an object or a list holding the index: writing
// past a list's end would grow it (a large index, by gigabytes).
void CheckTarget(const Json& config, const Json::json_pointer& pointer, const std::string& where,
                 const std::string& config_source) {
  const Json::json_pointer parent = pointer.parent_pointer();
  bool found = false;
  try {
    found = config.contains(parent);
  } catch (const Json::exception&) {  // a key where a list needs an index ("dictionary.x")
  }
  KOOPCTL_THROW_UNLESS(found, where << ": " << Echo(parent.to_string()) << " is not in " << config_source);
  const Json& node = config[parent];
  KOOPCTL_THROW_UNLESS(node.is_object() || node.is_array(),
                       where << ": " << Echo(parent.to_string()) << " in " << config_source << " is not an object or a list");
  if (node.is_array()) {
    const std::string& last = pointer.back();
    const bool index = !last.empty() && last.size() <= 9 && last.find_first_not_of("0123456789") == std::string::npos;
    KOOPCTL_THROW_UNLESS(index && std::stoul(last) < node.size(),
                         where << ": " << Echo(parent.to_string()) << " in " << config_source << " is a list of "
                               << node.size() << "; expected an index below " << node.size());
  }
}

Grid ParseGrid(const std::string& text, const Json& config, const std::string& config_source) {
  const size_t eq = text.find('=');
  const std::string where = "--grid " + Echo(eq == std::string::npos ? text : text.substr(0, eq));
  KOOPCTL_THROW_UNLESS(eq != std::string::npos && eq > 0, where << ": expected path=[v1,v2,...]");
  Grid g;
  g.text = text;
  g.path = text.substr(0, eq);
  g.pointer = Pointer(g.path, where);
  g.values = ParseJson(text.substr(eq + 1), where);  // depth-checked; names the option on a syntax error
  KOOPCTL_THROW_UNLESS(g.values.is_array() && !g.values.empty(),
                       where << ": expected a non-empty JSON list of values after '=', got " << Echo(g.values.dump()));
  CheckTarget(config, g.pointer, where, config_source);
  return g;
}

// Checked before the candidates are built: each is a copy of the config, parsed.
constexpr double kMaxCandidates = 100000;

void CheckGridSize(const std::vector<Grid>& grids, int folds) {
  double candidates = 1;
  for (const Grid& g : grids) candidates *= static_cast<double>(g.values.size());
  KOOPCTL_THROW_UNLESS(candidates * folds <= kMaxCandidates,
                       "--grid: " << candidates << " candidates x " << folds << " folds; expected at most "
                                  << kMaxCandidates << " fits");
}

struct Candidate {
  Json values = Json::array();  ///< one per grid
  Json config;
  koopman::IdentifyConfig parsed;
};

std::vector<Candidate> Candidates(const std::vector<Grid>& grids, const Json& base, const std::string& source) {
  std::vector<Candidate> out(1);
  out[0].config = base;
  for (const Grid& g : grids) {
    std::vector<Candidate> next;
    for (const Candidate& c : out)
      for (const Json& v : g.values) {
        Candidate d = c;
        d.values.push_back(v);
        d.config[g.pointer] = v;
        next.push_back(std::move(d));
      }
    out = std::move(next);
  }
  for (size_t i = 0; i < out.size(); ++i)
    out[i].parsed = koopman::IdentifyConfig::FromJson(out[i].config, source + " (candidate " + std::to_string(i) +
                                                                         " " + out[i].values.dump() + ")");
  return out;
}

koopman::Trajectories Subset(const koopman::Trajectories& all, int folds, int fold, bool held_out) {
  koopman::Trajectories t = all;
  t.states.clear();
  t.inputs.clear();
  for (size_t e = 0; e < all.states.size(); ++e) {
    if ((static_cast<int>(e % folds) == fold) != held_out) continue;
    t.states.push_back(all.states[e]);
    t.inputs.push_back(all.inputs[e]);
  }
  t.source = all.source + (held_out ? " (fold " : " (all but fold ") + std::to_string(fold) + ")";
  return t;
}

struct Score {
  double mean_nrmse = 0;  ///< over the states
  VectorX nrmse;
};

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double SampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

// Under MPI (several ranks) every rank reads and checks the input, then takes (candidate, fold)
// jobs from a dist::Dealer, one per thread at a time; each job's scores go to rank 0 with the
// job's index, and rank 0 alone ranks, refits the best and writes (the other ranks return null).
// The failure reported is the lowest failing job's, as one process reports it.
Json Select(const SelectArgs& args) {
  std::vector<Grid> grids;
  std::optional<std::vector<Candidate>> built;
  std::optional<koopman::Trajectories> read;
  dist::Checked([&] {
    std::vector<std::filesystem::path> inputs = args.data;
    inputs.push_back(args.config);
    io::GuardOutputs(inputs, {args.out});
    const Json base = ReadJsonFile(args.config);
    const std::string source = args.config.string();
    const auto base_config = koopman::IdentifyConfig::FromJson(base, source);
    KOOPCTL_THROW_UNLESS(args.folds >= 2, "--folds: expected an integer >= 2, got " << args.folds);
    KOOPCTL_THROW_UNLESS(args.horizon >= 1, "--horizon: expected an integer >= 1, got " << args.horizon);
    KOOPCTL_THROW_UNLESS(args.threads >= 0, "--threads: expected an integer >= 1, got " << args.threads);
    for (const auto& g : args.grid) grids.push_back(ParseGrid(g, base, source));
    CheckGridSize(grids, args.folds);
    built.emplace(Candidates(grids, base, source));
    read.emplace(io::ReadTrajectories(args.data, StateColumns(base_config), InputColumns(base_config), base_config.time));
    long rows = 0;
    for (const auto& X : read->states) rows = std::max<long>(rows, X.rows());
    KOOPCTL_THROW_UNLESS(args.horizon < rows, "--horizon " << args.horizon << ": longer than every episode of "
                                                           << read->source << " (the longest has " << rows
                                                           << " samples)");
    KOOPCTL_THROW_UNLESS(static_cast<int>(read->states.size()) >= args.folds,
                         read->source << ": " << read->states.size() << " episodes for --folds " << args.folds
                                      << ": a fold is whole episodes, need at least one per fold");
  });
  const std::string source = args.config.string();
  const std::vector<Candidate>& candidates = *built;
  const koopman::Trajectories& data = *read;

  // Every (candidate, fold) in its own slot: the result does not depend on the schedule.
  const size_t jobs = candidates.size() * static_cast<size_t>(args.folds);
  const long states = static_cast<long>(data.state_names.size());
  std::vector<Score> scores(jobs);
  const int threads = args.threads > 0 ? args.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena arena(threads);
  std::vector<double> mine;  // per job run here: its index, its mean nrmse, its per-state nrmse
  {
    // One process takes every job at once (one parallel_for, no wait between chunks).
    dist::Dealer dealer(jobs, dist::Size() > 1 ? static_cast<size_t>(threads) : jobs);
    std::exception_ptr error;
    size_t failed = 0;
    try {
      while (const auto chunk = dealer.Next()) {
        const size_t first = chunk->first, n = chunk->second - first;
        // Each job's failure in its slot, the lowest one rethrown: the same whatever the timing.
        std::vector<std::exception_ptr> errors(n);
        arena.execute([&] {
          tbb::parallel_for(size_t{0}, n, [&](size_t i) {
            const size_t j = first + i;
            try {
              const Candidate& c = candidates[j / args.folds];
              const int fold = static_cast<int>(j % args.folds);
              const auto fit = koopman::Identify(Subset(data, args.folds, fold, false), c.parsed);
              const auto val = koopman::Validate(fit.model, Subset(data, args.folds, fold, true), args.horizon);
              scores[j] = {val.nrmse.mean(), val.nrmse};
            } catch (...) {
              errors[i] = std::current_exception();
            }
          });
        });
        for (size_t i = 0; i < n; ++i) {
          if (!errors[i]) continue;
          failed = first + i;
          std::rethrow_exception(errors[i]);
        }
        for (size_t j = first; j < first + n; ++j) {
          KOOPCTL_DEMAND(scores[j].nrmse.size() == states);
          mine.push_back(static_cast<double>(j));  // exact: job counts are far below 2^53
          mine.push_back(scores[j].mean_nrmse);
          mine.insert(mine.end(), scores[j].nrmse.data(), scores[j].nrmse.data() + states);
        }
      }
    } catch (...) {
      error = std::current_exception();
      dealer.Stop();
    }
    dist::CheckFirst(error, failed);
  }
  const std::vector<double> dealt = dist::GatherToRoot(mine);
  if (!dist::IsRoot()) return nullptr;
  const size_t record = 2 + static_cast<size_t>(states);
  KOOPCTL_DEMAND(dealt.size() == jobs * record);
  for (size_t at = 0; at < dealt.size(); at += record) {
    const auto j = static_cast<size_t>(dealt[at]);
    KOOPCTL_DEMAND(j < jobs);
    scores[j].mean_nrmse = dealt[at + 1];
    scores[j].nrmse = Eigen::Map<const VectorX>(dealt.data() + at + 2, states);
  }

  Json table = Json::array();
  std::ostringstream csv;
  csv << "candidate";
  for (const Grid& g : grids) csv << "," << g.path;
  csv << ",mean_nrmse,std_nrmse\n";
  // A candidate whose held-out prediction blows up in some fold (non-finite nrmse: an overfitted
  // polynomial lift) scores +inf and cannot be the best; JSON shows it as null with the count.
  std::optional<size_t> best;
  std::vector<double> means;
  auto number = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  for (size_t i = 0; i < candidates.size(); ++i) {
    std::vector<double> folds;
    int diverged = 0;
    VectorX per_state = VectorX::Zero(static_cast<long>(data.state_names.size()));
    for (int f = 0; f < args.folds; ++f) {
      folds.push_back(scores[i * args.folds + f].mean_nrmse);
      diverged += std::isfinite(folds.back()) ? 0 : 1;
      per_state += scores[i * args.folds + f].nrmse / static_cast<double>(args.folds);
    }
    means.push_back(diverged ? INFINITY : Mean(folds));
    if (!diverged && (!best || means[i] < means[*best])) best = i;
    Json values = Json::object();
    for (size_t g = 0; g < grids.size(); ++g) values[grids[g].path] = candidates[i].values[g];
    Json fold_json = Json::array(), state_json = Json::array();
    for (double v : folds) fold_json.push_back(number(v));
    for (double v : per_state) state_json.push_back(number(v));
    table.push_back({{"candidate", i}, {"values", values}, {"mean_nrmse", number(means[i])},
                     {"std_nrmse", diverged ? Json(nullptr) : Json(SampleStd(folds))}, {"diverged_folds", diverged},
                     {"fold_nrmse", fold_json}, {"state_nrmse", state_json}});
    csv << i;
    for (const Json& v : candidates[i].values) csv << "," << v.dump();
    csv << "," << (diverged ? "inf" : FormatDouble(means[i])) << "," << (diverged ? "nan" : FormatDouble(SampleStd(folds)))
        << "\n";
  }
  if (!best) throw RunError(source + ": every candidate's held-out prediction diverged in some fold");

  const koopman::IdentifyResult refit = koopman::Identify(data, candidates[*best].parsed);
  Json model = ModelReport(refit);
  Json files = Json::array();
  for (const auto& d : args.data) files.push_back(d.string());
  model["fit"]["data"] = files;
  model["fit"]["config"] = candidates[*best].parsed.ToJson();
  model["fit"]["koopctl_version"] = kVersion;
  Json grid_json = Json::array();
  for (const Grid& g : grids) grid_json.push_back({{"path", g.path}, {"values", g.values}});
  Json result = {{"koopctl_version", kVersion},
                 {"command", "select"},
                 {"config", source},
                 {"data", files},
                 {"grid", grid_json},
                 {"folds", args.folds},
                 {"fold_rule", "episode i (over all files, in order) is in fold i mod folds"},
                 {"horizon", args.horizon},
                 {"score", "held-out nrmse at the horizon, averaged over the states"},
                 {"episodes", data.states.size()},
                 {"table", table},
                 {"best", {{"candidate", *best}, {"values", table[*best]["values"]}, {"mean_nrmse", means[*best]},
                           {"std_nrmse", table[*best]["std_nrmse"]}}}};
  io::OutputSet out;
  out.Add(args.out / "select.csv", csv.str());
  out.AddJson(args.out / "best_config.json", candidates[*best].config);
  out.AddJson(args.out / "model.json", model);
  out.AddJson(args.out / "select.json", result);  // last: the set's mark (io::OutputSet)
  out.Commit();
  if (args.log) {
    *args.log << "koopctl select: " << candidates.size() << " candidates x " << args.folds << " folds, horizon "
              << args.horizon << ", " << threads << " threads\n";
    for (size_t i = 0; i < candidates.size(); ++i) {
      *args.log << (i == *best ? "  * " : "    ") << candidates[i].values.dump() << "  nrmse ";
      if (std::isfinite(means[i])) *args.log << means[i] << " ± " << table[i]["std_nrmse"].get<double>() << "\n";
      else *args.log << "diverged in " << table[i]["diverged_folds"].get<int>() << " folds\n";
    }
  }
  return result;
}

}  // namespace koopctl::app
