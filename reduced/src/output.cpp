#include "reduced/output.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "h5/h5.hpp"
#include "h5/vocabulary.hpp"

namespace reduced {

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

namespace {
// One profile group in the run files' layout: x, c_small = 1 - c_large, c_large, each described.
void write_profile(hid_t loc, const std::string& group, const std::string& vocabulary, const std::vector<double>& x,
                   const std::vector<double>& c_large) {
  const h5::Handle g = h5::create_group(loc, group);
  std::vector<double> c_small(c_large.size());
  for (std::size_t i = 0; i < c_large.size(); ++i) c_small[i] = 1.0 - c_large[i];
  h5::write_fixed(g.get(), "x", x);
  h5::write_fixed(g.get(), "c_small", c_small);
  h5::write_fixed(g.get(), "c_large", c_large);
  for (const char* n : {"x", "c_small", "c_large"}) h5::describe(g.get(), vocabulary, n);
}

std::string numbered(std::size_t k) {
  char name[24];
  std::snprintf(name, sizeof name, "%06zu", k);
  return name;
}
}  // namespace

void write_prediction_hdf5(const std::string& path, const Prediction& p, const Bed& bed,
                           double large_fraction, const Attributes& extra) {
  const std::string tmp = path + ".partial";
  {
    // The DEM run file's names for the same things (h5/vocabulary.hpp): /series/time and
    // /series/segregation_index; /profiles/NNNNNN/{x, c_small, c_large} with attribute time,
    // from t = 0 to the final state; /steady_analytic/{x, c_small, c_large}.
    const h5::Handle file = h5::create_file(tmp);
    const auto& tr = p.transient;
    {
      const h5::Handle series = h5::create_group(file.get(), "series");
      h5::write_fixed(series.get(), "time", tr.times);
      h5::write_fixed(series.get(), "segregation_index", tr.index);
      for (const char* n : {"time", "segregation_index"}) h5::describe(series.get(), "series", n);
    }
    {
      const h5::Handle prof = h5::create_group(file.get(), "profiles");
      // Without kept profiles (PredictionSettings::keep_profiles), the final state alone.
      const bool kept = !tr.profiles.empty();
      const std::size_t n = kept ? tr.profiles.size() : 1;
      for (std::size_t k = 0; k < n; ++k) {
        write_profile(prof.get(), numbered(k), "profiles", p.x_centres, kept ? tr.profiles[k] : tr.final_state);
        const h5::Handle g = h5::open_group(prof.get(), numbered(k));
        h5::write_attribute(g.get(), "time", kept ? tr.times[k] : tr.t_end);
      }
      h5::write_attribute(prof.get(), "count", static_cast<std::int64_t>(n));
    }
    if (!p.steady_analytic_on_cells.empty())
      write_profile(file.get(), "steady_analytic", "steady_analytic", p.x_centres, p.steady_analytic_on_cells);
    h5::write_attribute(file.get(), "pattern", to_string(p.pattern));
    h5::write_attribute(file.get(), "I_inf", p.index_final);
    h5::write_attribute(file.get(), "I_steady_analytic", p.index_steady_analytic);
    h5::write_attribute(file.get(), "I_max", p.index_max);
    h5::write_attribute(file.get(), "t_half_s", p.t_half);
    h5::write_attribute(file.get(), "bands", static_cast<double>(p.bands));
    h5::write_attribute(file.get(), "radius_m", bed.radius);
    h5::write_attribute(file.get(), "fill", bed.fill);
    h5::write_attribute(file.get(), "large_fraction", large_fraction);
    h5::write_attribute(file.get(), "max_rel_volume_error", tr.max_volume_error);
    h5::write_attribute(file.get(), "solver_stats", to_string(tr.stats));
    h5::write_attribute(file.get(), "steady_state_form", to_string(p.form));
    for (const auto& [k, v] : extra) h5::write_attribute(file.get(), k, v);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

}  // namespace reduced
