#include "koopctl/koopman/validate.hpp"

#include <cmath>

#include "data_select.hpp"
#include "json_util.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman {

nlohmann::json ValidationResult::ToJson() const {
  return {{"horizon", horizon}, {"names", names}, {"rmse", internal::VectorToJson(rmse)},
          {"nrmse", internal::VectorToJson(nrmse)}, {"windows", windows}};
}

ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, int horizon) {
  data.Validate();
  const std::string& src = data.source.empty() ? std::string("data") : data.source;
  KOOPCTL_THROW_UNLESS(horizon >= 1, src << ": horizon: expected an integer >= 1, got " << horizon);
  const auto states = internal::SelectColumns(data, model.state_names(), true, src + ": state");
  const auto inputs = internal::SelectColumns(data, model.input_names(), false, src + ": input");
  const int n = model.state_dim(), d = model.delay();
  VectorX sse = VectorX::Zero(n), sum = VectorX::Zero(n), sum2 = VectorX::Zero(n);
  long windows = 0, samples = 0;
  VectorX x_aug(model.augmented_dim());
  for (size_t e = 0; e < states.size(); ++e) {
    const MatrixX& X = states[e];
    for (long t = 0; t < X.rows(); ++t) sum += X.row(t).transpose(), sum2 += X.row(t).transpose().cwiseAbs2();
    samples += X.rows();
    for (long k = d; k + horizon < X.rows(); ++k) {
      for (int lag = 0; lag <= d; ++lag) x_aug.segment(lag * n, n) = X.row(k - lag).transpose();
      VectorX z = model.Lift(x_aug);
      for (int j = 0; j < horizon; ++j) z = model.StepLifted(z, inputs[e].row(k + j).transpose());
      sse += (model.C() * z - X.row(k + horizon).transpose()).cwiseAbs2();
      ++windows;
    }
  }
  KOOPCTL_THROW_UNLESS(windows > 0, src << ": horizon: " << horizon << " steps (plus delay " << d
                                        << ") is longer than every episode");
  ValidationResult result;
  result.horizon = horizon;
  result.names = model.state_names();
  result.windows = windows;
  result.rmse = (sse / static_cast<double>(windows)).cwiseSqrt();
  const VectorX mean = sum / static_cast<double>(samples);
  const VectorX var = (sum2 / static_cast<double>(samples) - mean.cwiseAbs2()).cwiseMax(0.0);
  result.nrmse.resize(n);
  for (int i = 0; i < n; ++i) result.nrmse[i] = var[i] > 0 ? result.rmse[i] / std::sqrt(var[i]) : result.rmse[i];
  return result;
}

}  // namespace koopctl::koopman
