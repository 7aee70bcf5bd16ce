#include "reduced/drift_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "reduced/gsl_util.hpp"
#include "validation.hpp"

namespace reduced {
namespace {

constexpr double kMinRowSpacing = 1e-9;  // m
constexpr double kMaxPassPeriod = 1e6;   // s
constexpr size_t kMaxCsvBytes = 8u << 20;

std::string where(const DriftTable& t) { return t.origin.empty() ? "drift table" : t.origin; }

// The file, and for a CSV table the line of row i: "run_drift.csv:7".
std::string where(const DriftTable& t, size_t i) {
  std::string s = where(t);
  if (i < t.lines.size()) s.append(":").append(std::to_string(t.lines[i]));  // (not ":" + …: GCC 12 -Wrestrict)
  return s;
}

std::string cell(const DriftTable& t, const char* name, size_t i, double v) {
  return where(t, i) + ": column " + name + " row " + std::to_string(i + 1) + " = " + format_value(v);
}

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
      throw std::invalid_argument(cell(t, name, i, col[i]) + " is out of range: must be " + range);
}

// |v| <= limit for every row (limit from the tumbler's size, so a message says where it comes from).
void require_within(const DriftTable& t, const std::vector<double>& col, const char* name, double limit,
                    const std::string& limit_text, const std::string& unit, const std::string& why) {
  for (size_t i = 0; i < col.size(); ++i)
    if (!(std::fabs(col[i]) <= limit))
      throw std::invalid_argument(cell(t, name, i, col[i]) + " " + unit + " is out of range: " + limit_text + " = " +
                                  format_value(limit) + " " + unit + " " + why);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  const auto e = s.find_last_not_of(" \t\r\"");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// A field as shown in a message: control bytes (a NUL, an escape) as \xNN, so they are seen.
std::string printable(const std::string& s) {
  std::string out;
  for (const unsigned char ch : s) {
    if (ch >= 0x20 && ch != 0x7f) {
      out += static_cast<char>(ch);
      continue;
    }
    char b[8];
    std::snprintf(b, sizeof b, "\\x%02x", ch);
    out += b;
  }
  return out;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}


}  // namespace

void validate(const DriftTable& t) {
  if (t.x_m.size() < 2)
    throw std::invalid_argument(where(t) + ": needs at least 2 rows, has " +
                                std::to_string(t.x_m.size()));
  validate_rows(t);
  // Rows closer than a nanometre would make the splines' slopes overflow (no table has them).
  for (size_t i = 1; i < t.x_m.size(); ++i)
    if (!(t.x_m[i] - t.x_m[i - 1] >= kMinRowSpacing))
      throw std::invalid_argument(cell(t, "x_m", i, t.x_m[i]) +
                                  " is out of range: x_m must increase from row to row, by at least 1e-09 m "
                                  "(previous row " + format_value(t.x_m[i - 1]) + ")");
  // A half table is mirrored about x = 0: its first row is 0 itself, or its mirror image is a row away.
  if (t.x_m.front() > 0.0 && t.x_m.front() < 0.5 * kMinRowSpacing)
    throw std::invalid_argument(cell(t, "x_m", 0, t.x_m.front()) +
                                " is out of range: a table with x_m >= 0 (one half, mirrored) must start at 0 "
                                "or at least 5e-10 m from it");
}

void validate_rows(const DriftTable& t) {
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
  auto period = [](double v) { return v > 0.0 && v <= kMaxPassPeriod; };
  require_each(t, t.x_m, "x_m", +finite, "finite");
  require_each(t, t.mean_dx_small_m, "mean_dx_small_m", +finite, "finite");
  require_each(t, t.mean_dx_large_m, "mean_dx_large_m", +finite, "finite");
  require_each(t, t.var_dx_small_m2, "var_dx_small_m2", +non_negative, "finite and >= 0");
  require_each(t, t.var_dx_large_m2, "var_dx_large_m2", +non_negative, "finite and >= 0");
  // A pass longer than the longest run (run.duration_s <= 1e6 s) cannot have been measured.
  require_each(t, t.pass_period_small_s, "pass_period_small_s", +period, "in (0, 1e+06] s");
  require_each(t, t.pass_period_large_s, "pass_period_large_s", +period, "in (0, 1e+06] s");
  // Counts of passes: whole numbers, and below 2^53, where doubles still count exactly.
  auto count = [](double v) { return v >= 0.0 && v <= 9007199254740992.0 && v == std::floor(v); };
  require_each(t, t.n_small, "n_small", +count, "a whole number in [0, 2^53]");
  require_each(t, t.n_large, "n_large", +count, "a whole number in [0, 2^53]");
}

DriftTable read_drift_csv(const std::string& path) { return parse_drift_csv(read_table_text(path), path); }

std::string read_table_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open drift table " + path);
  // Reading stops after kMaxCsvBytes: /dev/zero or an endless pipe is refused, not read into memory.
  std::string text(kMaxCsvBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw std::runtime_error("error while reading drift table " + path);
  if (static_cast<size_t>(in.gcount()) > kMaxCsvBytes)
    throw std::invalid_argument(path + ": longer than 8 MiB: not a drift table (a DEM run's has tens of rows)");
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

namespace {
DriftTable parse_columns(const std::string& csv_text, const std::string& path);
}  // namespace

DriftTable parse_drift_csv(const std::string& csv_text, const std::string& path) {
  DriftTable t = parse_columns(csv_text, path);
  validate(t);
  return t;
}

DriftTable parse_drift_rows(const std::string& csv_text, const std::string& path) {
  DriftTable t = parse_columns(csv_text, path);
  validate_rows(t);
  return t;
}

namespace {
DriftTable parse_columns(const std::string& csv_text, const std::string& path) {
  std::istringstream in(csv_text);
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
  std::vector<int> lines;
  int row = 1, data_rows = 0;
  while (std::getline(in, line)) {
    ++row;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto cells = split_csv(line);
    if (cells.size() != header.size())
      throw std::invalid_argument(path + ":" + std::to_string(row) + ": row " + std::to_string(data_rows + 1) +
                                  " has " + std::to_string(cells.size()) + " fields, the header has " +
                                  std::to_string(header.size()));
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string at = path + ":" + std::to_string(row) + ": column " + header[i] + " row " +
                             std::to_string(data_rows + 1) + " = '" + printable(cells[i]) + "'";
      if (!plain_decimal(cells[i]))
        throw std::invalid_argument(at + " is not a plain decimal number (digits with an optional '.' and "
                                         "exponent, such as -1.5e-05; no hexadecimal, inf, nan or blank)");
      const double v = std::strtod(cells[i].c_str(), nullptr);
      if (!std::isfinite(v))
        throw std::invalid_argument(at + " is out of range: beyond the largest double (about 1.8e308)");
      cols[header[i]].push_back(v);
    }
    lines.push_back(row);
    ++data_rows;
  }
  DriftTable t;
  t.origin = path;
  t.lines = std::move(lines);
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
  return t;
}
}  // namespace

bool is_hdf5_path(const std::string& path) {
  auto ends_with = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return ends_with(".h5") || ends_with(".hdf5");
}

DriftTable read_drift_table(const std::string& path, const std::string& group) {
  return is_hdf5_path(path) ? read_drift_hdf5(path, group) : read_drift_csv(path);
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
  const double r = bed.radius, d = 2.0 * r;
  require_within(t, t.x_m, "x_m", r, "|x_m| must be <= the radius", "m", "(x_m is in metres)");
  const std::string drift = "(one pass cannot carry a particle further than the tumbler's diameter)";
  require_within(t, t.mean_dx_small_m, "mean_dx_small_m", d, "|mean_dx_small_m| must be <= the diameter 2R", "m", drift);
  require_within(t, t.mean_dx_large_m, "mean_dx_large_m", d, "|mean_dx_large_m| must be <= the diameter 2R", "m", drift);
  const std::string spread = "(an rms spread per pass beyond the tumbler's diameter)";
  require_within(t, t.var_dx_small_m2, "var_dx_small_m2", d * d, "var_dx_small_m2 must be in [0, (2R)^2]", "m^2",
                 spread);
  require_within(t, t.var_dx_large_m2, "var_dx_large_m2", d * d, "var_dx_large_m2 must be in [0, (2R)^2]", "m^2",
                 spread);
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
  auto mu_s = std::make_shared<gsl::Spline>(t.x_m, t.mean_dx_small_m);
  auto mu_l = std::make_shared<gsl::Spline>(t.x_m, t.mean_dx_large_m);
  auto var_s = std::make_shared<gsl::Spline>(t.x_m, t.var_dx_small_m2);
  auto var_l = std::make_shared<gsl::Spline>(t.x_m, t.var_dx_large_m2);
  auto per_s = std::make_shared<gsl::Spline>(t.x_m, t.pass_period_small_s);
  auto per_l = std::make_shared<gsl::Spline>(t.x_m, t.pass_period_large_s);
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
