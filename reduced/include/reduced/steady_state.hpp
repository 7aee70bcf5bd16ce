// The analytic steady state J = 0 (docs/reduced-model.md §6). With u = logit c the zero-flux
// condition is u′ = v/D(c), D(c) = (1 − c) D_L + c D_S, hence
//   common D (D_L = D_S = D):      logit c = Ψ(x) + C,             Ψ = ∫₀ˣ v/D dx′
//   proportional (D_L = r D_S):    r ln c − ln(1 − c) = Ψ_S(x) + C, Ψ_S = ∫₀ˣ v/D_S dx′
//   otherwise:                     the ODE u′ = v/D(σ(u)), u(0) = C, integrated as a quadrature
//                                  (also when v depends on c: u′ = v(x, σ(u))/D(σ(u)))
// with C fixed by the large volume ∫ A_act c dx = φ ∫ A_act dx (a monotone 1-D root, GSL Brent).
#pragma once

#include <string>
#include <vector>

#include "reduced/discretisation.hpp"
#include "reduced/geometry.hpp"
#include "reduced/transport.hpp"

namespace reduced {

enum class DiffusionForm { common, proportional, general };
std::string to_string(DiffusionForm f);

class AnalyticSteadyState {
 public:
  // `intervals` of the fine quadrature grid on [−x_end, x_end] (even). force_quadrature uses the
  // ODE form even where a closed form applies (an independent check of the closed forms).
  AnalyticSteadyState(const Bed& bed, const Transport& t, double large_fraction,
                      int intervals = 4096, bool force_quadrature = false);

  // Closed forms: Ψ from the nearest node plus adaptive quadrature; ODE form: cubic Hermite in u.
  double concentration(double x) const;
  std::vector<double> on_grid(const Grid& g) const;  // at cell centres
  double index() const { return index_; }  // paper eq. (1), inert solids at φ
  DiffusionForm form() const { return form_; }
  double constant() const { return constant_; }
  double diffusivity_ratio() const { return ratio_; }  // r = D_L/D_S (proportional form)

 private:
  std::vector<double> profile_u(double constant) const;

  Bed bed_;
  Transport transport_;
  double phi_;
  double h_;
  std::vector<double> x_, area_, psi_, v_, dl_, ds_;       // at fine nodes
  std::vector<double> v_mid_, dl_mid_, ds_mid_;            // at interval midpoints (ODE form)
  // Drift by state (Transport::drift_states): each node's drift at the fine nodes and midpoints.
  std::vector<std::vector<double>> v_states_, v_states_mid_;
  double drift(const std::vector<std::vector<double>>& by_state, const std::vector<double>& v,
               std::size_t k, double c) const;
  DiffusionForm form_ = DiffusionForm::common;
  double ratio_ = 1.0, constant_ = 0.0, index_ = 0.0;
  std::vector<double> u_, du_;                             // solution at the fine nodes
};

}  // namespace reduced
