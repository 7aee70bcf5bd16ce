#include "reduced/prediction.hpp"

#include <chrono>
#include <limits>

#include "validation.hpp"

namespace reduced {

Prediction predict(const Bed& bed, const Transport& transport, double large_fraction,
                   const PredictionSettings& s) {
  const auto start = std::chrono::steady_clock::now();
  require_positive("rtol", s.rel_tol, "");
  require_positive("atol", s.abs_tol, "");
  require_positive("steady-intervals", s.steady_intervals, "");
  const FiniteVolumeModel model(bed, transport, s.cells, large_fraction, s.fault);
  TransientOptions opt;
  opt.rel_tol = s.rel_tol;
  opt.abs_tol = s.abs_tol;
  opt.keep_profiles = s.keep_profiles;
  Prediction p;
  p.transient = run_transient(model, opt);
  p.index_final = p.transient.index_final;
  p.index_max = perfect_segregation_index(bed, large_fraction);
  p.index_min = -perfect_segregation_index(bed, 1.0 - large_fraction);
  p.t_half = p.transient.t_half;
  p.bands = count_bands(p.transient.final_state, large_fraction);
  p.pattern = classify(p.index_final, p.bands);
  for (int i = 0; i < model.size(); ++i) p.x_centres.push_back(model.grid().centre(i));
  // The closed forms need D > 0 and an integrable v/D; where they fail (D = 0, or the
  // Kramers–Moyal drift's 1/A singularity at the chord ends) the transient still stands.
  try {
    const AnalyticSteadyState steady(bed, transport, large_fraction, s.steady_intervals);
    p.index_steady_analytic = steady.index();
    p.form = steady.form();
    p.steady_analytic_on_cells = steady.on_grid(model.grid());
  } catch (const std::exception& e) {
    p.index_steady_analytic = std::numeric_limits<double>::quiet_NaN();
    p.steady_analytic_failure = e.what();
    p.steady_analytic_on_cells.assign(model.size(), std::numeric_limits<double>::quiet_NaN());
  }
  p.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return p;
}

}  // namespace reduced
