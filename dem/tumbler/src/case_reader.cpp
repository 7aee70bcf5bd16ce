// Validating TOML table reader for case files (see case_reader.hpp).
#include "case_reader.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace dem::case_detail {

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::text() const {
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + number_text(lo);
  return std::string("in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) +
         (hi_open ? ")" : "]");
}

void Diagnostics::add(const toml::node* where, const std::string& message) {
  std::string prefix = source_;
  if (const auto g = given_.find(where); where && g != given_.end()) prefix = g->second;
  else if (where && where->source().begin.line > 0)
    prefix += ":" + std::to_string(where->source().begin.line);
  messages_.push_back(prefix + ": " + message);
}

std::string Diagnostics::text() const {
  std::string out;
  for (const auto& m : messages_) out += (out.empty() ? "" : "\n") + m;
  return out;
}

std::string value_text(const toml::node& n) {
  if (n.is_floating_point()) return number_text(n.as_floating_point()->get());
  if (n.is_integer()) return std::to_string(n.as_integer()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (n.is_string()) return "\"" + n.as_string()->get() + "\"";
  if (n.is_table()) return "{table}";
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

namespace {
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::floating_point: return "float";
    case toml::node_type::integer: return "integer";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::string: return "string";
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    default: return "date/time";
  }
}
}  // namespace

TableReader::TableReader(Diagnostics& diag, const toml::table* table, std::string path, bool broken)
    : diag_(diag), table_(table), path_(std::move(path)), broken_(broken) {}

bool TableReader::has(const std::string& key) const { return node(key) != nullptr; }

const toml::node* TableReader::node(const std::string& key) const {
  return table_ ? table_->get(key) : nullptr;
}

const toml::node* TableReader::take(const std::string& key, bool required,
                                    const std::string& expected) {
  known_.insert(key);
  const toml::node* n = node(key);
  if (!n && required && !broken_)
    diag_.add(table_, dotted(key) + ": missing; required: " + expected);
  return n;
}

double TableReader::number(const std::string& key, const Range& r, double fallback) {
  const std::string expected = "a number " + r.text();
  const toml::node* n = take(key, true, expected);
  if (!n) return fallback;
  double v;
  if (n->is_floating_point()) {
    v = n->as_floating_point()->get();
  } else if (n->is_integer()) {
    v = static_cast<double>(n->as_integer()->get());
  } else {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected " + expected);
    return fallback;
  }
  if (!r.contains(v)) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": must be " + r.text());
    return fallback;
  }
  return v;
}

std::optional<double> TableReader::optional_number(const std::string& key, const Range& r) {
  if (!has(key)) {
    known_.insert(key);
    return std::nullopt;
  }
  return number(key, r);
}

std::int64_t TableReader::integer(const std::string& key, std::int64_t lo, std::int64_t hi,
                                  std::optional<std::int64_t> default_value) {
  const std::string range = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const std::string expected = "an integer " + range;
  const toml::node* n = take(key, !default_value, expected);
  if (!n) return default_value.value_or(lo);
  if (!n->is_integer()) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected " + expected);
    return default_value.value_or(lo);
  }
  const std::int64_t v = n->as_integer()->get();
  if (v < lo || v > hi) {
    diag_.add(n, dotted(key) + " = " + std::to_string(v) + ": must be " + range);
    return default_value.value_or(lo);
  }
  return v;
}

bool TableReader::boolean(const std::string& key, std::optional<bool> default_value) {
  const toml::node* n = take(key, !default_value, "true or false");
  if (!n) return default_value.value_or(false);
  if (!n->is_boolean()) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected true or false");
    return default_value.value_or(false);
  }
  return n->as_boolean()->get();
}

std::size_t TableReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                std::optional<std::size_t> default_value) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  const toml::node* n = take(key, !default_value, "one of " + list);
  if (!n) return default_value.value_or(0);
  if (!n->is_string()) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected one of " + list);
    return default_value.value_or(0);
  }
  const std::string& s = n->as_string()->get();
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (s == choices[i]) return i;
  diag_.add(n, dotted(key) + " = " + value_text(*n) + ": must be one of " + list);
  return default_value.value_or(0);
}

std::string TableReader::string(const std::string& key) {
  const toml::node* n = take(key, true, "a string");
  if (!n) return {};
  if (!n->is_string()) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected a string");
    return {};
  }
  return n->as_string()->get();
}

TableReader TableReader::sub(const std::string& key) {
  known_.insert(key);
  const toml::node* n = node(key);
  if (n && !n->is_table()) {
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": wrong type (" + type_name(*n) +
                     "); expected a table [" + dotted(key) + "]");
    return TableReader(diag_, nullptr, dotted(key), true);
  }
  return TableReader(diag_, n ? n->as_table() : nullptr, dotted(key), broken_);
}

void TableReader::refuse(const std::string& key, const std::string& why) {
  known_.insert(key);
  if (const toml::node* n = node(key))
    diag_.add(n, dotted(key) + " = " + value_text(*n) + ": " + why);
}

void TableReader::finish() {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (known_.count(key)) continue;
    std::string allowed;
    for (const auto& a : known_) allowed += (allowed.empty() ? "" : ", ") + a;
    diag_.add(&v, dotted(key) + " = " + value_text(v) + ": unknown key; allowed " +
                      (path_.empty() ? "tables" : "keys in [" + path_ + "]") + ": " + allowed);
  }
}

}  // namespace dem::case_detail
