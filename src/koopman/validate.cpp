#include "koopctl/koopman/validate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "data_select.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/schema_eigen.hpp"

namespace koopctl::koopman {
namespace {

nlohmann::json Vec(const VectorX& v) { return nlohmann::json(schema::VectorToJson(v)); }

}  // namespace

nlohmann::json ValidationResult::ToJson() const {
  nlohmann::json j = {{"horizon", horizon}, {"names", names}, {"rmse", Vec(rmse)},
                      {"nrmse", Vec(nrmse)}, {"windows", windows}};
  j["horizons"] = nlohmann::json::array();
  j["per_horizon"] = nlohmann::json::array();
  for (const auto& h : per_horizon) {
    j["horizons"].push_back(h.horizon);
    j["per_horizon"].push_back({{"horizon", h.horizon}, {"rmse", Vec(h.rmse)},
                                {"nrmse", Vec(h.nrmse)}, {"windows", h.windows}});
  }
  return j;
}

ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, int horizon) {
  return Validate(model, data, std::vector<int>{horizon});
}

ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, const std::vector<int>& horizons,
                          const PredictionSink& sink, bool distributed) {
  KOOPCTL_DEMAND(!(sink && distributed));  // the predictions of every episode go to one sink
  data.Validate();
  const std::string& src = data.source.empty() ? std::string("data") : data.source;
  KOOPCTL_THROW_UNLESS(!horizons.empty(), src << ": horizon: expected at least one horizon");
  for (int h : horizons) KOOPCTL_THROW_UNLESS(h >= 1, src << ": horizon: expected an integer >= 1, got " << h);
  const auto states = internal::SelectColumns(data, model.state_names(), true, src + ": state");
  const auto inputs = internal::SelectColumns(data, model.input_names(), false, src + ": input");
  const int n = model.state_dim(), d = model.delay();
  const int shortest = *std::min_element(horizons.begin(), horizons.end());
  const int longest = *std::max_element(horizons.begin(), horizons.end());
  // Checked before the per-step slots are allocated: a horizon may be any int.
  long rows = 0;
  for (const auto& X : states) rows = std::max<long>(rows, X.rows());
  KOOPCTL_THROW_UNLESS(static_cast<long>(longest) + d < rows - 0 && static_cast<long>(longest) + d + 1 <= rows,
                       src << ": horizon: " << longest << " steps (plus delay " << d
                           << ") is longer than every episode (the longest has " << rows << " samples)");
  // slot[j]: the horizons (indices into `horizons`) compared after j steps.
  std::vector<std::vector<size_t>> slot(longest + 1);
  for (size_t i = 0; i < horizons.size(); ++i) slot[horizons[i]].push_back(i);
  // Each episode's sums on their own, then added in episode order: the same bits in one process
  // and split over MPI ranks (a block of episodes per rank; the partials gathered in episode order).
  const size_t H = horizons.size();
  const size_t width = H * n + H + 2 * n + 1;  // per horizon Σ|e|² and windows; Σx, Σx², samples
  // Not a structured binding: the lambda below captures them (C++20 allows it; clang 14 does not).
  const std::pair<size_t, size_t> block = distributed ? dist::MyBlock(states.size()) : std::pair<size_t, size_t>{0, states.size()};
  const size_t first = block.first, last = block.second;
  std::vector<double> partial((last - first) * width, 0.0);
  const auto predict = [&] {
    VectorX x_aug(model.augmented_dim());
    for (size_t e = first; e < last; ++e) {
      double* p = partial.data() + (e - first) * width;
      Eigen::Map<MatrixX> sse(p, n, static_cast<long>(H));
      double* windows = p + H * n;
      Eigen::Map<VectorX> sum(windows + H, n), sum2(windows + H + n, n);
      const MatrixX& X = states[e];
      for (long t = 0; t < X.rows(); ++t) sum += X.row(t).transpose(), sum2 += X.row(t).transpose().cwiseAbs2();
      p[width - 1] = static_cast<double>(X.rows());
      for (long k = d; k + shortest < X.rows(); ++k) {
        for (int lag = 0; lag <= d; ++lag) x_aug.segment(lag * n, n) = X.row(k - lag).transpose();
        VectorX z = model.Lift(x_aug);
        const long steps = std::min<long>(longest, X.rows() - 1 - k);
        for (long j = 0; j < steps; ++j) {
          z = model.StepLifted(z, inputs[e].row(k + j).transpose());
          if (slot[j + 1].empty()) continue;
          const VectorX predicted = model.C() * z;
          const VectorX truth = X.row(k + j + 1).transpose();
          for (size_t i : slot[j + 1]) {
            sse.col(static_cast<long>(i)) += (predicted - truth).cwiseAbs2();
            ++windows[i];
            if (sink) sink(e, k, horizons[i], predicted, truth);
          }
        }
      }
    }
  };
  // Distributed, a failure on any rank is every rank's (core/dist.hpp); else no collective at all
  // (select and tune call this inside one rank's share).
  if (distributed) {
    dist::Checked(predict);
    partial = dist::BroadcastFromRoot(dist::GatherToRoot(partial));
  } else {
    predict();
  }
  std::vector<VectorX> sse(H, VectorX::Zero(n));
  std::vector<long> windows(H, 0);
  VectorX sum = VectorX::Zero(n), sum2 = VectorX::Zero(n);
  long samples = 0;
  for (size_t e = 0; e < states.size(); ++e) {
    const double* p = partial.data() + e * width;
    for (size_t i = 0; i < H; ++i) {
      sse[i] += Eigen::Map<const VectorX>(p + i * n, n);
      windows[i] += static_cast<long>(p[H * n + i]);
    }
    sum += Eigen::Map<const VectorX>(p + H * n + H, n);
    sum2 += Eigen::Map<const VectorX>(p + H * n + H + n, n);
    samples += static_cast<long>(p[width - 1]);
  }
  KOOPCTL_THROW_UNLESS(windows[std::min_element(horizons.begin(), horizons.end()) - horizons.begin()] > 0,
                       src << ": horizon: " << shortest << " steps (plus delay " << d
                           << ") is longer than every episode");
  ValidationResult result;
  result.names = model.state_names();
  const VectorX mean = sum / static_cast<double>(samples);
  const VectorX var = (sum2 / static_cast<double>(samples) - mean.cwiseAbs2()).cwiseMax(0.0);
  for (size_t i = 0; i < horizons.size(); ++i) {
    HorizonError h;
    h.horizon = horizons[i];
    h.windows = windows[i];
    KOOPCTL_THROW_UNLESS(h.windows > 0, src << ": horizon: " << h.horizon << " steps (plus delay " << d
                                            << ") is longer than every episode");
    h.rmse = (sse[i] / static_cast<double>(h.windows)).cwiseSqrt();
    h.nrmse.resize(n);
    for (int s = 0; s < n; ++s) h.nrmse[s] = var[s] > 0 ? h.rmse[s] / std::sqrt(var[s]) : h.rmse[s];
    result.per_horizon.push_back(std::move(h));
  }
  result.horizon = result.per_horizon[0].horizon;
  result.rmse = result.per_horizon[0].rmse;
  result.nrmse = result.per_horizon[0].nrmse;
  result.windows = result.per_horizon[0].windows;
  return result;
}

