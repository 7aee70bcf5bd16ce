#include "sweep/sweep_file.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace sweep {

namespace fs = std::filesystem;
using dem::CaseError;

namespace {

std::string where(const std::string& path, const toml::node& n) {
  return path + ":" + std::to_string(n.source().begin.line);
}

// A TOML value as the text `--set key=value` reads back to the same value.
std::string as_toml(const toml::node& n) {
  std::ostringstream o;
  n.visit([&](const auto& v) {
    if constexpr (toml::is_string<decltype(v)>) {
      o << toml::value<std::string>(v.get());
    } else if constexpr (toml::is_floating_point<decltype(v)>) {
      char b[32];  // the shortest text that reads back to the same double (0.3, not 0.29999999999999999)
      const auto r = std::to_chars(b, b + sizeof b, v.get());
      std::string t(b, r.ptr);
      if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stays a float in TOML
      o << t;
    } else {
      o << v;
    }
  });
  return o.str();
}

// A point's name may hold letters, digits, '.', '_' and '-' (it names files).
void check_name(const std::string& name, const std::string& origin) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-';
  });
  if (!ok) throw CaseError(origin + ": the point name '" + name + "' may hold only letters, digits, '.', '_' and '-'");
}

// Tables of toml++ are ordered by key; the file's order is the order of the source lines.
template <class Table>
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const Table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (const auto& [k, v] : t) out.emplace_back(std::string(k.str()), &v);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line;
  });
  return out;
}

void check_key(const std::string& origin, const std::string& axis, const std::string& key) {
  if (key.find('.') == std::string::npos)
    throw CaseError(origin + ": axes." + axis + ": '" + key + "' is not a case key: it names its section (e.g. \"tumbler.fill\")");
}

// A value's text for a label: strings as they are, anything else as TOML.
std::string plain(const toml::node& v) { return v.is_string() ? *v.value<std::string>() : as_toml(v); }

Axis read_axis(const std::string& path, const std::string& name, const toml::table& t) {
  Axis a;
  a.name = name;
  std::vector<std::string> first_values;  // the first key's, to name the points without labels
  auto grow = [&](std::size_t n, const toml::node& at, const std::string& what) {
    if (!a.settings.empty() && a.settings.size() != n)
      throw CaseError(where(path, at) + ": axes." + name + "." + what + " has " + std::to_string(n) + " values, the axis's other lists " +
                      std::to_string(a.settings.size()) + ": one per point of the axis");
    a.settings.resize(n);
  };
  for (const auto& [key, node] : in_file_order(t)) {
    const auto* arr = node->as_array();
    if (!arr || arr->empty())
      throw CaseError(where(path, *node) + ": axes." + name + "." + key + " must be a non-empty list");
    if (key == "labels") {
      for (const auto& v : *arr) a.labels.push_back(plain(v));
      continue;
    }
    grow(arr->size(), *node, key);
    for (std::size_t i = 0; i < arr->size(); ++i) {
      if (key == "values") {  // one table of case keys per point
        const auto* point = (*arr)[i].as_table();
        if (!point || point->empty())
          throw CaseError(where(path, (*arr)[i]) + ": axes." + name + ".values[" + std::to_string(i) +
                          "] must be a table of case keys, e.g. { \"tumbler.wall\" = \"rough\" }");
        for (const auto& [k, v] : in_file_order(*point)) {
          check_key(where(path, *v), name, k);
          a.settings[i].push_back(k + "=" + as_toml(*v));
          if (i == first_values.size() && a.settings[i].size() == 1) first_values.push_back(plain(*v));
        }
      } else {
        check_key(where(path, *node), name, key);
        a.settings[i].push_back(key + "=" + as_toml((*arr)[i]));
        if (i == first_values.size()) first_values.push_back(plain((*arr)[i]));
      }
    }
  }
  if (a.settings.empty()) throw CaseError(path + ": axes." + name + " sets no case key");
  if (a.labels.empty()) a.labels = first_values;
  if (a.labels.size() != a.settings.size())
    throw CaseError(path + ": axes." + name + ".labels has " + std::to_string(a.labels.size()) + " names for " +
                    std::to_string(a.settings.size()) + " points");
  return a;
}

}  // namespace

