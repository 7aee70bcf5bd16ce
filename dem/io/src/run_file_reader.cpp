// Readers of run files (run_file.hpp): series, datasets, root attributes, the snapshot list.
#include <cmath>

#include "dem/io/run_file.hpp"
#include "h5/h5.hpp"

namespace dem {

using h5::Handle;

std::vector<double> read_series(const std::string& file, const std::string& name) {
  return read_dataset(file, "/series/" + name);
}

std::vector<double> read_dataset(const std::string& file, const std::string& dataset) {
  Handle f = h5::open_file(file, false);
  if (!h5::exists(f.get(), dataset)) throw RunFileError(file + ": no dataset " + dataset);
  return h5::read_doubles(f.get(), dataset);
}

std::vector<std::int32_t> read_int_dataset(const std::string& file, const std::string& dataset) {
  Handle f = h5::open_file(file, false);
  if (!h5::exists(f.get(), dataset)) throw RunFileError(file + ": no dataset " + dataset);
  return h5::read_ints(f.get(), dataset);
}

namespace {
AttributeValue root_attribute(const std::string& file, const std::string& name) {
  Handle f = h5::open_file(file, false);
  if (h5::check(H5Aexists(f.get(), name.c_str()), "H5Aexists " + name) <= 0)
    throw RunFileError(file + ": no root attribute " + name);
  return h5::read_attribute(f.get(), name);
}
}  // namespace

bool has_attribute(const std::string& file, const std::string& name) {
  Handle f = h5::open_file(file, false);
  return h5::check(H5Aexists(f.get(), name.c_str()), "H5Aexists " + name) > 0;
}

std::string read_attribute_string(const std::string& file, const std::string& name) {
  const AttributeValue v = root_attribute(file, name);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw RunFileError(file + ": attribute " + name + " is a number, not a string");
}

double read_attribute_double(const std::string& file, const std::string& name) {
  const AttributeValue v = root_attribute(file, name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw RunFileError(file + ": attribute " + name + " is a string, not a number");
}

std::int64_t read_attribute_int(const std::string& file, const std::string& name) {
  const AttributeValue v = root_attribute(file, name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw RunFileError(file + ": attribute " + name + " is not an integer");
}

std::vector<SnapshotInfo> list_snapshots(const std::string& file) {
  Handle f = h5::open_file(file, false);
  std::vector<SnapshotInfo> out;
  if (!h5::exists(f.get(), "snapshots")) return out;
  Handle g = h5::open_group(f.get(), "snapshots");
  for (const auto& m : h5::members(g.get())) {
    if (m.empty() || m[0] == '.') continue;  // a group still being written
    Handle s = h5::open_group(g.get(), m);
    SnapshotInfo info;
    info.group = "/snapshots/" + m;
    info.step = static_cast<std::uint64_t>(std::get<std::int64_t>(h5::read_attribute(s.get(), "step")));
    info.time = std::get<double>(h5::read_attribute(s.get(), "time"));
    info.particles = h5::length(s.get(), "x");
    out.push_back(info);
  }
  return out;
}

}  // namespace dem
