// Validating reader over one TOML table, used by case_file.cpp. Every access records the key as
// known, checks type and range, and records an error naming the dotted key, the value and the
// allowed range; `finish` reports the keys nobody asked for. Errors are collected so a user sees
// every mistake of a case file at once.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dem::case_detail {

// Shortest text that reads back to the same double (std::to_chars).
std::string number_text(double v);

// An interval of allowed values; open or closed at each end, hi may be +infinity.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string text() const;  // "in (0, 0.95]", ">= 5", "> 0"
};
inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
inline Range closed_open(double lo, double hi) { return {lo, hi, false, true}; }
inline Range open(double lo, double hi) { return {lo, hi, true, true}; }
inline Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, true}; }
inline Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, true}; }

// The error list of one parse, with the source name for "file:line: " prefixes.
// Keys given on the command line (`--set`) are named by their --set, not by a line of the file.
using GivenOnCommandLine = std::map<const toml::node*, std::string>;
class Diagnostics {
 public:
  explicit Diagnostics(std::string source, GivenOnCommandLine given = {})
      : source_(std::move(source)), given_(std::move(given)) {}
  void add(const toml::node* where, const std::string& message);
  bool empty() const { return messages_.empty(); }
  std::string text() const;  // one message per line
 private:
  std::string source_;
  GivenOnCommandLine given_;
  std::vector<std::string> messages_;
};

// The value of a node as the user wrote it ("1.3", "\"rough\"", "true", "{table}").
std::string value_text(const toml::node& n);

class TableReader {
 public:
  // `table` may be null (table absent: every required key is reported missing); `broken`
  // suppresses missing-key reports when the table itself was already reported.
  TableReader(Diagnostics& diag, const toml::table* table, std::string path, bool broken = false);

  double number(const std::string& key, const Range& r, double fallback = 0.0);
  std::optional<double> optional_number(const std::string& key, const Range& r);
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi,
                       std::optional<std::int64_t> default_value = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> default_value);
  // One of `choices`; returns the index of the choice (0 on error).
  std::size_t choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::size_t> default_value = std::nullopt);
  std::string string(const std::string& key);
  TableReader sub(const std::string& key);

  // Reports a key that is present although it must not be (e.g. d_w for a smooth wall).
  void refuse(const std::string& key, const std::string& why);
  // Marks a key as known without judging it.
  void skip(const std::string& key) { known_.insert(key); }
  bool has(const std::string& key) const;
  const toml::node* node(const std::string& key) const;

  // Reports every key of the table that no accessor asked for.
  void finish();

  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  Diagnostics& diagnostics() { return diag_; }

 private:
  const toml::node* take(const std::string& key, bool required, const std::string& expected);
  Diagnostics& diag_;
  const toml::table* table_;
  std::string path_;
  bool broken_;
  std::set<std::string> known_;
};

}  // namespace dem::case_detail
