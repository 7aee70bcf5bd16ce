// Runs of one case over several seeds, combined with error bars (`tumbler combine`).
#pragma once

#include <string>
#include <vector>

namespace dem {

struct CombinedRuns {
  std::size_t runs = 0;
  std::vector<double> time, mean_index, standard_error;  // I(t) across seeds, on the shortest run's times
  std::vector<double> i_inf;                             // per seed
  double i_inf_mean = 0, i_inf_error = 0;                // standard error across seeds (NaN for one run)
};

// Reads completed run files; refuses an incomplete run, the same file given twice (also under
// another path), runs of different cases (a key other than run.seed, case.name and those that change
// no physics differs: the message names it) and two runs of the same seed.
CombinedRuns combine_runs(const std::vector<std::string>& files);

}  // namespace dem
