// The fits for control through the CLI (issue 18): `select` searches over objective, horizon and
// stability.max_spectral_radius like any other key.

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"

namespace koopctl {
namespace {

using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

std::string CollectArm(const std::filesystem::path& out, const std::string& extra) {
  const auto r = RunCli("collect " + SourcePath("problems/arm_collect.json") + " " + extra + " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return out.string();
}

// select over objective, horizon and stability.max_spectral_radius (identity lift, small data, a
// capped L-BFGS): every combination is a row, and the best config carries its values.
TEST(ControlFitCli, SelectSearchesObjectiveHorizonAndSpectralRadius) {
  const auto dir = ScratchDir("control_fit_select");
  const std::string data = CollectArm(dir / "d.csv", "--set collect.episodes=6 --set collect.samples=200");
  const Json config = {{"method", "edmdc"},
                       {"dictionary", {{{"type", "identity"}}}},
                       {"regularization", {{"type", "ridge"}, {"lambda", 1e-8}}},
                       {"stability", {{"max_spectral_radius", 1}, {"method", "project"}}},
                       {"lbfgs", {{"max_iterations", 10}}}};
  {
    std::ofstream(dir / "c.json") << config.dump();
  }
  const auto r = RunCli("select " + data + " --config " + (dir / "c.json").string() +
                        " --grid 'objective=[\"one_step\",\"multi_step\"]' --grid 'horizon=[5,20]'"
                        " --grid 'stability.max_spectral_radius=[0.999,1.01]' --folds 3 --horizon 20 --quiet --out " +
                        (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Json s = Json::parse(ReadText(dir / "out" / "select.json"));
  ASSERT_EQ(s["table"].size(), 8u);
  const Json best = Json::parse(ReadText(dir / "out" / "best_config.json"));
  EXPECT_EQ(best["objective"], s["best"]["values"]["objective"]);
  EXPECT_EQ(best["horizon"], s["best"]["values"]["horizon"]);
  EXPECT_EQ(best["stability"]["max_spectral_radius"], s["best"]["values"]["stability.max_spectral_radius"]);
  // The rows differ: the multi-step and the constrained fits are other models.
  std::set<double> means;
  for (const auto& row : s["table"])
    if (row["mean_nrmse"].is_number()) means.insert(row["mean_nrmse"].get<double>());
  EXPECT_GE(means.size(), 3u);
  const Json model = Json::parse(ReadText(dir / "out" / "model.json"));
  EXPECT_LE(model["fit"]["stability"]["spectral_radius"].get<double>(),
            best["stability"]["max_spectral_radius"].get<double>() + 1e-9);
}

}  // namespace
}  // namespace koopctl
