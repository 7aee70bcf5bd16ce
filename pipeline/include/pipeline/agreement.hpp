// The agreement study (docs/agreement.md): checks that a pipeline run's outputs are consistent,
// and the table of finished study runs against their blind predictions.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/pipeline.hpp"
#include "pipeline/window_prediction.hpp"
#include "verify/report.hpp"

namespace pipeline {

// Adds to `rep` the consistency checks of one quick pipeline run (complete run file, windows
// within the whole run's counts, predictions within perfect-band bounds, report and pictures).
void check_pipeline(verify::Report& rep, const PipelineResult& r);

// One finished run against its predictions: the early, late and whole-run windows, the whole
// run's drift by state (docs/reduced-model.md §13) and, given a state source, the early table with
// the source's departures ("borrowed"), in that order.
struct WindowRecord {
  WindowPrediction prediction;
  Comparison comparison;
  Verdict verdict;
  double window_end_s = NAN;             // the DEM time the prediction needed: when its table is final
  double dem_index_at_window_end = NAN;  // the persistence baseline's prediction
  bool blind = false;                    // the window closed before the DEM's pattern settled
  bool applies = true;                   // false: borrowing refused (another bed, or the source)
};
struct RunRecord {
  std::string file;
  DemResult dem;
  std::vector<WindowRecord> windows;
};
inline constexpr std::size_t kBorrowedWindow = 4;
RunRecord evaluate_run(const std::string& file, const AgreementSettings& s, const StateSource* source = nullptr);

// Every finished run file (*.h5) of the folders, in name order within each folder, the folders in
// the order given (a study spans sweep folders: out/study, out/paper-study, ...); runs still going
// (*.h5.partial) go to `running`, files that could not be read to `failed` (with the reason).
std::vector<RunRecord> evaluate_runs(const std::vector<std::string>& runs_dirs, const AgreementSettings& s,
                                     std::vector<std::string>& running, std::vector<std::string>& failed,
                                     const StateSource* source = nullptr);

// The skill test of one window (0 early, 1 late, kBorrowedWindow) over the settled runs it applies
// to: the mean |ΔI| of the model against the persistence and the (leave-one-out) constant
// baseline. A settled run whose window gave no prediction counts, as a prediction of no pattern
// (I = 0) that does not agree.
struct Skill {
  std::size_t runs = 0, agreeing = 0, failed = 0;  // failed: settled runs whose window gave no prediction
  double model = NAN, persistence = NAN, constant = NAN;
  double worst_time_share = NAN;  // largest (window end) / (DEM time to settle)
  bool beats_both() const { return model < persistence && model < constant; }
};
Skill skill(const std::vector<RunRecord>& runs, std::size_t window);

// Markdown: one row per run, the runs in progress, and the skill summary of both windows.
std::string agreement_row(const RunRecord& r);
std::string agreement_table(const std::vector<RunRecord>& runs, const std::vector<std::string>& running,
                            const std::vector<std::string>& failed, const AgreementSettings& s,
                            const std::string& state_source = "");
// docs/data/agreement-runs.csv: one row per run and window (docs/agreement.md lists the columns).
std::string agreement_csv(const std::vector<RunRecord>& runs);

}  // namespace pipeline
