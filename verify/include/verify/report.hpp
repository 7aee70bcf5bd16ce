// A verification report: rows of measured value against an analytic reference, each with its
// tolerance and the source of the reference. Printed as a table or JSON; a miss fails the run.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace verify {

struct Check {
  std::string group;      // e.g. "binary head-on"
  std::string quantity;   // e.g. "restitution e=0.87 d=2:4 worst over 32 phases"
  double measured = 0.0;
  double reference = 0.0;
  double error = 0.0;     // |measured - reference| (or relative, as `relative` says)
  double tolerance = 0.0; // written as a formula of dt/tc where it applies; see `source`
  bool relative = false;
  std::string source;     // where the reference comes from (equation, paper, derivation)
  bool passed() const { return error <= tolerance; }
};

class Report {
 public:
  // Adds a row; error = |measured - reference|, divided by |reference| when relative.
  void add(std::string group, std::string quantity, double measured, double reference,
           double tolerance, std::string source, bool relative = false);
  // Adds a row whose pass/fail is a boolean property (measured 1 = holds).
  void add_property(std::string group, std::string quantity, bool holds, std::string source);
  // Adds a free-form informational line shown under the table (not a pass/fail row).
  void note(std::string text);

  const std::vector<Check>& checks() const { return checks_; }
  const std::vector<std::string>& notes() const { return notes_; }
  int failures() const;
  void print_table(std::ostream& out) const;
  void print_json(std::ostream& out) const;
  void append(const Report& other);

 private:
  std::vector<Check> checks_;
  std::vector<std::string> notes_;
};

}  // namespace verify
