#include "koopctl/app/plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/core/joint_names.hpp"
#include "koopctl/report/gnuplot.hpp"
#include "plot_inputs.hpp"
#include "plot_validation.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;
using report::GnuplotQuote;

// The trajectory contract's columns for N joints (core/joint_names.hpp) and the references; the
// sliding surfaces s1..sN are optional.
std::vector<std::string> RequiredColumns(int joints) {
  std::vector<std::string> columns = JointColumns(joints);
  for (int j = 1; j <= joints; ++j) columns.push_back("q" + std::to_string(j) + "_ref");
  return columns;
}

// The joint count of a trajectory: its columns q1, q2, ... up to the first missing one.
int JointCount(const CsvTable& table) {
  int joints = 0;
  while (joints < kMaxJoints && table.HasColumn("q" + std::to_string(joints + 1))) ++joints;
  return joints;
}

// Okabe–Ito colours: told apart with the common colour-vision deficiencies. Black is kept for the
// reference. A run keeps its colour in every figure (indexed by its place in the report).
const char* const kColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                               "#E69F00", "#56B4E9", "#882255"};

struct Run {
  std::string name, label;
  bool model_space = false, diverged = false;
  int joints = 0;
  double t_end = 0;
  std::string path;  ///< the CSV as the scripts name it: relative to DIR where possible
  CsvTable table;
  const std::vector<double>& Col(const std::string& c) const { return table.columns[table.Column(c)]; }
};

enum class Kind { kTracking, kError, kPlain };

struct Figure {
  std::string name, title, ylabel, column, paper;
  std::string what;  ///< the caption's subject
  Kind kind;
  bool optional;  ///< drawn only for the runs that have the column (surfaces)
};

std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

/// One figure per joint and quantity.
std::vector<Figure> Figures(int joints) {
  std::vector<std::string> names;
  for (int j = 1; j <= joints; ++j) names.push_back(std::to_string(j));
  std::vector<Figure> figures;
  for (const std::string& j : names) {
    figures.push_back({"tracking_q" + j, "Joint " + j + ": angle q" + j + " and its reference",
                       "q" + j + " [rad]", "q" + j, "paper Fig. 3",
                       "joint " + j + " angle q" + j + " [rad] with the reference q" + j + "_ref (dashed)",
                       Kind::kTracking, false});
  }
  for (const std::string& j : names) {
    figures.push_back({"error_q" + j, "Joint " + j + ": tracking error e" + j + " = q" + j + "_ref - q" + j,
                       "e" + j + " [rad]", "q" + j, "paper Fig. 4",
                       "joint " + j + " tracking error e" + j + " = q" + j + "_ref - q" + j + " [rad]",
                       Kind::kError, false});
  }
  for (const std::string& j : names) {
    figures.push_back({"velocity_dq" + j, "Joint " + j + ": velocity dq" + j, "dq" + j + " [rad/s]",
                       "dq" + j, "paper Fig. 5", "joint " + j + " velocity dq" + j + " [rad/s]",
                       Kind::kPlain, false});
  }
  for (const std::string& j : names) {
    figures.push_back({"torque_tau" + j, "Joint " + j + ": control signal tau" + j,
                       "tau" + j + " [N·m]", "tau" + j, "paper Fig. 6",
                       "joint " + j + " control signal tau" + j + " [N·m]", Kind::kPlain, false});
  }
  for (const std::string& j : names) {
    figures.push_back({"surface_s" + j, "Joint " + j + ": sliding surface s" + j,
                       "s" + j + " (sliding surface)", "s" + j, "not in the paper",
                       "joint " + j + " sliding surface s" + j + " of the sliding-mode runs",
                       Kind::kPlain, true});
  }
  return figures;
}

// Relative to DIR so that DIR and the report's folder can move together (results/paper/...).
std::string ScriptPath(const fs::path& file, const fs::path& out) {
  const fs::path absolute = fs::weakly_canonical(fs::absolute(file));
  const fs::path relative = absolute.lexically_relative(out);
  return (relative.empty() ? absolute : relative).generic_string();
}

