#pragma once
// The fractional sliding surface shared by FOSMC and KFOSMC, over N channels:
//
//   s = r + α D^μ e + β D^-μ e                        (paper eq. 8 with r = ė; eq. 35 with r = e)
//   w = α D^(1+μ) e + β D^(1-μ) e + K_r s            corrected (PAPER_NOTES item 3)
//   w = α μ D^(1+μ) e - β μ D^(1-μ) e + K_r s        paper (eqs. 12, 40 as printed)
//
// With r = ė (or e), an input that makes the plant follow q̈ = q̈_d + w (or ẏ = ẏ_d + w) gives
// ṡ = -K_r s with the corrected w; the caller maps that to its input. D^(1+μ) e is evaluated as D^μ ė
// from the caller's ė (measured velocities), not by differentiating e numerically.
//
// Forms: the derivative group (D^μ e, D^μ ė, D^(1-μ) e) and the integral group (D^-μ e) act
// either on the signal (Riemann–Liouville) or on its deviation from the first sample (Caputo).

#include <memory>
#include <span>

#include <Eigen/Core>

#include "koopctl/fractional/operator.hpp"

namespace koopctl::control {

enum class SurfaceVariant { kCorrected, kPaper };

template <int N>
class FractionalSurface {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  struct Params {
    Vec alpha, beta, kr;
    double mu = 0.75;
    SurfaceVariant variant = SurfaceVariant::kCorrected;
    fractional::Form derivative_form = fractional::Form::kCaputo;
    fractional::Form integral_form = fractional::Form::kRiemannLiouville;
    fractional::OperatorOptions fractional;
  };

  FractionalSurface(const Params& p, double period) : p_(p), period_(period) { MakeOperators(); }
  FractionalSurface(const FractionalSurface& o)
      : p_(o.p_),
        period_(o.period_),
        d_mu_e_(o.d_mu_e_->Clone()),
        d_mu_de_(o.d_mu_de_->Clone()),
        i_mu_e_(o.i_mu_e_->Clone()),
        d_1mmu_e_(o.d_1mmu_e_->Clone()),
        started_(o.started_),
        e0_(o.e0_),
        de0_(o.de0_),
        s_(o.s_) {}
  FractionalSurface& operator=(const FractionalSurface&) = delete;

  /// Pushes one sample (error e, its derivative de, the surface's leading term r) and returns w.
  Vec Update(const Vec& e, const Vec& de, const Vec& r) {
    if (!started_) {
      e0_ = e;
      de0_ = de;
      started_ = true;
    }
    using fractional::Form;
    const bool caputo_d = p_.derivative_form == Form::kCaputo;
    const bool caputo_i = p_.integral_form == Form::kCaputo;
    const Vec e_d = caputo_d ? Vec(e - e0_) : e;
    const Vec de_d = caputo_d ? Vec(de - de0_) : de;
    const Vec e_i = caputo_i ? Vec(e - e0_) : e;
    const Vec d_mu_e = Push(*d_mu_e_, e_d);
    const Vec d_mu_de = Push(*d_mu_de_, de_d);
    const Vec i_mu_e = Push(*i_mu_e_, e_i);
    const Vec d_1mmu_e = Push(*d_1mmu_e_, e_d);
    s_ = r + p_.alpha.cwiseProduct(d_mu_e) + p_.beta.cwiseProduct(i_mu_e);
    Vec w;
    if (p_.variant == SurfaceVariant::kCorrected) {
      w = p_.alpha.cwiseProduct(d_mu_de) + p_.beta.cwiseProduct(d_1mmu_e);
    } else {  // as printed: spurious factors μ and the sign of the β term
      w = p_.mu * p_.alpha.cwiseProduct(d_mu_de) - p_.mu * p_.beta.cwiseProduct(d_1mmu_e);
    }
    return w + p_.kr.cwiseProduct(s_);  // reaching law u_r = K_r s (eq. 13)
  }

  void Reset() {
    d_mu_e_->Reset();
    d_mu_de_->Reset();
    i_mu_e_->Reset();
    d_1mmu_e_->Reset();
    started_ = false;
    e0_.setZero();
    de0_.setZero();
    s_.setZero();
  }

  const Vec& s() const { return s_; }
  const Params& params() const { return p_; }

  /// New gains for the next run (a tuner's evaluation). The operators depend only on the order:
  /// they are rebuilt when mu changes (the fast operators' compression comes from a shared cache,
  /// fractional/soe.hpp, so each (order, horizon) is compressed once), and kept otherwise. The
  /// working state is reset.
  void SetParams(const Params& p) {
    const bool same_operators = p.mu == p_.mu && p.fractional.method == p_.fractional.method &&
                                p.fractional.tolerance == p_.fractional.tolerance &&
                                p.fractional.max_samples == p_.fractional.max_samples;
    p_ = p;
    if (!same_operators) MakeOperators();
    Reset();
  }

 private:
  void MakeOperators() {
    using fractional::Form;
    // Initial-value subtraction (the Caputo form) is done here, so the operators are all RL.
    d_mu_e_ = fractional::MakeOperator(p_.mu, period_, N, Form::kRiemannLiouville, p_.fractional);
    d_mu_de_ = fractional::MakeOperator(p_.mu, period_, N, Form::kRiemannLiouville, p_.fractional);
    i_mu_e_ = fractional::MakeOperator(-p_.mu, period_, N, Form::kRiemannLiouville, p_.fractional);
    d_1mmu_e_ = fractional::MakeOperator(1 - p_.mu, period_, N, Form::kRiemannLiouville, p_.fractional);
  }

  static Vec Push(fractional::FractionalOperator& op, const Vec& f) {
    Vec out;
    op.Push(std::span<const double>(f.data(), N), std::span<double>(out.data(), N));
    return out;
  }

  Params p_;
  double period_;
  std::unique_ptr<fractional::FractionalOperator> d_mu_e_, d_mu_de_, i_mu_e_, d_1mmu_e_;
  bool started_ = false;
  Vec e0_ = Vec::Zero(), de0_ = Vec::Zero(), s_ = Vec::Zero();
};

}  // namespace koopctl::control
