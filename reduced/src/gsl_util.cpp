#include "reduced/gsl_util.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace reduced::gsl {
namespace {

// GSL calls abort() by default; we want exceptions. Installed once, before the first call.
const bool handler_off = [] {
  gsl_set_error_handler_off();
  return true;
}();

double trampoline(double x, void* params) {
  return (*static_cast<const std::function<double(double)>*>(params))(x);
}

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};
struct SolverDeleter {
  void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
};

}  // namespace

void check(int status, const std::string& what) {
  (void)handler_off;
  if (status != GSL_SUCCESS) throw std::runtime_error(what + ": " + gsl_strerror(status));
}

double integrate(const std::function<double(double)>& f, double a, double b, double abs_tol,
                 double rel_tol) {
  (void)handler_off;
  constexpr size_t limit = 2000;
  std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> work(
      gsl_integration_workspace_alloc(limit));
  gsl_function fn{&trampoline, const_cast<std::function<double(double)>*>(&f)};
  double result = 0.0, error = 0.0;
  check(gsl_integration_qags(&fn, a, b, abs_tol, rel_tol, limit, work.get(), &result, &error),
        "quadrature (gsl_integration_qags)");
  return result;
}

double find_root(const std::function<double(double)>& f, double lo, double hi, double x_tol,
                 const std::string& what) {
  (void)handler_off;
  const double flo = f(lo), fhi = f(hi);
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  if (std::signbit(flo) == std::signbit(fhi))
    throw std::runtime_error(what + ": root not bracketed in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
  std::unique_ptr<gsl_root_fsolver, SolverDeleter> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  gsl_function fn{&trampoline, const_cast<std::function<double(double)>*>(&f)};
  check(gsl_root_fsolver_set(solver.get(), &fn, lo, hi), what);
  for (int iter = 0; iter < 200; ++iter) {
    check(gsl_root_fsolver_iterate(solver.get()), what);
    const double a = gsl_root_fsolver_x_lower(solver.get());
    const double b = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(a, b, x_tol, 0.0) == GSL_SUCCESS)
      return gsl_root_fsolver_root(solver.get());
  }
  throw std::runtime_error(what + ": Brent root finder did not converge in 200 iterations");
}

struct Spline::Interp {
  gsl_interp* p;
  ~Interp() { gsl_interp_free(p); }
};

Spline::Spline(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  gsl_interp* p = gsl_interp_alloc(x_.size() >= 3 ? gsl_interp_steffen : gsl_interp_linear, x_.size());
  if (!p) throw std::runtime_error("gsl_interp_alloc failed (" + std::to_string(x_.size()) + " rows)");
  interp_.reset(new Interp{p});
  check(gsl_interp_init(p, x_.data(), y_.data(), x_.size()), "gsl_interp_init");
}

Spline::~Spline() = default;

double Spline::operator()(double x) const {
  const double xc = std::clamp(x, x_.front(), x_.back());  // hold end values
  return gsl_interp_eval(interp_->p, x_.data(), y_.data(), xc, nullptr);
}

}  // namespace reduced::gsl
