// Case files: TOML → dem::Case with every key validated, and dem::Case → TOML (round trip).
// The keys, units, ranges and defaults are tabulated in docs/case-files.md; keep the two in step.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "case_reader.hpp"
#include "dem/tumbler/case.hpp"

namespace dem {

using case_detail::above;
using case_detail::at_least;
using case_detail::closed;
using case_detail::closed_open;
using case_detail::Diagnostics;
using case_detail::GivenOnCommandLine;
using case_detail::number_text;
using case_detail::open;
using case_detail::open_closed;
using case_detail::TableReader;

namespace {

// Keys in mm are converted by division, the correctly rounded operation, so "d_mm = 2" gives
// exactly the double 0.002.
double from_mm(double mm) { return mm / 1000.0; }

// The mm value whose from_mm is exactly `metres`: the nearest mm double, or an ulp-neighbour
// of it (needed because ×1000 and ÷1000 do not invert each other for every double). Every
// diameter parse_case produces is reachable; one set in code may not be, and gets the nearest.
double mm_value(double metres) {
  double mm = metres * 1000.0;
  for (int k = 0; k < 8 && from_mm(mm) != metres; ++k)
    mm = std::nextafter(mm, from_mm(mm) < metres ? INFINITY : -INFINITY);
  return from_mm(mm) == metres ? mm : metres * 1000.0;
}
std::string mm_text(double metres) { return number_text(mm_value(metres)); }

// TOML float text (an integral value needs ".0" to stay a float).
std::string float_text(double v) {
  std::string s = number_text(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// Derived numbers in messages (products of user values), without round-off noise.
std::string short_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

constexpr double kMaxLargeOverRadius = 0.25;  // largest particle ≤ R/4: a bed several layers deep
constexpr double kShareTolerance = 1e-9;

Species read_species(TableReader t, const std::string& name) {
  Species s;
  s.name = name;
  s.diameter = from_mm(t.number("d_mm", closed(0.1, 50.0), 1.0));
  s.polydispersity = t.number("polydispersity", closed_open(0.0, 0.5), 0.0);
  s.volume_share = t.number("volume_share", open(0.0, 1.0), 0.5);
  t.finish();
  return s;
}

void check_cross_keys(const Case& c, const toml::table& root, Diagnostics& diag) {
  const auto* small_node = root.at_path("particles.small.d_mm").node();
  const auto* large_node = root.at_path("particles.large.d_mm").node();
  if (!(c.small.diameter < c.large.diameter))
    diag.add(small_node, "particles.small.d_mm = " + mm_text(c.small.diameter) +
                             ": must be less than particles.large.d_mm = " +
                             mm_text(c.large.diameter));
  const double share_sum = c.small.volume_share + c.large.volume_share;
  if (std::abs(share_sum - 1.0) > kShareTolerance)
    diag.add(root.at_path("particles.large.volume_share").node(),
             "particles.small.volume_share + particles.large.volume_share = " +
                 number_text(c.small.volume_share) + " + " + number_text(c.large.volume_share) +
                 " = " + number_text(share_sum) + ": must equal 1 within 1e-9");
  const double largest = c.large.diameter * (1.0 + c.large.polydispersity);
  if (largest > kMaxLargeOverRadius * c.radius)
    diag.add(large_node, "particles.large.d_mm = " + mm_text(c.large.diameter) +
                             ": the largest particle, d (1 + polydispersity) = " +
                             short_text(largest * 1e3) +
                             " mm, must be at most tumbler.radius_m / 4 = " +
                             short_text(c.radius * kMaxLargeOverRadius * 1e3) + " mm");
  const double dt = c.dt();
  const std::pair<const char*, double> intervals[] = {
      {"series_interval_s", c.series_interval},
      {"profile_interval_s", c.profile_interval},
      {"snapshot_interval_s", c.snapshot_interval}};
  if (c.duration < dt)
    diag.add(root.at_path("run.duration_s").node(),
             "run.duration_s = " + number_text(c.duration) + ": must be at least the time step dt = "
             "contact.collision_time_s / contact.dt_ratio = " + short_text(dt) + " s");
  for (const auto& [key, value] : intervals)
    if (value < dt)
      diag.add(root.at_path(std::string("output.") + key).node(),
               std::string("output.") + key + " = " + number_text(value) +
                   ": must be at least the time step dt = contact.collision_time_s / "
                   "contact.dt_ratio = " + short_text(dt) + " s");
}

}  // namespace

namespace {
toml::table parse_toml(const std::string& toml_text, const std::string& source_name) {
  try {
    return toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw CaseError(os.str());
  }
}

// One `--set section.key=value`: the value is read as TOML (a number, true/false, "text"); a bare
// word that is not TOML is taken as a string (--set tumbler.wall=rough). It replaces or adds the
// key; every key is then validated as if the file had it, errors naming the --set.
const toml::node* apply_override(toml::table& root, const std::string& assignment) {
  const std::string source = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(source + ": expected section.key=value (e.g. --set tumbler.fill=0.4)");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> path;
  for (std::size_t a = 0, b; a <= key.size(); a = b + 1) {
    b = std::min(key.find('.', a), key.size());
    path.push_back(key.substr(a, b - a));
    if (path.back().empty()) throw CaseError(source + ": the key '" + key + "' has an empty part");
  }
  if (path.size() < 2) throw CaseError(source + ": the key '" + key + "' names no section (e.g. run.seed)");
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value, source);
  } catch (const toml::parse_error&) {
    std::string quoted;
    for (const char ch : value) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      quoted += ch;
    }
    try {
      parsed = toml::parse("value = \"" + quoted + "\"", source);
    } catch (const toml::parse_error& e) {
      throw CaseError(source + ": the value cannot be read as TOML: " + std::string(e.description()));
    }
  }
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (!t->contains(path[k])) t->insert(path[k], toml::table{});
    t = (*t)[path[k]].as_table();
    if (!t) throw CaseError(source + ": '" + path[k] + "' is a value, not a section");
  }
  t->insert_or_assign(path.back(), *parsed.get("value"));
  return t->get(path.back());
}
}  // namespace

