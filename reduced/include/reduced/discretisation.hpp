// Finite-volume semi-discretisation of ∂(A c)/∂t + ∂J/∂x = 0 with
// J = A [c(1 − c) v − D(c) ∂c/∂x], D(c) = (1 − c) D_L + c D_S, J = 0 at both ends
// (docs/reduced-model.md §5). Uniform cells on the active extent [−x_end, x_end]; the face flux is
// the Scharfetter–Gummel flux of the exclusion form
//   F = (A D/Δx) [B(−ΔΦ) c_i (1 − c_{i+1}) − B(ΔΦ) c_{i+1} (1 − c_i)],  ΔΦ = v Δx/D,
// B(z) = z/(eᶻ − 1). It vanishes exactly on the discrete logistic profile
// logit c_{i+1} − logit c_i = ΔΦ, tends to upwinding as |ΔΦ| → ∞, and never pushes c out of [0, 1].
#pragma once

#include <string>
#include <vector>

#include "reduced/cvode_integrator.hpp"
#include "reduced/geometry.hpp"
#include "reduced/transport.hpp"

namespace reduced {

// Faults injected on purpose so that verification can show it notices them.
enum class Fault {
  none,
  flux_sign,           // advective part of the face flux with the wrong sign
  area_ignored,        // cell volumes and face areas as if A(x) were constant
  jacobian_perturbed,  // off-diagonal Jacobian entries 5 % too large
  diffusion_halved,    // diffusive part of the face flux halved
};
Fault parse_fault(const std::string& name);  // "none", "flux-sign", ... ; throws on others
std::string fault_name(Fault f);
std::vector<std::string> fault_names();      // all but "none"

// Bernoulli function B(z) = z/(eᶻ − 1) and its derivative, stable for all z.
double bernoulli(double z);
double bernoulli_derivative(double z);

struct Grid {
  int cells = 0;
  double x_lo = 0.0, dx = 0.0;
  double centre(int i) const { return x_lo + (i + 0.5) * dx; }
  double face(int i) const { return x_lo + i * dx; }  // face i is the left face of cell i
};
Grid make_grid(const Bed& bed, int cells);  // validates cells >= 4

// Zero-flux ODE-free pieces of the scheme, evaluated once from the bed and the transport.
struct FaceCoefficients {
  std::vector<double> area, drift, d_large, d_small;  // at interior faces 1..N-1 (index f-1)
  // Drift by state (Transport::drift_states): the nodes and each node's drift at every face.
  std::vector<double> states;
  std::vector<std::vector<double>> drift_by_state;  // [node][face]
  // v at face f for the face's mean share c̄, and dv/dc̄ (0 without states).
  double drift_at(std::size_t f, double cbar, double* slope) const;
};
FaceCoefficients face_coefficients(const Bed& bed, const Transport& t, const Grid& g);
std::vector<double> cell_volumes(const Bed& bed, const Grid& g);  // W_i = ∫_cell A_act dx

// Per-cell pieces of the segregation index (paper eq. 1) for piecewise-constant c.
struct IndexWeights {
  std::vector<double> volume, moment;  // ∫_cell A_act dx, ∫_cell |x| A_act dx
  double inert_volume = 0.0, inert_moment = 0.0;
  double radius = 0.0, large_fraction = 0.0;
};
IndexWeights index_weights(const Bed& bed, const Grid& g, double large_fraction);
// I = (1/R)(⟨|x|⟩_large − ⟨|x|⟩_small), inert solids counted at the initial share φ.
double segregation_index(const IndexWeights& w, const std::vector<double>& c);

class FiniteVolumeModel : public TridiagonalSystem {
 public:
  FiniteVolumeModel(const Bed& bed, const Transport& transport, int cells, double large_fraction,
                    Fault fault = Fault::none);

  int size() const override { return grid_.cells; }
  const Grid& grid() const { return grid_; }
  const Bed& bed() const { return bed_; }
  double large_fraction() const { return phi_; }
  Fault fault() const { return fault_; }

  // dc_i/dt = (F_{i−1/2} − F_{i+1/2}) / W_i + source_i.
  void rhs(const double* c, double* dcdt) const override;
  // Tridiagonal ∂(dc/dt)/∂c: lower[i] = ∂f_i/∂c_{i−1}, diag[i], upper[i] = ∂f_i/∂c_{i+1}.
  void jacobian(const double* c, double* lower, double* diag, double* upper) const override;
  double face_flux(int face, double c_left, double c_right) const;  // F at interior face

  // A steady manufactured source (rate per cell, added to dc/dt); empty = none.
  void set_source(std::vector<double> s) { source_ = std::move(s); }

  // Measured with the true geometry whatever the fault: Σ W_i c_i and I(c).
  double large_volume(const std::vector<double>& c) const;
  double index(const std::vector<double>& c) const { return segregation_index(weights_, c); }
  const IndexWeights& weights() const { return weights_; }
  const std::vector<double>& true_cell_volumes() const { return weights_.volume; }
  // Time scale x_end² / max(D̄, x_end |v̄|) of the slowest process, for output spacing.
  double time_scale() const { return time_scale_; }

 private:
  Bed bed_;
  Grid grid_;
  double phi_;
  Fault fault_;
  FaceCoefficients faces_;
  std::vector<double> volume_;  // W_i used by the scheme (faulted for area_ignored)
  std::vector<double> source_;
  IndexWeights weights_;
  double time_scale_ = 0.0;
};

// Largest |J_analytic − J_central-difference| relative to max |J| over the tridiagonal band.
double jacobian_mismatch(const FiniteVolumeModel& model, const std::vector<double>& c);

// The exact zero-flux state of the discrete scheme with the true geometry (no fault): the face
// recurrences solved cell by cell from the left, the first value fixed by the large volume
// Σ W_i c_i = φ Σ W_i (Brent). Independent of FiniteVolumeModel's flux code.
std::vector<double> discrete_steady_state(const Bed& bed, const Transport& t, int cells,
                                          double large_fraction);

}  // namespace reduced
