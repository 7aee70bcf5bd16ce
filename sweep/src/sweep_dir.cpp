#include "sweep/sweep_dir.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "dem/io/outputs.hpp"

namespace sweep {

namespace fs = std::filesystem;

namespace {
constexpr const char* kCaseHeader = "# A point of this folder's sweep (sweep.toml; tumbler sweep expand): ";

void write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
}  // namespace

std::string to_string(PointState s) {
  switch (s) {
    case PointState::pending: return "pending";
    case PointState::resumable: return "resumable";
    case PointState::finished: return "finished";
    case PointState::failed: return "failed";
  }
  return "?";
}

std::string SweepDir::case_path(const Point& p) const { return (fs::path(dir) / "cases" / (p.name + ".toml")).string(); }
std::string SweepDir::run_path(const Point& p) const { return (fs::path(dir) / (p.name + ".h5")).string(); }

PointState SweepDir::state(const Point& p) const {
  const std::string run = run_path(p);
  if (fs::exists(run)) return PointState::finished;
  if (fs::exists((fs::path(dir) / (p.name + ".failed")))) return PointState::failed;
  if (fs::exists(run + ".ckpt") || fs::exists(run + ".settle.ckpt")) return PointState::resumable;
  return PointState::pending;
}

SweepDir expand_into(const std::string& sweep_file, const std::string& dir, bool force) {
  SweepDir d;
  d.dir = dir;
  d.spec = read_sweep_file(sweep_file);
  d.points = expand(d.spec);  // everything is validated before anything is written
  // The folder reads on its own: the sweep file, its base case beside it as base.toml.
  const std::string copy_text = std::regex_replace(read_text(sweep_file), std::regex(R"((^|\n)\s*base\s*=[^\n]*)"),
                                                   "$1base = \"base.toml\"  # the sweep's base case, copied");
  const std::string manifest = (fs::path(dir) / "manifest.csv").string(), copy = (fs::path(dir) / "sweep.toml").string();
  if (fs::exists(manifest) && fs::exists(copy) && !force && read_text(copy) != copy_text)
    throw std::runtime_error(dir + " holds another sweep (its sweep.toml differs from " + sweep_file +
                             "); use another --out-dir, or --force to expand this one there");
  dem::claim_output_dir(dir, {sweep_file});
  fs::create_directories(fs::path(dir) / "cases");
  write_atomically((fs::path(dir) / "base.toml").string(), read_text(d.spec.base));
  write_atomically(copy, copy_text);
  for (const Point& p : d.points)
    write_atomically(d.case_path(p), std::string(kCaseHeader) + p.name + "\n" + dem::to_toml(p.resolved));
  write_manifest(d);
  return d;
}

SweepDir open_sweep_dir(const std::string& dir) {
  const std::string copy = (fs::path(dir) / "sweep.toml").string();
  if (!fs::exists(copy)) throw std::runtime_error(dir + " is not a sweep folder (no sweep.toml; write one with tumbler sweep expand)");
  SweepDir d;
  d.dir = dir;
  d.spec = read_sweep_file(copy);
  d.points = expand(d.spec);
  return d;
}

void write_manifest(const SweepDir& d) {
  std::ostringstream o;
  o << kManifestHeader;
  for (const auto& a : d.spec.axes) o << "," << csv_field(a.name);
  o << ",seed,case,output,state\n";
  for (const Point& p : d.points) {
    o << p.index << "," << csv_field(p.name);
    for (const auto& l : p.labels) o << "," << csv_field(l);
    o << "," << p.seed << "," << csv_field("cases/" + p.name + ".toml") << "," << csv_field(p.name + ".h5") << ","
      << to_string(d.state(p)) << "\n";
  }
  write_atomically((fs::path(d.dir) / "manifest.csv").string(), o.str());
}

}  // namespace sweep
