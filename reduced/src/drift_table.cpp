#include "reduced/drift_table.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "validation.hpp"

namespace reduced {
namespace {

std::string where(const DriftTable& t) { return t.origin.empty() ? "drift table" : t.origin; }

void require_column_size(const DriftTable& t, const std::vector<double>& col, const char* name) {
  if (col.size() != t.x_m.size())
    throw std::invalid_argument(where(t) + ": column " + name + " has " +
                                std::to_string(col.size()) + " rows, x_m has " +
                                std::to_string(t.x_m.size()));
}

void require_each(const DriftTable& t, const std::vector<double>& col, const char* name,
                  bool (*ok)(double), const char* range) {
  for (size_t i = 0; i < col.size(); ++i)
    if (!ok(col[i]))
      throw std::invalid_argument(where(t) + ": column " + name + " row " + std::to_string(i + 1) +
                                  " = " + format_value(col[i]) + " is out of range: must be " +
                                  range);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  const auto e = s.find_last_not_of(" \t\r\"");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// RAII GSL spline over one column.
class Spline {
 public:
  Spline(const std::vector<double>& x, const std::vector<double>& y)
      : x_(x), y_(y),
        interp_(gsl_interp_alloc(x.size() >= 3 ? gsl_interp_steffen : gsl_interp_linear, x.size()),
                &gsl_interp_free) {
    if (gsl_interp_init(interp_.get(), x_.data(), y_.data(), x_.size()) != 0)
      throw std::runtime_error("gsl_interp_init failed");
  }
  double operator()(double x) const {
    const double xc = std::clamp(x, x_.front(), x_.back());  // hold end values
    return gsl_interp_eval(interp_.get(), x_.data(), y_.data(), xc, nullptr);
  }

 private:
  std::vector<double> x_, y_;
  std::unique_ptr<gsl_interp, void (*)(gsl_interp*)> interp_;
};

}  // namespace

void validate(const DriftTable& t) {
  if (t.x_m.size() < 2)
    throw std::invalid_argument(where(t) + ": needs at least 2 rows, has " +
                                std::to_string(t.x_m.size()));
  require_column_size(t, t.mean_dx_small_m, "mean_dx_small_m");
  require_column_size(t, t.mean_dx_large_m, "mean_dx_large_m");
  require_column_size(t, t.var_dx_small_m2, "var_dx_small_m2");
  require_column_size(t, t.var_dx_large_m2, "var_dx_large_m2");
  require_column_size(t, t.pass_period_small_s, "pass_period_small_s");
  require_column_size(t, t.pass_period_large_s, "pass_period_large_s");
  if (!t.n_small.empty()) require_column_size(t, t.n_small, "n_small");
  if (!t.n_large.empty()) require_column_size(t, t.n_large, "n_large");
  auto finite = [](double v) { return std::isfinite(v); };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require_each(t, t.x_m, "x_m", +finite, "finite");
  for (size_t i = 1; i < t.x_m.size(); ++i)
    if (!(t.x_m[i] > t.x_m[i - 1]))
      throw std::invalid_argument(where(t) + ": column x_m row " + std::to_string(i + 1) + " = " +
                                  format_value(t.x_m[i]) +
                                  " is out of range: x_m must increase strictly (previous row " +
                                  format_value(t.x_m[i - 1]) + ")");
  require_each(t, t.mean_dx_small_m, "mean_dx_small_m", +finite, "finite");
  require_each(t, t.mean_dx_large_m, "mean_dx_large_m", +finite, "finite");
  require_each(t, t.var_dx_small_m2, "var_dx_small_m2", +non_negative, "finite and >= 0");
  require_each(t, t.var_dx_large_m2, "var_dx_large_m2", +non_negative, "finite and >= 0");
  require_each(t, t.pass_period_small_s, "pass_period_small_s", +positive, "finite and > 0");
  require_each(t, t.pass_period_large_s, "pass_period_large_s", +positive, "finite and > 0");
  require_each(t, t.n_small, "n_small", +non_negative, "finite and >= 0");
  require_each(t, t.n_large, "n_large", +non_negative, "finite and >= 0");
}

DriftTable read_drift_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open drift table " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(path + ": empty file, no header line");
  const auto header = split_csv(line);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < header.size(); ++i) {
    if (index.count(header[i]))
      throw std::invalid_argument(path + ": column " + header[i] + " appears twice in the header");
    index[header[i]] = i;
  }
  for (const char* name : kRequiredColumns)
    if (!index.count(name))
      throw std::invalid_argument(path + ": required column " + std::string(name) +
                                  " is missing from the header (need x_m, mean_dx_small_m, "
                                  "mean_dx_large_m, var_dx_small_m2, var_dx_large_m2, "
                                  "pass_period_s)");
  for (const auto& name : header) {
    bool known = false;
    for (const char* k : kRequiredColumns) known = known || name == k;
    for (const char* k : kOptionalColumns) known = known || name == k;
    if (!known)
      throw std::invalid_argument(path + ": unknown column '" + name +
                                  "' in the header (optional columns: pass_period_small_s, "
                                  "pass_period_large_s, n_small, n_large)");
  }
  std::map<std::string, std::vector<double>> cols;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto cells = split_csv(line);
    if (cells.size() != header.size())
      throw std::invalid_argument(path + ": line " + std::to_string(row) + " has " +
                                  std::to_string(cells.size()) + " fields, the header has " +
                                  std::to_string(header.size()));
    for (size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      const double v = std::strtod(cells[i].c_str(), &end);
      if (cells[i].empty() || *end != '\0')
        throw std::invalid_argument(path + ": line " + std::to_string(row) + " column " +
                                    header[i] + " = '" + cells[i] + "' is not a number");
      cols[header[i]].push_back(v);
    }
  }
  DriftTable t;
  t.origin = path;
  t.x_m = cols["x_m"];
  t.mean_dx_small_m = cols["mean_dx_small_m"];
  t.mean_dx_large_m = cols["mean_dx_large_m"];
  t.var_dx_small_m2 = cols["var_dx_small_m2"];
  t.var_dx_large_m2 = cols["var_dx_large_m2"];
  const auto& common = cols["pass_period_s"];
  t.pass_period_small_s = index.count("pass_period_small_s") ? cols["pass_period_small_s"] : common;
  t.pass_period_large_s = index.count("pass_period_large_s") ? cols["pass_period_large_s"] : common;
  if (index.count("n_small")) t.n_small = cols["n_small"];
  if (index.count("n_large")) t.n_large = cols["n_large"];
  validate(t);
  return t;
}

