// `tumbler verify reduced`: the reduced model against analytic references, conservation laws and
// independent computations (docs/reduced-model.md §9). Each case fails under every injected fault.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "reduced/discretisation.hpp"
#include "reduced/geometry.hpp"
#include "reduced/transient.hpp"
#include "reduced/transport.hpp"
#include "verify/report.hpp"

namespace verify {

struct ReducedOptions {
  reduced::Fault fault = reduced::Fault::none;
};

std::vector<std::string> reduced_case_names();
// Runs the named case ("all" runs every case); throws on an unknown name.
Report run_reduced_case(const std::string& name, const ReducedOptions& o);

void reduced_conservation_case(Report& r, const ReducedOptions& o);
void reduced_steady_order_case(Report& r, const ReducedOptions& o);
void reduced_manufactured_case(Report& r, const ReducedOptions& o);
void reduced_symmetry_case(Report& r, const ReducedOptions& o);
void reduced_hard_cases(Report& r, const ReducedOptions& o);
void reduced_segregation_case(Report& r, const ReducedOptions& o);

// Shared by the cases: verification solver settings and the checks every transient run gets.
inline constexpr double kVerifyRelTol = 1e-8, kVerifyAbsTol = 1e-12;
inline constexpr double kConservationTol = 1e-10;  // issue 4: relative large-volume error
inline constexpr double kSteadyTol = 100 * kVerifyRelTol;  // transient → discrete steady state
inline constexpr double kJacobianTol = 1e-5;        // analytic vs central-difference Jacobian

struct CaseRun {
  reduced::TransientResult transient;
  std::vector<double> discrete_steady;  // exact zero-flux state of the unfaulted scheme
  reduced::Grid grid;
  double jacobian_mismatch = 0.0;
};

// Integrates from c = φ to steady state with the verification tolerances.
CaseRun run_to_steady(const reduced::Bed& bed, const reduced::Transport& t, double phi, int cells,
                      reduced::Fault fault, bool find_half_time = false);
// Adds: volume conservation, 0 <= c <= 1, transient → discrete steady state, Jacobian check.
void add_run_checks(Report& r, const std::string& group, const std::string& label,
                    const CaseRun& run);

// Test fields in Fickian form (docs §9): x_e is the active half-extent.
reduced::Transport sine_drift(double x_end, double velocity, double diffusivity, int waves = 1);
reduced::Transport constant_diffusion(std::function<double(double)> v, double diffusivity);

// Least-squares slope of log(error) against log(1/N).
double observed_order(const std::vector<int>& cells, const std::vector<double>& errors);

// Speed against error of the default prediction (docs §10): prints the table, one row per
// (cells, rel_tol), errors against a fine reference.
void reduced_speed_study(std::ostream& out);

}  // namespace verify
