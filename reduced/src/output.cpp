#include "reduced/output.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "h5/h5.hpp"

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

void write_prediction_hdf5(const std::string& path, const Prediction& p, const Bed& bed,
                           double large_fraction, const Attributes& extra) {
  const std::string tmp = path + ".partial";
  {
    const h5::Handle file = h5::create_file(tmp);
    const auto& tr = p.transient;
    {
      const h5::Handle series = h5::create_group(file.get(), "series");
      h5::write_fixed(series.get(), "time_s", tr.times);
      h5::write_fixed(series.get(), "index", tr.index);
    }
    {
      const h5::Handle prof = h5::create_group(file.get(), "profiles");
      h5::write_fixed(prof.get(), "x_m", p.x_centres);
      std::vector<double> rows;
      for (const auto& c : tr.profiles) rows.insert(rows.end(), c.begin(), c.end());
      if (!tr.profiles.empty())
        h5::write_matrix(prof.get(), "c", rows, tr.profiles.size(), p.x_centres.size());
      h5::write_fixed(prof.get(), "c_final", tr.final_state);
      h5::write_fixed(prof.get(), "c_steady_analytic", p.steady_analytic_on_cells);
    }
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
