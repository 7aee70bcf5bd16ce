#include "dem/peers/lammps_dump.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <map>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/engine/species.hpp"

namespace dem {

namespace {
const char* const kRequired[] = {"id", "type", "diameter", "mass", "x", "y", "z", "vx", "vy", "vz"};
const char* const kSpin[] = {"omegax", "omegay", "omegaz"};
const char* const kExpected = "id type diameter mass x y z vx vy vz [omegax omegay omegaz]";

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string{} : s.substr(a, b - a + 1);
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t j = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > j) w.push_back(s.substr(j, i - j));
  }
  return w;
}
}  // namespace

LammpsDumpReader::LammpsDumpReader(std::istream& in, std::string source, SpeciesOf species_of)
    : in_(in), source_(std::move(source)), species_of_(std::move(species_of)) {}

bool LammpsDumpReader::getline(std::string& s) {
  if (!std::getline(in_, s)) return false;
  ++lineno_;
  return true;
}

void LammpsDumpReader::fail(const std::string& what) const {
  throw std::runtime_error(source_ + ":" + std::to_string(lineno_) + ": " + what);
}

bool LammpsDumpReader::next(LammpsDumpFrame& f) {
  std::string line;
  // Skip blank lines before a frame; a clean end of the stream ends the series.
  do {
    if (!getline(line)) return false;
  } while (trim(line).empty());
  f = LammpsDumpFrame{};
  f.line = lineno_;
  auto expect_item = [&](const std::string& item) {
    if (trim(line) != "ITEM: " + item) fail("expected 'ITEM: " + item + "', found '" + trim(line) + "'");
  };
  auto need_line = [&](const std::string& what) {
    if (!getline(line)) fail("the file ends inside a frame; expected " + what);
  };
  auto integer = [&](const std::string& what) {
    const std::string t = trim(line);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || errno) fail("expected " + what + " (an integer), found '" + t + "'");
    return v;
  };
  auto read_time = [&] {
    need_line("the time");
    const std::string t = trim(line);
    char* end = nullptr;
    f.time = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0') fail("expected the time (a number), found '" + t + "'");
    f.has_time = true;
  };
  // `dump_modify time yes` puts ITEM: TIME first; hand-written dumps may have it after the step.
  if (trim(line) == "ITEM: TIME") {
    read_time();
    need_line("'ITEM: TIMESTEP'");
  }
  expect_item("TIMESTEP");
  need_line("the step number");
  f.step = integer("the step number");
  need_line("'ITEM: NUMBER OF ATOMS' or 'ITEM: TIME'");
  if (trim(line) == "ITEM: TIME" && !f.has_time) {
    read_time();
    need_line("'ITEM: NUMBER OF ATOMS'");
  }
  expect_item("NUMBER OF ATOMS");
  need_line("the number of atoms");
  const long long n = integer("the number of atoms");
  if (n < 0) fail("negative number of atoms");
  need_line("'ITEM: BOX BOUNDS ...'");
  if (trim(line).rfind("ITEM: BOX BOUNDS", 0) != 0)
    fail("expected 'ITEM: BOX BOUNDS ...', found '" + trim(line) + "'");
  for (int k = 0; k < 3; ++k) need_line("a line of box bounds");
  need_line("'ITEM: ATOMS " + std::string(kExpected) + "'");
  const auto head = words(line);
  if (head.size() < 2 || head[0] != "ITEM:" || head[1] != "ATOMS")
    fail("expected 'ITEM: ATOMS " + std::string(kExpected) + "', found '" + trim(line) + "'");
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 2; k < head.size(); ++k)
    if (!col.emplace(head[k], k - 2).second) fail("column '" + head[k] + "' appears twice in the ATOMS header");
  const std::size_t ncol = head.size() - 2;
  std::string found;
  for (std::size_t k = 2; k < head.size(); ++k) found += (k > 2 ? " " : "") + head[k];
  std::size_t req[10];
  for (int k = 0; k < 10; ++k) {
    const auto it = col.find(kRequired[k]);
    if (it == col.end())
      fail("the ATOMS header lacks column '" + std::string(kRequired[k]) + "' (need " + kExpected +
           "; found: " + found + ")");
    req[k] = it->second;
  }
  int nspin = 0;
  std::size_t spin[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    if (const auto it = col.find(kSpin[k]); it != col.end()) {
      spin[k] = it->second;
      ++nspin;
    }
  if (nspin != 0 && nspin != 3)
    fail("the ATOMS header has " + std::to_string(nspin) + " of the columns omegax omegay omegaz: give all three or none (found: " + found + ")");
  f.spins = nspin == 3;

  struct Row {
    int species;
    double v[13];
  };
  std::map<long long, Row> rows;
  std::vector<double> vals(ncol);
  for (long long a = 0; a < n; ++a) {
    if (!getline(line))
      fail("the frame of step " + std::to_string(f.step) + " ends after " + std::to_string(a) + " of " +
           std::to_string(n) + " atom rows");
    const char* s = line.c_str();
    for (std::size_t k = 0; k < ncol; ++k) {
      char* end = nullptr;
      vals[k] = std::strtod(s, &end);
      if (end == s) fail("atom row " + std::to_string(a + 1) + ": expected " + std::to_string(ncol) + " numbers (" + found + ")");
      s = end;
    }
    while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
    if (*s != '\0') fail("atom row " + std::to_string(a + 1) + ": more than the header's " + std::to_string(ncol) + " columns");
    const double idv = vals[req[0]], tv = vals[req[1]];
    if (idv != std::floor(idv)) fail("atom id " + std::to_string(idv) + " is not an integer");
    int species = -1;
    const auto tname = [tv] {
      char t[64];
      std::snprintf(t, sizeof t, "%g", tv);
      return std::string(t);
    };
    if (!species_of_) {
      if (tv != 1.0 && tv != 2.0) fail("atom type " + tname() + ": expected 1 (small) or 2 (large)");
      species = tv == 1.0 ? kSmall : kLarge;
    } else {
      if (tv != std::floor(tv) || !(tv >= 1)) fail("atom type " + tname() + ": must be a whole number >= 1");
      try {
        species = species_of_(static_cast<long long>(tv), vals[req[2]]);
      } catch (const std::runtime_error& e) {
        fail("atom row " + std::to_string(a + 1) + ": " + e.what());
      }
    }
    Row r{species, {}};
    for (int k = 2; k < 10; ++k) r.v[k - 2] = vals[req[k]];
    for (int k = 0; k < 3; ++k) r.v[8 + k] = f.spins ? vals[spin[k]] : 0.0;
    if (!(r.v[0] > 0) || !std::isfinite(r.v[0])) fail("diameter " + std::to_string(r.v[0]) + ": must be > 0");
    if (!(r.v[1] > 0) || !std::isfinite(r.v[1])) fail("mass " + std::to_string(r.v[1]) + ": must be > 0");
    for (int k = 2; k < 11; ++k)
      if (!std::isfinite(r.v[k])) fail("atom row " + std::to_string(a + 1) + ": a position, velocity or spin is not finite");
    if (!rows.emplace(static_cast<long long>(idv), r).second)
      fail("atom id " + std::to_string(static_cast<long long>(idv)) + " appears twice in the frame of step " + std::to_string(f.step));
  }
  for (const auto& [id, r] : rows) {
    const int species = r.species;
    const double rad = 0.5 * r.v[0], m = r.v[1];
    const auto i = f.particles.add({r.v[2], r.v[3], r.v[4]}, rad, m / (4.0 / 3.0 * std::numbers::pi * rad * rad * rad), species);
    // The file's mass, not the one recomputed from the density (they differ in the last bits).
    f.particles.mass[i] = m;
    f.particles.inv_mass[i] = 1.0 / m;
    f.particles.inv_inertia[i] = 1.0 / (0.4 * m * rad * rad);
    f.particles.set_velocity(i, {r.v[5], r.v[6], r.v[7]});
    f.particles.set_spin(i, {r.v[8], r.v[9], r.v[10]});
    (species == kSmall ? f.small : f.large) += 1;
    f.ids.push_back(id);
  }
  return true;
}

