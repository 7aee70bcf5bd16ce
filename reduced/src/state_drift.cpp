#include "reduced/state_drift.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "h5/h5.hpp"
#include "reduced/gsl_util.hpp"
#include "validation.hpp"

namespace reduced {
namespace {

constexpr const char* kStateColumn = "c_large";

std::string first_field(const std::string& line) {
  const auto comma = line.find(',');
  std::string f = line.substr(0, comma);
  const auto b = f.find_first_not_of(" \t\r\""), e = f.find_last_not_of(" \t\r\"");
  return b == std::string::npos ? "" : f.substr(b, e - b + 1);
}

std::string after_first_field(const std::string& line) {
  const auto comma = line.find(',');
  return comma == std::string::npos ? "" : line.substr(comma + 1);
}

void check_state(double c, const std::string& where) {
  if (!(c >= 0.0 && c <= 1.0))
    throw std::invalid_argument(where + ": column c_large = " + format_value(c) +
                                " is out of range: a share of large particles, in [0, 1]");
}

// A bin's first row: its c_large must exceed the previous bin's.
void require_next_bin(const std::string& where, double c, double previous) {
  if (!(c > previous))
    throw std::invalid_argument(where + ": c_large = " + format_value(c) + " follows " + format_value(previous) +
                                ": the rows of each bin must come together, bins in increasing c_large");
}

// The bins' rows are checked one by one; each bin's x must increase, and the bins must cover
// both halves of the bed (the composition breaks the mirror symmetry a half table assumes).
void validate(const StateDriftTable& t) {
  if (t.bins.empty()) throw std::invalid_argument(t.origin + ": the table by state has no rows");
  double x_min = INFINITY, x_max = -INFINITY;
  for (std::size_t b = 0; b < t.bins.size(); ++b) {
    const DriftTable& bin = t.bins[b];
    validate_rows(bin);
    if (bin.n_small.empty() || bin.n_large.empty())
      throw std::invalid_argument(bin.origin + ": columns n_small and n_large are required in a table by state "
                                               "(a bin's rows count as measured by their passes)");
    // Pooling needs sample variances: at least 2 passes per species in a row (the DEM writes no fewer).
    for (std::size_t i = 0; i < bin.x_m.size(); ++i)
      for (const auto* col : {&bin.n_small, &bin.n_large})
        if (!((*col)[i] >= 2.0))
          throw std::invalid_argument(bin.origin + (i < bin.lines.size() ? ":" + std::to_string(bin.lines[i]) : "") +
                                      ": column " + (col == &bin.n_small ? "n_small" : "n_large") + " row " +
                                      std::to_string(i + 1) + " = " + format_value((*col)[i]) +
                                      " is out of range: a table by state needs >= 2 passes per row");
    if (b > 0) require_next_bin(t.origin, t.states[b], t.states[b - 1]);
    for (std::size_t i = 1; i < bin.x_m.size(); ++i)
      if (!(bin.x_m[i] > bin.x_m[i - 1]))
        throw std::invalid_argument(bin.origin + ": x_m = " + format_value(bin.x_m[i]) + " after " +
                                    format_value(bin.x_m[i - 1]) + ": x_m must increase within a bin");
    x_min = std::min(x_min, bin.x_m.front());
    x_max = std::max(x_max, bin.x_m.back());
  }
  if (!(x_min < 0.0 && x_max > 0.0))
    throw std::invalid_argument(t.origin + ": x_m spans [" + format_value(x_min) + ", " + format_value(x_max) +
                                "] m: a table by state must cover both halves of the bed (no mirroring)");
}

double drift(const DriftTable& t, std::size_t i) {
  return t.mean_dx_large_m[i] / t.pass_period_large_s[i] - t.mean_dx_small_m[i] / t.pass_period_small_s[i];
}

bool measured(const DriftTable& t, std::size_t i, const StateModelSettings& s) {
  return t.n_small[i] >= s.min_passes && t.n_large[i] >= s.min_passes;
}

// Row of `bin` at x (rows share the DEM's bin centres exactly), or -1.
long row_at(const DriftTable& bin, double x) {
  const auto it = std::lower_bound(bin.x_m.begin(), bin.x_m.end(), x);
  return it != bin.x_m.end() && *it == x ? it - bin.x_m.begin() : -1;
}

}  // namespace

StateDriftTable parse_state_drift_csv(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string header;
  if (!std::getline(in, header)) throw std::invalid_argument(origin + ": empty file, no header line");
  if (first_field(header) != kStateColumn)
    throw std::invalid_argument(origin + ": the first column of a table by state must be c_large, not '" +
                                first_field(header) + "'");
  // One pass over the lines finds the bins; each bin is then parsed by the x-only reader from the
  // file's text with the other bins' rows commented out, so that messages keep the file's lines.
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::vector<double> states;
  std::vector<std::size_t> bin_of(lines.size(), SIZE_MAX);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string f = first_field(lines[k]);
    if (f.empty() && after_first_field(lines[k]).find_first_not_of(" \t\r,") == std::string::npos) continue;
    if (!f.empty() && f[0] == '#') continue;
    const std::string where = origin + ":" + std::to_string(k + 2);
    if (!plain_decimal(f))
      throw std::invalid_argument(where + ": column c_large = '" + f + "' is not a plain decimal number");
    const double c = std::strtod(f.c_str(), nullptr);
    check_state(c, where);
    if (states.empty() || c != states.back()) {
      if (!states.empty()) require_next_bin(where, c, states.back());
      states.push_back(c);
    }
    bin_of[k] = states.size() - 1;
  }
  StateDriftTable t;
  t.origin = origin;
  t.states = states;
  for (std::size_t b = 0; b < states.size(); ++b) {
    std::string one = after_first_field(header) + "\n";
    for (std::size_t k = 0; k < lines.size(); ++k)
      one += (bin_of[k] == b ? after_first_field(lines[k]) : "#") + "\n";
    t.bins.push_back(parse_drift_rows(one, origin + " (c_large = " + format_value(states[b]) + ")"));
    t.bins.back().lines.clear();  // parse_drift_rows counted from the file's first line too
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (bin_of[k] == b) t.bins.back().lines.push_back(static_cast<int>(k + 2));
  }
  validate(t);
  return t;
}

