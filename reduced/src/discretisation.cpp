#include "reduced/discretisation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "reduced/gsl_util.hpp"
#include "validation.hpp"

namespace reduced {

Fault parse_fault(const std::string& name) {
  for (Fault f : {Fault::none, Fault::flux_sign, Fault::area_ignored, Fault::jacobian_perturbed,
                  Fault::diffusion_halved})
    if (fault_name(f) == name) return f;
  std::string all = "none";
  for (const auto& n : fault_names()) all += ", " + n;
  throw std::invalid_argument("inject-fault = '" + name + "' is unknown: allowed " + all);
}

std::string fault_name(Fault f) {
  switch (f) {
    case Fault::none: return "none";
    case Fault::flux_sign: return "flux-sign";
    case Fault::area_ignored: return "area-ignored";
    case Fault::jacobian_perturbed: return "jacobian-perturbed";
    case Fault::diffusion_halved: return "diffusion-halved";
  }
  return "?";
}

std::vector<std::string> fault_names() {
  return {"flux-sign", "area-ignored", "jacobian-perturbed", "diffusion-halved"};
}

double bernoulli(double z) {
  if (std::fabs(z) < 1e-6) return 1.0 - z / 2.0 + z * z / 12.0;
  if (z > 0.0) return z * std::exp(-z) / -std::expm1(-z);
  return z / std::expm1(z);
}

double bernoulli_derivative(double z) {
  if (std::fabs(z) < 1e-3) return -0.5 + z / 6.0 - z * z * z / 180.0;
  const double b = bernoulli(z);
  return b * (1.0 - b) / z - b;  // from (ln B)' = 1/z − 1 − B/z
}

Grid make_grid(const Bed& bed, int cells) {
  if (cells < 4)
    throw std::invalid_argument("cells = " + std::to_string(cells) +
                                " is out of range: must be >= 4");
  Grid g;
  g.cells = cells;
  g.x_lo = -bed.x_end;
  g.dx = 2.0 * bed.x_end / cells;
  return g;
}

double FaceCoefficients::drift_at(std::size_t f, double cbar, double* slope) const {
  *slope = 0.0;
  if (states.empty()) return drift[f];
  return interpolate_in_state(states, cbar, [&](std::size_t b) { return drift_by_state[b][f]; }, slope);
}

FaceCoefficients face_coefficients(const Bed& bed, const Transport& t, const Grid& g) {
  validate_states(t);
  FaceCoefficients f;
  f.states = t.drift_states;
  for (int i = 1; i < g.cells; ++i) {
    const double x = g.face(i);
    f.area.push_back(active_area(bed, x));
    f.drift.push_back(effective_drift(bed, t, x));
    f.d_large.push_back(t.diffusivity_large(x));
    f.d_small.push_back(t.diffusivity_small(x));
    if (t.depends_on_state()) {
      const auto by_state = effective_drift_by_state(bed, t, x);
      f.drift_by_state.resize(by_state.size());
      for (std::size_t b = 0; b < by_state.size(); ++b) {
        f.drift_by_state[b].push_back(by_state[b]);
        if (!std::isfinite(by_state[b]))
          throw std::invalid_argument("transport at x = " + format_value(x) + " m: drift of state c = " +
                                      format_value(t.drift_states[b]) + " is " + format_value(by_state[b]) +
                                      " m/s; need finite v");
      }
    }
    if (!std::isfinite(f.drift.back()) || !(f.d_large.back() >= 0.0) ||
        !(f.d_small.back() >= 0.0) || !std::isfinite(f.d_large.back() + f.d_small.back()))
      throw std::invalid_argument("transport at x = " + format_value(x) + " m: v = " +
                                  format_value(f.drift.back()) + " m/s, D_L = " +
                                  format_value(f.d_large.back()) + ", D_S = " +
                                  format_value(f.d_small.back()) +
                                  " m²/s; need finite v and finite D >= 0");
  }
  return f;
}

std::vector<double> cell_volumes(const Bed& bed, const Grid& g) {
  std::vector<double> w(g.cells);
  for (int i = 0; i < g.cells; ++i)
    w[i] = gsl::integrate([&](double x) { return active_area(bed, x); }, g.face(i), g.face(i + 1),
                          0.0, 1e-13);
  return w;
}

IndexWeights index_weights(const Bed& bed, const Grid& g, double large_fraction) {
  IndexWeights w;
  w.volume = cell_volumes(bed, g);
  for (int i = 0; i < g.cells; ++i)
    w.moment.push_back(gsl::integrate([&](double x) { return std::fabs(x) * active_area(bed, x); },
                                      g.face(i), g.face(i + 1), 0.0, 1e-13));
  if (bed.surface_height > 0.0) {
    auto inert = [&](double x) { return inert_area(bed, x); };
    w.inert_volume = 2.0 * gsl::integrate(inert, 0.0, bed.radius, 0.0, 1e-13);
    w.inert_moment =
        2.0 * gsl::integrate([&](double x) { return x * inert(x); }, 0.0, bed.radius, 0.0, 1e-13);
  }
  w.radius = bed.radius;
  w.large_fraction = large_fraction;
  return w;
}

double segregation_index(const IndexWeights& w, const std::vector<double>& c) {
  const double phi = w.large_fraction;
  double vl = phi * w.inert_volume, ml = phi * w.inert_moment;
  double vs = (1.0 - phi) * w.inert_volume, ms = (1.0 - phi) * w.inert_moment;
  for (size_t i = 0; i < c.size(); ++i) {
    vl += w.volume[i] * c[i];
    ml += w.moment[i] * c[i];
    vs += w.volume[i] * (1.0 - c[i]);
    ms += w.moment[i] * (1.0 - c[i]);
  }
  return (ml / vl - ms / vs) / w.radius;
}

FiniteVolumeModel::FiniteVolumeModel(const Bed& bed, const Transport& transport, int cells,
                                     double large_fraction, Fault fault)
    : bed_(bed), grid_(make_grid(bed, cells)), phi_(large_fraction), fault_(fault) {
  require_open_unit("large-fraction", large_fraction);
  faces_ = face_coefficients(bed, transport, grid_);
  weights_ = index_weights(bed, grid_, large_fraction);
  volume_ = weights_.volume;
  if (fault_ == Fault::area_ignored) {  // a cylinder of the same active volume
    double total = 0.0;
    for (double w : volume_) total += w;
    const double mean_area = total / (2.0 * bed.x_end);
    std::fill(volume_.begin(), volume_.end(), mean_area * grid_.dx);
    std::fill(faces_.area.begin(), faces_.area.end(), mean_area);
  }
  if (fault_ == Fault::flux_sign) {
    for (double& v : faces_.drift) v = -v;
    for (auto& node : faces_.drift_by_state)
      for (double& v : node) v = -v;
  }
  if (fault_ == Fault::diffusion_halved) {
    for (double& d : faces_.d_large) d *= 0.5;
    for (double& d : faces_.d_small) d *= 0.5;
  }
  double d_mean = 0.0, v_mean = 0.0;
  const double n_faces = static_cast<double>(faces_.drift.size());
  for (size_t f = 0; f < faces_.drift.size(); ++f) {
    d_mean += std::max(faces_.d_large[f], faces_.d_small[f]) / n_faces;
    double v = std::fabs(faces_.drift[f]);  // with states, the fastest node's drift
    for (const auto& node : faces_.drift_by_state) v = std::max(v, std::fabs(node[f]));
    v_mean += v / n_faces;
  }
  const double rate = std::max(d_mean, bed.x_end * v_mean);
  time_scale_ = rate > 0.0 ? bed.x_end * bed.x_end / rate : 1.0;
}

namespace {

// Forward/backward Scharfetter–Gummel weights a± = (D/Δx) B(∓vΔx/D) and their D- and
// v-derivatives.
struct Weights {
  double forward, backward, d_forward, d_backward, v_forward, v_backward;
};

Weights sg_weights(double v, double d, double dx) {
  if (d <= 0.0)  // D → 0: pure upwinding, and d/dD (D/Δx)B(z) = (B − zB')/Δx → 0
    return {std::max(v, 0.0), std::max(-v, 0.0), 0.0, 0.0, v > 0.0 ? 1.0 : 0.0, v < 0.0 ? -1.0 : 0.0};
  const double z = v * dx / d;
  const double bm = bernoulli(-z), bp = bernoulli(z);
  return {d / dx * bm,
          d / dx * bp,
          (bm + z * bernoulli_derivative(-z)) / dx,
          (bp - z * bernoulli_derivative(z)) / dx,
          -bernoulli_derivative(-z),
          bernoulli_derivative(z)};
}

}  // namespace

double FiniteVolumeModel::face_flux(int face, double cl, double cr) const {
  const size_t f = static_cast<size_t>(face - 1);
  const double cbar = 0.5 * (cl + cr);
  const double d = (1.0 - cbar) * faces_.d_large[f] + cbar * faces_.d_small[f];
  double slope = 0.0;
  const Weights w = sg_weights(faces_.drift_at(f, cbar, &slope), d, grid_.dx);
  return faces_.area[f] * (w.forward * cl * (1.0 - cr) - w.backward * cr * (1.0 - cl));
}

void FiniteVolumeModel::rhs(const double* c, double* dcdt) const {
  const int n = grid_.cells;
  double left = 0.0;  // J = 0 at x = −x_end
  for (int i = 0; i < n; ++i) {
    const double right = i + 1 < n ? face_flux(i + 1, c[i], c[i + 1]) : 0.0;  // J = 0 at x_end
    dcdt[i] = (left - right) / volume_[i] + (source_.empty() ? 0.0 : source_[i]);
    left = right;
  }
}

void FiniteVolumeModel::jacobian(const double* c, double* lower, double* diag,
                                 double* upper) const {
  const int n = grid_.cells;
  for (int i = 0; i < n; ++i) lower[i] = diag[i] = upper[i] = 0.0;
  for (int face = 1; face < n; ++face) {
    const size_t f = static_cast<size_t>(face - 1);
    const int l = face - 1, r = face;
    const double cl = c[l], cr = c[r], cbar = 0.5 * (cl + cr);
    const double d = (1.0 - cbar) * faces_.d_large[f] + cbar * faces_.d_small[f];
    const double dd_dc = 0.5 * (faces_.d_small[f] - faces_.d_large[f]);
    double dv_dcbar = 0.0;
    const Weights w = sg_weights(faces_.drift_at(f, cbar, &dv_dcbar), d, grid_.dx);
    const double a = faces_.area[f];
    // D and (with states) v depend on c̄ = (c_l + c_r)/2: the same term in both derivatives.
    const double via_d = (w.d_forward * cl * (1.0 - cr) - w.d_backward * cr * (1.0 - cl)) * dd_dc;
    const double via_v =
        (w.v_forward * cl * (1.0 - cr) - w.v_backward * cr * (1.0 - cl)) * 0.5 * dv_dcbar;
    const double dF_dl = a * (w.forward * (1.0 - cr) + w.backward * cr + via_d + via_v);
    const double dF_dr = a * (-w.forward * cl - w.backward * (1.0 - cl) + via_d + via_v);
    // F leaves cell l and enters cell r.
    diag[l] -= dF_dl / volume_[l];
    upper[l] -= dF_dr / volume_[l];
    lower[r] += dF_dl / volume_[r];
    diag[r] += dF_dr / volume_[r];
  }
  if (fault_ == Fault::jacobian_perturbed)
    for (int i = 0; i < n; ++i) {
      lower[i] *= 1.05;
      upper[i] *= 1.05;
    }
}

double FiniteVolumeModel::large_volume(const std::vector<double>& c) const {
  double v = 0.0;
  for (size_t i = 0; i < c.size(); ++i) v += weights_.volume[i] * c[i];
  return v;
}

double jacobian_mismatch(const FiniteVolumeModel& model, const std::vector<double>& c) {
  const int n = model.size();
  std::vector<double> lo(n), di(n), up(n), fp(n), fm(n), y = c;
  model.jacobian(c.data(), lo.data(), di.data(), up.data());
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < n; ++i)
    scale = std::max({scale, std::fabs(lo[i]), std::fabs(di[i]), std::fabs(up[i])});
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1e-3, std::min(c[j], 1.0 - c[j]) + 1e-3);
    y[j] = c[j] + h;
    model.rhs(y.data(), fp.data());
    y[j] = c[j] - h;
    model.rhs(y.data(), fm.data());
    y[j] = c[j];
    for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i) {
      const double fd = (fp[i] - fm[i]) / (2.0 * h);
      const double an = i == j ? di[i] : (i == j - 1 ? up[i] : lo[i]);
      worst = std::max(worst, std::fabs(an - fd));
    }
  }
  return scale > 0.0 ? worst / scale : worst;
}

