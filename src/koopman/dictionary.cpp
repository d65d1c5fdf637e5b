#include "koopctl/koopman/dictionary.hpp"

#include <algorithm>

#include "koopctl/core/config.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"
#include "dictionaries/builders.hpp"

namespace koopctl::koopman {

nlohmann::json Dictionary::ToJson() const { return nlohmann::json(DictionarySpec::ToJson(Spec())); }

void Dictionary::Lift(const VectorX& x, const VectorX& u, double* out) const {
  KOOPCTL_DEMAND(x.size() >= static_cast<Eigen::Index>(state_dim()) * (delay() + 1));
  KOOPCTL_DEMAND(u.size() == input_dim() || input_dim() == 0);
  DoLift(x.data(), u.data(), out);
}

VectorX Dictionary::Lift(const VectorX& x, const VectorX& u) const {
  VectorX out(size());
  Lift(x, u, out.data());
  return out;
}

std::vector<std::string> DictionaryTypes() { return schema::internal::TypeNames<DictionaryVariant>(); }

std::unique_ptr<Dictionary> MakeDictionary(const DictionarySpec& spec, const DictionaryContext& context) {
  return std::visit([&](const auto& alt) { return internal::Build(alt, context); }, spec.value);
}

namespace internal {

int ResolveState(const Json& ref, const DictionaryContext& context, const std::string& where) {
  const int n = static_cast<int>(context.state_names.size());
  if (ref.is_number_integer()) {
    const int i = ref.get<int>();
    KOOPCTL_THROW_UNLESS(i >= 0 && i < n, where << ": expected a state index in [0, " << n << "), got " << i);
    return i;
  }
  KOOPCTL_THROW_UNLESS(ref.is_string(), where << ": expected a state name or index, got " << ref.dump());
  const auto it = std::find(context.state_names.begin(), context.state_names.end(), ref.get<std::string>());
  KOOPCTL_THROW_UNLESS(it != context.state_names.end(),
                       where << ": '" << ref.get<std::string>() << "' is not a state");
  return static_cast<int>(it - context.state_names.begin());
}

MatrixX StackedData(const DictionaryContext& context, const std::string& where, const std::string& what) {
  KOOPCTL_THROW_UNLESS(context.data != nullptr && !context.data->empty(),
                       where << ": " << what << " missing and no data to fit it from");
  Eigen::Index rows = 0;
  for (const auto& e : *context.data) rows += e.rows();
  KOOPCTL_THROW_UNLESS(rows > 0, where << ": no samples to fit " << what << " from");
  MatrixX all(rows, context.data->front().cols());
  Eigen::Index r = 0;
  for (const auto& e : *context.data) {
    all.middleRows(r, e.rows()) = e;
    r += e.rows();
  }
  return all;
}

}  // namespace internal
}  // namespace koopctl::koopman
