#include "koopctl/sim/simulation.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "koopctl/core/error.hpp"
#include "koopctl/model/linear_plant.hpp"
#include "koopctl/model/two_link_arm.hpp"
#include "koopctl/sim/integrators.hpp"

namespace koopctl::sim {
namespace {

// Step counts are kept in `long` and loop indices are converted to double (t_k = k T): below 2^53
// both are exact.
constexpr double kMaxCountableSteps = 9007199254740992.0;  // 2^53
constexpr double kMaxSubsteps = 2147483647.0;              // substeps() returns int

}  // namespace

long SimOptions::samples() const {
  const double ratio = t_final / control_period;
  const double nearest = std::round(ratio);
  return static_cast<long>(std::abs(ratio - nearest) < 1e-9 * std::max(1.0, ratio) ? nearest
                                                                                   : std::ceil(ratio));
}

int SimOptions::substeps() const {
  return std::max(1, static_cast<int>(std::ceil(control_period / max_step - 1e-9)));
}

void SimOptions::Validate(const std::string& where) const {
  const auto positive = [&](double v, const char* key) {
    KOOPCTL_THROW_UNLESS(std::isfinite(v) && v > 0,
                         where << "." << key << ": expected a finite value > 0, got " << v);
  };
  positive(t_final, "t_final");
  positive(control_period, "control_period");
  positive(max_step, "max_step");
  positive(rtol, "rtol");
  positive(atol, "atol");
  positive(max_velocity, "max_velocity");
  KOOPCTL_THROW_UNLESS(control_period <= t_final, where << ".control_period: expected at most t_final = "
                                                      << t_final << ", got " << control_period);
  // Counted in double before anything is converted to an integer: t_final / control_period can
  // exceed every integer type (control_period = 1e-300), and the cast would then be undefined.
  const double samples = std::ceil(t_final / control_period - 1e-9);
  const double substeps = integrator == Integrator::kRk4 ? std::max(1.0, std::ceil(control_period / max_step - 1e-9)) : 1;
  const double steps = samples * substeps;
  KOOPCTL_THROW_UNLESS(std::isfinite(steps) && steps <= kMaxCountableSteps && substeps <= kMaxSubsteps,
                       where << ".control_period: t_final = " << t_final << " s at control_period = "
                             << control_period << " s (max_step = " << max_step << " s) is " << steps
                             << " integration steps, too many to count; expected at most " << kMaxCountableSteps);
  KOOPCTL_THROW_UNLESS(steps <= max_steps,
                       where << ": t_final = " << t_final << " s at control_period = "
                                                << control_period << " s would take " << steps
                                                << " integration steps, more than max_steps = "
                                                << max_steps);
}

Integrator ParseIntegrator(const std::string& text, const std::string& key) {
  return schema::ParseEnum<Integrator>(text, key);
}

namespace {

// The plant kinds the one loop below integrates. Each holds the input of the current control
// period (Hold), gives the state derivative under it (Derivative), and says how the command
// becomes that input (Apply).

// Any manipulator, through its PlantData.
struct ArmKind {
  using State = StateVec;
  static constexpr const char* kInput = "torque";
  const model::ManipulatorPlant& plant;
  const Disturbance& disturbance;
  const bool disturbed;
  const int joints;
  const std::unique_ptr<model::PlantData> data = plant.CreateData();
  const JointVec no_disturbance = JointVec::Zero(joints);
  JointVec tau = JointVec::Zero(joints);

  JointVec Apply(const JointVec& command) const { return plant.Saturate(command); }
  void Hold(const JointVec& input) { tau = input; }
  State Derivative(double s, const State& y) const {
    State dy(2 * joints);
    dy.head(joints) = y.tail(joints);
    dy.tail(joints) = plant.Acceleration(y.head(joints), y.tail(joints), tau,
                                         disturbed ? disturbance.Eval(s) : no_disturbance, data.get());
    return dy;
  }
};

// The paper's arm on fixed-size vectors: its closed form without a virtual call or a run-time
// sized copy per right-hand side (issue 17: the general kind made the paper's PID run 1.3x
// dearer). The same operations as ArmKind, so the same bits.
struct TwoLinkKind {
  using State = Eigen::Vector4d;
  static constexpr const char* kInput = "torque";
  const model::TwoLinkArm& arm;
  const Disturbance& disturbance;
  const bool disturbed;
  Vec2 tau = Vec2::Zero();

  JointVec Apply(const JointVec& command) const { return arm.Saturate(command); }
  void Hold(const JointVec& input) { tau = input; }
  State Derivative(double s, const State& y) const {
    const Vec2 q = y.head<2>(), dq = y.tail<2>();
    State dy;
    dy << dq, arm.Acceleration2(q, dq, tau, disturbed ? Vec2(disturbance.Eval(s)) : Vec2::Zero());
    return dy;
  }
};

// A linear model dy/dt = K y + u (model/linear_plant.hpp): no limit, no disturbance.
struct LinearKind {
  using State = StateVec;
  static constexpr const char* kInput = "input";
  const model::LinearPlant& plant;
  JointVec u = JointVec::Zero(plant.num_inputs());

