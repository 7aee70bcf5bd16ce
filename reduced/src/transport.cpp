#include "reduced/transport.hpp"

#include <algorithm>
#include <memory>

#include "validation.hpp"

namespace reduced {

Transport transport_from_passes(DriftSource source) {
  auto src = std::make_shared<DriftSource>(std::move(source));
  Transport t;
  t.drift = [src](double x) {
    const PassStatistics p = (*src)(x);
    return p.mean_large / p.period_large - p.mean_small / p.period_small;
  };
  t.diffusivity_large = [src](double x) {
    const PassStatistics p = (*src)(x);
    return p.var_large / (2.0 * p.period_large);
  };
  t.diffusivity_small = [src](double x) {
    const PassStatistics p = (*src)(x);
    return p.var_small / (2.0 * p.period_small);
  };
  t.kramers_moyal = true;
  return t;
}

Transport scaled(const Transport& t, double s) {
  require_positive("scale", s, "");
  Transport r = t;
  r.drift = [f = t.drift, s](double x) { return s * f(x); };
  r.diffusivity_large = [f = t.diffusivity_large, s](double x) { return s * f(x); };
  r.diffusivity_small = [f = t.diffusivity_small, s](double x) { return s * f(x); };
  return r;
}

Transport species_swapped(const Transport& t) {
  Transport r = t;
  r.drift = [f = t.drift](double x) { return -f(x); };
  r.diffusivity_large = t.diffusivity_small;
  r.diffusivity_small = t.diffusivity_large;
  return r;
}

double effective_drift(const Bed& bed, const Transport& t, double x) {
  const double v = t.drift(x);
  if (!t.kramers_moyal) return v;
  // −(1/A) d/dx [A (D_L − D_S)] by a central difference kept inside the active extent.
  auto g = [&](double y) {
    return active_area(bed, y) * (t.diffusivity_large(y) - t.diffusivity_small(y));
  };
  // The stencil stays off the ends, where A = 0 and the pass period is 0/0.
  const double step = 1e-6 * bed.x_end, inside = bed.x_end * (1.0 - 1e-7);
  const double lo = std::max(-inside, x - step), hi = std::min(inside, x + step);
  const double area = active_area(bed, x);
  if (area <= 0.0 || hi <= lo) return v;
  const double g_lo = g(lo), g_hi = g(hi);
  if (g_lo == 0.0 && g_hi == 0.0) return v;  // species-independent D: no correction
  return v - (g_hi - g_lo) / ((hi - lo) * area);
}

}  // namespace reduced