StateDriftTable read_state_drift_csv(const std::string& path) {
  return parse_state_drift_csv(read_table_text(path), path);
}

StateDriftTable read_state_drift_hdf5(const std::string& path, const std::string& name) {
  check_drift_group_name(name);
  const h5::Handle file = h5::open_file(path, false);
  const std::string where = path + ":/" + name;
  if (!h5::exists(file.get(), name)) throw std::invalid_argument(path + ": group /" + name + " is missing");
  const h5::Handle group = h5::open_group(file.get(), name);
  auto column = [&](const std::string& c) {
    if (!h5::exists(group.get(), c)) throw std::invalid_argument(where + ": dataset " + c + " is missing");
    return h5::read_doubles(group.get(), c);
  };
  const auto c = column(kStateColumn);
  if (c.empty())
    throw std::invalid_argument(where + " is empty: no bin had enough passes of both species (its attribute "
                                "`passes` counts the passes it saw; a run resumed from a checkpoint older "
                                "than the table does not record it)");
  std::map<std::string, std::vector<double>> cols;
  for (const char* n : {"x_m", "mean_dx_small_m", "mean_dx_large_m", "var_dx_small_m2", "var_dx_large_m2",
                        "pass_period_small_s", "pass_period_large_s", "n_small", "n_large"}) {
    cols[n] = column(n);
    if (cols[n].size() != c.size())
      throw std::invalid_argument(where + ": dataset " + n + " has " + std::to_string(cols[n].size()) +
                                  " rows, c_large has " + std::to_string(c.size()));
  }
  StateDriftTable t;
  t.origin = where;
  for (std::size_t i = 0; i < c.size(); ++i) {
    check_state(c[i], where + " row " + std::to_string(i + 1));
    if (t.states.empty() || c[i] != t.states.back()) {
      if (!t.states.empty()) require_next_bin(where + " row " + std::to_string(i + 1), c[i], t.states.back());
      t.states.push_back(c[i]);
      t.bins.emplace_back();
      t.bins.back().origin = where + " (c_large = " + format_value(c[i]) + ")";
    }
    DriftTable& bin = t.bins.back();
    bin.x_m.push_back(cols["x_m"][i]);
    bin.mean_dx_small_m.push_back(cols["mean_dx_small_m"][i]);
    bin.mean_dx_large_m.push_back(cols["mean_dx_large_m"][i]);
    bin.var_dx_small_m2.push_back(cols["var_dx_small_m2"][i]);
    bin.var_dx_large_m2.push_back(cols["var_dx_large_m2"][i]);
    bin.pass_period_small_s.push_back(cols["pass_period_small_s"][i]);
    bin.pass_period_large_s.push_back(cols["pass_period_large_s"][i]);
    bin.n_small.push_back(cols["n_small"][i]);
    bin.n_large.push_back(cols["n_large"][i]);
  }
  validate(t);
  return t;
}

void check_fits(const StateDriftTable& table, const Bed& bed) {
  for (const DriftTable& bin : table.bins) check_fits(bin, bed);
}

StateDriftTable read_state_drift_table(const std::string& path, const std::string& group) {
  return is_hdf5_path(path) ? read_state_drift_hdf5(path, group) : read_state_drift_csv(path);
}

bool is_state_drift_table(const std::string& path, const std::string& group) {
  if (is_hdf5_path(path)) {
    const h5::Handle file = h5::open_file(path, false);
    if (!h5::exists(file.get(), group)) return false;
    const h5::Handle g = h5::open_group(file.get(), group);
    return h5::exists(g.get(), kStateColumn);
  }
  std::istringstream in(read_table_text(path));
  std::string header;
  return std::getline(in, header) && first_field(header) == kStateColumn;
}