std::vector<Run> LoadRuns(const fs::path& report_path, const Json& report, const fs::path& out) {
  const std::string file = report_path.string();
  ConfigNode node(report, file, "");
  const auto declared = schema::Read<internal::PlotRunReport>(node);
  KOOPCTL_THROW_UNLESS(!declared.runs.empty(), node.Where("runs") << ": expected a non-empty array of runs (a report "
                                                                     "written by koopctl simulate)");
  std::vector<Run> runs;
  for (size_t i = 0; i < declared.runs.size(); ++i) {
    const internal::PlotRun& entry = declared.runs[i];
    const std::string where = file + ": runs[" + std::to_string(i) + "]";
    Run run;
    run.name = entry.name;
    run.model_space = entry.acts_on == "model";
    run.diverged = entry.status == sim::SimStatus::kDiverged;
    const fs::path csv = report_path.parent_path() / entry.trajectory;
    KOOPCTL_THROW_UNLESS(fs::is_regular_file(csv), where << ".trajectory: cannot open the file \""
                                                         << csv.string() << "\"");
    run.table = ReadCsv(csv);
    const int joints = std::max(1, JointCount(run.table));
    KOOPCTL_THROW_UNLESS(runs.empty() || joints == runs.front().joints,
                         where << ".trajectory: " << joints << " joints, where runs[0] has " << runs.front().joints);
    run.joints = joints;
    for (const auto& column : RequiredColumns(joints)) run.table.Column(column);  // throws naming both
    run.t_end = entry.t_end.value_or(run.Col("t").back());
    run.label = run.name + (run.model_space ? " (model, not arm)" : "") +
                (run.diverged ? " (diverged at t = " + Short(run.t_end) + " s)" : "");
    run.path = ScriptPath(csv, out);
    runs.push_back(std::move(run));
  }
  return runs;
}

// The figure's y values of one run (the reference too when `reference`).
std::vector<double> Values(const Figure& f, const Run& run, bool reference = false) {
  if (reference) return run.Col(f.column + "_ref");
  std::vector<double> y = run.Col(f.column);
  if (f.kind == Kind::kError) {
    const auto& ref = run.Col(f.column + "_ref");
    for (size_t k = 0; k < y.size(); ++k) y[k] = ref[k] - y[k];
  }
  return y;
}

// A y range fitted to the completed runs, only when a diverged run leaves it: gnuplot's autoscale
// reads better otherwise, but would flatten every other curve under a blow-up. Likewise when the
// first kInitialWindow seconds (a sliding-mode law's kick at t = 0) reach more than kSpikeFactor
// times beyond the rest: the range then fits t >= kInitialWindow and the caption says so.
constexpr double kInitialWindow = 0.05, kSpikeFactor = 5;

struct FittedY {
  double lo = 0, hi = 0;
  bool initial_spike = false;  ///< fitted to t >= kInitialWindow
  double spike = 0;            ///< the largest |y| left out
};

std::optional<FittedY> FittedRange(const Figure& f, const std::vector<const Run*>& runs) {
  double lo = 0, hi = 0, lo_all = 0, hi_all = 0, early = 0;
  bool any = false, any_all = false;
  const auto extend = [&](const std::vector<double>& v, const std::vector<double>& t) {
    for (size_t k = 0; k < v.size(); ++k) {
      lo_all = any_all ? std::min(lo_all, v[k]) : v[k];
      hi_all = any_all ? std::max(hi_all, v[k]) : v[k];
      any_all = true;
      if (t[k] - t.front() < kInitialWindow) {
        early = std::max(early, std::abs(v[k]));
        continue;
      }
      lo = any ? std::min(lo, v[k]) : v[k];
      hi = any ? std::max(hi, v[k]) : v[k];
      any = true;
    }
  };
  for (const Run* run : runs) {
    if (run->diverged) continue;
    extend(Values(f, *run), run->Col("t"));
    if (f.kind == Kind::kTracking) extend(Values(f, *run, true), run->Col("t"));
  }
  if (!any_all) return std::nullopt;
  if (!any) lo = lo_all, hi = hi_all;
  bool escapes = false;
  for (const Run* run : runs) {
    if (!run->diverged) continue;
    for (double v : Values(f, *run)) escapes = escapes || v < lo || v > hi;
  }
  const double scale = std::max(std::abs(lo), std::abs(hi));
  const bool spike = scale > 0 && early > kSpikeFactor * scale;
  if (!escapes && !spike) return std::nullopt;
  if (!spike) lo = lo_all, hi = hi_all;
  const double pad = hi > lo ? 0.05 * (hi - lo) : std::max(1.0, std::abs(hi)) * 0.1;
  return FittedY{lo - pad, hi + pad, spike, early};
}

