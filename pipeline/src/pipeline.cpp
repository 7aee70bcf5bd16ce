#include "pipeline/pipeline.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "dem/analysis/drift.hpp"
#include "dem/io/outputs.hpp"
#include "dem/tumbler/run.hpp"
#include "pipeline/pipeline_report.hpp"

namespace pipeline {

namespace fs = std::filesystem;

namespace {
constexpr const char* kQuickCaseHeader = "# written by tumbler pipeline --quick from ";
std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

double quick_duration(double rpm) { return dem::kLateWindowTurns * 60.0 / rpm + 3.0; }

PipelineResult run_pipeline(const PipelineOptions& o, std::ostream& log) {
  const AgreementSettings s =
      read_agreement_settings(o.settings_path.empty() ? default_agreement_settings_path() : o.settings_path);
  // Before anything is written: the folder, and the run file the rest of its contents go with.
  // Without --force (or --resume) an earlier pipeline's folder is left alone; with it, only a
  // run file this program wrote is replaced (the run checks its own sidecars).
  dem::claim_output_dir(o.out_dir, {o.case_path});
  const std::string run_h5 = (fs::path(o.out_dir) / "run.h5").string();
  if (!o.resume)
    for (const std::string& f : {run_h5, run_h5 + ".partial"})
      dem::claim_output({f, dem::OutputKind::hdf5}, o.force, {o.case_path});
  PipelineResult r;
  r.quick = o.quick;
  r.case_used = o.case_path;
  dem::Case c = dem::load_case(o.case_path);
  if (o.quick) {  // a derived case, written beside the outputs and recorded in the run file
    const double d = quick_duration(c.rpm);
    if (c.duration > d) c.duration = d;
    c.snapshot_interval = std::min(c.snapshot_interval, c.duration);
    r.case_used = (fs::path(o.out_dir) / (c.name + "-quick.toml")).string();
    std::ostringstream text;
    text << kQuickCaseHeader << o.case_path << " (rotation capped at " << d << " s)\n" << dem::to_toml(c);
    // Rewritten only when it changes (a resumed run reads the same file).
    if (!fs::exists(r.case_used) || read_text(r.case_used) != text.str()) {
      dem::claim_output({r.case_used, dem::OutputKind::text, kQuickCaseHeader}, o.force, {o.case_path});
      std::ofstream f(r.case_used);
      f << text.str();
      if (!f) throw std::runtime_error("cannot write " + r.case_used);
    }
  }
  r.run_file = run_h5;
  log << "[1/4] DEM run of " << r.case_used << " -> " << r.run_file << " (" << c.duration
      << " s of rotation; drift windows: entries 2-6 s and t >= " << dem::kLateWindowTurns * 60.0 / c.rpm
      << " s)\n" << std::flush;
  dem::RunOptions ro;
  ro.case_path = r.case_used;
  ro.output = r.run_file;
  ro.force = o.force;
  ro.resume = o.resume;
  ro.progress = o.progress;
  std::ofstream run_log((fs::path(o.out_dir) / "run.log").string());
  const dem::RunSummary sum = dem::run_case(ro, run_log);
  if (!sum.completed) throw std::runtime_error("the DEM run stopped early; resume it with --resume");
  log << "      " << sum.small << " small + " << sum.large << " large, " << sum.simulated << " s, "
      << sum.passes << " passes (" << sum.early_passes << " early, " << sum.late_passes << " late), "
      << sum.trajectories << " trajectory starts; log: " << (fs::path(o.out_dir) / "run.log").string() << "\n";
  r.dem = read_dem_result(r.run_file, s);
  log << "      DEM: " << (r.dem.settled.settled ? "settled, pattern " + r.dem.pattern : std::string("DEM not settled"))
      << ", I = " << r.dem.settled.i_inf << " +- " << r.dem.settled.i_inf_error << "\n";
  log << "[2/4] reduced prediction from the early window (/drift_early)\n" << std::flush;
  r.early = predict_window(r.dem, "drift_early", s);
  log << "      " << (r.early.ok ? reduced::to_string(r.early.prediction.pattern) + ", I_inf = " + std::to_string(r.early.prediction.index_final) : r.early.error) << "\n";
  log << "[3/4] reduced prediction from the late window (/drift_late)\n" << std::flush;
  r.late = predict_window(r.dem, "drift_late", s);
  log << "      " << (r.late.ok ? reduced::to_string(r.late.prediction.pattern) + ", I_inf = " + std::to_string(r.late.prediction.index_final) : r.late.error) << "\n";
  r.early_vs_dem = compare(r.dem, r.early);
  r.late_vs_dem = compare(r.dem, r.late);
  log << "[4/4] report\n" << std::flush;
  r.report = write_pipeline_report(o.out_dir, r, s);
  log << "      " << r.report << "\n";
  return r;
}

}  // namespace pipeline
