#include "pipeline/run_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "dem/io/run_file.hpp"
#include "dem/tumbler/case.hpp"

namespace pipeline {

namespace {
bool is_hdf5(const std::string& path) {
  static const char signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::ifstream f(path, std::ios::binary);
  char head[8] = {};
  f.read(head, sizeof head);
  return f.gcount() == 8 && std::equal(head, head + 8, signature);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

std::optional<RunInputs> read_run_inputs(const std::string& path) {
  if (!is_hdf5(path)) return std::nullopt;
  std::string toml;
  try {
    toml = dem::read_attribute_string(path, "case_toml");
  } catch (const std::exception&) {
    return std::nullopt;  // an HDF5 drift table of one's own, not a run file
  }
  const dem::Case c = dem::parse_case(toml, path + " (case_toml)");
  RunInputs in;
  in.radius_m = c.radius;
  in.fill_requested = c.fill;
  in.large_fraction = c.large.volume_share;
  in.rpm = c.rpm;
  try {
    in.fill = dem::read_attribute_double(path, "achieved_fill");
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": no achieved_fill attribute (" + e.what() + "); give --fill");
  }
  return in;
}

ResolvedInput resolve_input(const std::string& option, bool given, double option_value,
                            const std::optional<double>& file_value, const std::string& file_key,
                            const std::string& file, bool override_file) {
  if (!file_value) return {option_value, given ? option : option + " default"};
  if (!given) return {*file_value, "run file (" + file_key + ")"};
  const bool same = std::fabs(option_value - *file_value) <= 1e-9 * std::fabs(*file_value);
  if (same) return {option_value, option + ", as the run file (" + file_key + ")"};
  if (!override_file)
    throw std::invalid_argument(option + " = " + num(option_value) + " disagrees with " + file + ": " + file_key +
                                " = " + num(*file_value) + "; drop " + option + " to use the run file's value, or add "
                                "--override to predict for " + num(option_value) + " anyway");
  return {option_value, option + ", overriding the run file's " + num(*file_value) + " (" + file_key + ")"};
}

}  // namespace pipeline
