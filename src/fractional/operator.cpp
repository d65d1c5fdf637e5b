#include "koopctl/fractional/operator.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"
#include "koopctl/fractional/exact_operator.hpp"
#include "koopctl/fractional/fast_operator.hpp"

namespace koopctl::fractional {

Form ParseForm(const std::string& text, const std::string& key) {
  if (text == "rl" || text == "riemann_liouville") return Form::kRiemannLiouville;
  if (text == "caputo") return Form::kCaputo;
  KOOPCTL_THROW(key << ": expected \"rl\", \"riemann_liouville\" or \"caputo\", got \"" << text
                    << "\"");
}

Method ParseMethod(const std::string& text, const std::string& key) {
  if (text == "exact") return Method::kExact;
  if (text == "fast") return Method::kFast;
  KOOPCTL_THROW(key << ": expected \"exact\" or \"fast\", got \"" << text << "\"");
}

std::string ToString(Form form) {
  return form == Form::kCaputo ? "caputo" : "riemann_liouville";
}

std::string ToString(Method method) { return method == Method::kFast ? "fast" : "exact"; }

void OperatorOptions::Validate() const {
  KOOPCTL_THROW_UNLESS(method == Method::kExact || method == Method::kFast,
                       "fractional method: unknown value " << static_cast<int>(method));
  // Below ~1e-14 the weights themselves carry more rounding than that (recurrence, exp).
  KOOPCTL_THROW_UNLESS(std::isfinite(tolerance) && tolerance >= 1e-14 && tolerance <= 1e-2,
                       "fractional tolerance: expected a value in [1e-14, 1e-2], got "
                           << tolerance);
  KOOPCTL_THROW_UNLESS(max_samples >= 1,
                       "fractional max_samples: expected >= 1, got " << max_samples);
}

std::unique_ptr<FractionalOperator> MakeOperator(double order, double h, int channels, Form form,
                                                 const OperatorOptions& options) {
  options.Validate();
  if (options.method == Method::kFast) {
    return std::make_unique<FastOperator>(order, h, channels, form, options.tolerance,
                                          options.max_samples);
  }
  return std::make_unique<ExactOperator>(order, h, channels, form, options.max_samples);
}

}  // namespace koopctl::fractional
