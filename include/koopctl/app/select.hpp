#pragma once
// `koopctl select`: model selection by cross-validation over whole episodes.
//
//   koopctl select DATA.csv... --config IDENT.json --grid "regularization.lambda=[1e-10,1e-8]"
//                  --grid "dictionary[2].degree=[2,3,4]" --folds 5 --horizon 10 --out DIR
//
// Candidates are the Cartesian product of the grids (the first grid varies slowest), each the
// config with those keys set (`a.b[i].c`: object keys and list indices). The episodes of all
// files, in order, are dealt to folds round-robin (episode i to fold i mod K): a fold is whole
// episodes, so no held-out window shares an episode with training data. For every candidate and
// fold the candidate is identified on the other folds and validated on the fold at the horizon;
// the fold's score is the nrmse averaged over the states. The best candidate has the lowest
// mean score over the folds (the first in grid order on a tie); it is refitted on all data.
//
// Candidate-folds run in parallel on a oneTBB arena of `threads` threads; each writes its own
// slot, so the outputs are the same bytes for every thread count.
//
// DIR gets select.json (settings, the table: per candidate its values, the mean and sample std of
// the fold scores, every fold's score and the per-state mean nrmse; the best), select.csv (the
// table), best_config.json and model.json (the best refitted on all data). All or nothing.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::app {

struct SelectArgs {
  std::vector<std::filesystem::path> data;
  std::filesystem::path config;
  std::vector<std::string> grid;  ///< "path=[v1, v2, ...]" (values as JSON)
  int folds = 5;
  int horizon = 10;
  int threads = 0;                ///< 0: every core
  std::filesystem::path out;
  std::ostream* log = nullptr;    ///< the table, when set
};

/// Returns select.json. Throws InputError for a bad grid (naming it), too few episodes for the
/// folds, or a candidate config that does not parse (naming the candidate).
Json Select(const SelectArgs& args);

}  // namespace koopctl::app
