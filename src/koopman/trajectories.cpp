#include "koopctl/koopman/trajectories.hpp"

#include <algorithm>
#include <cmath>

#include "koopctl/core/error.hpp"
#include "data_select.hpp"

namespace koopctl::koopman {

void Trajectories::Validate() const {
  const std::string& s = source.empty() ? std::string("data") : source;
  KOOPCTL_THROW_UNLESS(std::isfinite(dt) && dt > 0, s << ": dt: expected a positive sample time, got " << dt);
  KOOPCTL_THROW_UNLESS(!states.empty(), s << ": expected at least one episode, got none");
  KOOPCTL_THROW_UNLESS(inputs.empty() || inputs.size() == states.size(),
                       s << ": expected " << states.size() << " input episodes, got " << inputs.size());
  for (size_t e = 0; e < states.size(); ++e) {
    KOOPCTL_THROW_UNLESS(states[e].cols() == static_cast<long>(state_names.size()),
                         s << ": episode " << e << ": expected " << state_names.size() << " state columns, got "
                           << states[e].cols());
    KOOPCTL_THROW_UNLESS(states[e].allFinite(), s << ": episode " << e << ": non-finite state value");
    const long input_cols = inputs.empty() ? 0 : inputs[e].cols();
    KOOPCTL_THROW_UNLESS(input_cols == static_cast<long>(input_names.size()),
                         s << ": episode " << e << ": expected " << input_names.size() << " input columns, got "
                           << input_cols);
    if (!inputs.empty()) {
      KOOPCTL_THROW_UNLESS(inputs[e].rows() == states[e].rows(),
                           s << ": episode " << e << ": " << states[e].rows() << " state rows but " << inputs[e].rows()
                             << " input rows");
      KOOPCTL_THROW_UNLESS(inputs[e].allFinite(), s << ": episode " << e << ": non-finite input value");
    }
  }
}

long Trajectories::samples() const {
  long n = 0;
  for (const auto& e : states) n += e.rows();
  return n;
}

namespace internal {

std::vector<MatrixX> SelectColumns(const Trajectories& data, const std::vector<std::string>& names, bool states,
                                   const std::string& key) {
  const auto& available = states ? data.state_names : data.input_names;
  std::vector<long> index;
  for (const auto& name : names) {
    const auto it = std::find(available.begin(), available.end(), name);
    KOOPCTL_THROW_UNLESS(it != available.end(), key << ": column '" << name << "' is not among the "
                                                    << (states ? "state" : "input") << " columns of " << data.source);
    index.push_back(it - available.begin());
  }
  std::vector<MatrixX> out;
  for (size_t e = 0; e < data.states.size(); ++e) {
    const MatrixX& source = states ? data.states[e] : (data.inputs.empty() ? MatrixX(data.states[e].rows(), 0) : data.inputs[e]);
    MatrixX m(source.rows(), static_cast<long>(index.size()));
    for (size_t c = 0; c < index.size(); ++c) m.col(static_cast<long>(c)) = source.col(index[c]);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace internal
}  // namespace koopctl::koopman
