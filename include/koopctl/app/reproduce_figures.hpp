#pragma once
// The figures `koopctl reproduce` adds to the paper's: each a gnuplot script over a CSV (paths
// relative to the figures folder), rendered by RenderFigures (plot.hpp).

#include <string>
#include <vector>

#include "koopctl/app/plot.hpp"

namespace koopctl::app {

/// energy.png: E(t) - E(0) of the free arm for both Coriolis forms (CSV columns t, lagrange, paper).
GnuplotFigure EnergyFigure(const std::string& csv);
/// koopman_eigenvalues.png: both models' eigenvalues (CSVs re, im) with the unit circle.
GnuplotFigure EigenvalueFigure(const std::string& dmd_csv, const std::string& edmdc_csv);
/// prediction_dq1.png: held-out dq1 against both rollouts (CSV t, dq1, dq1_dmd, dq1_edmdc).
GnuplotFigure PredictionFigure(const std::string& csv);
/// tuning_convergence.png: the tuning study's best feasible cost ratio per evaluation (CSV
/// evaluation, then one column per controller) for `controllers`; those in `never_feasible` (an
/// empty column) are named in the caption instead.
GnuplotFigure ConvergenceFigure(const std::string& csv, const std::vector<std::string>& controllers,
                                const std::vector<std::string>& never_feasible);

}  // namespace koopctl::app
