#include "koopctl/koopman/config.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"
#include "json_util.hpp"

namespace koopctl::koopman {
namespace {

using internal::CheckKeys;
using internal::GetInt;
using internal::GetNumber;
using internal::GetString;
using internal::Join;

template <typename Enum>
Enum Parse(const std::string& text, const std::vector<std::pair<std::string, Enum>>& table, const std::string& key) {
  std::string known;
  for (const auto& [name, value] : table) {
    if (name == text) return value;
    known += (known.empty() ? "" : " | ") + name;
  }
  KOOPCTL_THROW(key << ": expected " << known << ", got '" << text << "'");
}

const std::vector<std::pair<std::string, Method>> kMethods = {
    {"dmd", Method::kDmd}, {"edmd", Method::kEdmd}, {"edmdc", Method::kEdmdc}};
const std::vector<std::pair<std::string, SolverType>> kSolvers = {
    {"closed_form", SolverType::kClosedForm}, {"ceres", SolverType::kCeres}};
const std::vector<std::pair<std::string, RegularizationType>> kRegularizations = {
    {"ridge", RegularizationType::kRidge}, {"stls", RegularizationType::kStls}};
const std::vector<std::pair<std::string, Factorization>> kFactorizations = {
    {"auto", Factorization::kAuto}, {"ldlt", Factorization::kLdlt}, {"qr", Factorization::kQr}, {"cod", Factorization::kCod}};
const std::vector<std::pair<std::string, Scaling>> kScalings = {{"none", Scaling::kNone},
                                                                {"standardize", Scaling::kStandardize}};
const std::vector<std::pair<std::string, Resample>> kResamples = {{"none", Resample::kNone}, {"linear", Resample::kLinear}};
const std::vector<std::pair<std::string, LossType>> kLosses = {
    {"squared", LossType::kSquared}, {"huber", LossType::kHuber}, {"cauchy", LossType::kCauchy}};

template <typename Enum>
std::string Name(Enum value, const std::vector<std::pair<std::string, Enum>>& table) {
  for (const auto& [name, v] : table)
    if (v == value) return name;
  return "?";
}

}  // namespace

std::string ToString(Method method) { return Name(method, kMethods); }
std::string ToString(Factorization factorization) { return Name(factorization, kFactorizations); }
std::string ToString(Resample resample) { return Name(resample, kResamples); }

nlohmann::json TimeOptions::ToJson() const { return {{"tolerance", tolerance}, {"resample", ToString(resample)}}; }

void IdentifyConfig::Validate() const {
  const std::string& s = source;
  KOOPCTL_THROW_UNLESS(std::isfinite(lambda) && lambda >= 0,
                       s << ": regularization.lambda: expected a number >= 0, got " << lambda);
  KOOPCTL_THROW_UNLESS(std::isfinite(threshold) && threshold >= 0,
                       s << ": regularization.threshold: expected a number >= 0, got " << threshold);
  KOOPCTL_THROW_UNLESS(stls_iterations >= 1 && stls_iterations <= 1000,
                       s << ": regularization.iterations: expected an integer in [1, 1000], got " << stls_iterations);
  KOOPCTL_THROW_UNLESS(regularization != RegularizationType::kStls || solver == SolverType::kClosedForm,
                       s << ": regularization.type: stls needs solver closed_form, got solver ceres");
  KOOPCTL_THROW_UNLESS(!lambda_absolute || (std::isfinite(*lambda_absolute) && *lambda_absolute >= 0),
                       s << ": regularization.lambda_absolute: expected a number >= 0, got " << *lambda_absolute);
  KOOPCTL_THROW_UNLESS(scale == Scaling::kNone || (solver == SolverType::kClosedForm && method != Method::kDmd),
                       s << ": scale: standardize needs solver closed_form and method edmd or edmdc");
  KOOPCTL_THROW_UNLESS(std::isfinite(time.tolerance) && time.tolerance >= 0 && time.tolerance < 0.5,
                       s << ": time.tolerance: expected a number in [0, 0.5), got " << time.tolerance);
  KOOPCTL_THROW_UNLESS(std::isfinite(loss_scale) && loss_scale > 0,
                       s << ": loss.scale: expected a positive number, got " << loss_scale);
  KOOPCTL_THROW_UNLESS(loss == LossType::kSquared || solver == SolverType::kCeres,
                       s << ": loss.type: a robust loss needs solver ceres, got solver closed_form");
  KOOPCTL_THROW_UNLESS(rank_type == RankType::kFull || method == Method::kDmd,
                       s << ": rank: only for method dmd, got method " << ToString(method));
  KOOPCTL_THROW_UNLESS(rank_type != RankType::kInteger || rank >= 1,
                       s << ": rank: expected an integer >= 1, got " << rank);
  KOOPCTL_THROW_UNLESS(rank_type != RankType::kEnergy || (energy > 0 && energy < 1),
                       s << ": rank: expected an energy fraction in (0, 1), got " << energy);
  KOOPCTL_THROW_UNLESS(method != Method::kDmd || solver == SolverType::kClosedForm,
                       s << ": solver: method dmd uses the SVD (closed_form), got ceres");
  KOOPCTL_THROW_UNLESS(ceres.max_iterations >= 1,
                       s << ": ceres.max_iterations: expected an integer >= 1, got " << ceres.max_iterations);
  KOOPCTL_THROW_UNLESS(ceres.num_threads >= 1,
                       s << ": ceres.num_threads: expected an integer >= 1, got " << ceres.num_threads);
  KOOPCTL_THROW_UNLESS(ceres.function_tolerance > 0 && ceres.function_tolerance < 1,
                       s << ": ceres.function_tolerance: expected a number in (0, 1), got " << ceres.function_tolerance);
  KOOPCTL_THROW_UNLESS(ceres.linear_solver == "dense_qr" || ceres.linear_solver == "dense_normal_cholesky" ||
                           ceres.linear_solver == "sparse_normal_cholesky",
                       s << ": ceres.linear_solver: expected dense_qr | dense_normal_cholesky | "
                            "sparse_normal_cholesky, got '" << ceres.linear_solver << "'");
  KOOPCTL_THROW_UNLESS(std::isfinite(max_memory_gib) && max_memory_gib > 0,
                       s << ": max_memory_gib: expected a positive number, got " << max_memory_gib);
  KOOPCTL_THROW_UNLESS(dictionary.is_array() && !dictionary.empty(),
                       s << ": dictionary: expected a non-empty list of specs, got " << dictionary.dump().substr(0, 80));
  KOOPCTL_THROW_UNLESS(method != Method::kEdmd || !input || input->empty(),
                       s << ": input: method edmd has no input (use edmdc), got " << input->size() << " names");
}

IdentifyConfig IdentifyConfig::FromJson(const nlohmann::json& json_in, const std::string& source) {
  // An empty file or `null` means every default.
  const nlohmann::json json = json_in.is_null() ? nlohmann::json::object() : json_in;
  IdentifyConfig c;
  c.source = source;
  const std::string where = source + ": ";
  CheckKeys(json, {"state", "input", "method", "dictionary", "regularization", "solver", "closed_form", "loss",
                   "rank", "seed", "ceres", "max_memory_gib", "scale", "time"},
            where);
  if (json.contains("state")) c.state = internal::GetStringList(json, "state", where);
  if (json.contains("input")) c.input = internal::GetStringList(json, "input", where);
  if (json.contains("method")) c.method = Parse(GetString(json, "method", where), kMethods, where + "method");
  if (c.method == Method::kEdmd && !c.input) c.input = std::vector<std::string>{};
  if (json.contains("dictionary")) c.dictionary = json.at("dictionary");
  if (json.contains("regularization")) {
    const auto& r = json.at("regularization");
    const std::string key = where + "regularization";
    CheckKeys(r, {"type", "lambda", "lambda_absolute", "threshold", "iterations"}, key);
    if (r.contains("type")) c.regularization = Parse(GetString(r, "type", key), kRegularizations, Join(key, "type"));
    KOOPCTL_THROW_UNLESS(!(r.contains("lambda") && r.contains("lambda_absolute")),
                         key << ": give lambda (per sample) or lambda_absolute, not both");
    if (r.contains("lambda")) c.lambda = GetNumber(r, "lambda", key);
    if (r.contains("lambda_absolute")) c.lambda_absolute = GetNumber(r, "lambda_absolute", key);
    if (r.contains("threshold")) c.threshold = GetNumber(r, "threshold", key);
    if (r.contains("iterations")) c.stls_iterations = GetInt(r, "iterations", key);
    KOOPCTL_THROW_UNLESS(c.regularization == RegularizationType::kStls || !r.contains("threshold"),
                         Join(key, "threshold") << ": only for type stls, got type ridge");
  }
  if (json.contains("solver")) c.solver = Parse(GetString(json, "solver", where), kSolvers, where + "solver");
  if (json.contains("closed_form")) {
    const std::string key = where + "closed_form";
    CheckKeys(json.at("closed_form"), {"factorization"}, key);
    if (json.at("closed_form").contains("factorization"))
      c.factorization = Parse(GetString(json.at("closed_form"), "factorization", key), kFactorizations,
                              Join(key, "factorization"));
  }
  if (json.contains("scale")) c.scale = Parse(GetString(json, "scale", where), kScalings, where + "scale");
  if (json.contains("time")) {
    const auto& t = json.at("time");
    const std::string key = where + "time";
    CheckKeys(t, {"tolerance", "resample"}, key);
    if (t.contains("tolerance")) c.time.tolerance = GetNumber(t, "tolerance", key);
    if (t.contains("resample")) c.time.resample = Parse(GetString(t, "resample", key), kResamples, Join(key, "resample"));
  }
  if (json.contains("loss")) {
    const auto& l = json.at("loss");
    const std::string key = where + "loss";
    CheckKeys(l, {"type", "scale"}, key);
    if (l.contains("type")) c.loss = Parse(GetString(l, "type", key), kLosses, Join(key, "type"));
    if (l.contains("scale")) c.loss_scale = GetNumber(l, "scale", key);
  }
  if (json.contains("rank")) {
    const auto& r = json.at("rank");
    if (r.is_string()) {
      KOOPCTL_THROW_UNLESS(r.get<std::string>() == "optimal",
                           where << "rank: expected an integer, a fraction in (0, 1) or \"optimal\", got " << r.dump());
      c.rank_type = RankType::kOptimal;
    } else if (r.is_number_integer()) {
      c.rank_type = RankType::kInteger, c.rank = r.get<int>();
    } else if (r.is_number()) {
      c.rank_type = RankType::kEnergy, c.energy = r.get<double>();
    } else {
      KOOPCTL_THROW(where << "rank: expected an integer, a fraction in (0, 1) or \"optimal\", got " << r.dump());
    }
  }
  if (json.contains("seed")) {
    KOOPCTL_THROW_UNLESS(json.at("seed").is_number_integer() && json.at("seed").get<long long>() >= 0,
                         where << "seed: expected an unsigned integer, got " << json.at("seed").dump());
    c.seed = json.at("seed").get<std::uint64_t>();
  }
  if (json.contains("ceres")) {
    const auto& o = json.at("ceres");
    const std::string key = where + "ceres";
    CheckKeys(o, {"max_iterations", "linear_solver", "num_threads", "function_tolerance"}, key);
    if (o.contains("max_iterations")) c.ceres.max_iterations = GetInt(o, "max_iterations", key);
    if (o.contains("linear_solver")) c.ceres.linear_solver = GetString(o, "linear_solver", key);
    if (o.contains("num_threads")) c.ceres.num_threads = GetInt(o, "num_threads", key);
    if (o.contains("function_tolerance")) c.ceres.function_tolerance = GetNumber(o, "function_tolerance", key);
  }
  if (json.contains("max_memory_gib")) c.max_memory_gib = GetNumber(json, "max_memory_gib", where);
  c.Validate();
  return c;
}

nlohmann::json IdentifyConfig::ToJson() const {
  nlohmann::json j;
  if (state) j["state"] = *state;
  if (input) j["input"] = *input;
  j["method"] = ToString(method);
  j["dictionary"] = dictionary;
  j["regularization"] = {{"type", Name(regularization, kRegularizations)}};
  if (lambda_absolute) j["regularization"]["lambda_absolute"] = *lambda_absolute;
  else j["regularization"]["lambda"] = lambda;
  if (regularization == RegularizationType::kStls) {
    j["regularization"]["threshold"] = threshold;
    j["regularization"]["iterations"] = stls_iterations;
  }
  j["solver"] = Name(solver, kSolvers);
  j["closed_form"] = {{"factorization", ToString(factorization)}};
  j["scale"] = Name(scale, kScalings);
  j["time"] = time.ToJson();
  j["loss"] = {{"type", Name(loss, kLosses)}, {"scale", loss_scale}};
  switch (rank_type) {
    case RankType::kFull: break;
    case RankType::kInteger: j["rank"] = rank; break;
    case RankType::kEnergy: j["rank"] = energy; break;
    case RankType::kOptimal: j["rank"] = "optimal"; break;
  }
  j["seed"] = seed;
  j["ceres"] = {{"max_iterations", ceres.max_iterations}, {"linear_solver", ceres.linear_solver},
                {"num_threads", ceres.num_threads}, {"function_tolerance", ceres.function_tolerance}};
  j["max_memory_gib"] = max_memory_gib;
  return j;
}

}  // namespace koopctl::koopman
