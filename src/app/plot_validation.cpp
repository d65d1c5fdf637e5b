#include "plot_validation.hpp"

#include <algorithm>
#include <sstream>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/report/gnuplot.hpp"

namespace koopctl::app::internal {
namespace {

using report::GnuplotQuote;

const char* const kColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#882255"};

std::string Header(const std::string& name, const std::string& title, const std::string& terminal,
                   const std::string& source, int height) {
  std::ostringstream s;
  s << "# koopctl plot: " << title << "\n"
    << "# From " << source << "; re-run from this folder: gnuplot " << name << ".gp\n"
    << "set encoding utf8\n"
    << "set terminal " << terminal << " size 900," << height << " noenhanced font 'Sans,10'\n"
    << "set output " << GnuplotQuote(name + ".png") << "\n"
    << "set grid\n";
  return s.str();
}

FigureScript NrmseFigure(const PlotValidationReport& report, const std::string& terminal, const std::string& source) {
  const std::vector<PlotHorizon>& per = report.per_horizon;
  const std::vector<std::string>& names = report.names;
  long lo = per[0].horizon, hi = lo;
  std::ostringstream data;
  for (const PlotHorizon& h : per) {
    lo = std::min(lo, h.horizon), hi = std::max(hi, h.horizon);
    data << h.horizon;
    // A prediction that blew up has no finite nrmse (null): a gap in the line, not a crash.
    for (const Json& v : h.nrmse) data << " " << (v.is_number() ? FormatDouble(v.get<double>()) : std::string("NaN"));
    data << "\n";
  }
  std::ostringstream s;
  s << Header("nrmse_horizon", "Prediction error against horizon", terminal, source, 500)
    << "$nrmse << EOD\n" << data.str() << "EOD\n"
    << "set title 'Prediction error against horizon (nrmse = rmse / std of the state)'\n"
    << "set xlabel 'horizon [samples]'\nset ylabel 'nrmse'\n"
    << "set key below center horizontal\n";
  if (hi >= 10 * lo) s << "set logscale x\n";
  s << "plot ";
  for (size_t i = 0; i < names.size(); ++i)
    s << (i ? ", \\\n     " : "") << "$nrmse using 1:" << i + 2 << " with linespoints lw 2 pt 7 ps 0.6 lc rgb '"
      << kColors[i % std::size(kColors)] << "' title " << GnuplotQuote(names[i]);
  s << "\n";
  return {"nrmse_horizon", s.str(),
          "nrmse of each state against the prediction horizon (" + std::to_string(per.size()) + " horizons, " +
              std::to_string(lo) + " to " + std::to_string(hi) + " samples)."};
}

FigureScript PredictionFigure(const std::string& csv, const std::vector<std::string>& names, long horizon,
                              const std::string& terminal, const std::string& source) {
  const int rows = static_cast<int>((names.size() + 1) / 2);
  std::ostringstream s;
  s << Header("prediction_episode", "Predicted and true states, episode 0", terminal, source, 300 * rows)
    << "set datafile separator comma\nset datafile columnheaders\n"
    << "set key top right\nset xlabel 't [s] from the episode start'\n"
    << "set multiplot layout " << rows << ",2 title 'Episode 0: " << horizon
    << "-step predictions (points) and the recorded state (line)'\n";
  // Rows of other episodes or horizons are skipped (NaN): the CSV is read as it is.
  const std::string keep = "(column('episode') == 0 && column('horizon') == " + std::to_string(horizon) + " ? ";
  for (size_t i = 0; i < names.size(); ++i) {
    s << "set title " << GnuplotQuote(names[i]) << "\nset ylabel " << GnuplotQuote(names[i]) << "\n"
      << "plot " << GnuplotQuote(csv) << " using " << keep << "column('t') : NaN):'" << names[i]
      << "_true' with lines lw 2 lc rgb 'black' title 'true', \\\n     " << GnuplotQuote(csv) << " using " << keep
      << "column('t') : NaN):'" << names[i] << "_pred' with points pt 7 ps 0.3 lc rgb '" << kColors[0]
      << "' title 'predicted'\n";
  }
  s << "unset multiplot\n";
  return {"prediction_episode", s.str(),
          "Episode 0: the " + std::to_string(horizon) + "-step prediction of each state, plotted at the predicted time, "
              "against the recorded state."};
}

}  // namespace

std::vector<FigureScript> ValidationFigures(const std::filesystem::path& report_path, const PlotValidationReport& report,
                                            const std::string& terminal,
                                            const std::function<std::string(const std::filesystem::path&)>& csv_path) {
  const std::string file = report_path.string();
  KOOPCTL_THROW_UNLESS(!report.per_horizon.empty(), file << ": per_horizon: expected a non-empty array of horizons");
  for (size_t i = 0; i < report.per_horizon.size(); ++i) {
    const Json& nrmse = report.per_horizon[i].nrmse;
    bool ok = nrmse.is_array() && nrmse.size() == report.names.size();
    for (size_t k = 0; ok && k < nrmse.size(); ++k) ok = nrmse[k].is_number() || nrmse[k].is_null();
    KOOPCTL_THROW_UNLESS(ok, file << ": per_horizon[" << i << "].nrmse: expected " << report.names.size()
                                  << " numbers (or null), one per name, got " << nrmse.dump().substr(0, 80));
  }
  const std::string source = csv_path(report_path);
  std::vector<FigureScript> figures{NrmseFigure(report, terminal, source)};
  if (report.predictions) {
    const std::filesystem::path csv = report_path.parent_path() / *report.predictions;
    KOOPCTL_THROW_UNLESS(std::filesystem::is_regular_file(csv),
                         file << ": predictions: cannot open the file \"" << csv.string() << "\"");
    long longest = 0;
    for (const PlotHorizon& h : report.per_horizon) longest = std::max(longest, h.horizon);
    figures.push_back(PredictionFigure(csv_path(csv), report.names, longest, terminal, source));
  }
  return figures;
}

}  // namespace koopctl::app::internal
