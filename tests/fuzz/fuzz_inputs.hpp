// The fuzz target: one input given to the input parsers (case files, drift-table CSV), which must
// either accept it or refuse it cleanly. A clean refusal is the parser's own exception type
// (dem::CaseError, std::invalid_argument) with a message that starts with the input's name; an
// accepted input must survive what follows it (a case round-trips through to_toml, a drift table
// interpolates to finite numbers). Anything else is an internal error: InternalError is thrown.
#pragma once

#include <stdexcept>
#include <string>

namespace fuzz {

struct InternalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The names the inputs get in messages (every refusal must start with its input's name).
inline constexpr const char* kCaseName = "fuzz.toml";
inline constexpr const char* kDriftName = "fuzz.csv";

struct Verdict {
  bool accepted = false;
  std::string message;  // the refusal, empty when accepted
};

Verdict check_case(const std::string& toml_text);
Verdict check_drift(const std::string& csv_text);
// `tumbler run --set assignment` on the case file at case_path.
Verdict check_override(const std::string& case_path, const std::string& assignment);

// Both parsers on the same bytes; returns 1 if the case parser accepted, + 2 if the drift reader
// did. Throws InternalError when either breaks its contract.
int check_one(const std::string& bytes);

}  // namespace fuzz
