#include "verify/report.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

namespace verify {

void Report::add(std::string group, std::string quantity, double measured, double reference,
                 double tolerance, std::string source, bool relative) {
  double error = std::fabs(measured - reference);
  if (relative) error /= std::fabs(reference);
  if (std::isnan(error)) error = INFINITY;  // a NaN measurement must never pass
  checks_.push_back({std::move(group), std::move(quantity), measured, reference, error, tolerance,
                     relative, std::move(source)});
}

void Report::add_property(std::string group, std::string quantity, bool holds, std::string source) {
  checks_.push_back({std::move(group), std::move(quantity), holds ? 1.0 : 0.0, 1.0,
                     holds ? 0.0 : 1.0, 0.0, false, std::move(source)});
}

void Report::note(std::string text) { notes_.push_back(std::move(text)); }

int Report::failures() const {
  int n = 0;
  for (const auto& c : checks_) n += c.passed() ? 0 : 1;
  return n;
}

void Report::append(const Report& other) {
  checks_.insert(checks_.end(), other.checks_.begin(), other.checks_.end());
  notes_.insert(notes_.end(), other.notes_.begin(), other.notes_.end());
}

void Report::print_table(std::ostream& out) const {
  char line[512];
  std::string group;
  for (const auto& c : checks_) {
    if (c.group != group) {
      group = c.group;
      out << "\n== " << group << " ==\n";
      std::snprintf(line, sizeof line, "%-58s %14s %14s %10s %10s  %-4s  %s\n", "quantity",
                    "measured", "reference", "error", "tolerance", "", "reference from");
      out << line;
    }
    std::snprintf(line, sizeof line, "%-58s %14.7g %14.7g %10.3g%s %10.3g  %-4s  %s\n",
                  c.quantity.c_str(), c.measured, c.reference, c.error, c.relative ? "r" : " ",
                  c.tolerance, c.passed() ? "pass" : "FAIL", c.source.c_str());
    out << line;
  }
  for (const auto& n : notes_) out << n << "\n";
  out << "\n" << (checks_.size() - static_cast<size_t>(failures())) << " passed, " << failures()
      << " failed\n";
}

void Report::print_json(std::ostream& out) const {
  nlohmann::ordered_json j;
  j["passed"] = checks_.size() - static_cast<size_t>(failures());
  j["failed"] = failures();
  auto& checks = j["checks"] = nlohmann::ordered_json::array();
  for (const auto& c : checks_)
    checks.push_back({{"group", c.group},         {"quantity", c.quantity}, {"measured", c.measured},
                      {"reference", c.reference}, {"error", c.error},       {"relative", c.relative},
                      {"tolerance", c.tolerance}, {"pass", c.passed()},     {"source", c.source}});
  j["notes"] = notes_;
  out << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
}

}  // namespace verify
