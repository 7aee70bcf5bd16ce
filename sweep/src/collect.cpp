#include "sweep/collect.hpp"

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "dem/io/run_file.hpp"
#include "pipeline/run_inputs.hpp"
#include "reduced/drift_table.hpp"
#include "reduced/prediction.hpp"
#include "reduced/transport.hpp"

namespace sweep {

namespace {
std::pair<double, double> mean_se(const std::vector<double>& v) {
  if (v.empty()) return {NAN, NAN};
  const double n = static_cast<double>(v.size());
  double m = 0, s = 0;
  for (double x : v) m += x / n;
  for (double x : v) s += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(s / (n - 1) / n) : NAN};
}

// The reduced model from a run's blind early window, for the run's own bed.
reduced::Prediction predict_from_run(const std::string& run) {
  const auto in = pipeline::read_run_inputs(run);
  if (!in) throw std::runtime_error(run + " is not a run file");
  const reduced::Bed bed = reduced::make_bed(in->radius_m, in->fill);
  const reduced::DriftTable table = reduced::read_drift_table(run, "drift_early");
  reduced::check_fits(table, bed);
  return reduced::predict(bed, reduced::transport_from_passes(reduced::interpolated_passes(table)), in->large_fraction, {});
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

std::vector<CollectedRow> collect(const SweepDir& d) {
  std::map<std::vector<std::string>, CollectedRow> by_labels;
  std::vector<std::vector<std::string>> order;
  std::map<std::vector<std::string>, std::vector<double>> dem, pred;
  for (const Point& p : d.points) {
    auto [it, fresh] = by_labels.try_emplace(p.labels);
    CollectedRow& row = it->second;
    if (fresh) {
      order.push_back(p.labels);
      row.labels = p.labels;
      for (std::size_t k = 0; k < d.spec.axes.size(); ++k) {
        const std::string& first = d.spec.axes[k].settings[p.at[k]].front();  // the axis's first key=value
        row.x_values.push_back(first.substr(first.find('=') + 1));
      }
    }
    ++row.seeds;
    if (d.state(p) != PointState::finished) continue;
    const std::string run = d.run_path(p);
    ++row.finished;
    const bool settled = dem::read_attribute_int(run, "settled") != 0;
    row.settled += settled ? 1 : 0;
    row.dem_patterns += (row.dem_patterns.empty() ? "" : " ") + dem::read_attribute_string(run, "pattern");
    dem[p.labels].push_back(dem::read_attribute_double(run, "I_inf"));
    try {
      const reduced::Prediction pr = predict_from_run(run);
      pred[p.labels].push_back(pr.index_final);
      row.pred_patterns += (row.pred_patterns.empty() ? "" : " ") + reduced::to_string(pr.pattern);
    } catch (const std::exception& e) {
      row.pred_error = p.name + ": " + e.what();
    }
  }
  std::vector<CollectedRow> rows;
  for (const auto& labels : order) {
    CollectedRow row = by_labels.at(labels);
    std::tie(row.dem_i_inf, row.dem_i_err) = mean_se(dem[labels]);
    std::tie(row.pred_i_inf, row.pred_i_err) = mean_se(pred[labels]);
    rows.push_back(row);
  }
  return rows;
}

std::string collected_csv(const SweepDir& d, const std::vector<CollectedRow>& rows) {
  std::ostringstream o;
  o << kCollectedHeader << " " << d.dir << ": I_inf over seeds (mean, standard error) and the reduced model from /drift_early\n";
  for (const auto& a : d.spec.axes) o << a.name << ",";
  for (const auto& a : d.spec.axes) {
    const std::string& first = a.settings.front().front();
    o << first.substr(0, first.find('=')) << ",";
  }
  o << "seeds,finished,settled,dem_patterns,dem_I_inf,dem_I_err,pred_patterns,pred_I_inf,pred_I_err,pred_error\n";
  for (const auto& r : rows) {
    for (const auto& l : r.labels) o << l << ",";
    for (std::string v : r.x_values) {
      if (v.size() > 1 && (v.front() == '"' || v.front() == '\'')) v = v.substr(1, v.size() - 2);  // a TOML string
      o << v << ",";
    }
    o << r.seeds << "," << r.finished << "," << r.settled << "," << r.dem_patterns << "," << number(r.dem_i_inf) << ","
      << number(r.dem_i_err) << "," << r.pred_patterns << "," << number(r.pred_i_inf) << "," << number(r.pred_i_err)
      << ",\"" << std::regex_replace(r.pred_error, std::regex("[\"\n]"), "'") << "\"\n";
  }
  return o.str();
}

}  // namespace sweep
