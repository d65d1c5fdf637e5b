#include "koopctl/koopman/dictionary_spec.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::koopman {

void DictionaryList::ReadFrom(ConfigNode& node, const std::string& key, DictionaryList* value) {
  const Json* raw = node.Optional(key);
  if (!raw) return;  // the default list
  KOOPCTL_THROW_UNLESS(raw->is_array(), node.Where(key) << ": expected a list of dictionary specs [{\"type\": ...}], got "
                                                        << raw->dump().substr(0, 120));
  value->specs.clear();
  for (size_t i = 0; i < raw->size(); ++i) {
    ConfigNode item((*raw)[i], node.source(), schema::ChildPath(node, key) + "[" + std::to_string(i) + "]");
    value->specs.push_back(DictionarySpec::Read(item));
  }
}

Json DictionaryList::ToJson(const DictionaryList& value) {
  Json out = Json::array();
  for (const auto& spec : value.specs) out.push_back(DictionarySpec::ToJson(spec));
  return out;
}

Json DictionaryList::JsonSchema() { return {{"type", "array"}, {"items", DictionarySpec::JsonSchema()}}; }

void HermiteSpec::Validate(const std::string& where) const {
  KOOPCTL_THROW_UNLESS(mean.has_value() == stddev.has_value(),
                       where << "." << (mean ? "std" : "mean")
                             << ": give both mean and std, or neither (then they are fitted)");
  KOOPCTL_THROW_UNLESS(!mean || mean->size() == stddev->size(),
                       where << ".std: expected " << mean->size() << " numbers (as mean), got " << stddev->size());
}

void RbfCenters::ReadFrom(ConfigNode& node, const std::string& key, RbfCenters* value) {
  const Json& raw = node.Raw(key);
  if (raw.is_object()) {
    ConfigNode centers = node.Child(key);
    value->kmeans = static_cast<int>(centers.Integer("kmeans", std::nullopt, Range::Closed(1, 100000)));
    centers.Finish();
    return;
  }
  KOOPCTL_THROW_UNLESS(raw.is_array(), node.Where(key) << ": expected a list of points or {\"kmeans\": K}, got "
                                                       << raw.dump().substr(0, 80));
  value->kmeans = 0;
  value->points = schema::MatrixFromJson(raw, node.Where(key));
}

Json RbfCenters::ToJson(const RbfCenters& value) {
  if (value.kmeans > 0) return {{"kmeans", value.kmeans}};
  return schema::MatrixToJson(value.points);
}

Json RbfCenters::JsonSchema() {
  Json kmeans = {{"type", "object"},
                 {"properties", {{"kmeans", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100000}}}}},
                 {"required", {"kmeans"}},
                 {"additionalProperties", false}};
  return {{"oneOf", {schema::MatrixSchema(), kmeans}}};
}

std::string DictionarySpec::type() const {
  return std::visit([](const auto& alt) { return std::string(alt.kType); }, value);
}

void DictionarySpec::ReadFrom(ConfigNode& node, const std::string& key, DictionarySpec* value) {
  ConfigNode block = node.Child(key);
  *value = Read(block);
}

DictionarySpec DictionarySpec::Read(ConfigNode& node) {
  DictionarySpec spec;
  schema::ReadPolymorphic(node, &spec.value);
  return spec;
}

Json DictionarySpec::ToJson(const DictionarySpec& value) { return schema::WriteValue(value.value); }

Json DictionarySpec::JsonSchema() { return {{"$ref", "#/$defs/dictionary"}}; }

Json DictionarySpec::Definitions() {
  return {{"dictionary", schema::PolymorphicSchema<DictionaryVariant>()}};
}

DictionarySpec ParseDictionarySpec(const Json& json, const std::string& source, const std::string& path) {
  ConfigNode node(json, source, path);
  return DictionarySpec::Read(node);
}

}  // namespace koopctl::koopman
