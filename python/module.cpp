// The koopctl Python extension (_koopctl): thin bindings over the library. Every computation is
// the library's; this file converts between Python objects and koopctl's types (JSON values,
// data tables, Eigen matrices) and maps koopctl's errors to Python exceptions. The public API,
// with its docstrings, is python/koopctl/__init__.py.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/app/commands.hpp"
#include "koopctl/app/identify.hpp"
#include "koopctl/app/tune.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/io/data_table.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/koopman/validate.hpp"
#include "koopctl/version.hpp"

namespace py = pybind11;

namespace koopctl::python {
namespace {

using Model = koopman::KoopmanModel;

// --- JSON <-> Python ---------------------------------------------------------------------------

py::object ToPython(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return py::none();
    case Json::value_t::boolean: return py::bool_(j.get<bool>());
    case Json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float: return py::float_(j.get<double>());
    case Json::value_t::string: return py::str(j.get<std::string>());
    case Json::value_t::array: {
      py::list out;
      for (const auto& item : j) out.append(ToPython(item));
      return out;
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [key, value] : j.items()) out[py::str(key)] = ToPython(value);
      return out;
    }
    default: return py::none();
  }
}

// `where` names the value in messages ("problem", "config").
Json FromPython(py::handle h, const std::string& where) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) return h.cast<std::int64_t>();
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    Json out = Json::object();
    for (const auto& [key, value] : h.cast<py::dict>()) {
      KOOPCTL_THROW_UNLESS(py::isinstance<py::str>(key), where << ": expected string keys, got " << py::repr(key).cast<std::string>());
      const std::string k = key.cast<std::string>();
      out[k] = FromPython(value, where + "." + k);
    }
    return out;
  }
  if (py::isinstance<py::array>(h)) return FromPython(h.attr("tolist")(), where);  // numpy arrays and scalars
  if (py::hasattr(h, "item") && py::hasattr(h, "dtype")) return FromPython(h.attr("item")(), where);
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    Json out = Json::array();
    size_t i = 0;
    for (const auto& item : h) out.push_back(FromPython(item, where + "[" + std::to_string(i++) + "]"));
    return out;
  }
  KOOPCTL_THROW(where << ": expected JSON-like values (dict, list, str, number, bool, None), got "
                      << py::repr(h).cast<std::string>());
}

// --- data ----------------------------------------------------------------------------------------

// Trajectory data given from Python: each item a file to read or a dict of numpy arrays, read
// where they are (io::TableView). The arrays are held here while the views read them; the files
// are read by Resolve, which touches no Python object (so the GIL can be released around it).
class Data {
 public:
  // `data`: a path, a dict of columns, or a list of either (one table per file or episode).
  explicit Data(py::handle data) {
    std::vector<py::handle> items;
    if (py::isinstance<py::list>(data) || py::isinstance<py::tuple>(data)) {
      for (const auto& item : data) items.push_back(item);
    } else {
      items.push_back(data);
    }
    KOOPCTL_THROW_UNLESS(!items.empty(), "data: expected a path, a dict of columns, or a list of them");
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string source = items.size() == 1 ? "data" : "data[" + std::to_string(i) + "]";
      if (py::isinstance<py::dict>(items[i])) {
        views_.push_back(ViewOf(items[i].cast<py::dict>(), source));
        paths_.emplace_back();
      } else if (py::isinstance<py::str>(items[i]) || py::hasattr(items[i], "__fspath__")) {
        views_.emplace_back();
        paths_.push_back(py::module_::import("os").attr("fspath")(items[i]).cast<std::string>());
      } else {
        KOOPCTL_THROW(source << ": expected a path or a dict of column name -> array, got "
                             << py::repr(items[i]).cast<std::string>());
      }
    }
  }

  // Reads the files, in order; the views stay valid while this object lives.
  const std::vector<io::TableView>& Resolve() {
    for (size_t i = 0; i < paths_.size(); ++i) {
      if (paths_[i].empty()) continue;
      files_.push_back(io::ReadDataTable(paths_[i]));
      views_[i] = io::TableView::Of(files_.back());
    }
    return views_;
  }

 private:
  // A dict of column name -> 1-D array, like one CSV file. A float64 array is read in place,
  // strided or not (X[:, i] of a matrix); any other array is converted once.
  io::TableView ViewOf(const py::dict& columns, const std::string& source) {
    io::TableView view;
    view.source = source;
    for (const auto& [key, value] : columns) {
      KOOPCTL_THROW_UNLESS(py::isinstance<py::str>(key), source << ": expected column names (str), got "
                                                                << py::repr(key).cast<std::string>());
      const std::string name = key.cast<std::string>();
      auto array = py::array_t<double, py::array::forcecast>::ensure(value);
      if (array && array.ndim() == 1 && array.strides(0) % static_cast<py::ssize_t>(sizeof(double)) != 0) {
        array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
      }
      KOOPCTL_THROW_UNLESS(array && array.ndim() == 1, source << ", column " << name
                                                              << ": expected a 1-D array of numbers");
      view.header.push_back(name);
      view.columns.push_back({array.data(), static_cast<long>(array.size()),
                              static_cast<long>(array.strides(0) / static_cast<py::ssize_t>(sizeof(double)))});
      keep_.push_back(std::move(array));
      KOOPCTL_THROW_UNLESS(view.columns.back().size == view.columns.front().size,
                           source << ", column " << name << ": expected " << view.columns.front().size
                                  << " values like column " << view.header.front() << ", got "
                                  << view.columns.back().size);
    }
    KOOPCTL_THROW_UNLESS(!view.header.empty() && view.columns.front().size > 0, source << ": no data");
    return view;
  }

  std::vector<py::object> keep_;
  std::vector<std::string> paths_;  // empty for a dict
  std::vector<io::TableView> views_;
  std::deque<CsvTable> files_;      // a deque: the views hold on to its tables' columns
};

