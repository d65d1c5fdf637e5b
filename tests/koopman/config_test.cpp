#include <gtest/gtest.h>

#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;

// Runs `f`, expects an InputError whose message contains every one of `parts`.
template <typename F>
void ExpectInputError(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

Trajectories SmallLinear(int episodes = 2, int samples = 30) {
  return testing::LinearData(MatrixX::Identity(2, 2) * 0.5, MatrixX::Ones(2, 1), episodes, samples, 1);
}

TEST(Config, UnknownKeySuggestsTheNearestValidKey) {
  ExpectInputError([] { Config({{"dictonary", nlohmann::json::array()}}); },
                   {"test.json", "dictonary", "(did you mean \"dictionary\"?)"});
  ExpectInputError([] { Config({{"regularization", {{"type", "ridge"}, {"lamda", 1}}}}); },
                   {"test.json", "regularization.lamda", "(did you mean \"lambda\"?)"});
  ExpectInputError([] { Config({{"ceres", {{"linear_solvr", "dense_qr"}}}}); }, {"ceres.linear_solvr", "\"linear_solver\""});
}

TEST(Config, BadValuesNameTheKeyAndTheValue) {
  ExpectInputError([] { Config({{"method", "dmdc"}}); }, {"test.json", "method", "dmdc"});
  ExpectInputError([] { Config({{"regularization", {{"lambda", -1}}}}); }, {"regularization.lambda", "-1"});
  ExpectInputError([] { Config({{"method", "dmd"}, {"rank", 1.5}}); }, {"rank", "1.5"});
  ExpectInputError([] { Config({{"solver", "ceres"}, {"ceres", {{"linear_solver", "cgnr"}}}}); }, {"ceres.linear_solver", "cgnr"});
  ExpectInputError([] { Config({{"loss", {{"type", "huber"}}}}); }, {"loss.type", "ceres"});
}

TEST(Config, JsonRoundTrip) {
  const auto c = Config({{"method", "edmdc"}, {"solver", "ceres"}, {"loss", {{"type", "cauchy"}, {"scale", 0.3}}},
                         {"dictionary", {{{"type", "identity"}}}}, {"seed", 9}});
  const auto again = IdentifyConfig::FromJson(c.ToJson(), "again.json");
  EXPECT_EQ(again.ToJson(), c.ToJson());
}

// A written-back config (a model's fit.config) holds what was given: no "$schema": "" and no
// nulls for the options left unset.
TEST(Config, WrittenConfigLeavesOutWhatWasNotGiven) {
  const Json plain = IdentifyConfig::FromJson(Json::object(), "c.json").ToJson();
  for (const char* key : {"$schema", "state", "input"}) EXPECT_FALSE(plain.contains(key)) << key;
  EXPECT_FALSE(plain["regularization"].contains("lambda_absolute"));
  const Json given = {{"$schema", "../schemas/identify.schema.json"}, {"state", {"q1"}}};
  const Json written = IdentifyConfig::FromJson(given, "c.json").ToJson();
  EXPECT_EQ(written["$schema"], given["$schema"]);
  EXPECT_EQ(written["state"], given["state"]);
}

TEST(Config, UnknownDictionaryTypeNamesTheKey) {
  ExpectInputError([] { Identify(SmallLinear(), Config({{"dictionary", {{{"type", "identity"}}, {{"type", "hermit"}, {"degree", 2}}}}})); },
                   {"test.json: dictionary[1].type", "hermit", "(did you mean \"hermite\"?)"});
  ExpectInputError([] { Identify(SmallLinear(), Config({{"dictionary", {{{"type", "monomials"}, {"degre", 2}}}}})); },
                   {"dictionary[0].degre", "(did you mean \"degree\"?)"});
}

TEST(Config, TooFewSnapshotsGivesTheCounts) {
  // 2 episodes x 5 samples = 8 pairs; monomials degree 3 of 2 states = 9 plus 1 input = 10 regressors.
  ExpectInputError([] { Identify(SmallLinear(2, 5), Config({{"dictionary", {{{"type", "monomials"}, {"degree", 3}}}}})); },
                   {"test.json: dictionary", "8 snapshot pairs", "10 regressors"});
}

TEST(Config, MemoryEstimateIsRefusedBeforeAllocating) {
  // Monomials of degree 5 in 20 states: 53,129 functions; x 25,000 samples x 8 bytes ≈ 9.9 GiB.
  std::mt19937_64 rng(1);
  Trajectories data;
  data.dt = 0.1;
  data.state_names = testing::Names("x", 20);
  data.source = "big.csv";
  data.states = {testing::RandomMatrix(25000, 20, rng)};
  data.inputs = {MatrixX(25000, 0)};
  ExpectInputError([&] { Identify(data, Config({{"method", "edmd"}, {"dictionary", {{{"type", "monomials"}, {"degree", 5}}}}})); },
                   {"test.json: dictionary", "GiB", "max_memory_gib = 8"});
}

TEST(Config, DataThatDoesNotFitTheConfig) {
  ExpectInputError([] { Identify(SmallLinear(), Config({{"state", {"x1", "q9"}}})); }, {"test.json: state", "q9"});
  // edmd without an `input` key ignores the data's inputs; naming inputs is a contradiction.
  ExpectInputError([] { Config({{"method", "edmd"}, {"input", {"u1"}}}); }, {"test.json: input", "edmd"});
  Trajectories bad = SmallLinear();
  bad.dt = 0;
  ExpectInputError([&] { Identify(bad, Config({})); }, {"synthetic.csv", "dt"});
}

}  // namespace
}  // namespace koopctl::koopman