namespace {
// Every drift face k can see: the one drift, or one per state node.
std::vector<double> drifts_at_face(const FaceCoefficients& f, size_t k) {
  if (f.states.empty()) return {f.drift[k]};
  std::vector<double> v;
  for (const auto& node : f.drift_by_state) v.push_back(node[k]);
  return v;
}
}  // namespace

std::vector<double> discrete_steady_state(const Bed& bed, const Transport& t, int cells,
                                          double large_fraction) {
  require_open_unit("large-fraction", large_fraction);
  const Grid g = make_grid(bed, cells);
  const FaceCoefficients f = face_coefficients(bed, t, g);
  const std::vector<double> w = cell_volumes(bed, g);
  auto logistic = [](double u) { return 1.0 / (1.0 + std::exp(-u)); };
  // Zero SG flux ⇔ logit c_r − logit c_l = vΔx/D(c̄): in logit u the recurrence is
  // u_r = u_l + vΔx/D((σ(u_l) + σ(u_r))/2), one bracketed root per face when D depends on c.
  auto profile = [&](double u0) {
    std::vector<double> u(cells);
    u[0] = u0;
    for (int i = 1; i < cells; ++i) {
      const size_t k = static_cast<size_t>(i - 1);
      const double dl = f.d_large[k], ds = f.d_small[k];
      if (dl <= 0.0 && ds <= 0.0)
        throw std::invalid_argument("discrete steady state needs D > 0 at every face");
      auto jump = [&](double ur) {
        const double cbar = 0.5 * (logistic(u[i - 1]) + logistic(ur));
        double slope = 0.0;
        return f.drift_at(k, cbar, &slope) * g.dx / ((1.0 - cbar) * dl + cbar * ds);
      };
      if (dl == ds && f.states.empty()) {
        u[i] = u[i - 1] + f.drift[k] * g.dx / dl;
      } else {
        // The jump lies between the extremes of v/D over the nodes' drifts and both D's.
        double j1 = INFINITY, j2 = -INFINITY;
        for (double v : drifts_at_face(f, k))
          for (double d : {dl, ds}) j1 = std::min(j1, v * g.dx / d), j2 = std::max(j2, v * g.dx / d);
        const double pad = 1e-12 * (1.0 + std::fabs(u[i - 1]) + std::fabs(j1) + std::fabs(j2));
        const double lo = u[i - 1] + j1 - pad;  // pad: rounding at the bracket
        const double hi = u[i - 1] + j2 + pad;
        u[i] = gsl::find_root([&](double ur) { return ur - u[i - 1] - jump(ur); }, lo, hi,
                              1e-13 * (1.0 + std::fabs(hi)), "discrete steady-state face root");
      }
    }
    return u;
  };
  double total = 0.0, span = 0.0;
  for (double wi : w) total += wi;
  for (size_t k = 0; k < f.drift.size(); ++k)
    for (double v : drifts_at_face(f, k)) span += std::fabs(v) * g.dx / std::min(f.d_large[k], f.d_small[k]);
  auto excess = [&](double u0) {
    const auto u = profile(u0);
    double v = 0.0;
    for (int i = 0; i < cells; ++i) v += w[i] * logistic(u[i]);
    return v / total - large_fraction;
  };
  const double bound = span + 40.0;
  const double u0 = gsl::find_root(excess, -bound, bound, 1e-14 * bound, "discrete steady state");
  const auto u = profile(u0);
  std::vector<double> c(cells);
  for (int i = 0; i < cells; ++i) c[i] = logistic(u[i]);
  return c;
}

}  // namespace reduced
