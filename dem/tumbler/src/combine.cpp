#include "dem/tumbler/combine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem/tumbler/case.hpp"
#include "dem/io/run_file.hpp"

namespace dem {

namespace {
// Mean and standard error of the mean.
std::pair<double, double> mean_se(const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  double m = 0, s = 0;
  for (double x : v) m += x / n;
  for (double x : v) s += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(s / (n - 1) / n) : NAN};
}
}  // namespace

CombinedRuns combine_runs(const std::vector<std::string>& files) {
  if (files.empty()) throw std::invalid_argument("combine: no run files given");
  CombinedRuns out;
  const Case first = parse_case(read_attribute_string(files[0], "case_toml"));
  std::vector<std::vector<double>> index;
  for (const auto& f : files) {
    if (read_attribute_int(f, "complete") != 1)
      throw std::runtime_error(f + " is not a completed run (complete = 0)");
    Case c = parse_case(read_attribute_string(f, "case_toml"));
    // Seeds of one scene: the seed may differ, and what changes no physics (the name, which
    // scripts give per seed, the thread count, the skin).
    c.seed = first.seed;
    c.name = first.name;
    c.threads = first.threads;
    c.skin = first.skin;
    if (!same_case(c, first))
      throw std::runtime_error(f + " is a different case from " + files[0] +
                               " (more than the seed, name, threads or skin differs)");
    const auto t = read_series(f, "time");
    if (out.time.empty() || t.size() < out.time.size()) out.time = t;
    index.push_back(read_series(f, "segregation_index"));
    out.i_inf.push_back(read_attribute_double(f, "I_inf"));
  }
  out.runs = files.size();
  for (std::size_t k = 0; k < out.time.size(); ++k) {
    std::vector<double> at;
    for (const auto& s : index) at.push_back(s[k]);
    const auto [m, se] = mean_se(at);
    out.mean_index.push_back(m);
    out.standard_error.push_back(se);
  }
  std::tie(out.i_inf_mean, out.i_inf_error) = mean_se(out.i_inf);
  return out;
}

}  // namespace dem