SweepSpec read_sweep_file(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw CaseError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  SweepSpec s;
  s.path = path;
  const auto* sw = root["sweep"].as_table();
  if (!sw) throw CaseError(path + ": no [sweep] table (base, name, seeds)");
  for (const auto& [k, v] : *sw)
    if (k != "base" && k != "name" && k != "seeds" && k != "until_settled")
      throw CaseError(where(path, v) + ": sweep." + std::string(k.str()) + " is not a sweep key (base, name, seeds, until_settled)");
  const auto base = (*sw)["base"].value<std::string>();
  if (!base) throw CaseError(path + ": sweep.base (the base case file) is missing");
  s.base = (fs::path(path).parent_path() / *base).lexically_normal().string();
  s.name_template = (*sw)["name"].value_or(std::string("{sweep}"));
  if (const auto* seeds = (*sw)["seeds"].as_array()) {
    for (const auto& v : *seeds) {
      const auto seed = v.value<std::int64_t>();
      if (!seed || *seed < 1) throw CaseError(where(path, v) + ": sweep.seeds: each seed must be an integer >= 1");
      s.seeds.push_back(static_cast<std::uint64_t>(*seed));
    }
  }
  if (s.seeds.empty()) s.seeds = {1};
  if (std::set<std::uint64_t>(s.seeds.begin(), s.seeds.end()).size() != s.seeds.size())
    throw CaseError(path + ": sweep.seeds lists a seed twice");
  s.until_settled = (*sw)["until_settled"].value_or(true);
  if (const auto* axes = root["axes"].as_table())
    for (const auto& [name, node] : in_file_order(*axes)) {
      const auto* t = node->as_table();
      if (!t) throw CaseError(where(path, *node) + ": axes." + name + " must be a table of case keys and their values");
      s.axes.push_back(read_axis(path, name, *t));
    }
  for (const auto& [k, v] : root)
    if (k != "sweep" && k != "axes") throw CaseError(where(path, v) + ": [" + std::string(k.str()) + "] is not part of a sweep file ([sweep], [axes.NAME])");
  return s;
}

std::vector<Point> expand(const SweepSpec& spec) {
  std::size_t combinations = 1;
  for (const auto& a : spec.axes) combinations *= a.labels.size();
  std::vector<Point> points;
  std::set<std::string> names;
  for (std::size_t c = 0; c < combinations; ++c) {
    // Mixed radix: the last axis varies fastest.
    std::vector<std::size_t> at(spec.axes.size());
    for (std::size_t k = spec.axes.size(), rest = c; k-- > 0;) {
      at[k] = rest % spec.axes[k].labels.size();
      rest /= spec.axes[k].labels.size();
    }
    for (const std::uint64_t seed : spec.seeds) {
      Point p;
      p.index = points.size();
      p.at = at;
      p.seed = seed;
      std::string name = spec.name_template;
      auto substitute = [&](const std::string& field, const std::string& value) {
        for (std::size_t pos; (pos = name.find("{" + field + "}")) != std::string::npos;) name.replace(pos, field.size() + 2, value);
      };
      for (std::size_t k = 0; k < spec.axes.size(); ++k) {
        const Axis& a = spec.axes[k];
        p.labels.push_back(a.labels[at[k]]);
        substitute(a.name, a.labels[at[k]]);
        p.overrides.insert(p.overrides.end(), a.settings[at[k]].begin(), a.settings[at[k]].end());
      }
      substitute("seed", std::to_string(seed));
      substitute("sweep", fs::path(spec.path).parent_path().filename().string());
      check_name(name, spec.path);
      if (!names.insert(name).second)
        throw CaseError(spec.path + ": two points are named '" + name + "': put every axis and {seed} in sweep.name");
      p.name = name;
      p.overrides.push_back("run.seed=" + std::to_string(seed));
      p.overrides.push_back("case.name=\"" + name + "\"");
      try {
        p.resolved = dem::load_case(spec.base, p.overrides);
      } catch (const CaseError& e) {
        throw CaseError(spec.path + ": point " + name + ": " + e.what());
      }
      points.push_back(std::move(p));
    }
  }
  return points;
}

}  // namespace sweep
