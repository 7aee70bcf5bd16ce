// The checks behind every fuzz input (fuzz_inputs.hpp): parsers run, exceptions sorted.
#include "fuzz_inputs.hpp"

#include <cmath>
#include <exception>
#include <typeinfo>

#include "dem/tumbler/case.hpp"
#include "reduced/drift_table.hpp"
#include "reduced/geometry.hpp"

namespace fuzz {

namespace {
bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// A refusal must name its input first ("fuzz.toml:12: ...", "--set run.seed=x: ...").
Verdict refused(const std::string& what, const std::string& message, const std::string& name,
                const std::string& alt_name = "") {
  if (message.empty() || !(starts_with(message, name) || (!alt_name.empty() && starts_with(message, alt_name))))
    throw InternalError(what + ": refusal does not start with '" + name + "': " + message);
  return {false, message};
}

[[noreturn]] void unexpected(const std::string& what, const std::exception& e) {
  throw InternalError(what + ": unexpected exception " + typeid(e).name() + ": " + e.what());
}

// An accepted case must read back to itself (to_toml is what every run file stores).
void require_round_trip(const dem::Case& c, const std::string& what) {
  dem::Case back;
  try {
    back = dem::parse_case(dem::to_toml(c), "round-trip");
  } catch (const std::exception& e) {
    throw InternalError(what + ": accepted case does not read back from to_toml: " + e.what());
  }
  if (!dem::same_case(c, back)) throw InternalError(what + ": accepted case reads back as another case");
}
}  // namespace

Verdict check_case(const std::string& toml_text) {
  try {
    require_round_trip(dem::parse_case(toml_text, kCaseName), "case parser");
    return {true, {}};
  } catch (const InternalError&) {
    throw;
  } catch (const dem::CaseError& e) {
    return refused("case parser", e.what(), kCaseName);
  } catch (const std::exception& e) {
    unexpected("case parser", e);
  } catch (...) {
    throw InternalError("case parser: an exception not derived from std::exception");
  }
}

Verdict check_override(const std::string& case_path, const std::string& assignment) {
  try {
    require_round_trip(dem::load_case(case_path, {assignment}), "--set " + assignment);
    return {true, {}};
  } catch (const InternalError&) {
    throw;
  } catch (const dem::CaseError& e) {
    return refused("--set " + assignment, e.what(), case_path, "--set ");
  } catch (const std::exception& e) {
    unexpected("--set " + assignment, e);
  } catch (...) {
    throw InternalError("--set " + assignment + ": an exception not derived from std::exception");
  }
}

Verdict check_drift(const std::string& csv_text) {
  reduced::DriftTable t;
  try {
    t = reduced::parse_drift_csv(csv_text, kDriftName);
    // What `tumbler predict` does next: the table must fit a tumbler (R = 7 cm, the default).
    reduced::check_fits(t, reduced::make_bed(0.07, 0.3));
  } catch (const std::invalid_argument& e) {
    return refused("drift reader", e.what(), kDriftName);
  } catch (const std::exception& e) {
    unexpected("drift reader", e);
  } catch (...) {
    throw InternalError("drift reader: an exception not derived from std::exception");
  }
  try {
    const auto passes = reduced::interpolated_passes(t);
    for (double x : {-0.07, -0.03, 0.0, 0.011, 0.07, t.x_m.front(), t.x_m.back()}) {
      const auto p = passes(x);
      for (double v : {p.mean_small, p.mean_large, p.var_small, p.var_large, p.period_small, p.period_large})
        if (!std::isfinite(v))
          throw InternalError("drift reader: accepted table interpolates to a non-finite value at x = " +
                              std::to_string(x));
    }
  } catch (const InternalError&) {
    throw;
  } catch (const std::exception& e) {
    unexpected("interpolation of an accepted drift table", e);
  }
  return {true, {}};
}

int check_one(const std::string& bytes) {
  return (check_case(bytes).accepted ? 1 : 0) + (check_drift(bytes).accepted ? 2 : 0);
}

}  // namespace fuzz
