#include "pipeline/agreement_settings.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dem/analysis/drift.hpp"
#include "dem/tumbler/run.hpp"

namespace pipeline {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

class Reader {
 public:
  Reader(const toml::table& root, std::string file) : root_(root), file_(std::move(file)) {}
  double number(const std::string& table, const std::string& key, double lo, double hi, bool open_lo = false) {
    const std::string where = file_ + ": [" + table + "] " + key;
    const auto* t = root_[table].as_table();
    if (!t) throw std::invalid_argument(file_ + ": table [" + table + "] is missing");
    const toml::node* n = t->get(key);
    if (!n) throw std::invalid_argument(where + " is missing (allowed " + range(lo, hi, open_lo) + ")");
    std::optional<double> v = n->value<double>();
    if (!v || !(n->is_floating_point() || n->is_integer()))
      throw std::invalid_argument(where + " must be a number (allowed " + range(lo, hi, open_lo) + ")");
    if (!std::isfinite(*v) || *v > hi || *v < lo || (open_lo && *v == lo))
      throw std::invalid_argument(where + " = " + num(*v) + " is out of range: allowed " + range(lo, hi, open_lo));
    return *v;
  }
  std::string text(const std::string& table, const std::string& key, std::initializer_list<const char*> allowed) {
    const std::string where = file_ + ": [" + table + "] " + key;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string("\"") + a + "\"";
    const auto* t = root_[table].as_table();
    if (!t) throw std::invalid_argument(file_ + ": table [" + table + "] is missing");
    const toml::node* n = t->get(key);
    if (!n || !n->is_string()) throw std::invalid_argument(where + " must be one of " + list);
    const std::string v = *n->value<std::string>();
    for (const char* a : allowed)
      if (v == a) return v;
    throw std::invalid_argument(where + " = \"" + v + "\" is not allowed: one of " + list);
  }

 // The skill test's baselines: exactly "persistence" and "constant", each once (both are always
  // computed; the key states them in the file so that the file says what the verdict means).
  void both_baselines(const std::string& table, const std::string& key) {
    const std::string where = file_ + ": [" + table + "] " + key;
    const auto* t = root_[table].as_table();
    if (!t) throw std::invalid_argument(file_ + ": table [" + table + "] is missing");
    const toml::array* a = t->get_as<toml::array>(key);
    const std::string need = " must be [\"persistence\", \"constant\"]";
    if (!a || a->size() != 2) throw std::invalid_argument(where + need);
    bool persistence = false, constant = false;
    for (const auto& n : *a) {
      const auto v = n.value<std::string>();
      if (!v || !n.is_string()) throw std::invalid_argument(where + need);
      persistence = persistence || *v == "persistence";
      constant = constant || *v == "constant";
    }
    if (!persistence || !constant) throw std::invalid_argument(where + need);
  }

 private:
  static std::string range(double lo, double hi, bool open_lo) {
    return std::string(open_lo ? "(" : "[") + num(lo) + ", " + num(hi) + "]";
  }
  const toml::table& root_;
  std::string file_;
};

void must_equal(const std::string& file, const std::string& key, double v, double dem_value) {
  if (v != dem_value)
    throw std::invalid_argument(file + ": " + key + " = " + num(v) + " differs from the DEM's fixed value " +
                                num(dem_value) + " (dem/analysis drift.hpp, dem/tumbler run.hpp): the runs record that value");
}

}  // namespace

AgreementSettings read_agreement_settings(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ": " << e.description() << " (line " << e.source().begin.line << ")";
    throw std::invalid_argument(s.str());
  }
  Reader r(root, path);
  AgreementSettings s;
  s.source = path;
  s.early_from_s = r.number("windows", "early_from_s", 0, 1e4);
  s.early_to_s = r.number("windows", "early_to_s", 0, 1e4);
  s.late_from_turns = r.number("windows", "late_from_turns", 0, 1e3);
  must_equal(path, "[windows] early_from_s", s.early_from_s, dem::kEarlyWindowFrom);
  must_equal(path, "[windows] early_to_s", s.early_to_s, dem::kEarlyWindowTo);
  must_equal(path, "[windows] late_from_turns", s.late_from_turns, dem::kLateWindowTurns);
  s.min_count = static_cast<int>(r.number("drift", "min_count", 2, 1e6));
  must_equal(path, "[drift] min_count", s.min_count, 5);  // PassTracker::table's default, used by run_case
  s.se_target_m = r.number("drift", "se_target_m", 0, 0.01, true);
  s.cells = static_cast<int>(r.number("reduced", "cells", 10, 5000));
  s.rel_tol = r.number("reduced", "rel_tol", 1e-12, 1e-2);
  s.abs_tol = r.number("reduced", "abs_tol", 1e-15, 1e-2);
  s.achieved_fill = r.text("reduced", "fill", {"achieved", "case"}) == "achieved";
  s.settled_window_s = r.number("dem", "settled_window_s", 0, 1e4, true);
  must_equal(path, "[dem] settled_window_s", s.settled_window_s, dem::kSettledWindow);
  s.pattern_threshold = r.number("dem", "pattern_threshold", 0, 1);
  must_equal(path, "[dem] pattern_threshold", s.pattern_threshold, dem::kPatternThreshold);
  s.t_half_smoothing_s = r.number("dem", "t_half_smoothing_s", 0, 100);
  s.max_time_s = r.number("dem", "max_time_s", 0, 1e5, true);
  s.uncertainty_samples = static_cast<int>(r.number("uncertainty", "samples", 2, 10000));
  s.uncertainty_seed = static_cast<int>(r.number("uncertainty", "seed", 0, 1e9));
  s.di_floor = r.number("agreement", "di_floor", 0, 1);
  s.di_share = r.number("agreement", "di_share", 0, 1);
  if (s.di_floor == 0 && s.di_share == 0)
    throw std::invalid_argument(path + ": [agreement] di_floor and di_share are both 0: no |dI| could agree");
  s.ratio_tolerance = r.number("agreement", "ratio_tolerance", 1, 100);
  r.both_baselines("skill", "baselines");
  s.persistence_average_s = r.number("skill", "persistence_average_s", 0, 100, true);
  s.max_time_share = r.number("skill", "max_time_share", 0, 1, true);
  return s;
}

std::string default_agreement_settings_path() { return TUMBLER_SOURCE_DIR "/docs/agreement-settings.toml"; }

}  // namespace pipeline
