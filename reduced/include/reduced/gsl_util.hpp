// Thin wrappers over the GSL tools the reduced model needs everywhere: adaptive quadrature
// (QAGS), bracketing root finding (Brent) and interpolation of tabulated columns. GSL's abort-on-error handler is switched off and
// every status code becomes an exception naming the caller.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace reduced::gsl {

// Throws std::runtime_error("<what>: <gsl message>") when status is not GSL_SUCCESS.
void check(int status, const std::string& what);

// ∫_a^b f dx to the given absolute / relative tolerance (QAGS, 21-point Gauss-Kronrod).
double integrate(const std::function<double(double)>& f, double a, double b,
                 double abs_tol = 1e-14, double rel_tol = 1e-12);

// The root of f in [lo, hi] (f(lo), f(hi) of opposite sign) to |x - root| <= x_tol (Brent).
double find_root(const std::function<double(double)>& f, double lo, double hi, double x_tol,
                 const std::string& what);

// One tabulated column y(x), x strictly increasing: Steffen's monotone spline (3 or more rows,
// never overshooting between nodes) or linear (2 rows); the end values are held beyond the table.
// Thread-safe: no accelerator is shared.
class Spline {
 public:
  Spline(std::vector<double> x, std::vector<double> y);
  ~Spline();
  Spline(const Spline&) = delete;
  Spline& operator=(const Spline&) = delete;
  double operator()(double x) const;

 private:
  struct Interp;  // the GSL object (its type is an unnamed struct: it cannot be declared here)
  std::vector<double> x_, y_;
  std::unique_ptr<Interp> interp_;
};

}  // namespace reduced::gsl
