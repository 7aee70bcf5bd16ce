// The reduced model in the front end: `tumbler predict` (one prediction from a drift table or the
// closure), `tumbler phase` (a phase diagram over two closure parameters) and
// `tumbler verify reduced` (verification cases, injected faults, the speed-against-error study).
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "json_output.hpp"
#include "dem/io/outputs.hpp"
#include "dem/io/provenance.hpp"
#include "pipeline/run_inputs.hpp"
#include "reduced/closure.hpp"
#include "reduced/drift_table.hpp"
#include "reduced/output.hpp"
#include "reduced/parallel.hpp"
#include "reduced/prediction.hpp"
#include "reduced/state_drift.hpp"
#include "reduced/uncertainty.hpp"
#include "verify/reduced_cases.hpp"
#include "verify_reduced.hpp"

namespace app {
namespace {

struct ModelOptions {
  std::string drift;  // empty: closure
  std::string drift_group = "drift";  // HDF5 group of the table (drift, drift_early, drift_late)
  double radius = 0.07, fill = 0.3, large_fraction = 0.5;
  // Where radius, fill and large_fraction came from (resolve_from_run_file).
  std::string radius_from = "--radius", fill_from = "--fill", large_fraction_from = "--large-fraction";
  reduced::ClosureParameters closure;
  reduced::PredictionSettings solver;
  reduced::StateModelSettings state;  // for a table by state (/drift_state)
  bool pool_states = false;           // a table by state taken as the x-only table of its passes
  std::string state_departures;       // a table by state whose departures the x-only drift borrows
  bool state_min_passes_given = false;
};

void add_model_options(CLI::App* cmd, ModelOptions& m) {
  auto* drift = cmd->add_option("--drift", m.drift,
                                "drift table (CSV, or HDF5 with group /drift); without it the "
                                "analytic closure is used")
                    ->check(CLI::ExistingFile);
  cmd->add_option("--drift-group", m.drift_group,
                  "HDF5 group of the drift table in a run file: drift (whole run), drift_early "
                  "(entries 2-6 s), drift_late (entries after 3 turns), drift_state (whole run, by "
                  "the local composition: drift v(x, c))")
      ->capture_default_str()->needs(drift);
  cmd->add_option("--state-min-passes", m.state.min_passes,
                  "with a table by state (--drift-group drift_state, or a CSV whose first column is "
                  "c_large): passes of each species a composition bin's row needs to count")
      ->capture_default_str()->needs(drift)->check(CLI::Range(2.0, 1e9));
  cmd->add_flag("--pool-states", m.pool_states,
                "with a table by state: pool its composition bins and predict with the x-only model of "
                "the same passes (the side-by-side comparison)")
      ->needs(drift);
  cmd->add_option("--state-departures", m.state_departures,
                  "a table by state (a run file's /drift_state, or <run>_drift_state.csv) of another run "
                  "of the same bed: its bins' departures from its pooled drift are added to the x-only "
                  "--drift table's drift")
      ->check(CLI::ExistingFile)->needs(drift);
  cmd->add_option("--radius", m.radius, "tumbler radius R [m] (with --drift RUN.h5: the run's)")->capture_default_str();
  cmd->add_option("--fill", m.fill, "fill fraction f, in (0, 1) (with --drift RUN.h5: the run's achieved fill)")
      ->capture_default_str();
  cmd->add_option("--large-fraction", m.large_fraction,
                  "large-particle share φ, in (0, 1) (with --drift RUN.h5: the run's)")->capture_default_str();
  auto& c = m.closure;
  cmd->add_option("--omega", c.omega, "closure: rotation rate [rad/s]")->capture_default_str()->excludes(drift);
  cmd->add_option("--curvature", c.curvature, "closure: curvature amplitude a [-]")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--surface-drift", c.surface_drift, "closure: surface drift amplitude d_L [-]")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--deep-drift", c.deep_drift, "closure: deep drift amplitude d_S [-]")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--small-exit", c.small_exit, "closure: exit position p_S of small particles")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--sigma-small", c.sigma_small, "closure: per-pass rms displacement, small [m]")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--sigma-large", c.sigma_large, "closure: per-pass rms displacement, large [m]")
      ->capture_default_str()->excludes(drift);
  cmd->add_option("--cells", m.solver.cells, "finite-volume cells")->capture_default_str();
  cmd->add_option("--rtol", m.solver.rel_tol, "CVODE relative tolerance")->capture_default_str();
  cmd->add_option("--atol", m.solver.abs_tol, "CVODE absolute tolerance")->capture_default_str();
}