std::vector<int> ParseHorizons(const std::string& text, const std::string& key) {
  auto number = [&](std::string_view item) {
    int v = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    KOOPCTL_THROW_UNLESS(ec == std::errc() && ptr == item.data() + item.size() && v >= 1 && v <= 100000000,
                         key << ": expected horizons as N, N1,N2,... or A:B (integers >= 1), got '" << text << "'");
    return v;
  };
  std::vector<int> out;
  const std::string_view all(text);
  if (all.find(':') != std::string_view::npos) {
    std::vector<int> parts;
    size_t start = 0;
    while (true) {
      const size_t colon = all.find(':', start);
      parts.push_back(number(all.substr(start, colon == std::string_view::npos ? colon : colon - start)));
      if (colon == std::string_view::npos) break;
      start = colon + 1;
    }
    KOOPCTL_THROW_UNLESS((parts.size() == 2 || parts.size() == 3) && parts[0] <= parts[1],
                         key << ": expected A:B or A:B:STEP with A <= B, got '" << text << "'");
    const int step = parts.size() == 3 ? parts[2] : 1;
    KOOPCTL_THROW_UNLESS((parts[1] - parts[0]) / step < 100000, key << ": at most 100000 horizons, got '" << text << "'");
    for (int h = parts[0]; h <= parts[1]; h += step) out.push_back(h);
    return out;
  }
  size_t start = 0;
  while (true) {
    const size_t comma = all.find(',', start);
    out.push_back(number(all.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  std::vector<int> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  KOOPCTL_THROW_UNLESS(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end(),
                       key << ": a horizon appears twice in '" << text << "'");
  return out;
}

}  // namespace koopctl::koopman
