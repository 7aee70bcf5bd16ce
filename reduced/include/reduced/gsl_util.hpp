// Thin wrappers over the two GSL tools the reduced model needs everywhere: adaptive quadrature
// (QAGS) and bracketing root finding (Brent). GSL's abort-on-error handler is switched off and
// every status code becomes an exception naming the caller.
#pragma once

#include <functional>
#include <string>

namespace reduced::gsl {

// Throws std::runtime_error("<what>: <gsl message>") when status is not GSL_SUCCESS.
void check(int status, const std::string& what);

// ∫_a^b f dx to the given absolute / relative tolerance (QAGS, 21-point Gauss-Kronrod).
double integrate(const std::function<double(double)>& f, double a, double b,
                 double abs_tol = 1e-14, double rel_tol = 1e-12);

// The root of f in [lo, hi] (f(lo), f(hi) of opposite sign) to |x - root| <= x_tol (Brent).
double find_root(const std::function<double(double)>& f, double lo, double hi, double x_tol,
                 const std::string& what);

}  // namespace reduced::gsl