// With --drift RUN.h5 (a run file of ours) the bed is the run's: its radius, achieved fill and
// large share, unless an option says otherwise, which is refused without --override.
void resolve_from_run_file(CLI::App* cmd, ModelOptions& m, bool override_file) {
  const auto run = m.drift.empty() ? std::nullopt : pipeline::read_run_inputs(m.drift);
  auto take = [&](const char* option, double& value, std::string& from, std::optional<double> file_value,
                  const char* key) {
    const auto r = pipeline::resolve_input(option, cmd->count(option) > 0, value, file_value, key, m.drift, override_file);
    value = r.value;
    from = r.from;
  };
  take("--radius", m.radius, m.radius_from, run ? std::optional(run->radius_m) : std::nullopt, "case tumbler.radius_m");
  take("--fill", m.fill, m.fill_from, run ? std::optional(run->fill) : std::nullopt, "achieved_fill of the settled bed");
  take("--large-fraction", m.large_fraction, m.large_fraction_from,
       run ? std::optional(run->large_fraction) : std::nullopt, "case particles.large.volume_share");
}

// The drift given with --drift, checked against the bed; none for the closure. A table by state
// also gives the x-only table of the same passes (`table`), for --uncertainty's refusal and reports.
struct DriftInput {
  std::optional<reduced::DriftTable> table;
  std::optional<reduced::StateDriftTable> by_state, departures;
};
std::string shortest(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

// The departures of another run apply to a bed of the same radius and requested fill: checked
// when both are run files, refused unless --override (as the run file's own bed is).
void check_departures_bed(const ModelOptions& m, bool override_file) {
  const auto source = pipeline::read_run_inputs(m.state_departures);
  const auto target = pipeline::read_run_inputs(m.drift);
  if (!source || !target || override_file) return;
  if (std::fabs(source->radius_m - target->radius_m) > 1e-9 * target->radius_m ||
      std::fabs(source->fill_requested - target->fill_requested) > 1e-9)
    throw std::invalid_argument("--state-departures = " + m.state_departures + " is another bed: R = " +
                                shortest(source->radius_m) + " m, fill " + shortest(source->fill_requested) +
                                " against " + shortest(target->radius_m) + " m, " +
                                shortest(target->fill_requested) + " of " + m.drift +
                                " (the same radius and requested fill are needed; --override takes it anyway)");
}

DriftInput drift_input_for(const ModelOptions& m, const reduced::Bed& bed, bool override_file) {
  DriftInput in;
  if (m.drift.empty()) return in;
  const bool by_state = reduced::is_state_drift_table(m.drift, m.drift_group);
  if (m.pool_states && !by_state)
    throw std::invalid_argument("--pool-states needs a table by state; --drift = " + m.drift + " (" + m.drift_group +
                                ") is an x-only table");
  if (m.state_min_passes_given && !by_state && m.state_departures.empty())
    throw std::invalid_argument("--state-min-passes = " + shortest(m.state.min_passes) +
                                " applies to drift by state only: give a table by state or --state-departures");
  if (by_state) {
    if (!m.state_departures.empty())
      throw std::invalid_argument("--state-departures = " + m.state_departures + " needs an x-only --drift table; " +
                                  m.drift + " (" + m.drift_group + ") is a table by state already");
    in.by_state = reduced::read_state_drift_table(m.drift, m.drift_group);
    reduced::check_fits(*in.by_state, bed);
    in.table = reduced::pooled(*in.by_state);
    return in;
  }
  in.table = reduced::read_drift_table(m.drift, m.drift_group);
  reduced::check_fits(*in.table, bed);
  if (!m.state_departures.empty()) {
    check_departures_bed(m, override_file);
    in.departures = reduced::read_state_drift_table(m.state_departures, "drift_state");
    reduced::check_fits(*in.departures, bed);
  }
  return in;
}

reduced::Transport transport_for(const ModelOptions& m, const reduced::Bed& bed, const DriftInput& in) {
  if (in.by_state && !m.pool_states) return reduced::transport_from_state_table(*in.by_state, m.state);
  if (in.departures)
    return reduced::with_state_departures(reduced::transport_from_passes(reduced::interpolated_passes(*in.table)),
                                          *in.departures, m.state);
  if (in.table) return reduced::transport_from_passes(reduced::interpolated_passes(*in.table));
  return reduced::closure_transport(bed, m.closure);
}

// "x only", or the composition nodes the state model kept and their measured rows.
std::string drift_model_text(const ModelOptions& m, const DriftInput& in, const reduced::Transport& t) {
  if (!in.by_state && !in.departures) return m.drift.empty() ? "closure" : "x only";
  if (m.pool_states) return "x only (the table by state's bins pooled)";
  const reduced::StateDriftTable& st = in.by_state ? *in.by_state : *in.departures;
  std::string s = in.by_state ? "by state, nodes c_large =" : "x only + departures by state of " + st.origin + ", nodes c_large =";
  const auto rows = reduced::measured_rows(st, m.state);
  for (std::size_t b = 0; b < st.states.size(); ++b) {
    char one[64];
    std::snprintf(one, sizeof one, " %.2g (%d rows)", st.states[b], rows[b]);
    s += one;
  }
  s += "; kept " + std::to_string(t.drift_states.size()) + " with rows of >= " +
       std::to_string(static_cast<long>(m.state.min_passes)) + " passes";
  return s;
}

Json spread_json(const reduced::PredictionSpread* u) {
  if (!u) return nullptr;
  return {{"samples", u->samples},
          {"failed", u->failed},
          {"I_inf_mean", u->index_mean},
          {"I_inf_sd", u->index_sd},
          {"t_half_mean_s", u->t_half_mean},
          {"t_half_sd_s", u->t_half_sd},
          {"patterns", {{"SLS", u->sls}, {"LSL", u->lsl}, {"none", u->none}, {"multi-band", u->other}}}};
}

Json prediction_json(const reduced::Prediction& p, const ModelOptions& m, const reduced::PredictionSpread* u,
                     const std::string& drift_model) {
  const auto& s = p.transient.stats;
  Json j;
  j["pattern"] = reduced::to_string(p.pattern);
  j["I_inf"] = p.index_final;
  j["I_steady_analytic"] = p.index_steady_analytic;
  j["t_half_s"] = p.t_half;
  j["I_max"] = p.index_max;
  j["bands"] = p.bands;
  j["steady_reached"] = p.transient.steady;
  j["t_end_s"] = p.transient.t_end;
  j["max_rel_volume_error"] = p.transient.max_volume_error;
  j["source"] = m.drift.empty() ? "closure" : m.drift;
  j["drift_model"] = drift_model;
  j["radius_m"] = m.radius;
  j["fill"] = m.fill;
  j["large_fraction"] = m.large_fraction;
  j["inputs_from"] = {{"radius_m", m.radius_from}, {"fill", m.fill_from}, {"large_fraction", m.large_fraction_from}};
  j["cells"] = m.solver.cells;
  j["rel_tol"] = m.solver.rel_tol;
  j["abs_tol"] = m.solver.abs_tol;
  j["wall_time_s"] = p.wall_seconds;
  j["uncertainty"] = spread_json(u);
  j["solver"] = {{"steps", s.steps},
                 {"rhs_evals", s.rhs_evals},
                 {"jac_evals", s.jac_evals},
                 {"lin_setups", s.lin_setups},
                 {"newton_iters", s.nonlin_iters},
                 {"newton_conv_fails", s.nonlin_conv_fails},
                 {"err_test_fails", s.err_test_fails}};
  return j;
}


void print_summary(std::ostream& out, const reduced::Prediction& p, const ModelOptions& m,
                   const reduced::PredictionSpread* u, const std::string& drift_model) {
  char b[600];
  std::snprintf(b, sizeof b,
                "reduced model: R = %.4g m, f = %.3g, φ = %.3g, source %s\n"
                "  pattern              %s (%d bands; 'none' if |I| < %.2f)\n"
                "  I_inf                %.6f   (transient, t_end = %.4g s, steady %s)\n"
                "  I_steady_analytic    %.6f   (%s)\n"
                "  I_max(f, φ)          %.6f\n"
                "  t_half               %.6g s\n"
                "  large volume error   %.2e (relative, max over the run)\n"
                "  discretisation       %d cells, CVODE BDF rtol %.1e atol %.1e, %.3f s wall\n",
                m.radius, m.fill, m.large_fraction, m.drift.empty() ? "closure" : m.drift.c_str(),
                reduced::to_string(p.pattern).c_str(), p.bands, reduced::kNoPatternIndex,
                p.index_final, p.transient.t_end, p.transient.steady ? "yes" : "NO",
                p.index_steady_analytic,
                p.steady_analytic_failure.empty() ? reduced::to_string(p.form).c_str() : "unavailable", p.index_max, p.t_half,
                p.transient.max_volume_error, m.solver.cells, m.solver.rel_tol, m.solver.abs_tol,
                p.wall_seconds);
  out << b;
  out << "  drift                " << drift_model << "\n";
  out << "  inputs               R from " << m.radius_from << "; f from " << m.fill_from << "; φ from "
      << m.large_fraction_from << "\n";
  if (!p.steady_analytic_failure.empty())
    out << "  analytic steady state unavailable: " << p.steady_analytic_failure << "\n";
  out << "  solver statistics    " << reduced::to_string(p.transient.stats) << "\n"
      << "  half-time pass       " << reduced::to_string(p.transient.half_time_stats) << "\n";
  if (u) {
    std::snprintf(b, sizeof b,
                  "  drift sampling error I_inf %.4f ± %.4f, t_half %.4g ± %.2g s over %d resampled tables "
                  "(%d failed); patterns SLS %d, LSL %d, none %d, multi-band %d\n",
                  u->index_mean, u->index_sd, u->t_half_mean, u->t_half_sd, u->samples, u->failed, u->sls, u->lsl,
                  u->none, u->other);
    out << b;
  }
}

}  // namespace