DriftTable pooled(const StateDriftTable& t) {
  validate(t);
  // Exact sums per x: n, Σdx = n μ, Σdx² = (n − 1)σ² + n μ², Σ duration = n T, per species.
  struct Sums {
    double n = 0, sum = 0, sum2 = 0, time = 0;
    void add(double count, double mean, double var, double period) {
      n += count;
      sum += count * mean;
      sum2 += (count - 1.0) * var + count * mean * mean;
      time += count * period;
    }
  };
  std::map<double, Sums[2]> at;
  for (const DriftTable& bin : t.bins)
    for (std::size_t i = 0; i < bin.x_m.size(); ++i) {
      at[bin.x_m[i]][0].add(bin.n_small[i], bin.mean_dx_small_m[i], bin.var_dx_small_m2[i], bin.pass_period_small_s[i]);
      at[bin.x_m[i]][1].add(bin.n_large[i], bin.mean_dx_large_m[i], bin.var_dx_large_m2[i], bin.pass_period_large_s[i]);
    }
  DriftTable p;
  p.origin = t.origin + " (all composition bins pooled)";
  for (const auto& [x, s] : at) {
    auto mean = [](const Sums& a) { return a.sum / a.n; };
    auto var = [](const Sums& a) { return std::max(0.0, (a.sum2 - a.sum * a.sum / a.n) / (a.n - 1.0)); };
    p.x_m.push_back(x);
    p.mean_dx_small_m.push_back(mean(s[0]));
    p.mean_dx_large_m.push_back(mean(s[1]));
    p.var_dx_small_m2.push_back(var(s[0]));
    p.var_dx_large_m2.push_back(var(s[1]));
    p.pass_period_small_s.push_back(s[0].time / s[0].n);
    p.pass_period_large_s.push_back(s[1].time / s[1].n);
    p.n_small.push_back(s[0].n);
    p.n_large.push_back(s[1].n);
  }
  validate(p);
  return p;
}

std::vector<int> measured_rows(const StateDriftTable& t, const StateModelSettings& s) {
  std::vector<int> n;
  for (const DriftTable& bin : t.bins) {
    n.push_back(0);
    for (std::size_t i = 0; i < bin.x_m.size(); ++i) n.back() += measured(bin, i, s) ? 1 : 0;
  }
  return n;
}

Transport transport_from_state_table(const StateDriftTable& t, const StateModelSettings& s) {
  return with_state_departures(transport_from_passes(interpolated_passes(pooled(t))), t, s);
}

Transport with_state_departures(const Transport& base, const StateDriftTable& t, const StateModelSettings& s) {
  if (!(s.min_passes >= 2.0 && s.min_passes <= 1e9))
    throw std::invalid_argument("state-min-passes = " + format_value(s.min_passes) +
                                " is out of range: must lie in [2, 1e9]");
  if (base.depends_on_state())
    throw std::invalid_argument(t.origin + ": the transport it would be added to depends on the state already");
  const DriftTable all = pooled(t);
  Transport tr = base;
  // v_b at every pooled row where bin b is measured (NaN elsewhere).
  const std::size_t nb = t.bins.size(), nx = all.x_m.size();
  std::vector<std::vector<double>> v(nb, std::vector<double>(nx, NAN));
  std::vector<bool> used(nb, false);
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t i = 0; i < nx; ++i) {
      const long r = row_at(t.bins[b], all.x_m[i]);
      if (r >= 0 && measured(t.bins[b], static_cast<std::size_t>(r), s)) {
        v[b][i] = drift(t.bins[b], static_cast<std::size_t>(r));
        used[b] = true;
      }
    }
  if (std::none_of(used.begin(), used.end(), [](bool u) { return u; }))
    throw std::invalid_argument(t.origin + ": no composition bin has a row with state-min-passes = " +
                                format_value(s.min_passes) + " passes of each species");
  // Each node's drift is the pooled drift plus a spline of its measured departure from it, so
  // bins that agree with the pooled rows give the x-only model exactly.
  for (std::size_t b = 0; b < nb; ++b) {
    if (!used[b]) continue;
    std::vector<double> departure(nx);
    for (std::size_t i = 0; i < nx; ++i) {
      // Measured here; else the nearest measured bin in c at this x (the mean of two equally
      // near); else no departure.
      double best = INFINITY, sum = 0.0;
      int count = 0;
      for (std::size_t o = 0; o < nb; ++o) {
        if (std::isnan(v[o][i])) continue;
        const double d = std::fabs(t.states[o] - t.states[b]);
        if (d < best - 1e-12) best = d, sum = v[o][i], count = 1;
        else if (std::fabs(d - best) <= 1e-12) sum += v[o][i], ++count;
      }
      departure[i] = count > 0 ? sum / count - drift(all, i) : 0.0;
    }
    tr.drift_states.push_back(t.states[b]);
    auto spline = std::make_shared<gsl::Spline>(all.x_m, departure);
    tr.drift_by_state.push_back([spline, reference = tr.drift](double x) { return reference(x) + (*spline)(x); });
  }
  return tr;
}

}  // namespace reduced
