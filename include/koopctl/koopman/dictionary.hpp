#pragma once
// Dictionaries: the observables ψ that lift a state into the space where a Koopman model is linear.
//
// Most users never touch a Dictionary directly: they list specs under the config key `dictionary`
// and Identify() builds them through MakeDictionary(). Implementations live in dictionaries/;
// MakeDictionary is the one factory that lists them all (DictionaryTypes()).
//
// Contract of every dictionary (checked for each registered type by dictionary_contract_test):
//  - It acts on the *augmented* state x̃ = [x_k, x_{k-1}, ..., x_{k-d}] (each x of size
//    state_dim() = n). Only the `delay` dictionary reads past samples; every other one reads the
//    leading n entries, so it may also be handed a plain x_k. Lift() needs at least
//    n * (delay() + 1) entries.
//  - An input-lifted dictionary (input_dim() = m > 0, type `input_product`) also reads u (size m);
//    its features are bilinear ψ(x) u and go into the input features φ of a model, not into the lift.
//  - Lift writes exactly size() finite values for finite input; names() has size() entries.
//  - Spec() is a spec that MakeDictionary() turns back into a dictionary whose Lift is bit-for-bit
//    the same *without data*: fitted quantities (k-means centers, Hermite scalings) are stored in it.
//  - StateIndex(i) is the position in the lift that equals x_k[i] exactly, or -1. A model uses it to
//    make its output matrix C an exact selection.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/core/types.hpp"
#include "koopctl/koopman/dictionary_spec.hpp"

namespace koopctl::koopman {

class Dictionary {
 public:
  virtual ~Dictionary() = default;

  virtual std::string type() const = 0;
  /// n: size of the current state x_k.
  virtual int state_dim() const = 0;
  /// Number of past samples read (x̃ has n (delay() + 1) entries).
  virtual int delay() const { return 0; }
  /// m for input-lifted dictionaries, 0 for state dictionaries.
  virtual int input_dim() const { return 0; }
  /// Number of lifted functions.
  virtual int size() const = 0;
  /// A readable name per lifted function, e.g. "q1^2*dq2", "rbf3(...)", "sin(q1+q2)".
  virtual std::vector<std::string> names() const = 0;
  /// The spec that rebuilds this dictionary exactly (see the contract above).
  virtual DictionarySpec Spec() const = 0;
  /// Spec() as JSON.
  nlohmann::json ToJson() const;
  /// Index in the lift equal to x_k[i], or -1.
  virtual int StateIndex(int /*i*/) const { return -1; }

  /// Writes ψ(x̃[, u]) to out[0 .. size()). `x` has at least n (delay() + 1) entries, `u` has
  /// input_dim() entries (ignored for state dictionaries). Throws LogicError on a size mismatch.
  void Lift(const VectorX& x, const VectorX& u, double* out) const;
  VectorX Lift(const VectorX& x, const VectorX& u = VectorX()) const;

  /// Unchecked hot-loop form: x has n (delay() + 1) entries, u has input_dim() entries.
  virtual void DoLift(const double* x, const double* u, double* out) const = 0;

  /// ∂ψ/∂x_k at (x̃, u): writes size() x n entries, row-major (jac[j * n + a] = ∂out_j/∂x_k[a]),
  /// and returns true; false (nothing written) where it is not provided (delay, which reads past
  /// samples). The multi-step fit reads it for the input_product features it rolls forward from
  /// the predicted state (fit_lbfgs.hpp). Unchecked, like DoLift.
  virtual bool DoJacobian(const double* /*x*/, const double* /*u*/, double* /*jac*/) const { return false; }
};

/// What a dictionary may need when it is built.
struct DictionaryContext {
  /// Names of the current-state components (size n); `of` lists may use them.
  std::vector<std::string> state_names;
  /// Names of the inputs (size m), for input_product.
  std::vector<std::string> input_names;
  /// Episodes of states (samples x n) to fit data-driven parts (k-means centers, scalings). Null
  /// when a saved model is loaded: the spec must then carry the fitted values.
  const std::vector<MatrixX>* data = nullptr;
  /// Seed for anything random (k-means).
  std::uint64_t seed = 0;
  /// "<source>: dictionary[i]", used to prefix every error message.
  std::string where;
};

/// Builds one dictionary from its spec (read and range-checked by DictionarySpec::Read). Throws
/// InputError at context.where for what needs the context: state names, data, sizes.
std::unique_ptr<Dictionary> MakeDictionary(const DictionarySpec& spec, const DictionaryContext& context);

/// Every registered type, in the registry's order (DictionaryVariant).
std::vector<std::string> DictionaryTypes();

}  // namespace koopctl::koopman
