#include "koopctl/koopman/dictionaries/input_product.hpp"

#include <vector>

#include "koopctl/core/error.hpp"
#include "builders.hpp"

namespace koopctl::koopman {

InputProductDictionary::InputProductDictionary(std::unique_ptr<ConcatenatedDictionary> inner,
                                               std::vector<std::string> input_names)
    : inner_(std::move(inner)), input_names_(std::move(input_names)) {
  KOOPCTL_DEMAND(inner_->delay() == 0 && inner_->input_dim() == 0 && !input_names_.empty());
}

std::vector<std::string> InputProductDictionary::names() const {
  std::vector<std::string> out;
  for (const auto& psi : inner_->names())
    for (const auto& u : input_names_) out.push_back(psi + "*" + u);
  return out;
}

DictionarySpec InputProductDictionary::Spec() const {
  InputProductSpec spec;
  spec.dictionary = std::get<ConcatenationSpec>(inner_->Spec().value).items;
  return {spec};
}

void InputProductDictionary::DoLift(const double* x, const double* u, double* out) const {
  // Per-thread scratch keeps a const model safe to share between threads.
  thread_local std::vector<double> scratch;
  scratch.resize(inner_->size());
  inner_->DoLift(x, u, scratch.data());
  const int m = input_dim();
  for (int j = 0; j < inner_->size(); ++j)
    for (int i = 0; i < m; ++i) out[j * m + i] = scratch[j] * u[i];
}

bool InputProductDictionary::DoJacobian(const double* x, const double* u, double* jac) const {
  // ∂(ψ_j(x) u_i)/∂x = u_i ∂ψ_j/∂x.
  const int n = state_dim(), m = input_dim();
  thread_local std::vector<double> inner;
  inner.resize(static_cast<size_t>(inner_->size()) * n);
  if (!inner_->DoJacobian(x, u, inner.data())) return false;
  for (int j = 0; j < inner_->size(); ++j)
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < n; ++a) jac[(static_cast<size_t>(j) * m + i) * n + a] = inner[j * n + a] * u[i];
  return true;
}

namespace internal {

std::unique_ptr<Dictionary> Build(const InputProductSpec& spec, const DictionaryContext& context) {
  KOOPCTL_THROW_UNLESS(!context.input_names.empty(),
                       Join(context.where, "type") << ": input_product needs inputs, but `input` is empty");
  DictionaryContext inner_context = context;
  inner_context.where = Join(context.where, "dictionary");
  auto inner = BuildList(spec.dictionary, inner_context);
  KOOPCTL_THROW_UNLESS(inner->size() > 0, Join(context.where, "dictionary") << ": expected a non-empty list");
  KOOPCTL_THROW_UNLESS(inner->delay() == 0 && inner->input_dim() == 0,
                       Join(context.where, "dictionary")
                           << ": expected state dictionaries without delay or input_product inside input_product");
  return std::make_unique<InputProductDictionary>(std::move(inner), context.input_names);
}

}  // namespace internal
}  // namespace koopctl::koopman
