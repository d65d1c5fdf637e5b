#include "koopctl/koopman/dictionaries/concatenation.hpp"

#include <algorithm>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"
#include "builders.hpp"

namespace koopctl::koopman {

ConcatenatedDictionary::ConcatenatedDictionary(int state_dim, std::vector<std::shared_ptr<const Dictionary>> items)
    : state_dim_(state_dim), items_(std::move(items)) {
  for (const auto& item : items_) {
    KOOPCTL_DEMAND(item->state_dim() == state_dim_);
    delay_ = std::max(delay_, item->delay());
    input_dim_ = std::max(input_dim_, item->input_dim());
    size_ += item->size();
  }
}

std::vector<std::string> ConcatenatedDictionary::names() const {
  std::vector<std::string> out;
  for (const auto& item : items_) {
    auto n = item->names();
    out.insert(out.end(), n.begin(), n.end());
  }
  return out;
}

DictionarySpec ConcatenatedDictionary::Spec() const {
  ConcatenationSpec spec;
  for (const auto& item : items_) spec.items.specs.push_back(item->Spec());
  return {spec};
}

int ConcatenatedDictionary::StateIndex(int i) const {
  int offset = 0;
  for (const auto& item : items_) {
    const int j = item->StateIndex(i);
    if (j >= 0) return offset + j;
    offset += item->size();
  }
  return -1;
}

void ConcatenatedDictionary::DoLift(const double* x, const double* u, double* out) const {
  for (const auto& item : items_) {
    item->DoLift(x, u, out);
    out += item->size();
  }
}

bool ConcatenatedDictionary::DoJacobian(const double* x, const double* u, double* jac) const {
  for (const auto& item : items_) {
    if (!item->DoJacobian(x, u, jac)) return false;
    jac += static_cast<size_t>(item->size()) * state_dim_;
  }
  return true;
}

namespace internal {

std::unique_ptr<ConcatenatedDictionary> BuildList(const DictionaryList& list, const DictionaryContext& context) {
  std::vector<std::shared_ptr<const Dictionary>> items;
  for (size_t i = 0; i < list.specs.size(); ++i) {
    DictionaryContext item_context = context;
    item_context.where = context.where + "[" + std::to_string(i) + "]";
    // Each item gets its own seed stream so that adding an item does not change another's k-means.
    item_context.seed = SubSeed(context.seed, i);
    items.push_back(MakeDictionary(list.specs[i], item_context));
  }
  return std::make_unique<ConcatenatedDictionary>(static_cast<int>(context.state_names.size()), std::move(items));
}

std::unique_ptr<Dictionary> Build(const ConcatenationSpec& spec, const DictionaryContext& context) {
  DictionaryContext inner = context;
  inner.where = Join(context.where, "items");
  return BuildList(spec.items, inner);
}

}  // namespace internal
}  // namespace koopctl::koopman
