#include "reduced/closure.hpp"

#include <cmath>
#include <numbers>

#include "validation.hpp"

namespace reduced {

void validate(const ClosureParameters& p) {
  require_positive("omega", p.omega, "rad/s");
  require_finite("curvature", p.curvature);
  require_finite("surface-drift", p.surface_drift);
  require_finite("deep-drift", p.deep_drift);
  if (!(p.small_exit > 0.0 && p.small_exit <= 1.0))
    throw std::invalid_argument("small-exit = " + format_value(p.small_exit) +
                                " is out of range: must lie in (0, 1]");
  require_non_negative("sigma-small", p.sigma_small, "m");
  require_non_negative("sigma-large", p.sigma_large, "m");
}

PassStatistics closure_passes(const Bed& bed, const ClosureParameters& p, double x) {
  const double shape = x * surface_half_chord(bed, x) / bed.x_end;  // x L(x)/x_end [m]
  const double a = p.curvature * shape;
  const double d_large = p.surface_drift * shape;
  const double d_small = p.deep_drift * shape;
  const double period = rotation_pass_period(bed, x, p.omega);
  PassStatistics s;
  s.mean_large = d_large;  // X(1) − x: sin(π) = 0, the curvature returns
  s.mean_small = a * std::sin(std::numbers::pi * p.small_exit) + d_small * p.small_exit;
  s.var_small = p.sigma_small * p.sigma_small;
  s.var_large = p.sigma_large * p.sigma_large;
  s.period_small = s.period_large = period;
  return s;
}

Transport closure_transport(const Bed& bed, const ClosureParameters& p) {
  validate(p);
  Transport t = transport_from_passes([bed, p](double x) { return closure_passes(bed, p, x); });
  // Equal spreads and a common pass period make D_L ≡ D_S: the Kramers–Moyal term is exactly 0.
  if (p.sigma_small == p.sigma_large) t.kramers_moyal = false;
  return t;
}

}  // namespace reduced
