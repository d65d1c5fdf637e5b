#pragma once
// `koopctl plot REPORT.json --out DIR`: the seed paper's figures (Figs. 3–6) from a simulate
// report, drawn by gnuplot; from a validate report instead nrmse against horizon and predicted
// against true states (src/app/plot_validation.hpp).
//
// One figure per quantity and joint, every run of the report overlaid and named in the legend:
//   tracking_q<j>   q_j of each run and the reference q_j_ref   (paper Fig. 3)   t [s], q [rad]
//   error_q<j>      e_j = q_j_ref - q_j                          (paper Fig. 4)   e [rad]
//   velocity_dq<j>  dq_j                                         (paper Fig. 5)   dq [rad/s]
//   torque_tau<j>   tau_j                                        (paper Fig. 6)   tau [N·m]
//   surface_s<j>    the sliding surface s_j, for the runs that record it (FOSMC, KFOSMC)
// Runs with "acts_on": "model" are labelled "(model, not arm)": their q is the linear model's
// state and their tau an acceleration-level input. A diverged run is drawn up to its last sample,
// labelled "(diverged at t = ...)" with a dotted line at that time, and the y range is fitted to
// the runs that completed so that its blow-up does not flatten the others.
//
// For each figure DIR gets <name>.gp, a self-contained gnuplot script that reads the trajectory
// CSVs by paths relative to DIR (re-run it from DIR: `gnuplot <name>.gp`), and <name>.png
// (900x500, pngcairo when available); and DIR/figures.md lists the figures with captions. The
// scripts depend only on the report and where it lies relative to DIR: the same input gives the
// same bytes.
//
// Errors: a missing or malformed report, a run without name or trajectory, a missing CSV or
// column throw InputError (exit 2) before anything is written; gnuplot missing or failing throws
// RunError (exit 1). Either way DIR gets no new file: figures are rendered in a temporary folder
// beside DIR and moved into place together (io::OutputSet).

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/io/output.hpp"

namespace koopctl::app {

struct PlotArgs {
  std::filesystem::path report;  ///< a report.json written by simulate (or reproduce)
  std::filesystem::path out;     ///< output folder
  /// For callers that compose figures from several reports (`reproduce`): only these figures
  /// (names as above, e.g. "tracking_q1"; empty = all), file names prefixed by `prefix`, and no
  /// figures.md when `index` is false.
  std::vector<std::string> only;
  std::string prefix;
  bool index = true;
};

/// Writes the figures; returns {"figures": [{"name", "png", "script", "caption"}, ...]}.
Json Plot(const PlotArgs& args);

/// A figure drawn by a caller's own gnuplot script. The script must write `name`.png into the
/// working folder (set output '<name>.png') and read data by paths relative to the output folder.
struct GnuplotFigure {
  std::string name, script, caption;
};

/// Renders the scripts in a scratch folder beside `out` (a sibling, so relative paths resolve the
/// same), then moves every script and PNG into `out` together. Returns the figures as Plot does.
/// Throws RunError if gnuplot fails (nothing is then written).
Json RenderFigures(const std::filesystem::path& out, const std::vector<GnuplotFigure>& figures);

/// As RenderFigures, but stages every script and PNG in `outputs` for the caller to commit with
/// its other files. `data` are files (name, content) the scripts read relative to `out` that are
/// not written yet: they are placed in the scratch folder for the rendering. All figures are drawn
/// by one gnuplot process.
Json StageFigures(const std::filesystem::path& out, const std::vector<GnuplotFigure>& figures,
                  const std::vector<std::pair<std::string, std::string>>& data, io::OutputSet& outputs);

/// The PNG terminal line every koopctl figure uses (900x500, no enhanced text).
std::string FigureTerminal();

}  // namespace koopctl::app
