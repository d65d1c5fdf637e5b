#include "koopctl/tune/constraints.hpp"

#include <algorithm>
#include <cmath>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::tune {

const std::vector<std::string>& ConstraintMetrics() {
  static const std::vector<std::string> names{"max_abs_commanded_torque", "max_abs_torque", "saturation_time",
                                              "max_abs_error", "max_abs_error_after", "diverged"};
  return names;
}

std::string Constraint::Label() const {
  std::string label = metric;
  if (t) label += "(" + FormatDouble(*t) + ")";
  if (joint) label += "[" + std::to_string(*joint) + "]";
  return label;
}

Json Constraint::ToJson() const {
  Json j{{"metric", metric}, {"label", Label()}, {"joint", joint ? Json(*joint) : Json(nullptr)}, {"max", max}};
  if (t) j["t"] = *t;
  return j;
}

double Constraint::Value(const report::Metrics& m, bool diverged) const {
  if (metric == "diverged") return diverged ? 1.0 : 0.0;
  KOOPCTL_DEMAND(joint.has_value());
  const int j = *joint;
  if (metric == "max_abs_commanded_torque") return m.max_abs_commanded_torque[j];
  if (metric == "max_abs_torque") return m.max_abs_torque[j];
  if (metric == "saturation_time") return m.saturation_time[j];
  if (metric == "max_abs_error") return m.max_abs_error[j];
  KOOPCTL_DEMAND(metric == "max_abs_error_after" && t.has_value());
  // A run that ended before t has no samples there: its error after t is unknown, not small;
  // the diverged flag (and the cost's penalty) speak for it.
  return m.max_abs_error_after.at(*t)[j];
}

std::vector<Constraint> ReadConstraints(const Json* list, const std::string& source, const std::string& where) {
  std::vector<Constraint> out;
  if (list == nullptr || list->is_null()) return out;
  KOOPCTL_THROW_UNLESS(list->is_array(), source << ": " << where << ": expected a list of {\"metric\", \"max\"}, got "
                                                << list->dump());
  for (size_t i = 0; i < list->size(); ++i) {
    ConfigNode node((*list)[i], source, where + "[" + std::to_string(i) + "]");
    Constraint c;
    c.metric = node.String("metric", std::nullopt);
    const auto& names = ConstraintMetrics();
    if (std::find(names.begin(), names.end(), c.metric) == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      const std::string near = NearestWord(c.metric, names);
      KOOPCTL_THROW(node.Where("metric") << ": unknown metric \"" << c.metric << "\""
                                         << (near.empty() ? "" : " (did you mean \"" + near + "\"?)")
                                         << "; supported: " << all);
    }
    c.max = node.Number("max", std::nullopt);
    const bool needs_t = c.metric == "max_abs_error_after";
    if (needs_t) {
      c.t = node.Number("t", std::nullopt, Range::NonNegative());
    } else {
      KOOPCTL_THROW_UNLESS(!node.Has("t"), node.Where("t") << ": only max_abs_error_after takes a time");
    }
    std::optional<int> joint;
    if (c.metric != "diverged") {
      if (node.Has("joint")) joint = static_cast<int>(node.Integer("joint", std::nullopt, Range::Closed(0, 1)));
    } else {
      KOOPCTL_THROW_UNLESS(!node.Has("joint"), node.Where("joint") << ": diverged is one flag for the run, not per joint");
    }
    node.Finish();
    if (c.metric == "diverged" || joint) {
      c.joint = joint;
      out.push_back(c);
    } else {
      for (int j = 0; j < 2; ++j) {
        c.joint = j;
        out.push_back(c);
      }
    }
  }
  for (size_t a = 0; a < out.size(); ++a) {
    for (size_t b = 0; b < a; ++b) {
      KOOPCTL_THROW_UNLESS(out[a].Label() != out[b].Label(),
                           source << ": " << where << ": \"" << out[a].Label() << "\" is constrained twice");
    }
  }
  return out;
}

std::vector<double> ErrorAfterTimes(const std::vector<Constraint>& constraints) {
  std::vector<double> times;
  for (const auto& c : constraints) {
    if (c.t && std::find(times.begin(), times.end(), *c.t) == times.end()) times.push_back(*c.t);
  }
  return times;
}

}  // namespace koopctl::tune