DriftTable read_drift_table(const std::string& path, const std::string& group) {
  auto ends_with = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return ends_with(".h5") || ends_with(".hdf5") ? read_drift_hdf5(path, group) : read_drift_csv(path);
}

void write_drift_csv(const DriftTable& t, const std::string& path) {
  validate(t);
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << "x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,"
           "pass_period_small_s,pass_period_large_s";
    const bool counts = !t.n_small.empty() && !t.n_large.empty();
    if (counts) out << ",n_small,n_large";
    out << "\n";
    out.precision(17);
    for (size_t i = 0; i < t.x_m.size(); ++i) {
      out << t.x_m[i] << ',' << t.mean_dx_small_m[i] << ',' << t.mean_dx_large_m[i] << ','
          << t.var_dx_small_m2[i] << ',' << t.var_dx_large_m2[i] << ','
          << 0.5 * (t.pass_period_small_s[i] + t.pass_period_large_s[i]) << ','
          << t.pass_period_small_s[i] << ',' << t.pass_period_large_s[i];
      if (counts) out << ',' << t.n_small[i] << ',' << t.n_large[i];
      out << "\n";
    }
    if (!out) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

void check_fits(const DriftTable& t, const Bed& bed) {
  for (size_t i = 0; i < t.x_m.size(); ++i)
    if (std::fabs(t.x_m[i]) > bed.radius)
      throw std::invalid_argument(where(t) + ": column x_m row " + std::to_string(i + 1) + " = " +
                                  format_value(t.x_m[i]) + " m is out of range: |x_m| must be <= " +
                                  "the radius " + format_value(bed.radius) +
                                  " m (x_m is in metres)");
}

DriftSource interpolated_passes(const DriftTable& table) {
  validate(table);
  DriftTable t = table;
  const bool half = t.x_m.front() >= 0.0;
  if (half) {  // mirror: x → −x, means odd, variances and periods even
    auto mirror = [&](std::vector<double>& col, double sign) {
      std::vector<double> full;
      const size_t skip = t.x_m.front() == 0.0 ? 1 : 0;
      for (size_t i = col.size(); i-- > skip;) full.push_back(sign * col[i]);
      full.insert(full.end(), col.begin(), col.end());
      col = std::move(full);
    };
    mirror(t.mean_dx_small_m, -1.0);
    mirror(t.mean_dx_large_m, -1.0);
    mirror(t.var_dx_small_m2, 1.0);
    mirror(t.var_dx_large_m2, 1.0);
    mirror(t.pass_period_small_s, 1.0);
    mirror(t.pass_period_large_s, 1.0);
    mirror(t.x_m, -1.0);
  }
  auto mu_s = std::make_shared<Spline>(t.x_m, t.mean_dx_small_m);
  auto mu_l = std::make_shared<Spline>(t.x_m, t.mean_dx_large_m);
  auto var_s = std::make_shared<Spline>(t.x_m, t.var_dx_small_m2);
  auto var_l = std::make_shared<Spline>(t.x_m, t.var_dx_large_m2);
  auto per_s = std::make_shared<Spline>(t.x_m, t.pass_period_small_s);
  auto per_l = std::make_shared<Spline>(t.x_m, t.pass_period_large_s);
  return [=](double x) {
    PassStatistics p;
    p.mean_small = (*mu_s)(x);
    p.mean_large = (*mu_l)(x);
    p.var_small = (*var_s)(x);
    p.var_large = (*var_l)(x);
    p.period_small = (*per_s)(x);
    p.period_large = (*per_l)(x);
    return p;
  };
}

}  // namespace reduced
