#include "dem/peers/lammps_data.hpp"

#include <algorithm>
#include <fstream>
#include <istream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dem/engine/species.hpp"

namespace dem {

LammpsBed read_lammps_data(std::istream& in, const std::string& source) {
  struct Atom {
    int type = 0;
    double d = 0, rho = 0, x = 0, y = 0, z = 0;
    double v[6] = {0, 0, 0, 0, 0, 0};
    bool has_v = false;
  };
  std::map<long, Atom> atoms;
  long n_atoms = -1, lineno = 0;
  std::string line;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(lineno) + ": " + what);
  };
  auto strip = [](std::string s) {
    if (const auto h = s.find('#'); h != std::string::npos) s.erase(h);
    const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string{} : s.substr(a, b - a + 1);
  };
  // Reads n non-blank lines of a section body.
  auto section = [&](long n, auto&& per_line) {
    long got = 0;
    while (got < n && std::getline(in, line)) {
      ++lineno;
      const std::string s = strip(line);
      if (s.empty()) continue;
      per_line(s);
      ++got;
    }
    if (got < n) fail("the section ends after " + std::to_string(got) + " of " + std::to_string(n) + " lines");
  };
  std::getline(in, line);  // the first line is a title
  ++lineno;
  bool seen_atoms = false, seen_velocities = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string raw = line;
    const std::string s = strip(line);
    if (s.empty()) continue;
    if (s.rfind("Atoms", 0) == 0) {
      const auto h = raw.find('#');
      const std::string style = h == std::string::npos ? "" : strip(raw.substr(h + 1));
      if (!style.empty() && style != "sphere")
        fail("atom style '" + style + "': only 'Atoms # sphere' (id type diameter density x y z) is read");
      if (n_atoms < 0) fail("'Atoms' before the header's 'N atoms'");
      section(n_atoms, [&](const std::string& b) {
        std::istringstream ls(b);
        long id;
        Atom a;
        ls >> id >> a.type >> a.d >> a.rho >> a.x >> a.y >> a.z;
        if (!ls) fail("expected 'id type diameter density x y z'");
        if (a.type != 1 && a.type != 2) fail("atom type " + std::to_string(a.type) + ": expected 1 (small) or 2 (large)");
        if (!(a.d > 0) || !(a.rho > 0)) fail("diameter and density must be > 0");
        if (!atoms.emplace(id, a).second) fail("atom id " + std::to_string(id) + " appears twice");
      });
      seen_atoms = true;
    } else if (s.rfind("Velocities", 0) == 0) {
      if (!seen_atoms) fail("'Velocities' before 'Atoms'");
      section(n_atoms, [&](const std::string& b) {
        std::istringstream ls(b);
        long id;
        double v[6];
        ls >> id;
        for (double& x : v) ls >> x;
        if (!ls) fail("expected 'id vx vy vz wx wy wz'");
        const auto it = atoms.find(id);
        if (it == atoms.end()) fail("velocity for unknown atom id " + std::to_string(id));
        std::copy(v, v + 6, it->second.v);
        it->second.has_v = true;
      });
      seen_velocities = true;
    } else if (!seen_atoms) {
      std::istringstream ls(s);
      long n;
      std::string word;
      if (ls >> n >> word && word == "atoms") n_atoms = n;
      // other header lines (atom types, box bounds) are not needed
    } else {
      // Another section (Bonds, ...): not part of a granular bed.
      const std::string word = s.substr(0, s.find_first_of(" \t"));
      fail("section '" + word + "' is not read (only Atoms # sphere and Velocities)");
    }
  }
  if (!seen_atoms) throw std::runtime_error(source + ": no 'Atoms # sphere' section");
  LammpsBed bed;
  bed.velocities = seen_velocities;
  for (const auto& [id, a] : atoms) {
    const int species = a.type == 1 ? kSmall : kLarge;
    const auto i = bed.particles.add({a.x, a.y, a.z}, 0.5 * a.d, a.rho, species);
    bed.particles.set_velocity(i, {a.v[0], a.v[1], a.v[2]});
    bed.particles.set_spin(i, {a.v[3], a.v[4], a.v[5]});
    (species == kSmall ? bed.small : bed.large) += 1;
  }
  return bed;
}

LammpsBed read_lammps_data_file(const std::string& path) {
  std::ifstream f(path);
  if (!f)
    throw std::runtime_error("cannot open the LAMMPS data file '" + path +
                             "' (the shared settled bed: bench/data/lammps/tumbler/"
                             "settled_R0.035.data from the repository root; or give --bed-data PATH)");
  return read_lammps_data(f, path);
}

}  // namespace dem