// The body of parse_case, on a parsed table (load_case applies its overrides first).
Case parse_case_table(toml::table root, const std::string& source_name, GivenOnCommandLine given = {});

Case parse_case(const std::string& toml_text, const std::string& source_name) {
  return parse_case_table(parse_toml(toml_text, source_name), source_name);
}

Case parse_case_table(toml::table root, const std::string& source_name, GivenOnCommandLine given) {
  Diagnostics diag(source_name, std::move(given));
  TableReader top(diag, &root, "");
  Case c;

  {
    TableReader t = top.sub("case");
    c.name = t.string("name");
    if (t.has("name") && t.node("name")->is_string() && !valid_name(c.name))
      diag.add(t.node("name"), "case.name = \"" + c.name +
                                   "\": must be 1 to 64 characters from A-Z a-z 0-9 . _ -");
    t.finish();
  }
  {
    TableReader t = top.sub("tumbler");
    c.radius = t.number("radius_m", closed(0.005, 1.0), c.radius);
    c.fill = t.number("fill", open_closed(0.0, 0.95), c.fill);
    c.rpm = t.number("rpm", open_closed(0.0, 60.0), c.rpm);
    const auto* wall_node = t.node("wall");
    const std::string wall_value =
        wall_node && wall_node->is_string() ? wall_node->as_string()->get() : "";
    c.wall = t.choice("wall", {"smooth", "rough"}) == 1 ? WallKind::rough : WallKind::smooth;
    // d_w belongs to rough walls only; when the wall itself is invalid, d_w is not judged.
    if (wall_value == "rough") {
      c.wall_particle_diameter = from_mm(t.number("wall_particle_d_mm", closed(0.1, 10.0), 2.0));
      c.wall_lattice = t.choice("wall_lattice", {"rings", "fibonacci"}, 0) == 1
                           ? RoughLattice::fibonacci
                           : RoughLattice::rings;
    } else if (wall_value == "smooth") {
      for (const char* key : {"wall_particle_d_mm", "wall_lattice"})
        t.refuse(key, "not allowed for wall = \"smooth\" (remove it, or set wall = \"rough\")");
    } else {
      t.skip("wall_particle_d_mm");
      t.skip("wall_lattice");
    }
    c.mu_wall = t.number("mu_wall", closed(0.0, 10.0), c.mu_wall);
    t.finish();
  }
  {
    TableReader t = top.sub("particles");
    c.density = t.number("density", closed(100.0, 20000.0), c.density);
    c.mu = t.number("mu", closed(0.0, 10.0), c.mu);
    c.packing_fraction =
        t.optional_number("packing_fraction", closed(0.3, 0.74)).value_or(c.packing_fraction);
    c.trim_to_fill = t.boolean("trim_to_fill", false);
    c.small = read_species(t.sub("small"), "small");
    c.large = read_species(t.sub("large"), "large");
    t.finish();
  }
  {
    TableReader t = top.sub("contact");
    c.contact.collision_time = t.number("collision_time_s", closed(1e-6, 1e-2), 1e-4);
    c.contact.restitution = t.number("restitution", open_closed(0.0, 1.0), 0.87);
    c.contact.stiffness_ratio = t.optional_number("stiffness_ratio", open_closed(0.0, 1.0))
                                    .value_or(c.contact.stiffness_ratio);
    c.contact.tangential = t.choice("tangential", {"cundall-strack", "literal-sign"}, 0) == 1
                               ? TangentialModel::literal_sign
                               : TangentialModel::cundall_strack;
    c.contact.clamp_attraction = t.boolean("clamp_attraction", false);
    c.dt_ratio = t.number("dt_ratio", closed(5.0, 1e4), c.dt_ratio);
    c.skin = from_mm(t.optional_number("skin_mm", closed(0.0, 10.0)).value_or(0.0));
    c.resort_every = static_cast<std::uint64_t>(
        t.integer("resort_every", 0, 1000000000, static_cast<std::int64_t>(c.resort_every)));
    t.finish();
  }
  {
    TableReader t = top.sub("run");
    c.settle_time = t.number("settle_s", closed(0.0, 1e4), c.settle_time);
    c.duration = t.number("duration_s", open_closed(0.0, 1e6), c.duration);
    c.seed = static_cast<std::uint64_t>(
        t.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
    c.threads = static_cast<int>(t.integer("threads", 1, 256, 1));
    t.finish();
  }
  {
    TableReader t = top.sub("output");
    c.series_interval = t.number("series_interval_s", open_closed(0.0, 1e6), c.series_interval);
    c.profile_interval = t.number("profile_interval_s", open_closed(0.0, 1e6), c.profile_interval);
    c.snapshot_interval =
        t.number("snapshot_interval_s", open_closed(0.0, 1e6), c.snapshot_interval);
    c.checkpoint_wall_seconds = t.optional_number("checkpoint_wall_s", closed(1.0, 1e6))
                                    .value_or(c.checkpoint_wall_seconds);
    c.pictures = t.boolean("pictures", true);
    c.energy_budget = t.boolean("energy_budget", true);
    c.upstream_trajectories = t.boolean("upstream_trajectories", false);
    t.finish();
  }
  top.finish();

  // Relations between keys, checked only once every key is valid on its own.
  if (diag.empty()) check_cross_keys(c, root, diag);
  if (!diag.empty()) throw CaseError(diag.text());
  return c;
}

namespace {
// A case file is a few kB; reading stops after 1 MiB, so that /dev/zero, a pipe that never ends
// or a bed file given by mistake is refused instead of filling the memory.
constexpr std::size_t kMaxCaseBytes = 1 << 20;

std::string read_case_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path + ": cannot open the case file");
  std::string text(kMaxCaseBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw CaseError(path + ": error while reading the case file");
  if (static_cast<std::size_t>(in.gcount()) > kMaxCaseBytes)
    throw CaseError(path + ": longer than 1 MiB: not a case file (they are a few kB of TOML)");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}
}  // namespace

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(read_case_text(path), path);
  // The nodes stay where they are when the table is moved into parse_case_table.
  std::map<std::string, const toml::node*> by_key;
  for (const std::string& o : overrides) by_key[o.substr(0, o.find('='))] = apply_override(root, o);
  GivenOnCommandLine given;
  for (const std::string& o : overrides)
    if (const auto* n = by_key[o.substr(0, o.find('='))]) given[n] = "--set " + o;
  return parse_case_table(std::move(root), path, std::move(given));
}