// A config given as a dict or as a path to a JSON file: (json, name for messages).
std::pair<Json, std::string> ConfigJson(py::handle config, const std::string& what) {
  if (py::isinstance<py::dict>(config)) return {FromPython(config, what), what};
  const std::string path = py::module_::import("os").attr("fspath")(config).cast<std::string>();
  return {ReadJsonFile(path), path};
}

// --- verbs ---------------------------------------------------------------------------------------

py::dict Simulate(py::handle problem, std::vector<std::string> controllers, std::vector<std::string> overrides) {
  app::SimulateArgs args;
  args.controllers = std::move(controllers);
  args.overrides = std::move(overrides);
  if (py::isinstance<py::dict>(problem)) {
    args.problem = "problem";  // names the dict in messages; relative paths resolve from the cwd
    args.problem_json = FromPython(problem, "problem");
  } else {
    args.problem = py::module_::import("os").attr("fspath")(problem).cast<std::string>();
  }
  // The run and the parsing of each run's trajectory from the very CSV text `simulate` would
  // write, with the GIL released (no Python object is touched): threads simulate in parallel.
  app::SimulateOutput output;
  std::vector<std::pair<std::string, CsvTable>> tables;
  {
    py::gil_scoped_release release;
    output = app::RunSimulation(args);
    for (const auto& run : output.report["runs"]) {
      const std::string file = run["trajectory"].get<std::string>();
      for (const auto& [path, content] : output.files.files()) {
        if (path.filename() == file) tables.emplace_back(file, ParseCsv(content, file));
      }
    }
  }
  py::dict report = ToPython(output.report).cast<py::dict>();
  for (auto run : report["runs"]) {
    const std::string file = run["trajectory"].cast<std::string>();
    for (const auto& [name, table] : tables) {
      if (name != file) continue;
      py::dict data;
      for (size_t c = 0; c < table.header.size(); ++c) data[py::str(table.header[c])] = py::array_t<double>(
          static_cast<py::ssize_t>(table.columns[c].size()), table.columns[c].data());
      run["data"] = data;
    }
  }
  return report;
}

std::shared_ptr<Model> Identify(py::handle data, py::handle config) {
  const auto [json, source] = ConfigJson(config, "config");
  const auto parsed = koopman::IdentifyConfig::FromJson(json, source);
  Data tables(data);
  py::gil_scoped_release release;  // from here on C++ objects only: threads identify in parallel
  const koopman::Trajectories trajectories = io::TrajectoriesFromViews(
      tables.Resolve(), app::StateColumns(parsed), app::InputColumns(parsed), parsed.time);
  const Json model = app::ModelReport(koopman::Identify(trajectories, parsed));
  return std::make_shared<Model>(Model::FromJson(model, "identified model"));
}

py::dict Validate(const Model& model, py::handle data, const std::vector<int>& horizons) {
  Data tables(data);
  const Json report = [&] {
    py::gil_scoped_release release;
    const koopman::Trajectories trajectories = io::TrajectoriesFromViews(
        tables.Resolve(), model.state_names(), model.input_names(), model.time());
    app::RequireModelStep(trajectories, model, "model");
    KOOPCTL_THROW_UNLESS(!horizons.empty(), "horizons: expected at least one horizon");
    return koopman::Validate(model, trajectories, horizons).ToJson();
  }();
  return ToPython(report).cast<py::dict>();
}

