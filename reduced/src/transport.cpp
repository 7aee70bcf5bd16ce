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
  for (auto& v : r.drift_by_state) v = [f = v, s](double x) { return s * f(x); };
  return r;
}

Transport species_swapped(const Transport& t) {
  Transport r = t;
  r.drift = [f = t.drift](double x) { return -f(x); };
  r.diffusivity_large = t.diffusivity_small;
  r.diffusivity_small = t.diffusivity_large;
  // v'(x, c) = −v(x, 1 − c): nodes 1 − c_b in increasing order, drifts negated.
  r.drift_states.clear();
  r.drift_by_state.clear();
  for (std::size_t b = t.drift_states.size(); b-- > 0;) {
    r.drift_states.push_back(1.0 - t.drift_states[b]);
    r.drift_by_state.push_back([f = t.drift_by_state[b]](double x) { return -f(x); });
  }
  return r;
}

StateWeights state_weights(const std::vector<double>& states, double c) {
  StateWeights w;
  if (states.size() < 2 || !(c > states.front())) return w;  // node 0 alone, held; NaN holds it too
  if (c >= states.back()) {
    w.lo = states.size() - 2;
    w.upper = 1.0;
    return w;
  }
  w.lo = static_cast<std::size_t>(std::upper_bound(states.begin(), states.end(), c) - states.begin()) - 1;
  const double width = states[w.lo + 1] - states[w.lo];
  w.upper = (c - states[w.lo]) / width;
  w.slope = 1.0 / width;
  return w;
}

double drift_at(const Transport& t, double x, double c) {
  if (!t.depends_on_state()) return t.drift(x);
  return interpolate_in_state(t.drift_states, c, [&](std::size_t b) { return t.drift_by_state[b](x); });
}

void validate_states(const Transport& t) {
  if (t.drift_states.size() != t.drift_by_state.size())
    throw std::invalid_argument("drift states: " + std::to_string(t.drift_states.size()) + " nodes but " +
                                std::to_string(t.drift_by_state.size()) + " drift fields");
  for (std::size_t b = 0; b < t.drift_states.size(); ++b) {
    const double c = t.drift_states[b];
    if (!(c >= 0.0 && c <= 1.0) || (b > 0 && !(c > t.drift_states[b - 1])))
      throw std::invalid_argument("drift state node " + std::to_string(b) + " = " + format_value(c) +
                                  " is out of range: nodes must increase strictly within [0, 1]");
    if (!t.drift_by_state[b])
      throw std::invalid_argument("drift state node " + std::to_string(b) + " has no drift field");
  }
}

double effective_drift(const Bed& bed, const Transport& t, double x) {
  return t.drift(x) + kramers_moyal_drift(bed, t, x);
}

std::vector<double> effective_drift_by_state(const Bed& bed, const Transport& t, double x) {
  const double km = kramers_moyal_drift(bed, t, x);
  std::vector<double> v;
  for (const auto& f : t.drift_by_state) v.push_back(f(x) + km);
  return v;
}

double kramers_moyal_drift(const Bed& bed, const Transport& t, double x) {
  if (!t.kramers_moyal) return 0.0;
  // −(1/A) d/dx [A (D_L − D_S)] by a central difference kept inside the active extent.
  auto g = [&](double y) {
    return active_area(bed, y) * (t.diffusivity_large(y) - t.diffusivity_small(y));
  };
  // The stencil stays off the ends, where A = 0 and the pass period is 0/0.
  const double step = 1e-6 * bed.x_end, inside = bed.x_end * (1.0 - 1e-7);
  const double lo = std::max(-inside, x - step), hi = std::min(inside, x + step);
  const double area = active_area(bed, x);
  if (area <= 0.0 || hi <= lo) return 0.0;
  const double g_lo = g(lo), g_hi = g(hi);
  if (g_lo == 0.0 && g_hi == 0.0) return 0.0;  // species-independent D: no correction
  return -(g_hi - g_lo) / ((hi - lo) * area);
}

}  // namespace reduced
