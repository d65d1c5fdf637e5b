#include "koopctl/app/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace koopctl::app {
namespace {

// Three significant digits: the precision the verdicts quote (the JSON keeps full precision).
std::string N(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string Ms(double seconds) { return N(seconds * 1e3) + " ms"; }

double MaxAbs(const RunNumbers& r) { return std::max(std::abs(r.e1_4s), std::abs(r.e2_4s)); }

}  // namespace

Json Claim::ToJson() const {
  return {{"id", id}, {"claim", claim}, {"criterion", criterion},
          {"measured", measured}, {"holds", holds}, {"verdict", verdict}};
}

RunNumbers RunNumbers::From(const Json& run) {
  const Json& m = run["metrics"];
  const auto sum = [&](const char* key) { return m[key][0].get<double>() + m[key][1].get<double>(); };
  RunNumbers r;
  if (m["error_at"].contains("4")) {
    r.e1_4s = m["error_at"]["4"][0].get<double>();
    r.e2_4s = m["error_at"]["4"][1].get<double>();
  } else {  // a run that diverged before 4 s: its error there is unbounded
    r.e1_4s = r.e2_4s = std::numeric_limits<double>::infinity();
  }
  r.effort = sum("effort");
  r.torque_variation = sum("torque_variation");
  r.oscillation = std::max(m["oscillation"][0].get<double>(), m["oscillation"][1].get<double>());
  r.ok = run["status"] == "ok";
  return r;
}

Claim PidError4s(const RunNumbers& pid, const RunNumbers& other_output) {
  Claim c;
  c.id = "pid_error_4s";
  c.claim = "PID tracking error of joint 1 at t = 4 s is around 0.5";
  c.criterion = "|e1(4 s)| of the problem's PID within " + N(kPidErrorTarget) + " ± " + N(kPidErrorBand) +
                " rad; the other reading of eq. (6) (torque or acceleration output) is measured beside it";
  const double e = std::abs(pid.e1_4s), other = std::abs(other_output.e1_4s);
  c.measured = {{"e1_4s", e}, {"e1_4s_other_output", other}, {"target", kPidErrorTarget}, {"band", kPidErrorBand}};
  c.holds = std::abs(e - kPidErrorTarget) <= kPidErrorBand;
  c.verdict = c.holds ? "reproduced: |e1(4 s)| = " + N(e) + " rad is within 0.5 ± 0.1"
                      : "not reproduced: |e1(4 s)| = " + N(e) + " rad is outside 0.5 ± 0.1 (the other output reading gives " +
                            N(other) + " rad)";
  return c;
}

Claim KfosmcZeroError(const RunNumbers& kfosmc_arm, const RunNumbers& model_space) {
  Claim c;
  c.id = "kfosmc_zero_error";
  c.claim = "KFOSMC tracking error is zero";
  c.criterion = "on the arm, |e_j(4 s)| <= " + N(kZeroErrorTolerance) +
                " rad for both joints; the paper's model-space KFOSMC (which drives dy/dt = K y + u, not the arm) "
                "is measured beside it";
  const double arm = MaxAbs(kfosmc_arm), model = MaxAbs(model_space);
  const bool model_holds = model <= kZeroErrorTolerance;
  c.measured = {{"arm_max_abs_e_4s", arm}, {"model_space_max_abs_e_4s", model}, {"tolerance", kZeroErrorTolerance}};
  c.holds = arm <= kZeroErrorTolerance;
  c.verdict = std::string(c.holds ? "holds on the arm" : "does not hold on the arm") + ": max |e(4 s)| = " + N(arm) +
              " rad; in model space " + N(model) + " rad (" + (model_holds ? "zero there" : "also above the tolerance") +
              ", and a law that drives its own linear model proves no tracking of the robot)";
  return c;
}

Claim FosmcOscillation(const RunNumbers& pid, const RunNumbers& fosmc, const RunNumbers& kfosmc_arm,
                       const RunNumbers& model_space) {
  Claim c;
  c.id = "fosmc_oscillation";
  c.claim = "FOSMC creates oscillation; KFOSMC does not";
  const double floor = 1 / std::numbers::pi;
  c.criterion = "oscillation index = reversals per second of the velocity error ė = q̇_d - q̇ after t = 1 s (a "
                "reversal: ė crosses a ±1e-3 rad/s band), max over joints; holds if FOSMC's is at least " +
                N(kOscillationFactor) + " × KFOSMC's (arm) and at least " + N(kOscillationFactor) +
                " × 1/π = " + N(kOscillationFactor * floor) + "/s (1/π: a residual error at the reference's 1 rad/s)";
  c.measured = {{"oscillation_per_s", {{"pid", pid.oscillation}, {"fosmc", fosmc.oscillation},
                                       {"kfosmc", kfosmc_arm.oscillation}, {"kfosmc_model_space", model_space.oscillation}}},
                {"torque_variation", {{"pid", pid.torque_variation}, {"fosmc", fosmc.torque_variation},
                                      {"kfosmc", kfosmc_arm.torque_variation},
                                      {"kfosmc_model_space", model_space.torque_variation}}}};
  c.holds = fosmc.oscillation >= kOscillationFactor * kfosmc_arm.oscillation &&
            fosmc.oscillation >= kOscillationFactor * floor;
  c.verdict = std::string(c.holds ? "holds" : "not reproduced") + ": ė reversals per second after 1 s: FOSMC " +
              N(fosmc.oscillation) + ", KFOSMC (arm) " + N(kfosmc_arm.oscillation) + ", PID " + N(pid.oscillation) +
              "; Σ|Δτ| FOSMC " + N(fosmc.torque_variation) + ", KFOSMC " + N(kfosmc_arm.torque_variation) + ", PID " +
              N(pid.torque_variation);
  return c;
}

Claim KfosmcEffort(const RunNumbers& pid, const RunNumbers& fosmc, const RunNumbers& kfosmc_arm,
                   const RunNumbers& model_space) {
  Claim c;
  c.id = "kfosmc_effort";
  c.claim = "KFOSMC control signals are reduced significantly against PID and FOSMC";
  c.criterion = "on the arm, KFOSMC's ∫τ² dt (both joints) at most " + N(kEffortRatio) +
                " × PID's and at most " + N(kEffortRatio) +
                " × FOSMC's; the model-space run's ∫u² dt (u an acceleration-level input on the model) is measured beside it";
  c.measured = {{"effort", {{"pid", pid.effort}, {"fosmc", fosmc.effort}, {"kfosmc", kfosmc_arm.effort},
                            {"kfosmc_model_space", model_space.effort}}},
                {"ratio", kEffortRatio}};
  c.holds = kfosmc_arm.effort <= kEffortRatio * pid.effort && kfosmc_arm.effort <= kEffortRatio * fosmc.effort;
  c.verdict = std::string(c.holds ? "holds on the arm" : "does not hold on the arm") + ": ∫τ² dt KFOSMC " +
              N(kfosmc_arm.effort) + " against PID " + N(pid.effort) + " and FOSMC " + N(fosmc.effort) +
              "; the model-space input has ∫u² dt = " + N(model_space.effort) + ", an acceleration-level input on the model, no torque";
  return c;
}

Claim CoriolisEnergy(double drift_paper, double drift_lagrange) {
  Claim c;
  c.id = "coriolis_energy";
  c.claim = "Appendix A's Coriolis term (second row -M2 L1 L2 sin θ2 θ̇1 θ̇2) models the arm";
  c.criterion = "the free arm with it conserves energy: max |E(t) - E(0)| over 10 s from q = (0.3, 0.2), "
                "q̇ = (0.1, -0.2) at most " + N(kEnergyTolerance) +
                " J (Dormand–Prince, rtol = atol = 1e-12); the Lagrangian term is measured beside it";
  c.measured = {{"drift_paper_J", drift_paper}, {"drift_lagrange_J", drift_lagrange}, {"tolerance_J", kEnergyTolerance}};
  c.holds = drift_paper <= kEnergyTolerance;
  const bool lagrange_ok = drift_lagrange <= kEnergyTolerance;
  c.verdict = std::string(c.holds ? "holds" : "does not hold") + ": the appendix term drifts by " + N(drift_paper) +
              " J; the Lagrangian term by " + N(drift_lagrange) + " J (" +
              (lagrange_ok ? "conserved; koopctl's default" : "also drifting: check the integrator") + ")";
  return c;
}

Claim FosmcSampling(double stable_period, double diverged_period) {
  Claim c;
  c.id = "fosmc_sampling";
  c.claim = "FOSMC with K_r = 10, α = 10, β = 5, μ = 0.75 controls the arm (simulated with ode45; the paper gives "
            "no sample grid for the GL operators)";
  c.criterion = "the sampled loop (GL operators at the control period, zero-order hold) stays stable over the "
                "whole horizon at a control period of " + Ms(kUsablePeriod) +
                "; the stability boundary is bisected to 2 µs";
  c.measured = {{"stable_period", stable_period}, {"diverged_period", diverged_period}, {"usable_period", kUsablePeriod}};
  c.holds = stable_period >= kUsablePeriod;
  c.verdict = std::string(c.holds ? "holds" : "does not hold") + ": stable at " + Ms(stable_period) +
              ", diverges at " + Ms(diverged_period) + " (the GL feed-through α T^-μ of the newest ė)";
  return c;
}

Claim FosmcSliding(double corrected, double shortcut, double printed) {
  Claim c;
  c.id = "fosmc_sliding";
  c.claim = "The FOSMC law makes the surface slide, ṡ = -K_r s (eqs. 13-14)";
  c.criterion = "from the paper's initial error, max |s_j| over t in [1 s, t_final] at most " + N(kSlidingTolerance) +
                " for the problem's law (s(0⁺) = ė(0) = 1 decays as exp(-K_r t) to 5e-5 by 1 s); the shortcut and "
                "the printed law are measured beside it";
  c.measured = {{"max_abs_s_after_1s", {{"problem_law", corrected}, {"shortcut", shortcut}, {"paper", printed}}},
                {"tolerance", kSlidingTolerance}};
  c.holds = corrected <= kSlidingTolerance;
  c.verdict = std::string(c.holds ? "holds for the problem's law" : "does not hold for the problem's law") +
              ": max |s| after 1 s = " + N(corrected) + "; shortcut " + N(shortcut) + ", printed law " + N(printed);
  return c;
}

}  // namespace koopctl::app
