// Speed against error of a prediction (docs/reduced-model.md §10): the closure at f = 0.3 on
// cells × rel_tol, errors in I_inf, in I(t) (at common sample times) and in t_half against a fine
// reference (N = 1600, rel_tol 1e-10), with wall time (best of 3) and CVODE statistics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "reduced/closure.hpp"
#include "reduced/transient.hpp"
#include "verify/reduced_cases.hpp"

namespace verify {

using namespace reduced;

void reduced_speed_study(std::ostream& out) {
  const Bed bed = make_bed(0.07, 0.3);
  const Transport t = closure_transport(bed, ClosureParameters{});
  const double phi = 0.5;
  // Common sample times: 20 per decade over the reference run's span.
  const FiniteVolumeModel probe(bed, t, 1600, phi);
  TransientOptions ref_opt;
  ref_opt.rel_tol = 1e-10;
  ref_opt.abs_tol = 1e-13;
  ref_opt.keep_profiles = false;
  const TransientResult ref = run_transient(probe, ref_opt);
  TransientOptions fixed = ref_opt;
  fixed.sample_times.assign(ref.times.begin() + 1, ref.times.end());
  const TransientResult ref_fixed = run_transient(probe, fixed);

  char line[400];
  std::snprintf(line, sizeof line, "# reference N=1600 rtol=1e-10: I_inf=%.10f t_half=%.6f s, %s\n",
                ref.index_final, ref.t_half, to_string(ref.stats).c_str());
  out << line;
  out << "cells,rel_tol,abs_tol,err_I_inf,max_err_I_t,rel_err_t_half,wall_ms,steps,rhs_evals,"
         "jac_evals,newton_iters,err_test_fails\n";
  for (int cells : {25, 50, 100, 200, 400, 800}) {
    for (double rtol : {1e-4, 1e-5, 1e-6, 1e-8}) {
      const double atol = rtol * 1e-3;
      double best = INFINITY;
      TransientResult run, sampled;
      for (int rep = 0; rep < 3; ++rep) {
        const auto start = std::chrono::steady_clock::now();
        const FiniteVolumeModel model(bed, t, cells, phi);
        TransientOptions opt;
        opt.rel_tol = rtol;
        opt.abs_tol = atol;
        opt.keep_profiles = false;
        run = run_transient(model, opt);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                            start).count());
      }
      const FiniteVolumeModel model(bed, t, cells, phi);
      TransientOptions opt = fixed;
      opt.rel_tol = rtol;
      opt.abs_tol = atol;
      opt.find_half_time = false;
      sampled = run_transient(model, opt);
      double err_t = 0.0;
      for (size_t k = 0; k < sampled.index.size(); ++k)
        err_t = std::max(err_t, std::fabs(sampled.index[k] - ref_fixed.index[k]));
      std::snprintf(line, sizeof line, "%d,%.0e,%.0e,%.3e,%.3e,%.3e,%.2f,%ld,%ld,%ld,%ld,%ld\n",
                    cells, rtol, atol, std::fabs(run.index_final - ref.index_final), err_t,
                    std::fabs(run.t_half / ref.t_half - 1.0), 1e3 * best, run.stats.steps,
                    run.stats.rhs_evals + run.half_time_stats.rhs_evals,
                    run.stats.jac_evals + run.half_time_stats.jac_evals,
                    run.stats.nonlin_iters + run.half_time_stats.nonlin_iters,
                    run.stats.err_test_fails);
      out << line;
    }
  }
}

}  // namespace verify
