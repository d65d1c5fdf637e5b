#include <gtest/gtest.h>

#include <cmath>

#include "koopctl/koopman/dictionaries/polynomial.hpp"
#include "koopctl/koopman/dictionaries/rbf.hpp"
#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::RandomMatrix;

// A sample spec for every registered type; a type registered without one fails the contract test.
nlohmann::json SampleSpec(const std::string& type) {
  if (type == "identity" || type == "constant") return {{"type", type}};
  if (type == "monomials") return {{"type", "monomials"}, {"degree", 3}};
  if (type == "hermite") return {{"type", "hermite"}, {"degree", 3}};
  if (type == "rbf") return {{"type", "rbf"}, {"kernel", "thin_plate"}, {"centers", {{"kmeans", 5}}}, {"width", 0.7}};
  if (type == "trig") return {{"type", "trig"}, {"of", {"x1", 2}}, {"sums", "pairs"}};
  if (type == "delay") return {{"type", "delay"}, {"lags", 2}};
  if (type == "input_product")
    return {{"type", "input_product"}, {"dictionary", {{{"type", "constant"}}, {{"type", "trig"}, {"of", {"x2"}}}}}};
  if (type == "concatenation")
    return {{"type", "concatenation"},
            {"items", {{{"type", "identity"}}, {{"type", "rbf"}, {"kernel", "gaussian"}, {"centers", {{"kmeans", 3}}}}}}};
  return nullptr;
}

// The spec read as the config reader reads it (messages name "test.json: dictionary[0]").
std::unique_ptr<Dictionary> Make(const nlohmann::json& spec, const DictionaryContext& context) {
  return MakeDictionary(ParseDictionarySpec(Json(spec), "test.json", "dictionary[0]"), context);
}

struct ContractData {
  std::vector<MatrixX> episodes;
  DictionaryContext context;
  ContractData() {
    std::mt19937_64 rng(11);
    episodes = {RandomMatrix(60, 3, rng), RandomMatrix(40, 3, rng)};
    context.state_names = {"x1", "x2", "x3"};
    context.input_names = {"u1", "u2"};
    context.data = &episodes;
    context.seed = 5;
    context.where = "test.json: dictionary[0]";
  }
};

TEST(DictionaryContract, EveryRegisteredTypeHonoursTheContract) {
  ContractData d;
  std::mt19937_64 rng(3);
  for (const auto& type : DictionaryTypes()) {
    SCOPED_TRACE(type);
    const nlohmann::json spec = SampleSpec(type);
    ASSERT_FALSE(spec.is_null()) << "no sample spec for registered type " << type;
    const auto dict = Make(spec, d.context);
    EXPECT_EQ(dict->state_dim(), 3);
    EXPECT_GT(dict->size(), 0);
    EXPECT_EQ(static_cast<int>(dict->names().size()), dict->size());
    const VectorX x = RandomMatrix(3 * (dict->delay() + 1), 1, rng);
    const VectorX u = RandomMatrix(dict->input_dim(), 1, rng);
    const VectorX z = dict->Lift(x, u);
    EXPECT_EQ(z.size(), dict->size());
    EXPECT_TRUE(z.allFinite());
    // The saved spec rebuilds the dictionary without data, and the lift is bit-for-bit the same
    // (fitted centers and scalings live in the spec; JSON doubles round-trip exactly).
    DictionaryContext no_data = d.context;
    no_data.data = nullptr;
    const auto reloaded = Make(nlohmann::json::parse(dict->ToJson().dump()), no_data);
    EXPECT_EQ(reloaded->Lift(x, u), z);
    EXPECT_EQ(reloaded->ToJson(), dict->ToJson());
    EXPECT_EQ(reloaded->names(), dict->names());
    for (int i = 0; i < 3; ++i) {
      const int j = dict->StateIndex(i);
      if (j >= 0) {
        EXPECT_EQ(z[j], x[i]);
      }
    }
  }
}

TEST(Dictionary, MonomialsAreAllProductsToTheDegree) {
  MonomialDictionary m({"a", "b"}, 3);
  EXPECT_EQ(m.size(), 9);  // C(5, 3) - 1
  const VectorX z = m.Lift((VectorX(2) << 2.0, 3.0).finished());
  const auto names = m.names();
  for (int j = 0; j < m.size(); ++j) {
    // Recompute each monomial from its name, independent of the parent recursion.
    double expected = 1;
    for (char c : names[j]) {
      if (c == 'a') expected *= 2;
      if (c == 'b') expected *= 3;
    }
    if (names[j].find('^') != std::string::npos) {
      const char var = names[j][names[j].find('^') - 1];
      const int power = names[j][names[j].find('^') + 1] - '0';
      expected *= std::pow(var == 'a' ? 2.0 : 3.0, power - 1);
    }
    EXPECT_EQ(z[j], expected) << names[j];
  }
  EXPECT_DOUBLE_EQ(CountMultiIndices(4, 3), 34);
}

TEST(Dictionary, HermiteMatchesTheClosedForms) {
  HermiteDictionary h({"a"}, 4, VectorX::Constant(1, 1.0), VectorX::Constant(1, 2.0));
  const double xi = (2.0 - 1.0) / 2.0;
  const VectorX z = h.Lift(VectorX::Constant(1, 2.0));
  // He1..He4 = ξ, ξ² - 1, ξ³ - 3ξ, ξ⁴ - 6ξ² + 3; 1e-15: a few roundings of O(1) numbers.
  EXPECT_NEAR(z[0], xi, 1e-15);
  EXPECT_NEAR(z[1], xi * xi - 1, 1e-15);
  EXPECT_NEAR(z[2], xi * xi * xi - 3 * xi, 1e-15);
  EXPECT_NEAR(z[3], std::pow(xi, 4) - 6 * xi * xi + 3, 1e-15);
}

TEST(Dictionary, ThinPlateIsZeroAtTheCenterAndRSquaredLogR) {
  RbfDictionary r({"a", "b"}, RbfKernel::kThinPlate, 1.0, (MatrixX(2, 2) << 0, 0, 1, 1).finished());
  const VectorX z = r.Lift((VectorX(2) << 0.0, 0.0).finished());
  EXPECT_EQ(z[0], 0.0);
  const double rr = std::sqrt(2.0);
  EXPECT_NEAR(z[1], rr * rr * std::log(rr), 1e-15);  // 1e-15: one log and a few products
}

TEST(Dictionary, KMeansIsSeededAndFindsSeparatedClusters) {
  std::mt19937_64 rng(1);
  MatrixX samples = RandomMatrix(300, 2, rng, 0.05);
  samples.middleRows(100, 100).array() += 5.0;
  samples.bottomRows(100).col(0).array() -= 5.0;
  const MatrixX a = KMeans(samples, 3, 42), b = KMeans(samples, 3, 42);
  EXPECT_EQ(a, b);
  for (const VectorX& c : {VectorX((VectorX(2) << 0, 0).finished()), VectorX((VectorX(2) << 5, 5).finished()),
                          VectorX((VectorX(2) << -5, 0).finished())}) {
    double nearest = 1e9;
    for (long j = 0; j < 3; ++j) nearest = std::min(nearest, (a.row(j).transpose() - c).norm());
    EXPECT_LT(nearest, 0.05);  // 100 points of std 0.05: the mean is within ~0.01
  }
}

TEST(Dictionary, UnknownTypeNamesTheKeyAndSuggests) {
  ContractData d;
  try {
    Make({{"type", "rbff"}}, d.context);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.json: dictionary[0].type"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(did you mean \"rbf\"?)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace koopctl::koopman
