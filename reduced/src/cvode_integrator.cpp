#include "reduced/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <vector>

namespace reduced {

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  jac_evals += o.jac_evals;
  lin_setups += o.lin_setups;
  nonlin_iters += o.nonlin_iters;
  nonlin_conv_fails += o.nonlin_conv_fails;
  err_test_fails += o.err_test_fails;
  last_step = o.last_step;
  return *this;
}

std::string to_string(const SolverStats& s) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "steps %ld, rhs evals %ld, jacobian evals %ld, linear setups %ld, newton iters "
                "%ld, newton conv fails %ld, error test fails %ld, last step %.3g s",
                s.steps, s.rhs_evals, s.jac_evals, s.lin_setups, s.nonlin_iters,
                s.nonlin_conv_fails, s.err_test_fails, s.last_step);
  return buf;
}

void cvode_check(int flag, const std::string& what) {
  if (flag < 0) {
    const char* name = CVodeGetReturnFlagName(flag);
    const std::string text = name ? name : "unknown";
    std::free(const_cast<char*>(name));  // CVodeGetReturnFlagName allocates
    throw std::runtime_error("CVODE " + what + " failed: " + text + " (" + std::to_string(flag) +
                             ")");
  }
}

namespace {
void check_ptr(const void* p, const std::string& what) {
  if (!p) throw std::runtime_error("SUNDIALS: " + what + " returned null");
}
}  // namespace

// Owning handles, destroyed in reverse order of creation.
struct CvodeBdf::Impl {
  const TridiagonalSystem& system;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix band = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
  std::function<double(const double*)> root;
  std::vector<double> lower, diag, upper;
  std::string last_error;

  explicit Impl(const TridiagonalSystem& s) : system(s) {}
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (solver) SUNLinSolFree(solver);
    if (band) SUNMatDestroy(band);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // The C callbacks must not throw through CVODE: an exception becomes an unrecoverable -1.
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->system.rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (const std::exception& e) {
      self->last_error = e.what();
      return -1;
    }
  }
  static int jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                 N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      const int n = self->system.size();
      self->system.jacobian(N_VGetArrayPointer(y), self->lower.data(), self->diag.data(),
                            self->upper.data());
      for (int i = 0; i < n; ++i) {
        SM_ELEMENT_B(J, i, i) = self->diag[i];
        if (i > 0) SM_ELEMENT_B(J, i, i - 1) = self->lower[i];
        if (i + 1 < n) SM_ELEMENT_B(J, i, i + 1) = self->upper[i];
      }
      return 0;
    } catch (const std::exception& e) {
      self->last_error = e.what();
      return -1;
    }
  }
  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    g[0] = self->root(N_VGetArrayPointer(y));
    return 0;
  }
  static void silent(int, const char*, const char*, char* msg, void* data) {
    static_cast<Impl*>(data)->last_error = msg;
  }
};

CvodeBdf::CvodeBdf(const TridiagonalSystem& system, const double* y0, double t0, double rel_tol,
                   double abs_tol)
    : impl_(std::make_unique<Impl>(system)), t_(t0) {
  Impl& m = *impl_;
  const int n = system.size();
  m.lower.resize(n);
  m.diag.resize(n);
  m.upper.resize(n);
  cvode_check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = N_VNew_Serial(n, m.ctx);
  check_ptr(m.y, "N_VNew_Serial");
  std::copy(y0, y0 + n, N_VGetArrayPointer(m.y));
  m.band = SUNBandMatrix(n, 1, 1, m.ctx);
  check_ptr(m.band, "SUNBandMatrix");
  m.solver = SUNLinSol_Band(m.y, m.band, m.ctx);
  check_ptr(m.solver, "SUNLinSol_Band");
  m.mem = CVodeCreate(CV_BDF, m.ctx);
  check_ptr(m.mem, "CVodeCreate");
  cvode_check(CVodeSetErrHandlerFn(m.mem, &Impl::silent, &m), "CVodeSetErrHandlerFn");
  cvode_check(CVodeInit(m.mem, &Impl::rhs, t0, m.y), "CVodeInit");
  cvode_check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  cvode_check(CVodeSStolerances(m.mem, rel_tol, abs_tol), "CVodeSStolerances");
  cvode_check(CVodeSetLinearSolver(m.mem, m.solver, m.band), "CVodeSetLinearSolver");
  cvode_check(CVodeSetJacFn(m.mem, &Impl::jac), "CVodeSetJacFn");
  cvode_check(CVodeSetMaxNumSteps(m.mem, 5000), "CVodeSetMaxNumSteps");
  // Volume fractions are >= 0: CVODE rejects and shortens a step whose solution would go negative
  // (it never alters the state). CVODE has no upper-bound constraint; c <= 1 is the scheme's own.
  N_Vector positive = N_VNew_Serial(n, m.ctx);
  check_ptr(positive, "N_VNew_Serial");
  N_VConst(1.0, positive);
  const int flag = CVodeSetConstraints(m.mem, positive);  // CVODE keeps its own copy
  N_VDestroy(positive);
  cvode_check(flag, "CVodeSetConstraints");
}

CvodeBdf::~CvodeBdf() = default;

void CvodeBdf::set_root(std::function<double(const double*)> g) {
  impl_->root = std::move(g);
  cvode_check(CVodeRootInit(impl_->mem, 1, &Impl::roots), "CVodeRootInit");
  int direction = 1;
  cvode_check(CVodeSetRootDirection(impl_->mem, &direction), "CVodeSetRootDirection");
}

bool CvodeBdf::advance(double tout) {
  sunrealtype t = t_;
  const int flag = CVode(impl_->mem, tout, impl_->y, &t, CV_NORMAL);
  t_ = t;
  if (flag < 0 && !impl_->last_error.empty()) {
    try {
      cvode_check(flag, "CVode");
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(e.what()) + ": " + impl_->last_error);
    }
  }
  cvode_check(flag, "CVode");
  return flag == CV_ROOT_RETURN;
}

const double* CvodeBdf::y() const { return N_VGetArrayPointer(impl_->y); }

SolverStats CvodeBdf::stats() const {
  SolverStats s;
  void* mem = impl_->mem;
  cvode_check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
  cvode_check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals");
  cvode_check(CVodeGetNumJacEvals(mem, &s.jac_evals), "CVodeGetNumJacEvals");
  cvode_check(CVodeGetNumLinSolvSetups(mem, &s.lin_setups), "CVodeGetNumLinSolvSetups");
  cvode_check(CVodeGetNumNonlinSolvIters(mem, &s.nonlin_iters), "CVodeGetNumNonlinSolvIters");
  cvode_check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlin_conv_fails),
              "CVodeGetNumNonlinSolvConvFails");
  cvode_check(CVodeGetNumErrTestFails(mem, &s.err_test_fails), "CVodeGetNumErrTestFails");
  sunrealtype h = 0.0;
  cvode_check(CVodeGetLastStep(mem, &h), "CVodeGetLastStep");
  s.last_step = h;
  return s;
}

}  // namespace reduced