std::vector<LammpsDumpFrame> read_lammps_dump(std::istream& in, const std::string& source) {
  LammpsDumpReader r(in, source);
  std::vector<LammpsDumpFrame> frames;
  LammpsDumpFrame f;
  while (r.next(f)) frames.push_back(std::move(f));
  return frames;
}

void write_lammps_dump_frame(std::ostream& out, long long step, double time, const Particles& p, double box) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += p.fixed(i) ? 0 : 1;
  char buf[512];
  std::snprintf(buf, sizeof buf, "ITEM: TIMESTEP\n%lld\nITEM: TIME\n%.17g\nITEM: NUMBER OF ATOMS\n%zu\n", step, time, n);
  out << buf;
  std::snprintf(buf, sizeof buf, "ITEM: BOX BOUNDS ff ff ff\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", -box, box, -box, box, -box, box);
  out << buf;
  out << "ITEM: ATOMS id type diameter mass x y z vx vy vz omegax omegay omegaz\n";
  std::size_t id = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed(i)) continue;
    std::snprintf(buf, sizeof buf, "%zu %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", ++id,
                  p.species[i] == kLarge ? 2 : 1, 2 * p.radius[i], p.mass[i], p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i],
                  p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
    out << buf;
  }
}

}  // namespace dem
