#include "verify/report.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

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

namespace {
std::string json_escape(const std::string& s) {
  std::string r;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') r += '\\';
    if (ch == '\n') { r += "\\n"; continue; }
    r += ch;
  }
  return r;
}
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

void Report::print_json(std::ostream& out) const {
  out << "{\n  \"passed\": " << (checks_.size() - static_cast<size_t>(failures()))
      << ",\n  \"failed\": " << failures() << ",\n  \"checks\": [\n";
  for (size_t i = 0; i < checks_.size(); ++i) {
    const auto& c = checks_[i];
    out << "    {\"group\": \"" << json_escape(c.group) << "\", \"quantity\": \""
        << json_escape(c.quantity) << "\", \"measured\": " << json_number(c.measured)
        << ", \"reference\": " << json_number(c.reference) << ", \"error\": "
        << json_number(c.error) << ", \"relative\": " << (c.relative ? "true" : "false")
        << ", \"tolerance\": " << json_number(c.tolerance) << ", \"pass\": "
        << (c.passed() ? "true" : "false") << ", \"source\": \"" << json_escape(c.source)
        << "\"}" << (i + 1 < checks_.size() ? "," : "") << "\n";
  }
  out << "  ],\n  \"notes\": [";
  for (size_t i = 0; i < notes_.size(); ++i)
    out << (i ? ", " : "") << "\"" << json_escape(notes_[i]) << "\"";
  out << "]\n}\n";
}

}  // namespace verify
