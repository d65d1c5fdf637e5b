#include "koopctl/fractional/operator.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"
#include "koopctl/fractional/exact_operator.hpp"
#include "koopctl/fractional/fast_operator.hpp"

namespace koopctl::fractional {

Form ParseForm(const std::string& text, const std::string& key) {
  return schema::ParseEnum<Form>(text, key);
}

Method ParseMethod(const std::string& text, const std::string& key) {
  return schema::ParseEnum<Method>(text, key);
}

std::string ToString(Form form) { return schema::ToName(form); }

std::string ToString(Method method) { return schema::ToName(method); }

void OperatorOptions::Validate(const std::string& where) const {
  KOOPCTL_THROW_UNLESS(method == Method::kExact || method == Method::kFast,
                       where << ".method: unknown value " << static_cast<int>(method));
  // Below ~1e-14 the weights themselves carry more rounding than that (recurrence, exp). The
  // reader declares the same range (kToleranceRange), so a file is refused with its key path.
  KOOPCTL_THROW_UNLESS(kToleranceRange.Contains(tolerance),
                       where << ".tolerance: expected " << kToleranceRange.Describe() << ", got " << tolerance);
  KOOPCTL_THROW_UNLESS(max_samples >= 1, where << ".max_samples: expected >= 1, got " << max_samples);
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