  JointVec Apply(const JointVec& command) const { return command; }
  void Hold(const JointVec& input) { u = input; }
  State Derivative(double, const State& y) const { return plant.Derivative(y, u); }
};

// The closed loop, once for every plant kind.
template <class Kind>
SimResult Loop(Kind& kind, int joints, control::Controller& controller, const Reference& reference,
               const InitialState& start, const SimOptions& options, const std::vector<Observer>& observers) {
  using State = typename Kind::State;
  controller.Reset();
  const long n = options.samples();
  const double T = options.control_period;
  const int substeps = options.substeps();
  const double h = T / substeps;

  std::vector<double> signals(controller.SignalNames().size());
  State x = State::Zero(2 * joints);
  x << start.q, start.dq;
  SimResult result;
  DormandPrinceState dopri;
  // simulation.max_steps caps the adaptive integrator too (Validate() could only count one step
  // per control period); running out ends the run as diverged, with the reason.
  const DormandPrinceOptions dopri_options{options.rtol, options.atol, 1e-12,
                                           static_cast<long>(std::min(options.max_steps, kMaxCountableSteps))};
  const auto f = [&kind](double s, const State& y) { return kind.Derivative(s, y); };
  for (long k = 0; k <= n; ++k) {
    // t_k = k T (not accumulated, so that the grid does not drift).
    const double t = k == n ? options.t_final : static_cast<double>(k) * T;
    const ReferenceSample ref = reference.Eval(t);
    const control::ControlInput in{t, x.head(joints), x.tail(joints), ref.q, ref.dq, ref.ddq, &reference};
    const JointVec command = controller.Compute(in);
    controller.Signals(signals);
    result.t_end = t;
    // The state at the last sample passed to the observers, kept once the loop ends (not copied
    // at every sample).
    const auto keep_state = [&] {
      result.q_final = in.q;
      result.dq_final = in.dq;
    };
    if (!command.allFinite()) {
      keep_state();
      result.status = SimStatus::kDiverged;
      result.message = std::string("controller returned a non-finite ") + Kind::kInput;
      break;
    }
    const JointVec input = kind.Apply(command);
    if constexpr (std::is_same_v<Kind, LinearKind>) {
      // The linear plant's input has 2N entries; its first N are recorded as tau1..tauN.
      const JointVec tau = input.head(joints), tau_command = command.head(joints);
      const Sample sample{t, in.q, in.dq, tau, tau_command, ref, signals};
      for (const auto& observe : observers) observe(sample);
    } else {
      const Sample sample{t, in.q, in.dq, input, command, ref, signals};
      for (const auto& observe : observers) observe(sample);
    }
    ++result.samples;
    if (k == n) {
      keep_state();
      break;
    }

    kind.Hold(input);
    const double t_next = static_cast<double>(k + 1) * T;
    bool step_ok = true;
    if (options.integrator == Integrator::kRk4) {
      for (int j = 0; j < substeps; ++j) x = Rk4Step(f, t + j * h, x, h);
      result.integrator_steps += substeps;
    } else {
      step_ok = IntegrateDormandPrince(f, t, std::min(t_next, options.t_final), x, dopri,
                                       dopri_options);
      result.integrator_steps = dopri.steps;
    }
    const bool finite = x.allFinite();
    if (!step_ok || !finite || x.tail(joints).cwiseAbs().maxCoeff() > options.max_velocity) {
      std::ostringstream why;
      if (!step_ok && dopri.steps >= dopri_options.max_steps) {
        why << "Dormand-Prince used up simulation.max_steps = " << options.max_steps << " steps";
      } else if (!step_ok) {
        why << "adaptive step size collapsed";
      } else if (!finite) {
        why << "state became non-finite";
      } else {
        why << "|dq| exceeded max_velocity = " << options.max_velocity << " rad/s";
      }
      why << " between t = " << t << " and t = " << t_next << " s";
      keep_state();
      result.status = SimStatus::kDiverged;
      result.message = why.str();
      result.t_end = t_next;
      break;
    }
  }
  return result;
}

}  // namespace

SimResult Simulate(const model::ManipulatorPlant& plant, control::Controller& controller,
                   const Reference& reference, const Disturbance& disturbance,
                   const InitialState& x0, const SimOptions& options,
                   const std::vector<Observer>& observers) {
  options.Validate();
  const model::LinearPlant* linear = controller.LinearModel();
  const int joints = linear ? linear->num_joints() : plant.num_joints();
  InitialState start = x0;  // one value stands for every joint, as in a problem file
  schema::ResolveJointFields(&start, joints, "initial_state", plant.description());
  if (linear) {
    LinearKind kind{*linear};
    return Loop(kind, joints, controller, reference, start, options, observers);
  }
  // Most runs have no disturbance: skip its virtual call at every RK4 stage (Eval would return 0).
  const bool disturbed = dynamic_cast<const NoDisturbance*>(&disturbance) == nullptr;
  if (const auto* arm = dynamic_cast<const model::TwoLinkArm*>(&plant)) {
    TwoLinkKind kind{*arm, disturbance, disturbed};
    return Loop(kind, joints, controller, reference, start, options, observers);
  }
  ArmKind kind{plant, disturbance, disturbed, joints};
  return Loop(kind, joints, controller, reference, start, options, observers);
}

}  // namespace koopctl::sim
