// The figures `koopctl reproduce` draws beyond the paper's (plot.hpp draws those): gnuplot scripts
// over the CSVs the studies wrote, read by paths relative to the figures folder.

#include "koopctl/app/reproduce_figures.hpp"

#include <sstream>

#include "koopctl/report/gnuplot.hpp"

namespace koopctl::app {
namespace {

using report::GnuplotQuote;

std::string Header(const std::string& name, const std::string& title, const std::string& xlabel,
                   const std::string& ylabel) {
  std::ostringstream s;
  s << "# koopctl reproduce: " << title << "\n# re-run from this folder: gnuplot " << name << ".gp\n"
    << "set encoding utf8\n"
    << FigureTerminal() << "\n"
    << "set output " << GnuplotQuote(name + ".png") << "\n"
    << "set datafile separator comma\nset datafile columnheaders\n"
    << "set title " << GnuplotQuote(title) << "\n"
    << "set xlabel " << GnuplotQuote(xlabel) << "\nset ylabel " << GnuplotQuote(ylabel) << "\n"
    << "set grid\nset key below center horizontal Left reverse spacing 1.1 width 2\n";
  return s.str();
}

}  // namespace

GnuplotFigure EnergyFigure(const std::string& csv) {
  std::ostringstream s;
  s << Header("energy", "Free arm: energy drift E(t) - E(0) with each Coriolis term", "t [s]", "E(t) - E(0) [J]")
    << "plot " << GnuplotQuote(csv) << " using 't':'paper' with lines lw 2 lc rgb '#D55E00' "
    << "title 'Appendix A Coriolis row (paper)', \\\n     " << GnuplotQuote(csv)
    << " using 't':'lagrange' with lines lw 2 lc rgb '#0072B2' title 'Lagrangian Coriolis term (koopctl default)'\n";
  return {"energy", s.str(),
          "E(t) - E(0) [J] of the free arm over t [s] from q = (0.3, 0.2), dq = (0.1, -0.2), Dormand-Prince at "
          "rtol = atol = 1e-12, with Appendix A's Coriolis row and with the Lagrangian term (flat at zero: it "
          "conserves energy)."};
}

GnuplotFigure EigenvalueFigure(const std::string& dmd_csv, const std::string& edmdc_csv) {
  std::ostringstream s;
  const std::string points = GnuplotQuote(edmdc_csv) + " using 're':'im' with points pt 7 ps 0.8 lc rgb '#009E73' "
                             "title 'EDMDc (problems/arm_identify.json)', \\\n     " + GnuplotQuote(dmd_csv) +
                             " using 're':'im' with points pt 9 ps 1.6 lc rgb '#D55E00' title 'plain DMD (identity lift)'";
  s << Header("koopman_eigenvalues", "Koopman models of the arm: eigenvalues of A and the unit circle", "Re λ", "Im λ")
    << "set parametric\nset trange [0:2*pi]\n"
    << "set multiplot layout 1,2 title 'Koopman models of the arm: eigenvalues of A and the unit circle'\n"
    << "set size ratio -1\nset xrange [-1.1:1.1]\nset yrange [-1.1:1.1]\nset title 'whole plane'\n"
    << "plot cos(t), sin(t) with lines lw 1.5 dt 2 lc rgb 'black' title 'unit circle |λ| = 1', \\\n     " << points
    << "\nset size noratio\nset xrange [0.95:1.01]\nset yrange [-0.06:0.06]\nset title 'near λ = 1 (2 ms samples)'\n"
    << "unset key\nplot cos(t), sin(t) with lines lw 1.5 dt 2 lc rgb 'black', \\\n     " << points
    << "\nunset multiplot\n";
  return {"koopman_eigenvalues", s.str(),
          "Eigenvalues λ of the identified A (discrete time, one 2 ms sample) in the complex plane, Re λ against "
          "Im λ, for plain DMD and the recommended EDMDc, with the unit circle (dashed): inside it a mode decays. "
          "Left the whole plane, right the neighbourhood of λ = 1 where the slow modes sit."};
}

GnuplotFigure PredictionFigure(const std::string& csv) {
  std::ostringstream s;
  s << Header("prediction_dq1", "Held-out episode: joint 1 velocity dq1, truth and 50-step model predictions",
              "t [s]", "dq1 [rad/s]")
    << "stats " << GnuplotQuote(csv) << " using 'dq1' nooutput\n"
    << "pad = 0.25 * (STATS_max - STATS_min)\n"
    // The range follows the truth: a rollout that leaves it is clipped, not allowed to flatten it.
    << "set yrange [STATS_min - pad : STATS_max + pad]\n"
    << "plot " << GnuplotQuote(csv) << " using 't':'dq1' with lines lw 3 lc rgb 'black' title 'truth (held-out data)', \\\n     "
    << GnuplotQuote(csv) << " using 't':'dq1_edmdc' with lines lw 2 lc rgb '#009E73' title 'EDMDc prediction', \\\n     "
    << GnuplotQuote(csv) << " using 't':'dq1_dmd' with lines lw 1.5 dt 2 lc rgb '#D55E00' title 'plain DMD prediction'\n";
  return {"prediction_dq1", s.str(),
          "Joint 1 velocity dq1 [rad/s] over t [s] of held-out episode 0: the recorded truth and the predictions "
          "of plain DMD and EDMDc with the recorded torques, restarted from the measured state every 50 samples "
          "(0.1 s, the study's longest horizon); y range fitted to the truth."};
}

GnuplotFigure ConvergenceFigure(const std::string& csv, const std::vector<std::string>& controllers,
                                const std::vector<std::string>& never_feasible) {
  // Colour, dash and point differ per curve: two controllers may converge to the same costs.
  static const char* kStyles[] = {"lc rgb '#0072B2' dt 1 pt 7", "lc rgb '#D55E00' dt 2 pt 5", "lc rgb '#009E73' dt 4 pt 9",
                                  "lc rgb '#CC79A7' dt 3 pt 11"};
  std::ostringstream s;
  s << Header("tuning_convergence", "Tuning on the paper's problem under a 50 N·m limit: best feasible cost",
              "evaluation", "best feasible cost / cost of the paper's gains")
    << "set logscale y\nset xrange [0:*]\n"
    // The line at 1 is the paper's gains; it also keeps the plot drawable when no curve has a point.
    << "plot 1 with lines lw 1.5 dt 3 lc rgb 'black' title \"paper gains' cost\"";
  for (size_t i = 0; i < controllers.size(); ++i) {
    s << ", \\\n     " << GnuplotQuote(csv) << " using 'evaluation':" << GnuplotQuote(controllers[i])
      << " with linespoints lw 2 ps 1.2 " << kStyles[i % 4] << " title " << GnuplotQuote(controllers[i]);
  }
  s << "\n";
  std::string missing;
  for (const auto& name : never_feasible) missing += (missing.empty() ? "" : ", ") + name;
  return {"tuning_convergence", s.str(),
          "The tuning study (tuning/): after each evaluation, the best cost found so far among points that meet "
          "the constraint (saturation_time <= 0.02 s per joint under the tuning-only 50 N·m limit), over the cost "
          "of the paper's gains, for each controller; log scale, 1 = no improvement (dotted). A gap before a "
          "curve starts: no feasible point yet." +
              (missing.empty() ? std::string() : " No feasible point at all, not drawn: " + missing + ".")};
}

}  // namespace koopctl::app