void add_predict_command(CLI::App& root) {
  struct Options {
    ModelOptions model;
    bool json = false;
    std::string output, plots;
    int uncertainty = 0;
    bool override_file = false, force = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("predict",
                                  "Reduced model: predict the band pattern (SLS/LSL), I_inf and "
                                  "t_half from a drift table or the drift-curvature closure");
  add_model_options(cmd, o->model);
  cmd->add_flag("--json", o->json, "print pattern, I_inf, I_steady_analytic, t_half_s and the inputs as JSON");
  cmd->add_option("--out", o->output, "write I(t) and the profiles c(x, t) to this HDF5 file");
  cmd->add_option("--plots", o->plots, "write <prefix>_profiles.png and <prefix>_index.png");
  cmd->add_option("--uncertainty", o->uncertainty,
                  "also resample the drift table N times within its sampling error (its pass counts) "
                  "and report the spread of I_inf, t_half and the pattern")
      ->check(CLI::Range(2, 10000))->needs("--drift");
  cmd->add_flag("--force", o->force, "replace an existing --out or --plots this command wrote");
  cmd->add_flag("--override", o->override_file,
                "with --drift RUN.h5: let --radius, --fill or --large-fraction differ from the run file's values");
  cmd->callback([o, cmd] {
    resolve_from_run_file(cmd, o->model, o->override_file);
    const auto& m = o->model;
    // Before any work: what would be replaced (docs/reliability.md).
    if (!o->output.empty()) dem::claim_output({o->output, dem::OutputKind::hdf5}, o->force, {m.drift});
    if (!o->plots.empty())
      for (const char* suffix : {"_profiles.png", "_index.png"})
        dem::claim_output({o->plots + suffix, dem::OutputKind::png}, o->force, {m.drift});
    const reduced::Bed bed = reduced::make_bed(m.radius, m.fill);
    o->model.state_min_passes_given = cmd->count("--state-min-passes") > 0;
    const DriftInput in = drift_input_for(m, bed, o->override_file);
    if ((in.departures || (in.by_state && !m.pool_states)) && o->uncertainty > 0)
      throw std::invalid_argument("--uncertainty = " + std::to_string(o->uncertainty) +
                                  " is not available with drift by state: it resamples x-only tables");
    const reduced::Transport t = transport_for(m, bed, in);
    const std::string drift_model = drift_model_text(m, in, t);
    const reduced::Prediction p = reduced::predict(bed, t, m.large_fraction, m.solver);
    std::optional<reduced::PredictionSpread> u;
    if (o->uncertainty > 0)  // --uncertainty needs --drift, so the table is there
      u = reduced::predict_spread(bed, *in.table, m.large_fraction, m.solver, o->uncertainty, 1);
    if (o->json) print_json(prediction_json(p, m, u ? &*u : nullptr, drift_model));
    else print_summary(std::cout, p, m, u ? &*u : nullptr, drift_model);
    if (!o->output.empty()) {
      reduced::Attributes extra = {{"source", m.drift.empty() ? "closure" : m.drift},
                                   {"cells", std::to_string(m.solver.cells)},
                                   {"rel_tol", shortest(m.solver.rel_tol)},
                                   {"git_revision", dem::build_info().git_revision}};
      reduced::write_prediction_hdf5(o->output, p, bed, m.large_fraction, extra);
    }
    if (!o->plots.empty()) {
      char title[160];
      std::snprintf(title, sizeof title, "reduced model, R = %.3g m, f = %.2f, φ = %.2f", m.radius,
                    m.fill, m.large_fraction);
      reduced::plot_prediction(o->plots, p, title);
      for (const char* suffix : {"_profiles.png", "_index.png"}) dem::mark_png(o->plots + suffix);
    }
  });
}

void add_phase_command(CLI::App& root) {
  struct Axis {
    std::string name;
    std::pair<double, double> range;
    int points = 21;
  };
  struct Options {
    ModelOptions model;
    Axis x{"curvature", {0.0, 0.2}, 21}, y{"surface-drift", {0.0, 0.1}, 21};
    std::string output = "phase.png", csv;
    int threads = 2;
    bool force = false, json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = root.add_subcommand("phase", "Reduced model: phase diagram of pattern and I_inf "
                                           "over two closure parameters");
  add_model_options(cmd, o->model);
  o->model.solver.keep_profiles = false;
  const std::string axes = "curvature, surface-drift, deep-drift, small-exit, fill";
  cmd->add_option("--x-axis", o->x.name, "parameter on x (" + axes + ")")->capture_default_str();
  cmd->add_option("--x-range", o->x.range, "x range lo hi")->capture_default_str();
  cmd->add_option("--x-points", o->x.points, "points on x")->check(CLI::Range(2, 400));
  cmd->add_option("--y-axis", o->y.name, "parameter on y (" + axes + ")")->capture_default_str();
  cmd->add_option("--y-range", o->y.range, "y range lo hi")->capture_default_str();
  cmd->add_option("--y-points", o->y.points, "points on y")->check(CLI::Range(2, 400));
  cmd->add_option("--out", o->output, "PNG picture")->capture_default_str();
  cmd->add_option("--csv", o->csv, "also write the grid as CSV");
  cmd->add_option("--threads", o->threads, "worker threads")->check(CLI::Range(1, 64));
  cmd->add_flag("--force", o->force, "replace an existing --out or --csv this command wrote");
  cmd->add_flag("--json", o->json, "print the grid, the pattern counts and the outputs as JSON");
  cmd->callback([o] {
    const std::string csv_header = o->x.name + "," + o->y.name + ",I_inf,pattern";
    dem::claim_output({o->output, dem::OutputKind::png}, o->force);
    if (!o->csv.empty()) dem::claim_output({o->csv, dem::OutputKind::text, csv_header}, o->force);
    auto setter = [](const std::string& name) -> void (*)(ModelOptions&, double) {
      if (name == "curvature") return [](ModelOptions& m, double v) { m.closure.curvature = v; };
      if (name == "surface-drift") return [](ModelOptions& m, double v) { m.closure.surface_drift = v; };
      if (name == "deep-drift") return [](ModelOptions& m, double v) { m.closure.deep_drift = v; };
      if (name == "small-exit") return [](ModelOptions& m, double v) { m.closure.small_exit = v; };
      if (name == "fill") return [](ModelOptions& m, double v) { m.fill = v; };
      throw std::invalid_argument("axis = '" + name +
                                  "' is unknown: allowed curvature, surface-drift, deep-drift, "
                                  "small-exit, fill");
    };
    if (!o->model.drift.empty())
      throw std::invalid_argument("phase works on the closure; --drift is not allowed here");
    const auto set_x = setter(o->x.name), set_y = setter(o->y.name);
    const int nx = o->x.points, ny = o->y.points;
    std::vector<reduced::PhasePoint> points(static_cast<size_t>(nx * ny));
    reduced::parallel_for(nx * ny, o->threads, [&](int k) {
      ModelOptions m = o->model;
      const int i = k % nx, j = k / nx;
      const double xv = o->x.range.first + (o->x.range.second - o->x.range.first) * i / (nx - 1);
      const double yv = o->y.range.first + (o->y.range.second - o->y.range.first) * j / (ny - 1);
      set_x(m, xv);
      set_y(m, yv);
      const reduced::Bed bed = reduced::make_bed(m.radius, m.fill);
      const auto p = reduced::predict(bed, reduced::closure_transport(bed, m.closure),
                                      m.large_fraction, m.solver);
      points[static_cast<size_t>(k)] = {xv, yv, p.index_final, reduced::to_string(p.pattern)};
    });
    std::ostringstream csv;
    csv << csv_header << "\n";
    csv.precision(10);
    int counts[4] = {0, 0, 0, 0};
    for (const auto& q : points) {
      csv << q.x << "," << q.y << "," << q.index << "," << q.pattern << "\n";
      counts[q.pattern == "SLS" ? 0 : q.pattern == "LSL" ? 1 : q.pattern == "none" ? 2 : 3]++;
    }
    if (!o->csv.empty()) reduced::write_text_atomically(o->csv, csv.str());
    char title[200];
    std::snprintf(title, sizeof title, "reduced model phase diagram, f = %.2f, φ = %.2f",
                  o->model.fill, o->model.large_fraction);
    reduced::plot_phase_diagram(o->output, points, o->x.name, o->y.name, title);
    dem::mark_png(o->output);
    if (o->json) {
      Json j;
      j["x_axis"] = o->x.name;
      j["y_axis"] = o->y.name;
      j["fill"] = o->model.fill;
      j["large_fraction"] = o->model.large_fraction;
      j["predictions"] = nx * ny;
      j["patterns"] = {{"SLS", counts[0]}, {"LSL", counts[1]}, {"none", counts[2]}, {"multi-band", counts[3]}};
      j["out"] = o->output;
      j["csv"] = o->csv.empty() ? Json(nullptr) : Json(o->csv);
      auto& grid = j["points"] = Json::array();
      for (const auto& q : points) grid.push_back({{"x", q.x}, {"y", q.y}, {"I_inf", q.index}, {"pattern", q.pattern}});
      print_json(j);
      return;
    }
    std::cout << "phase diagram: " << nx * ny << " predictions: SLS " << counts[0] << ", LSL "
              << counts[1] << ", none " << counts[2] << ", multi-band " << counts[3] << " -> "
              << o->output << "\n";
  });
}

void add_verify_reduced(CLI::App& verify_cmd) {
  struct Options {
    bool json = false;
    std::string fault = "none", which = "all", study;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = verify_cmd.add_subcommand("reduced", "Reduced model against analytic results");
  cmd->add_flag("--json", o->json, "print the report as JSON");
  std::string faults;
  for (const auto& f : reduced::fault_names()) faults += (faults.empty() ? "" : ", ") + f;
  cmd->add_option("--inject-fault", o->fault, "break the scheme on purpose (" + faults + ")");
  std::string cases = "all";
  for (const auto& c : verify::reduced_case_names()) cases += ", " + c;
  cmd->add_option("--case", o->which, "which case (" + cases + ")")->capture_default_str();
  cmd->add_option("--study", o->study, "print a study instead: speed (speed against error, CSV)");
  cmd->callback([o] {
    if (o->study == "speed") {
      verify::reduced_speed_study(std::cout);
      return;
    }
    if (!o->study.empty())
      throw std::invalid_argument("study = '" + o->study + "' is unknown: allowed speed");
    verify::ReducedOptions opt;
    opt.fault = reduced::parse_fault(o->fault);
    const auto report = verify::run_reduced_case(o->which, opt);
    if (o->json) report.print_json(std::cout);
    else report.print_table(std::cout);
    if (report.failures() > 0) exit_code() = 1;
  });
}

}  // namespace app
