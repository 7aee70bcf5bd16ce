#include "reduced/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "reduced/gsl_util.hpp"
#include "validation.hpp"

namespace reduced {
namespace {

double logistic(double u) { return 1.0 / (1.0 + std::exp(-u)); }
double softplus(double u) { return u > 0.0 ? u + std::log1p(std::exp(-u)) : std::log1p(std::exp(u)); }

// Solves r ln σ(u) − ln(1 − σ(u)) = target for u (monotone: derivative r(1 − σ) + σ > 0).
double proportional_logit(double r, double target) {
  double u = target > 0.0 ? target : target / r;
  for (int it = 0; it < 100; ++it) {
    const double c = logistic(u);
    const double f = -r * softplus(-u) + softplus(u) - target;
    const double step = f / (r * (1.0 - c) + c);
    u -= std::clamp(step, -10.0, 10.0);
    if (std::fabs(step) <= 1e-14 * (1.0 + std::fabs(u))) return u;
  }
  throw std::runtime_error("proportional-D steady state: Newton did not converge");
}

}  // namespace

std::string to_string(DiffusionForm f) {
  switch (f) {
    case DiffusionForm::common: return "common D";
    case DiffusionForm::proportional: return "D_L/D_S constant";
    case DiffusionForm::general: return "general D(c) (ODE quadrature)";
  }
  return "?";
}

AnalyticSteadyState::AnalyticSteadyState(const Bed& bed, const Transport& t,
                                         double large_fraction, int intervals,
                                         bool force_quadrature)
    : bed_(bed), transport_(t), phi_(large_fraction) {
  require_open_unit("large-fraction", large_fraction);
  validate_states(t);
  if (intervals < 16 || intervals % 2 != 0)
    throw std::invalid_argument("steady-state intervals = " + std::to_string(intervals) +
                                " must be even and >= 16");
  const int m = intervals;
  const double xe = bed.x_end;
  h_ = 2.0 * xe / m;
  const double inside = xe * (1.0 - 1e-9);  // the fields may be 0/0 exactly at the ends
  auto clip = [&](double x) { return std::clamp(x, -inside, inside); };
  for (int k = 0; k <= m; ++k) {
    const double x = -xe + k * h_, xc = clip(x);
    x_.push_back(x);
    area_.push_back(k == 0 || k == m ? 0.0 : active_area(bed, x));
    v_.push_back(effective_drift(bed, t, xc));
    dl_.push_back(t.diffusivity_large(xc));
    ds_.push_back(t.diffusivity_small(xc));
    if (t.depends_on_state()) {
      v_states_.push_back(effective_drift_by_state(bed, t, xc));
      for (double vb : v_states_.back())
        if (!std::isfinite(vb))
          throw std::invalid_argument("analytic steady state at x = " + format_value(x) +
                                      " m needs finite drifts at every state node (got " + format_value(vb) + ")");
    }
    if (!(dl_.back() > 0.0 && ds_.back() > 0.0) || !std::isfinite(v_.back()))
      throw std::invalid_argument("analytic steady state at x = " + format_value(x) +
                                  " m needs finite v and D_L, D_S > 0 (D_L = " +
                                  format_value(dl_.back()) + ", D_S = " +
                                  format_value(ds_.back()) + ")");
  }
  for (int k = 0; k < m; ++k) {
    const double x = clip(-xe + (k + 0.5) * h_);
    v_mid_.push_back(effective_drift(bed, t, x));
    dl_mid_.push_back(t.diffusivity_large(x));
    ds_mid_.push_back(t.diffusivity_small(x));
    if (t.depends_on_state()) v_states_mid_.push_back(effective_drift_by_state(bed, t, x));
  }
  // Which closed form applies: compare D_L/D_S over the fine nodes.
  double dmax = 0.0, diff = 0.0, rmin = INFINITY, rmax = 0.0;
  for (size_t k = 0; k < x_.size(); ++k) {
    dmax = std::max({dmax, dl_[k], ds_[k]});
    diff = std::max(diff, std::fabs(dl_[k] - ds_[k]) / std::max(dl_[k], ds_[k]));
    rmin = std::min(rmin, dl_[k] / ds_[k]);
    rmax = std::max(rmax, dl_[k] / ds_[k]);
  }
  if (diff <= 1e-12) form_ = DiffusionForm::common;
  else if (rmax - rmin <= 1e-10 * rmax) form_ = DiffusionForm::proportional, ratio_ = 0.5 * (rmin + rmax);
  else form_ = DiffusionForm::general;
  if (force_quadrature || t.depends_on_state()) form_ = DiffusionForm::general, ratio_ = 1.0;

  // Ψ_S = ∫₀ˣ v/D_S by adaptive quadrature per fine interval, accumulated from the equator.
  psi_.assign(m + 1, 0.0);
  if (form_ != DiffusionForm::general) {
    auto rate = [&](double x) {
      const double xc = clip(x);
      return effective_drift(bed, t, xc) / t.diffusivity_small(xc);
    };
    const int mid = m / 2;
    for (int k = mid; k < m; ++k)
      psi_[k + 1] = psi_[k] + gsl::integrate(rate, x_[k], x_[k + 1], 1e-13, 1e-11);
    for (int k = mid; k > 0; --k)
      psi_[k - 1] = psi_[k] - gsl::integrate(rate, x_[k - 1], x_[k], 1e-13, 1e-11);
  }

  // Simpson weights on the fine nodes (m even).
  std::vector<double> simpson(m + 1);
  for (int k = 0; k <= m; ++k) simpson[k] = h_ / 3.0 * (k == 0 || k == m ? 1.0 : (k % 2 ? 4.0 : 2.0));
  double active = 0.0;
  for (int k = 0; k <= m; ++k) active += simpson[k] * area_[k];
  auto excess = [&](double constant) {
    const auto u = profile_u(constant);
    double vl = 0.0;
    for (int k = 0; k <= m; ++k) vl += simpson[k] * area_[k] * logistic(u[k]);
    return vl / active - phi_;
  };
  double span = 0.0;
  for (int k = 0; k < m; ++k) {
    double v = std::fabs(v_mid_[k]);
    if (!v_states_mid_.empty())
      for (double vb : v_states_mid_[static_cast<size_t>(k)]) v = std::max(v, std::fabs(vb));
    span += h_ * v / std::min(dl_mid_[k], ds_mid_[k]);
  }
  const double bound = (span + 40.0) * std::max(1.0, ratio_);
  constant_ = gsl::find_root(excess, -bound, bound, 1e-13 * bound, "analytic steady-state C");
  u_ = profile_u(constant_);
  du_.resize(u_.size());
  for (size_t k = 0; k < u_.size(); ++k) {
    const double c = logistic(u_[k]);
    du_[k] = drift(v_states_, v_, k, c) / ((1.0 - c) * dl_[k] + c * ds_[k]);
  }

  // Index (paper eq. 1) with the inert solids at φ.
  double vl = 0.0, ml = 0.0, vs = 0.0, ms = 0.0;
  for (int k = 0; k <= m; ++k) {
    const double c = logistic(u_[k]), w = simpson[k] * area_[k];
    vl += w * c;
    ml += w * c * std::fabs(x_[k]);
    vs += w * (1.0 - c);
    ms += w * (1.0 - c) * std::fabs(x_[k]);
  }
  if (bed.surface_height > 0.0) {
    auto inert = [&](double x) { return inert_area(bed, x); };
    const double iv = 2.0 * gsl::integrate(inert, 0.0, bed.radius, 0.0, 1e-13);
    const double im = 2.0 * gsl::integrate([&](double x) { return x * inert(x); }, 0.0,
                                           bed.radius, 0.0, 1e-13);
    vl += phi_ * iv, ml += phi_ * im, vs += (1.0 - phi_) * iv, ms += (1.0 - phi_) * im;
  }
  index_ = (ml / vl - ms / vs) / bed.radius;
}

std::vector<double> AnalyticSteadyState::profile_u(double constant) const {
  const int m = static_cast<int>(x_.size()) - 1, mid = m / 2;
  std::vector<double> u(m + 1);
  switch (form_) {
    case DiffusionForm::common:
      for (int k = 0; k <= m; ++k) u[k] = psi_[k] + constant;
      break;
    case DiffusionForm::proportional:
      for (int k = 0; k <= m; ++k) u[k] = proportional_logit(ratio_, psi_[k] + constant);
      break;
    case DiffusionForm::general: {
      // Classical RK4 on u′ = v/D(σ(u)) from the equator outward, nodes and midpoints tabulated.
      // At node (mid = false) or midpoint (mid = true) k: u′ = v(c)/D(c), c = σ(u).
      auto f = [&](bool at_mid, int k, double uu) {
        const double c = logistic(uu);
        const auto& dl = at_mid ? dl_mid_ : dl_;
        const auto& ds = at_mid ? ds_mid_ : ds_;
        const auto kk = static_cast<std::size_t>(k);
        const double v = at_mid ? drift(v_states_mid_, v_mid_, kk, c) : drift(v_states_, v_, kk, c);
        return v / ((1.0 - c) * dl[k] + c * ds[k]);
      };
      u[mid] = constant;
      for (int k = mid; k < m; ++k) {
        const double y = u[k];
        const double k1 = f(false, k, y);
        const double k2 = f(true, k, y + 0.5 * h_ * k1);
        const double k3 = f(true, k, y + 0.5 * h_ * k2);
        const double k4 = f(false, k + 1, y + h_ * k3);
        u[k + 1] = y + h_ / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      for (int k = mid; k > 0; --k) {
        const double y = u[k], s = -h_;
        const double k1 = f(false, k, y);
        const double k2 = f(true, k - 1, y + 0.5 * s * k1);
        const double k3 = f(true, k - 1, y + 0.5 * s * k2);
        const double k4 = f(false, k - 1, y + s * k3);
        u[k - 1] = y + s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
      break;
    }
  }
  return u;
}

double AnalyticSteadyState::drift(const std::vector<std::vector<double>>& by_state,
                                  const std::vector<double>& v, std::size_t k, double c) const {
  if (by_state.empty()) return v[k];
  return interpolate_in_state(transport_.drift_states, c, [&](std::size_t b) { return by_state[k][b]; });
}

double AnalyticSteadyState::concentration(double x) const {
  const int m = static_cast<int>(x_.size()) - 1;
  const double s = std::clamp((x - x_.front()) / h_, 0.0, static_cast<double>(m));
  const int k = std::min(m - 1, static_cast<int>(s));
  const double t = s - k;
  if (form_ != DiffusionForm::general) {  // exact Ψ(x) = Ψ_k + ∫_{x_k}^x v/D_S (jumps in v too)
    const double inside = bed_.x_end * (1.0 - 1e-9);
    const int near = t < 0.5 ? k : k + 1;
    const double xq = std::clamp(x, -inside, inside);
    const double psi = psi_[near] + gsl::integrate(
                                        [&](double y) {
                                          return effective_drift(bed_, transport_, y) /
                                                 transport_.diffusivity_small(y);
                                        },
                                        std::clamp(x_[near], -inside, inside), xq, 1e-13, 1e-11);
    const double target = psi + constant_;
    return logistic(form_ == DiffusionForm::common ? target : proportional_logit(ratio_, target));
  }
  const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  const double u = h00 * u_[k] + h10 * h_ * du_[k] + h01 * u_[k + 1] + h11 * h_ * du_[k + 1];
  return logistic(u);
}

std::vector<double> AnalyticSteadyState::on_grid(const Grid& g) const {
  std::vector<double> c(g.cells);
  for (int i = 0; i < g.cells; ++i) c[i] = concentration(g.centre(i));
  return c;
}

}  // namespace reduced
