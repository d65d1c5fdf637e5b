#pragma once
// Excitation for data collection: τ = τ_PD + τ_x(t), where τ_x is a seeded excitation signal
// and τ_PD an optional stabilizing law Kp (q* - q) - Kd q̇ (+ Ĝ(q) with gravity compensation)
// toward a set point q*, so that the data cover the region a controller will visit.
//
// Signals (per joint, amplitude a_i):
//   multisine  Σ_j a_i sqrt(2/n) cos(ω_j t + φ_ij), ω_j = j·bandwidth/n, seeded phases (std = a_i)
//   chirp      a_i sin(2π (f0 t + (f1 - f0) t² / (2 T))), a linear sweep from f0 to f1 Hz over T
//   prbs       ±a_i, the sign redrawn every `hold` seconds (seeded)
//   random     uniform on [-a_i, a_i], redrawn every `hold` seconds (seeded)

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/model/manipulator_plant.hpp"

namespace koopctl::control {

class ExcitationSignal {
 public:
  virtual ~ExcitationSignal() = default;
  virtual Vec2 Eval(double t) const = 0;
};

/// Reads an excitation block ({"type", "amplitude", ...}) for an episode of `duration` seconds;
/// `seed` seeds its random draws. Finishes the node; errors name the key.
std::unique_ptr<ExcitationSignal> MakeExcitation(ConfigNode& node, double duration,
                                                 std::uint64_t seed);

struct StabilizerParams {
  Vec2 kp = Vec2::Zero(), kd = Vec2::Zero();
  bool gravity_compensation = false;
};

class ExcitationController final : public Controller {
 public:
  /// `plant` is needed only with gravity compensation.
  ExcitationController(std::shared_ptr<const ExcitationSignal> signal,
                       std::optional<StabilizerParams> stabilizer, Vec2 set_point,
                       std::shared_ptr<const model::ManipulatorPlant> plant);
  Vec2 Compute(const ControlInput& in) override;
  void Reset() override {}
  std::unique_ptr<Controller> Clone() const override;
  std::string type() const override { return "excitation"; }

 private:
  std::shared_ptr<const ExcitationSignal> signal_;
  std::optional<StabilizerParams> stabilizer_;
  Vec2 set_point_;
  std::shared_ptr<const model::ManipulatorPlant> plant_;
};

}  // namespace koopctl::control