std::string case_key_origin(const std::string& path, const std::vector<std::string>& overrides,
                            const std::string& dotted_key) {
  for (const std::string& o : overrides)
    if (o.rfind(dotted_key + "=", 0) == 0) return "--set " + o;
  const toml::table root = parse_toml(read_case_text(path), path);
  const toml::node* n = root.at_path(dotted_key).node();
  return n && n->source().begin.line > 0 ? path + ":" + std::to_string(n->source().begin.line) : path;
}

std::string to_toml(const Case& c) {
  std::ostringstream o;
  auto num = [](double v) { return float_text(v); };
  auto str = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  o << "# tumbler case file (docs/case-files.md); SI units unless the key says mm or rpm\n"
    << "[case]\n"
    << "name = " << str(c.name) << "\n\n"
    << "[tumbler]\n"
    << "radius_m = " << num(c.radius) << "\n"
    << "fill = " << num(c.fill) << "\n"
    << "rpm = " << num(c.rpm) << "\n"
    << "wall = " << (c.wall == WallKind::rough ? "\"rough\"" : "\"smooth\"") << "\n";
  if (c.wall == WallKind::rough)
    o << "wall_particle_d_mm = " << float_text(mm_value(c.wall_particle_diameter)) << "\n"
      << "wall_lattice = "
      << (c.wall_lattice == RoughLattice::fibonacci ? "\"fibonacci\"" : "\"rings\"") << "\n";
  o << "mu_wall = " << num(c.mu_wall) << "\n\n"
    << "[particles]\n"
    << "density = " << num(c.density) << "\n"
    << "mu = " << num(c.mu) << "\n"
    << "packing_fraction = " << num(c.packing_fraction) << "\n"
    << "trim_to_fill = " << (c.trim_to_fill ? "true" : "false") << "\n";
  for (const Species* s : {&c.small, &c.large})
    o << "\n[particles." << (s == &c.small ? "small" : "large") << "]\n"
      << "d_mm = " << float_text(mm_value(s->diameter)) << "\n"
      << "polydispersity = " << num(s->polydispersity) << "\n"
      << "volume_share = " << num(s->volume_share) << "\n";
  o << "\n[contact]\n"
    << "collision_time_s = " << num(c.contact.collision_time) << "\n"
    << "restitution = " << num(c.contact.restitution) << "\n"
    << "stiffness_ratio = " << num(c.contact.stiffness_ratio) << "\n"
    << "tangential = "
    << (c.contact.tangential == TangentialModel::literal_sign ? "\"literal-sign\""
                                                              : "\"cundall-strack\"")
    << "\n"
    << "clamp_attraction = " << (c.contact.clamp_attraction ? "true" : "false") << "\n"
    << "dt_ratio = " << num(c.dt_ratio) << "\n"
    << "skin_mm = " << float_text(mm_value(c.skin)) << "\n"
    << "resort_every = " << c.resort_every << "\n\n"
    << "[run]\n"
    << "settle_s = " << num(c.settle_time) << "\n"
    << "duration_s = " << num(c.duration) << "\n"
    << "seed = " << c.seed << "\n"
    << "threads = " << c.threads << "\n\n"
    << "[output]\n"
    << "series_interval_s = " << num(c.series_interval) << "\n"
    << "profile_interval_s = " << num(c.profile_interval) << "\n"
    << "snapshot_interval_s = " << num(c.snapshot_interval) << "\n"
    << "checkpoint_wall_s = " << num(c.checkpoint_wall_seconds) << "\n"
    << "pictures = " << (c.pictures ? "true" : "false") << "\n"
    << "energy_budget = " << (c.energy_budget ? "true" : "false") << "\n"
    << "upstream_trajectories = " << (c.upstream_trajectories ? "true" : "false") << "\n";
  return o.str();
}

