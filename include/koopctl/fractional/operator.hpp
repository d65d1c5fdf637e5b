#pragma once
// Streaming Grünwald–Letnikov fractional operators on a uniform sample grid.
//
// A FractionalOperator of order a (a > 0: derivative D^a; a < 0: fractional integral D^-|a|)
// consumes the samples f_0, f_1, ... of a signal with `channels` components taken every h seconds
// (f_k = f(k h), the lower terminal is t = 0) and returns after each push the GL approximation
//
//     D^a f(t_n) ≈ h^(-a) Σ_{k=0..n} w_k f_{n-k},   w_0 = 1,  w_k = w_{k-1} (1 - (a + 1) / k),
//
// which is first order in h. The weights come from the recurrence, never from gamma-function
// binomials (those overflow for large k).
//
// Form: Riemann–Liouville applies the sum to f itself; Caputo applies it to f - f_0 (for a < 0
// the two coincide, and Caputo is accepted and means RL). Method: kExact keeps the full memory
// (cost O(n) per push); kFast has near-constant cost per push with a user-set tolerance.
// Neither truncates the memory: the tail of a fractional integral does not vanish.
//
// Orders: kExact accepts a in (-1, 0) ∪ (0, 2) (Caputo only up to a = 1: for 1 < a < 2 the Caputo
// derivative also subtracts t f'(0), which a sample stream cannot know; take D^(a-1) of f' instead).
// kFast accepts 0 < |a| < 1 and guarantees, for every push,
//     |fast - exact| <= eps_w h^(-a) Σ_{k>=K0} |w_k| |f_{n-k}|,
// with eps_w <= tolerance the relative weight error it measured at construction (see
// fast_operator.hpp; FastOperator::weight_error_bound()). Both forms, any number of channels.
//
// Most users want MakeOperator(); the concrete classes are in exact_operator.hpp and
// fast_operator.hpp.

#include <memory>
#include <span>
#include <string>

#include "koopctl/core/schema.hpp"

namespace koopctl::fractional {

enum class Form { kRiemannLiouville, kCaputo };
enum class Method { kExact, kFast };
inline std::span<const schema::Choice<Form>> Choices(Form) {
  static constexpr schema::Choice<Form> kNames[] = {{Form::kRiemannLiouville, "rl", true},
                                                    {Form::kRiemannLiouville, "riemann_liouville"},
                                                    {Form::kCaputo, "caputo"}};
  return kNames;
}
inline std::span<const schema::Choice<Method>> Choices(Method) {
  static constexpr schema::Choice<Method> kNames[] = {{Method::kExact, "exact"}, {Method::kFast, "fast"}};
  return kNames;
}

/// Parses "rl" / "riemann_liouville" / "caputo" and "exact" / "fast"; throws InputError naming `key`.
Form ParseForm(const std::string& text, const std::string& key);
Method ParseMethod(const std::string& text, const std::string& key);
std::string ToString(Form form);
std::string ToString(Method method);

struct OperatorOptions {
  /// The tolerances the fast method supports (soe.hpp): [1e-14, 1e-2].
  static constexpr Range kToleranceRange{1e-14, 1e-2, false, false};
  Method method = Method::kExact;
  /// kFast only: bound on the relative error of the compressed weights (see the method's doc).
  double tolerance = 1e-10;
  /// Largest number of samples the operator will see (kFast may size its compression from it).
  long max_samples = 100'000'000;
  /// Throws InputError naming the field (under `where`, the block's location) and the bad value.
  void Validate(const std::string& where = "fractional") const;
};

class FractionalOperator {
 public:
  virtual ~FractionalOperator() = default;

  /// Pushes f_n (size channels()) and writes D^a f(t_n) (size channels()) to `out`.
  virtual void Push(std::span<const double> f, std::span<double> out) = 0;
  /// Forgets the history: the next push is f_0 again.
  virtual void Reset() = 0;
  virtual std::unique_ptr<FractionalOperator> Clone() const = 0;

  virtual double order() const = 0;
  virtual double step() const = 0;
  virtual int channels() const = 0;
  virtual Form form() const = 0;
  /// Number of samples pushed since construction or the last Reset().
  virtual long samples() const = 0;
};

/// Builds an operator of order `order` (0 < |order| < 1 for kFast; order in (-1, 0) ∪ (0, 2) for
/// kExact, order <= 1 with Caputo), step h > 0, `channels` >= 1. Throws InputError on bad
/// arguments (the message names the argument and its value), and InputError if kFast cannot meet
/// `options.tolerance`.
std::unique_ptr<FractionalOperator> MakeOperator(double order, double h, int channels, Form form,
                                                 const OperatorOptions& options = {});

}  // namespace koopctl::fractional
