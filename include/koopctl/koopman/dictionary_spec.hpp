#pragma once
// The dictionary specs, declared once (core/schema.hpp): what a config's `dictionary` list and a
// model's `dictionary` hold. A spec is a block selected by its "type"; DictionaryVariant is the
// registry of every type (MakeDictionary builds each one, DictionaryTypes() lists them).
//
// The two list-holding types (concatenation, input_product) make the specs recursive. Their lists
// are a Custom type read and described outside the templates, so that the declarations do not
// instantiate themselves, and so that the JSON Schema refers to "#/$defs/dictionary" instead of
// repeating itself without end (a document that holds specs adds DictionarySpec::Definitions()).
//
// Checks that need the data (a state name exists, degree vs. the number of states, enough samples
// for k-means) are the builders' (dictionaries/*.cpp), with the same message format.

#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "koopctl/core/schema.hpp"
#include "koopctl/core/schema_eigen.hpp"

namespace koopctl::koopman {

struct DictionarySpec;

/// A list of specs (concatenated in order), as a JSON array.
struct DictionaryList {
  std::vector<DictionarySpec> specs;
  static void ReadFrom(ConfigNode& node, const std::string& key, DictionaryList* value);
  static Json ToJson(const DictionaryList& value);
  static Json JsonSchema();
};

struct IdentitySpec {
  static constexpr const char* kType = "identity";
  template <class Archive>
  void Serialize(Archive*) {}
};

struct ConstantSpec {
  static constexpr const char* kType = "constant";
  template <class Archive>
  void Serialize(Archive*) {}
};

/// Degrees above 50 only overflow the function count; the builder also caps that count.
inline const Range kDegreeRange = Range::Closed(1, 50);

struct MonomialsSpec {
  static constexpr const char* kType = "monomials";
  int degree = 1;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("degree", &degree, "every monomial of total degree 1 .. degree").In(kDegreeRange).Required());
  }
};

struct HermiteSpec {
  static constexpr const char* kType = "hermite";
  int degree = 1;
  std::optional<std::vector<double>> mean, stddev;  ///< absent: fitted from the data
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("degree", &degree, "products of He_k((x_i - mean_i) / std_i) to total degree")
                 .In(kDegreeRange)
                 .Required());
    a->Visit(schema::Nvp("mean", &mean, "per state; absent (with std): fitted from the data"));
    a->Visit(schema::Nvp("std", &stddev, "per state; absent (with mean): fitted from the data").In(Range::Positive()));
  }
  void Validate(const std::string& where) const;
};

enum class RbfKernel { kThinPlate, kGaussian, kMultiquadric };
inline std::span<const schema::Choice<RbfKernel>> Choices(RbfKernel) {
  static constexpr schema::Choice<RbfKernel> kNames[] = {{RbfKernel::kThinPlate, "thin_plate"},
                                                         {RbfKernel::kGaussian, "gaussian"},
                                                         {RbfKernel::kMultiquadric, "multiquadric"}};
  return kNames;
}

/// `centers`: the points themselves (K rows of n coordinates) or {"kmeans": K} to fit them.
struct RbfCenters {
  int kmeans = 0;  ///< > 0: fit this many centers by k-means; else `points`
  MatrixX points;
  static void ReadFrom(ConfigNode& node, const std::string& key, RbfCenters* value);
  static Json ToJson(const RbfCenters& value);
  static Json JsonSchema();
};

struct RbfSpec {
  static constexpr const char* kType = "rbf";
  RbfKernel kernel = RbfKernel::kThinPlate;
  double width = 1;
  RbfCenters centers;
  Json fitted_from;  ///< the K and seed that k-means centers came from (for the record)
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("kernel", &kernel, "φ(r) of r = |x - c| / width"));
    a->Visit(schema::Nvp("width", &width, "the radius that r is measured in").In(Range::Positive()));
    a->Visit(schema::Nvp("centers", &centers, "a list of points, or {\"kmeans\": K} fitted to the data").Required());
    a->Visit(schema::Nvp("fitted_from", &fitted_from, "written with fitted centers: {\"kmeans\": K, \"seed\": s}")
                 .Schema(R"({"type": ["object", "null"]})"));
  }
};

struct TrigSpec {
  static constexpr const char* kType = "trig";
  Json of;    ///< state names or indices; null: every state
  Json sums;  ///< "pairs", a list of [a, b], or null
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("of", &of, "sin and cos of these states (names or indices); absent: every state")
                 .Schema(R"({"oneOf": [{"type": "array", "items": {"type": ["string", "integer"], "minimum": 0}},
                                      {"type": "null"}]})"));
    a->Visit(schema::Nvp("sums", &sums, "sin and cos of x_a + x_b: \"pairs\" (of `of`) or a list of [a, b]")
                 .Schema(R"({"oneOf": [{"const": "pairs"},
                                      {"type": "array", "items": {"type": "array", "minItems": 2, "maxItems": 2,
                                                                  "items": {"type": ["string", "integer"], "minimum": 0}}},
                                      {"type": "null"}]})"));
  }
};

struct DelaySpec {
  static constexpr const char* kType = "delay";
  int lags = 1;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("lags", &lags, "past samples x_{k-1} .. x_{k-lags}").In(Range::Closed(1, 1000)).Required());
  }
};

struct InputProductSpec {
  static constexpr const char* kType = "input_product";
  DictionaryList dictionary;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("dictionary", &dictionary, "state dictionaries ψ_u whose products ψ_u(x) u_i are features")
                 .Required());
  }
};

struct ConcatenationSpec {
  static constexpr const char* kType = "concatenation";
  DictionaryList items;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("items", &items, "dictionaries lifted in order").Required());
  }
};

/// Every dictionary type, in the factory's order: the registry.
using DictionaryVariant = std::variant<IdentitySpec, ConstantSpec, MonomialsSpec, HermiteSpec, RbfSpec, TrigSpec,
                                       DelaySpec, InputProductSpec, ConcatenationSpec>;

/// One spec {"type": ..., ...}.
struct DictionarySpec {
  DictionaryVariant value;
  std::string type() const;
  static void ReadFrom(ConfigNode& node, const std::string& key, DictionarySpec* value);
  static Json ToJson(const DictionarySpec& value);
  static Json JsonSchema();  ///< {"$ref": "#/$defs/dictionary"}
  /// {"dictionary": the oneOf of every type}: a document's "$defs" where specs occur.
  static Json Definitions();
  /// Reads a spec object (`node` is the block itself).
  static DictionarySpec Read(ConfigNode& node);
};

/// Reads a spec from raw JSON (tests, the Python module): `path` names it in messages.
DictionarySpec ParseDictionarySpec(const Json& json, const std::string& source, const std::string& path);

}  // namespace koopctl::koopman