namespace {
// dotted key -> value text of every key of to_toml(c), in the order written.
std::vector<std::pair<std::string, std::string>> flat_keys(const Case& c) {
  std::vector<std::pair<std::string, std::string>> out;
  std::string section;
  std::istringstream in(to_toml(c));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) out.emplace_back(section + "." + line.substr(0, eq), line.substr(eq + 3));
  }
  return out;
}
}  // namespace

std::vector<CaseDifference> case_differences(const Case& a, const Case& b) {
  const auto ka = flat_keys(a), kb = flat_keys(b);
  std::vector<CaseDifference> out;
  auto value_in = [](const auto& keys, const std::string& key) -> std::string {
    for (const auto& [k, v] : keys)
      if (k == key) return v;
    return "(absent)";
  };
  for (const auto& [k, v] : ka)
    if (const std::string w = value_in(kb, k); w != v) out.push_back({k, v, w});
  for (const auto& [k, w] : kb)
    if (value_in(ka, k) == "(absent)") out.push_back({k, "(absent)", w});
  return out;
}

bool same_case(const Case& a, const Case& b) {
  auto same_species = [](const Species& x, const Species& y) {
    return x.name == y.name && x.diameter == y.diameter && x.polydispersity == y.polydispersity &&
           x.volume_share == y.volume_share;
  };
  const bool wall_same =
      a.wall == b.wall &&
      (a.wall == WallKind::smooth ||
       (a.wall_particle_diameter == b.wall_particle_diameter && a.wall_lattice == b.wall_lattice));
  return a.name == b.name && a.radius == b.radius && a.fill == b.fill && a.rpm == b.rpm &&
         wall_same && a.mu_wall == b.mu_wall && a.density == b.density && a.mu == b.mu &&
         same_species(a.small, b.small) && same_species(a.large, b.large) &&
         a.packing_fraction == b.packing_fraction && a.trim_to_fill == b.trim_to_fill &&
         a.contact.collision_time == b.contact.collision_time &&
         a.contact.restitution == b.contact.restitution &&
         a.contact.stiffness_ratio == b.contact.stiffness_ratio &&
         a.contact.clamp_attraction == b.contact.clamp_attraction &&
         a.contact.tangential == b.contact.tangential && a.dt_ratio == b.dt_ratio &&
         a.skin == b.skin && a.resort_every == b.resort_every && a.settle_time == b.settle_time && a.duration == b.duration &&
         a.seed == b.seed && a.threads == b.threads && a.series_interval == b.series_interval &&
         a.profile_interval == b.profile_interval && a.snapshot_interval == b.snapshot_interval &&
         a.checkpoint_wall_seconds == b.checkpoint_wall_seconds && a.pictures == b.pictures &&
         a.energy_budget == b.energy_budget && a.upstream_trajectories == b.upstream_trajectories;
}

}  // namespace dem
