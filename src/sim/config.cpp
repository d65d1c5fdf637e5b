#include "koopctl/sim/config.hpp"

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::sim {

InitialState ReadInitialState(ConfigNode& node) {
  InitialState x0;
  x0.q = node.Joint("q", std::nullopt);
  x0.dq = node.Joint("dq", Vec2::Zero());
  node.Finish();
  return x0;
}

std::unique_ptr<Reference> MakeReference(ConfigNode& node, const std::filesystem::path& base_dir) {
  const std::string type = node.String("type", std::nullopt, {"sine", "constant", "piecewise_linear"});
  std::unique_ptr<Reference> reference;
  if (type == "sine") {
    reference = std::make_unique<SineReference>(
        node.Joint("amplitude", Vec2::Ones()), node.Joint("frequency", Vec2::Ones()),
        node.Joint("phase", Vec2::Zero()), node.Joint("offset", Vec2::Zero()));
  } else if (type == "constant") {
    reference = std::make_unique<ConstantReference>(node.Joint("value", std::nullopt));
  } else {
    const std::filesystem::path file = base_dir / node.String("file", std::nullopt);
    const CsvTable table = ReadCsv(file);
    const auto& t = table.columns[table.Column("t")];
    const auto& q1 = table.columns[table.Column("q1")];
    const auto& q2 = table.columns[table.Column("q2")];
    std::vector<Vec2> values;
    for (long r = 0; r < table.rows(); ++r) {
      KOOPCTL_THROW_UNLESS(r == 0 || t[r] > t[r - 1], table.source << ": line " << table.lines[r]
                                                                   << ", column t: time " << t[r]
                                                                   << " does not increase");
      values.emplace_back(q1[r], q2[r]);
    }
    reference = std::make_unique<PiecewiseLinearReference>(t, std::move(values));
  }
  node.Finish();
  return reference;
}

std::unique_ptr<Disturbance> MakeDisturbance(ConfigNode& node) {
  const std::string type =
      node.String("type", std::nullopt, {"none", "constant", "sine", "step", "noise"});
  std::unique_ptr<Disturbance> d;
  if (type == "none") {
    d = std::make_unique<NoDisturbance>();
  } else if (type == "constant") {
    d = std::make_unique<ConstantDisturbance>(node.Joint("value", std::nullopt));
  } else if (type == "sine") {
    d = std::make_unique<SineDisturbance>(node.Joint("amplitude", std::nullopt),
                                          node.Joint("frequency", Vec2::Ones()),
                                          node.Joint("phase", Vec2::Zero()));
  } else if (type == "step") {
    const double time = node.Number("time", std::nullopt, Range::NonNegative());
    d = std::make_unique<StepDisturbance>(time, node.Joint("value", std::nullopt));
  } else {
    const Vec2 stddev = node.Joint("stddev", std::nullopt, Range::NonNegative());
    const double bandwidth = node.Number("bandwidth", std::nullopt, Range::Positive());
    const long components = node.Integer("components", 64, Range::Closed(1, 100000));
    const long seed = node.Integer("seed", std::nullopt, Range::NonNegative());
    d = std::make_unique<BandLimitedNoise>(stddev, bandwidth, static_cast<int>(components),
                                           static_cast<std::uint64_t>(seed));
  }
  node.Finish();
  return d;
}

SimOptions ReadSimOptions(ConfigNode& node) {
  SimOptions o;
  o.t_final = node.Number("t_final", o.t_final, Range::Positive());
  o.control_period = node.Number("control_period", o.control_period, Range::Positive());
  o.integrator = ParseIntegrator(node.String("integrator", "rk4"), node.Where("integrator"));
  o.max_step = node.Number("max_step", o.max_step, Range::Positive());
  o.rtol = node.Number("rtol", o.rtol, Range::Positive());
  o.atol = node.Number("atol", o.atol, Range::Positive());
  o.max_velocity = node.Number("max_velocity", o.max_velocity, Range::Positive());
  o.max_steps = node.Number("max_steps", o.max_steps, Range::Positive());
  node.Finish();
  o.Validate(node.Location());
  return o;
}

}  // namespace koopctl::sim