py::dict Tune(py::handle problem, const std::string& controller, std::optional<long> budget,
              std::optional<std::uint64_t> seed, std::vector<std::string> overrides, std::optional<int> threads) {
  app::TuneArgs args;
  args.problem = py::module_::import("os").attr("fspath")(problem).cast<std::string>();
  args.controller = controller;
  args.budget = budget;
  args.seed = seed;
  args.overrides = std::move(overrides);
  args.threads = threads;
  args.quiet = true;
  app::TuneOutput output = [&] {
    py::gil_scoped_release release;
    return app::RunTuning(args);
  }();
  py::dict result = ToPython(output.result).cast<py::dict>();
  result["tuned_problem"] = ToPython(output.tuned_problem);
  return result;
}

// --- the model -------------------------------------------------------------------------------------

VectorX StateVector(const Model& m, const Eigen::Ref<const VectorX>& x) {
  KOOPCTL_THROW_UNLESS(x.size() == m.augmented_dim(), "x: expected " << m.augmented_dim() << " values ("
                                                                     << m.state_dim() << " states x "
                                                                     << m.delay() + 1 << " lags), got " << x.size());
  return x;
}

// Rows of `x` are states: returns the lifted rows.
MatrixX Lift(const Model& m, const Eigen::Ref<const MatrixX>& x) {
  MatrixX z(x.rows(), m.lifted_dim());
  for (long r = 0; r < x.rows(); ++r) z.row(r) = m.Lift(StateVector(m, x.row(r).transpose())).transpose();
  return z;
}

MatrixX Predict(const Model& m, const Eigen::Ref<const VectorX>& x0, const Eigen::Ref<const MatrixX>& u) {
  KOOPCTL_THROW_UNLESS(u.cols() == m.input_dim(), "u: expected " << m.input_dim() << " columns (one per input), got "
                                                                 << u.cols());
  return m.Rollout(StateVector(m, x0), u);
}

void Save(const Model& m, const std::string& path) {
  io::OutputSet out;
  out.AddJson(path, m.ToJson());
  out.Commit();
}

Eigen::VectorXcd Eigenvalues(const Model& m) {
  Eigen::VectorXcd out(static_cast<long>(m.eigenvalues().size()));
  for (size_t i = 0; i < m.eigenvalues().size(); ++i) out[static_cast<long>(i)] = m.eigenvalues()[i];
  return out;
}

}  // namespace
}  // namespace koopctl::python

PYBIND11_MODULE(_koopctl, m) {
  using namespace koopctl::python;
  m.doc() = "koopctl's C++ library (see the koopctl package for the documented API)";
  m.attr("__version__") = koopctl::kVersion;
  koopctl::FixEigenBlocking();  // the CLI's bits on any CPU (core/resources.hpp)
  // The messages are the CLI's lines, word for word.
  py::register_exception<koopctl::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<koopctl::RunError>(m, "RunError", PyExc_RuntimeError);

  py::class_<Model, std::shared_ptr<Model>>(m, "Model")
      .def_property_readonly("method", &Model::method)
      .def_property_readonly("dt", &Model::dt)
      .def_property_readonly("state_names", &Model::state_names)
      .def_property_readonly("input_names", &Model::input_names)
      .def_property_readonly("lifted_names", &Model::lifted_names)
      .def_property_readonly("delay", &Model::delay)
      .def_property_readonly("A", &Model::A)
      .def_property_readonly("B", &Model::B)
      .def_property_readonly("C", &Model::C)
      .def_property_readonly("eigenvalues", &Eigenvalues)
      .def_property_readonly("fit", [](const Model& self) { return ToPython(self.fit()); })
      .def("lift", &Lift, py::arg("x"))
      .def("predict", &Predict, py::arg("x0"), py::arg("u"))
      .def("save", &Save, py::arg("path"))
      .def("to_dict", [](const Model& self) { return ToPython(self.ToJson()); });

  m.def("load_model", [](const std::string& path) {
    return std::make_shared<Model>(Model::FromJson(koopctl::ReadJsonFile(path), path));
  }, py::arg("path"));
  m.def("simulate", &Simulate, py::arg("problem"), py::arg("controllers"), py::arg("overrides"));
  m.def("identify", &Identify, py::arg("data"), py::arg("config"));
  m.def("validate", &Validate, py::arg("model"), py::arg("data"), py::arg("horizons"));
  m.def("tune", &Tune, py::arg("problem"), py::arg("controller"), py::arg("budget"), py::arg("seed"),
        py::arg("overrides"), py::arg("threads"));
}
