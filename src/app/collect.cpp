#include "koopctl/app/collect.hpp"

#include <cmath>
#include <sstream>

#include "koopctl/control/controllers/excitation.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

struct Box {
  Vec2 lo, hi;
  Vec2 Draw(Rng& rng) const { return {rng.Uniform(lo[0], hi[0]), rng.Uniform(lo[1], hi[1])}; }
};

Box ReadBox(ConfigNode& node, const std::string& lo_key, const std::string& hi_key, Vec2 lo, Vec2 hi) {
  Box box{node.Joint(lo_key, lo), node.Joint(hi_key, hi)};
  for (int i = 0; i < 2; ++i) {
    KOOPCTL_THROW_UNLESS(box.lo[i] <= box.hi[i], node.Where(lo_key) << "[" << i << "] = " << box.lo[i]
                                                                    << " exceeds " << hi_key << "[" << i
                                                                    << "] = " << box.hi[i]);
  }
  return box;
}

}  // namespace

CollectedData CollectData(const model::ManipulatorPlant& plant, ConfigNode& node,
                          const sim::SimOptions& integration) {
  const long episodes = node.Integer("episodes", std::nullopt, Range::Closed(1, 1e6));
  const long samples = node.Integer("samples", std::nullopt, Range::Closed(2, 1e8));
  const double dt = node.Number("sample_time", std::nullopt, Range::Positive());
  const long seed = node.Integer("seed", std::nullopt, Range::NonNegative());
  // Held in memory until written: 6 doubles per sample in the matrices, and the CSV row (8
  // numbers of at most about 24 bytes with their commas).
  CheckMemory(static_cast<double>(episodes) * static_cast<double>(samples) * (6 * 8 + 8 * 24), node.Location(),
              std::to_string(episodes) + " episodes x " + std::to_string(samples) + " samples");
  Box q0{Vec2::Constant(-1), Vec2::Constant(1)}, dq0{Vec2::Zero(), Vec2::Zero()};
  if (node.Optional("initial_state")) {
    ConfigNode x0 = node.Child("initial_state");
    q0 = ReadBox(x0, "q_min", "q_max", q0.lo, q0.hi);
    dq0 = ReadBox(x0, "dq_min", "dq_max", dq0.lo, dq0.hi);
    x0.Finish();
  }
  Box set_point{Vec2::Zero(), Vec2::Zero()};
  std::optional<control::StabilizerParams> stabilizer;
  if (node.Optional("stabilizer")) {
    ConfigNode s = node.Child("stabilizer");
    control::StabilizerParams p;
    p.kp = s.Joint("kp", std::nullopt, Range::NonNegative());
    p.kd = s.Joint("kd", std::nullopt, Range::NonNegative());
    p.gravity_compensation = s.Boolean("gravity_compensation", true);
    s.Finish();
    stabilizer = p;
  }
  if (node.Optional("set_point")) {
    ConfigNode s = node.Child("set_point");
    set_point = ReadBox(s, "q_min", "q_max", set_point.lo, set_point.hi);
    s.Finish();
  }
  const Json& excitation = node.Raw("excitation");
  node.Finish();

  sim::SimOptions o = integration;
  o.control_period = dt;
  o.t_final = dt * static_cast<double>(samples - 1);
  o.Validate(node.Location());

  CollectedData out;
  out.data.dt = dt;
  out.data.state_names = {"q1", "q2", "dq1", "dq2"};
  out.data.input_names = {"tau1", "tau2"};
  out.data.source = node.source() + ": collect";
  // Header on the first line (pandas and numpy read it with defaults); provenance goes in the
  // sidecar FILE.csv.json (Provenance below).
  std::ostringstream csv;
  csv << "t,q1,q2,dq1,dq2,tau1,tau2,episode\n";
  std::shared_ptr<const model::ManipulatorPlant> shared_plant = plant.Clone();
  for (long e = 0; e < episodes; ++e) {
    const std::uint64_t episode_seed = SubSeed(static_cast<std::uint64_t>(seed), static_cast<std::uint64_t>(e));
    Rng rng(episode_seed);
    const sim::InitialState x0{q0.Draw(rng), dq0.Draw(rng)};
    const Vec2 target = set_point.Draw(rng);
    ConfigNode excitation_node(excitation, node.source(), node.path() + ".excitation");
    std::shared_ptr<const control::ExcitationSignal> signal =
        control::MakeExcitation(excitation_node, o.t_final, rng.Bits());
    control::ExcitationController controller(signal, stabilizer, target, shared_plant);
    MatrixX states(samples, 4), inputs(samples, 2);
    long k = 0;
    const auto record = [&](const sim::Sample& s) {
      states.row(k) << s.q[0], s.q[1], s.dq[0], s.dq[1];
      inputs.row(k) << s.tau[0], s.tau[1];
      csv << FormatDouble(s.t) << ',' << FormatDouble(s.q[0]) << ',' << FormatDouble(s.q[1]) << ','
          << FormatDouble(s.dq[0]) << ',' << FormatDouble(s.dq[1]) << ',' << FormatDouble(s.tau[0])
          << ',' << FormatDouble(s.tau[1]) << ',' << e << '\n';
      ++k;
    };
    const sim::SimResult r = sim::Simulate(plant, controller, sim::ConstantReference(target),
                                           sim::NoDisturbance(), x0, o, {record});
    if (r.status != sim::SimStatus::kOk || k != samples) {
      throw RunError(node.Location() + ": episode " + std::to_string(e) + " diverged (" + r.message +
                     "); lower the excitation amplitude or add a stabilizer");
    }
    out.data.states.push_back(std::move(states));
    out.data.inputs.push_back(std::move(inputs));
  }
  out.csv = csv.str();
  out.summary = {{"episodes", episodes}, {"samples", samples}, {"sample_time", dt}, {"seed", seed}};
  return out;
}

Json Provenance(const CollectedData& collected, const std::string& command, const std::string& problem) {
  Json p = collected.summary;
  p["koopctl_version"] = kVersion;
  p["command"] = command;
  p["problem"] = problem;
  p["columns"] = {"t", "q1", "q2", "dq1", "dq2", "tau1", "tau2", "episode"};
  p["note"] = "provenance of the CSV beside this file; each episode draws from the stream SubSeed(seed, episode)";
  return p;
}

std::filesystem::path SidecarPath(const std::filesystem::path& csv) {
  std::filesystem::path sidecar = csv;
  sidecar += ".json";  // appended in place: GCC 12 warns falsely (-Wrestrict) on string + ".json"
  return sidecar;
}

Json Collect(const CollectArgs& args) {
  io::GuardOutputs({args.problem}, {args.out});
  io::LoadOptions load;
  load.build_controllers = false;
  const io::Problem problem = io::LoadProblem(args.problem, args.overrides, load);
  io::GuardOutputs(io::ProblemFiles(problem), {args.out});
  ConfigNode top(problem.json, problem.source, "");
  KOOPCTL_THROW_UNLESS(top.Has("collect"), problem.source << ": collect: missing; `koopctl collect` needs a collect block");
  ConfigNode node = top.Child("collect");
  CollectedData collected = CollectData(*problem.plant, node, problem.simulation);
  std::string command = "koopctl collect " + args.problem.string();
  for (const auto& o : args.overrides) command += " --set " + o;
  command += " --out " + args.out.string();
  io::OutputSet out;
  out.AddJson(SidecarPath(args.out), Provenance(collected, command, args.problem.string()));
  out.Add(args.out, std::move(collected.csv));
  out.Commit();
  return collected.summary;
}

}  // namespace koopctl::app