struct Rendered {
  std::string script, caption;
};

Rendered Draw(const Figure& f, const std::vector<const Run*>& runs, const std::vector<Run>& all,
              const std::string& terminal, const std::string& source, const std::string& prefix) {
  const auto color = [&](const Run* run) { return kColors[(run - all.data()) % std::size(kColors)]; };
  double t0 = runs.front()->Col("t").front(), t1 = runs.front()->Col("t").back();
  const Run* longest = runs.front();  // its reference covers the whole time axis
  for (const Run* run : runs) {
    t0 = std::min(t0, run->Col("t").front());
    if (run->Col("t").back() > t1) t1 = run->Col("t").back(), longest = run;
  }
  const auto range = FittedRange(f, runs);
  std::ostringstream s;
  s << "# koopctl plot: " << f.title << " (" << f.paper << ")\n"
    << "# From " << source << "; re-run from this folder: gnuplot " << prefix << f.name << ".gp\n"
    << "set encoding utf8\n"
    // noenhanced: run names such as kfosmc_model_space must not turn "_" into subscripts.
    << "set terminal " << terminal << " size 900,500 noenhanced font 'Sans,10'\n"
    << "set output " << GnuplotQuote(prefix + f.name + ".png") << "\n"
    << "set datafile separator comma\n"
    << "set datafile columnheaders\n"  // columns by name, whatever their order in the CSV
    << "set title " << GnuplotQuote(f.title) << "\n"
    << "set xlabel 't [s]'\n"
    << "set ylabel " << GnuplotQuote(f.ylabel) << "\n"
    << "set grid\n"
    << "set key below center horizontal Left reverse spacing 1.1 width 2\n";
  if (t1 > t0) s << "set xrange [" << FormatDouble(t0) << ":" << FormatDouble(t1) << "]\n";
  if (range) s << "set yrange [" << FormatDouble(range->lo) << ":" << FormatDouble(range->hi) << "]\n";
  for (const Run* run : runs) {
    if (!run->diverged) continue;
    s << "set arrow from " << FormatDouble(run->t_end) << ", graph 0 to " << FormatDouble(run->t_end)
      << ", graph 1 nohead dt 3 lc rgb '" << color(run) << "'\n";
  }
  const std::string y = f.kind == Kind::kError
                            ? "(column('" + f.column + "_ref') - column('" + f.column + "'))"
                            : GnuplotQuote(f.column);
  std::vector<std::string> clauses;
  for (const Run* run : runs) {
    // Each run a little thinner than the one before, so that a run hidden under a later one with
    // the same curve (FOSMC and KFOSMC on the arm) still shows as a rim.
    const double width = std::max(1.0, 2.6 - 0.4 * static_cast<double>(run - all.data()));
    clauses.push_back(GnuplotQuote(run->path) + " using 't':" + y + " with lines lw " + Short(width) +
                      " lc rgb '" + color(run) + "' title " + GnuplotQuote(run->label));
  }
  if (f.kind == Kind::kTracking) {
    clauses.push_back(GnuplotQuote(longest->path) + " using 't':'" + f.column +
                      "_ref' with lines lw 1.5 dt 2 lc rgb 'black' title 'reference " + f.column + "_ref'");
  }
  s << "plot ";
  for (size_t i = 0; i < clauses.size(); ++i) s << (i ? ", \\\n     " : "") << clauses[i];
  s << "\n";

  std::string names;
  bool model_space = false;
  for (const Run* run : runs) {
    names += (names.empty() ? "" : ", ") + run->label;
    model_space = model_space || run->model_space;
  }
  std::string caption = f.what + " over t [s] (" + f.paper + "); runs: " + names + ".";
  if (model_space) {
    caption += f.column.rfind("tau", 0) == 0
                   ? " For model-space runs the curve is the linear model's input u (acceleration level), not a torque."
                   : " Model-space runs show the linear Koopman model's state, not the arm.";
  }
  if (range && range->initial_spike) {
    caption += " The y range is fitted to t >= " + Short(kInitialWindow) + " s: the first samples reach |" + f.column +
               "| = " + Short(range->spike) + " (the sliding-mode law's kick at t = 0).";
  } else if (range) {
    caption += " The y range is fitted to the runs that completed.";
  }
  return {s.str(), caption};
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw RunError(path.string() + ": gnuplot reported success but wrote no figure");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The rendering folder beside DIR. Being DIR's sibling, it reaches the CSVs by the same relative
// paths as DIR does. Removed on destruction, with any parent folders it had to create unless the
// outputs were committed into them.
class ScratchFolder {
 public:
  explicit ScratchFolder(const fs::path& out)
      : path_(out.parent_path() / Name(out)) {
    for (fs::path p = out.parent_path(); !p.empty() && !fs::exists(p); p = p.parent_path()) created_ = p;
    std::error_code ec;
    fs::remove_all(path_, ec);
    fs::create_directories(path_, ec);
    if (ec) throw RunError(path_.string() + ": cannot create the folder: " + ec.message());
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
    if (!keep_parents_ && !created_.empty()) fs::remove_all(created_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }
  void KeepParents() { keep_parents_ = true; }

 private:
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string here.
  static std::string Name(const fs::path& out) {
    std::string name = ".";
    name += out.filename().string();
    name += ".plot-tmp-";
    name += std::to_string(::getpid());
    return name;
  }

  fs::path path_, created_;
  bool keep_parents_ = false;
};

// The folder as the figures' scripts see it: absolute, canonical, and below the root.
fs::path OutputFolder(const fs::path& requested) {
  fs::path out = fs::absolute(requested);
  if (out.filename().empty()) out = out.parent_path();  // "figs/"
  out = fs::weakly_canonical(out);
  KOOPCTL_THROW_UNLESS(out.has_parent_path() && out != out.root_path(),
                       requested.string() << ": --out must name a folder below the root");
  KOOPCTL_THROW_UNLESS(!fs::exists(out) || fs::is_directory(out),
                       requested.string() << ": --out exists and is not a folder");
  return out;
}

// Renders every figure in a scratch folder, stages script and PNG in `outputs`; the index lines.
Json Render(const fs::path& out, const std::vector<GnuplotFigure>& figures, ScratchFolder& scratch,
            io::OutputSet& outputs, std::ostringstream& md) {
  // loadpath: a CSV inside DIR itself (plot --out the report's folder) is then found from the
  // scratch folder too; gnuplot looks there only for files missing from the working folder.
  const std::vector<std::string> pre{"set loadpath " + GnuplotQuote(out.string())};
  Json summary = {{"figures", Json::array()}};
  for (const GnuplotFigure& f : figures) {
    const std::string gp = f.name + ".gp", png = f.name + ".png";
    std::ofstream(scratch.path() / gp, std::ios::binary) << f.script;
    report::RenderScript(scratch.path(), gp, pre);
    outputs.Add(out / gp, f.script);
    outputs.Add(out / png, ReadBytes(scratch.path() / png));
    md << "- [" << png << "](" << png << ") ([script](" << gp << ")): " << f.caption << "\n";
    summary["figures"].push_back({{"name", f.name}, {"png", png}, {"script", gp}, {"caption", f.caption}});
  }
  return summary;
}

}  // namespace

std::string FigureTerminal() {
  return "set terminal " + report::PngTerminal() + " size 900,500 noenhanced font 'Sans,10'";
}

Json RenderFigures(const fs::path& requested, const std::vector<GnuplotFigure>& figures) {
  const fs::path out = OutputFolder(requested);
  ScratchFolder scratch(out);
  io::OutputSet outputs;
  std::ostringstream md;
  Json summary = Render(out, figures, scratch, outputs, md);
  outputs.Commit();
  scratch.KeepParents();
  return summary;
}

Json StageFigures(const fs::path& requested, const std::vector<GnuplotFigure>& figures,
                  const std::vector<std::pair<std::string, std::string>>& data, io::OutputSet& outputs) {
  const fs::path out = OutputFolder(requested);
  ScratchFolder scratch(out);
  for (const auto& [name, content] : data) std::ofstream(scratch.path() / name, std::ios::binary) << content;
  // One gnuplot for every figure (a sweep has a dozen): each script sets its own terminal and
  // output, and `reset` between them leaves no setting behind.
  std::string batch;
  for (const GnuplotFigure& f : figures) {
    std::ofstream(scratch.path() / (f.name + ".gp"), std::ios::binary) << f.script;
    batch += "reset\nload " + GnuplotQuote(f.name + ".gp") + "\n";
  }
  const std::string driver = "figures.koopctl-batch.gp";
  std::ofstream(scratch.path() / driver, std::ios::binary) << batch;
  report::RenderScript(scratch.path(), driver, {"set loadpath " + GnuplotQuote(out.string())});
  Json summary = {{"figures", Json::array()}};
  for (const GnuplotFigure& f : figures) {
    const std::string gp = f.name + ".gp", png = f.name + ".png";
    outputs.Add(out / gp, f.script);
    outputs.Add(out / png, ReadBytes(scratch.path() / png));
    summary["figures"].push_back({{"name", f.name}, {"png", png}, {"script", gp}, {"caption", f.caption}});
  }
  return summary;
}

namespace {

// The figures of a validate report (nrmse against horizon, predicted against true), guarded.
std::vector<GnuplotFigure> ValidationFiguresGuarded(const PlotArgs& args, const Json& report, const fs::path& out,
                                                    const std::string& terminal) {
  ConfigNode node(report, args.report.string(), "");
  const auto declared = schema::Read<internal::PlotValidationReport>(node);
  std::vector<GnuplotFigure> figures;
  for (auto& f : internal::ValidationFigures(args.report, declared, terminal,
                                             [&](const fs::path& file) { return ScriptPath(file, out); })) {
    figures.push_back({f.name, std::move(f.script), std::move(f.caption)});
  }
  std::vector<fs::path> inputs{args.report};
  std::vector<io::OutputPath> outputs{out / "figures.md"};
  if (declared.predictions) inputs.push_back(args.report.parent_path() / *declared.predictions);
  for (const auto& f : figures) {
    outputs.push_back(out / (f.name + ".gp"));
    outputs.push_back(out / (f.name + ".png"));
  }
  io::GuardOutputs(inputs, outputs);
  return figures;
}

// The figures of a simulate report (the paper's Figs. 3-6 and the surfaces), guarded.
std::vector<GnuplotFigure> RunFiguresGuarded(const PlotArgs& args, const Json& report, const fs::path& out,
                                             const std::string& terminal) {
  const std::vector<Run> runs = LoadRuns(args.report, report, out);
  {
    // Figures may go beside the report (--out its folder), so compare the files plot writes, not
    // the folder, with the files it reads.
    std::vector<fs::path> inputs{args.report};
    std::vector<io::OutputPath> outputs{out / "figures.md"};
    for (const Run& run : runs) inputs.emplace_back(run.table.source);
    for (const Figure& f : Figures(runs.front().joints)) {
      outputs.push_back(out / (f.name + ".gp"));
      outputs.push_back(out / (f.name + ".png"));
    }
    io::GuardOutputs(inputs, outputs);
  }
  const std::string source = ScriptPath(args.report, out);
  std::vector<GnuplotFigure> figures;
  for (const Figure& f : Figures(runs.front().joints)) {
    if (!args.only.empty() && std::find(args.only.begin(), args.only.end(), f.name) == args.only.end()) continue;
    std::vector<const Run*> shown;
    for (const Run& run : runs) {
      if (!f.optional || run.table.HasColumn(f.column)) shown.push_back(&run);
    }
    if (shown.empty()) continue;
    Rendered r = Draw(f, shown, runs, terminal, source, args.prefix);
    figures.push_back({args.prefix + f.name, std::move(r.script), std::move(r.caption)});
  }
  return figures;
}

}  // namespace

Json Plot(const PlotArgs& args) {
  const Json report = ReadJsonFile(args.report);
  const fs::path out = OutputFolder(args.out);
  const std::string terminal = report::PngTerminal();
  const bool validation = report.is_object() && report.value("command", "") == "validate";
  const std::vector<GnuplotFigure> figures = validation ? ValidationFiguresGuarded(args, report, out, terminal)
                                                        : RunFiguresGuarded(args, report, out, terminal);
  const std::string source = ScriptPath(args.report, out);
  ScratchFolder scratch(out);
  io::OutputSet outputs;
  std::ostringstream md;
  md << "# Figures\n\nFrom `" << source << "` by `koopctl plot`. Each figure has its gnuplot script "
     << "beside it; re-run one from this folder with `gnuplot NAME.gp`.\n\n";
  Json summary = Render(out, figures, scratch, outputs, md);
  if (args.index) outputs.Add(out / "figures.md", md.str());
  outputs.Commit();
  scratch.KeepParents();
  return summary;
}

}  // namespace koopctl::app
