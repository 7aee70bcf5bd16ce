#include "reduced/transient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace reduced {

TransientResult run_transient(const FiniteVolumeModel& model, const TransientOptions& opt) {
  const int n = model.size();
  const double phi = model.large_fraction();
  const std::vector<double> c0(n, phi);
  TransientResult r;
  r.initial_volume = model.large_volume(c0);

  auto record = [&](double t, const std::vector<double>& c) {
    const double idx = model.index(c);
    r.times.push_back(t);
    r.index.push_back(idx);
    if (opt.keep_profiles) r.profiles.push_back(c);
    r.index_min = std::min(r.index_min, idx);
    r.index_max = std::max(r.index_max, idx);
    for (double ci : c) r.c_min = std::min(r.c_min, ci), r.c_max = std::max(r.c_max, ci);
    r.max_volume_error = std::max(
        r.max_volume_error, std::fabs(model.large_volume(c) - r.initial_volume) / r.initial_volume);
  };

  CvodeBdf solver(model, c0.data(), 0.0, opt.rel_tol, opt.abs_tol);
  record(0.0, c0);
  const double scale = model.time_scale();
  // Steady once, after one time scale, no cell moves by more than the threshold between two
  // samples (samples are 10^(1/samples_per_decade) apart, so this bounds the slowest mode).
  const double threshold = opt.steady_threshold > 0.0 ? opt.steady_threshold : 0.1 * opt.rel_tol;
  const bool fixed = !opt.sample_times.empty();
  std::vector<double> c(c0), previous(c0);
  for (int k = 0;; ++k) {
    const double t = fixed ? opt.sample_times[k]
                           : scale * opt.first_sample *
                                 std::pow(10.0, k / double(opt.samples_per_decade));
    try {
      solver.advance(t);
    } catch (const std::runtime_error& e) {
      if (opt.throw_on_failure) throw;
      r.failure = e.what();
      break;
    }
    std::copy(solver.y(), solver.y() + n, c.begin());
    record(t, c);
    double change = 0.0;
    for (int i = 0; i < n; ++i) change = std::max(change, std::fabs(c[i] - previous[i]));
    previous = c;
    if (t >= scale && change < threshold) r.steady = true;
    if (fixed ? k + 1 == static_cast<int>(opt.sample_times.size()) : r.steady) break;
    if (!fixed && t > opt.max_time * scale) break;  // fixed times: exactly those, all of them
  }
  r.stats = solver.stats();
  r.t_end = r.times.back();
  r.final_state = c;
  r.index_final = r.index.back();

  r.t_half = std::numeric_limits<double>::quiet_NaN();
  if (opt.find_half_time && r.index_final != 0.0 && r.failure.empty()) {
    // Second pass from t = 0 to the first upward crossing of sign(I_inf)·(I − I_inf/2).
    const double target = 0.5 * r.index_final, sign = r.index_final > 0.0 ? 1.0 : -1.0;
    CvodeBdf again(model, c0.data(), 0.0, opt.rel_tol, opt.abs_tol);
    std::vector<double> tmp(n);
    again.set_root([&](const double* y) {
      std::copy(y, y + n, tmp.begin());
      return sign * (model.index(tmp) - target);
    });
    if (again.advance(r.t_end)) r.t_half = again.t();
    r.half_time_stats = again.stats();
  }
  return r;
}

}  // namespace reduced
