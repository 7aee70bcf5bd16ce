#include "dem/tumbler/combine.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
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

// Keys that may differ between the seeds of one scene: the name (scripts give one per seed), the
// duration (a run may end when settled, or be extended: I(t) is combined over the shortest), what
// only costs time (threads, skin, re-sorts, checkpoints) and what is written beside I(t)
// (pictures, energy budget, upstream trajectories). run.seed is checked on its own: it must differ.
const char* const kMayDiffer[] = {"case.name",       "run.threads",          "contact.skin_mm",       "run.duration_s",
                                  "contact.resort_every", "output.checkpoint_wall_s", "output.pictures",
                                  "output.energy_budget", "output.upstream_trajectories"};

bool may_differ(const std::string& key) {
  return key == "run.seed" || std::find(std::begin(kMayDiffer), std::end(kMayDiffer), key) != std::end(kMayDiffer);
}

std::string may_differ_list() {
  std::string out;
  for (const char* k : kMayDiffer) out += (out.empty() ? "" : ", ") + std::string(k);
  return out;
}

// The same file given twice, also under another path (a link, "./", "../dir"): one sample twice
// would shrink the error bar.
void refuse_repeated_files(const std::vector<std::string>& files) {
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j) {
      std::error_code ec;
      if (std::filesystem::equivalent(files[i], files[j], ec))
        throw std::runtime_error("combine: " + files[j] + " is the same file as " + files[i] +
                                 (files[i] == files[j] ? "" : " (another path to it)") +
                                 ": give each run once");
    }
}

Case stored_case(const std::string& f) {
  return parse_case(read_attribute_string(f, "case_toml"), f + " (its stored case)");
}
}  // namespace

CombinedRuns combine_runs(const std::vector<std::string>& files) {
  if (files.empty()) throw std::invalid_argument("combine: no run files given");
  refuse_repeated_files(files);
  CombinedRuns out;
  std::vector<Case> cases;
  std::vector<std::vector<double>> index;
  for (const auto& f : files) {
    if (read_attribute_int(f, "complete") != 1)
      throw std::runtime_error(f + " is not a completed run (complete = 0)");
    const Case c = stored_case(f);
    for (const auto& d : case_differences(cases.empty() ? c : cases.front(), c))
      if (!may_differ(d.key))
        throw std::runtime_error("combine: " + f + " is a different case from " + files[0] + ": " + d.key +
                                    " = " + d.b + " in " + f + ", " + d.a + " in " + files[0] +
                                    " (only run.seed and what changes no physics may differ: " + may_differ_list() +
                                    ")");
    for (std::size_t k = 0; k < cases.size(); ++k)
      if (cases[k].seed == c.seed)
        throw std::runtime_error("combine: " + f + " and " + files[k] + " have the same run.seed = " +
                                    std::to_string(c.seed) +
                                    ": they are one sample, not two (combine runs of different seeds)");
    cases.push_back(c);
    const auto t = read_series(f, "time");
    const auto i = read_series(f, "segregation_index");
    if (t.empty() || i.size() != t.size())
      throw std::runtime_error("combine: " + f + " has " + std::to_string(t.size()) + " time samples and " +
                                  std::to_string(i.size()) + " of segregation_index: needs at least one of each, "
                                  "equally many");
    if (out.time.empty() || t.size() < out.time.size()) out.time = t;
    index.push_back(i);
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
