// Outputs of a prediction (docs/reduced-model.md §11): one self-describing HDF5 file with c(x, t),
// I(t) and the summary as attributes; PNG plots drawn by gnuplot. Every file is written under a
// temporary name and renamed when complete, so a half-written file never looks finished.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reduced/geometry.hpp"
#include "reduced/prediction.hpp"

namespace reduced {

using Attributes = std::vector<std::pair<std::string, std::string>>;

// /series/time_s, /series/index, /profiles/x_m, /profiles/c [samples × cells],
// /profiles/c_steady_analytic; root attributes: pattern, I_inf, I_steady_analytic, t_half_s,
// I_max, bands, solver statistics, plus `extra` (inputs, provenance).
void write_prediction_hdf5(const std::string& path, const Prediction& p, const Bed& bed,
                           double large_fraction, const Attributes& extra);

// <prefix>_profiles.png (c(x) at a few times and the analytic steady state) and
// <prefix>_index.png (I(t), log time). Needs gnuplot; throws if it fails.
void plot_prediction(const std::string& prefix, const Prediction& p, const std::string& title);

// A phase diagram: I_inf as a colour map over (x, y) with the pattern on top.
struct PhasePoint {
  double x = 0.0, y = 0.0, index = 0.0;
  std::string pattern;
};
void plot_phase_diagram(const std::string& path, const std::vector<PhasePoint>& points,
                        const std::string& x_label, const std::string& y_label,
                        const std::string& title);

// Writes `text` to path through a temporary file and a rename.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace reduced
