// CVODE (BDF, Newton, banded direct solver with an analytic tridiagonal Jacobian) wrapped the way
// the SUNDIALS examples are written: one context, owning RAII handles, one check() that turns every
// return code into an exception, and the solver statistics at the end.
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace reduced {

// An ODE system y' = f(t, y) whose Jacobian is tridiagonal.
class TridiagonalSystem {
 public:
  virtual ~TridiagonalSystem() = default;
  virtual int size() const = 0;
  virtual void rhs(const double* y, double* ydot) const = 0;
  virtual void jacobian(const double* y, double* lower, double* diag, double* upper) const = 0;
};

struct SolverStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0;
  long nonlin_iters = 0, nonlin_conv_fails = 0, err_test_fails = 0;
  double last_step = 0.0;
  SolverStats& operator+=(const SolverStats& o);
};
std::string to_string(const SolverStats& s);

// Throws std::runtime_error("CVODE <what> failed: <flag name> (<flag>)") when flag < 0.
void cvode_check(int flag, const std::string& what);

class CvodeBdf {
 public:
  CvodeBdf(const TridiagonalSystem& system, const double* y0, double t0, double rel_tol,
           double abs_tol);
  ~CvodeBdf();
  CvodeBdf(const CvodeBdf&) = delete;
  CvodeBdf& operator=(const CvodeBdf&) = delete;

  // Stop at the first upward zero crossing of g(y) (CVODE root finding), if set.
  void set_root(std::function<double(const double* y)> g);
  // Integrates to tout (or to a root); returns true if it stopped on a root. t() tells where.
  bool advance(double tout);
  double t() const { return t_; }
  const double* y() const;
  SolverStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
};

}  // namespace reduced
