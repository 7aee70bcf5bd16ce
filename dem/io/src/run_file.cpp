// The run's HDF5 file: written as `<path>.partial`, completed and renamed by finish()
// (run_file.hpp). Every write ends with an HDF5 flush, so between writes the file on disk is
// consistent and a SIGKILL there leaves a `.partial` that reopen() can continue. Snapshot and
// profile groups are built under a temporary name and moved into place last, so a kill inside a
// write leaves no half group with a real name.
#include "dem/io/run_file.hpp"
#include "h5/vocabulary.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "h5/h5.hpp"

namespace dem {

namespace fs = std::filesystem;
using h5::check;
using h5::Handle;

namespace {

constexpr const char* kIncomplete = ".incomplete";  // group being written

std::string partial_path(const std::string& path) { return path + ".partial"; }

std::string numbered(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}

void fsync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw RunFileError("cannot open " + path + " to sync it to disk");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw RunFileError("cannot sync " + path + " to disk");
}

void remove_if_present(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  if (ec) throw RunFileError("cannot remove " + path + ": " + ec.message());
}

// Deletes the temporary group and every numbered group with time > t; returns how many remain
// (they are numbered 0 … n−1 because times increase with the number).
std::size_t trim_group(hid_t file, const std::string& name, double t) {
  if (!h5::exists(file, name)) return 0;
  Handle g = h5::open_group(file, name);
  std::size_t kept = 0;
  for (const auto& m : h5::members(g.get())) {
    bool drop = m == kIncomplete;
    if (!drop) {
      Handle member = h5::open_group(g.get(), m);
      drop = check(H5Aexists(member.get(), "time"), "H5Aexists time") <= 0 ||
             std::get<double>(h5::read_attribute(member.get(), "time")) > t;
    }
    if (drop)
      check(H5Ldelete(g.get(), m.c_str(), H5P_DEFAULT), "cannot delete " + name + "/" + m);
    else
      ++kept;
  }
  return kept;
}

}  // namespace

ParticleFilter free_particles_only() {
  return [](const Particles& p, std::size_t i) { return !p.fixed(i); };
}

RunFile::RunFile(std::string path, std::int64_t file_id) : path_(std::move(path)), file_(file_id) {}

RunFile::RunFile(RunFile&& o) noexcept
    : path_(std::move(o.path_)), file_(std::exchange(o.file_, -1)),
      snapshots_(o.snapshots_), profiles_(o.profiles_) {}

RunFile& RunFile::operator=(RunFile&& o) noexcept {
  if (this != &o) {
    close();
    path_ = std::move(o.path_);
    file_ = std::exchange(o.file_, -1);
    snapshots_ = o.snapshots_;
    profiles_ = o.profiles_;
  }
  return *this;
}

RunFile::~RunFile() { close(); }

void RunFile::close() noexcept {
  if (file_ < 0) return;
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  H5Fclose(file_);
  file_ = -1;
}

RunFile RunFile::create(const std::string& path, bool force, const Attributes& attrs) {
  h5::quiet();
  const std::string partial = partial_path(path);
  if (!force) {
    if (fs::exists(path))
      throw RunFileError(path + " exists; refusing to overwrite it (use --force to replace it)");
    if (fs::exists(partial))
      throw RunFileError(partial + " exists: a run that did not finish; continue it with --resume "
                         "or start over with --force");
  } else {
    remove_if_present(path);
    remove_if_present(xdmf_path(path));
    remove_if_present(partial);
  }
  if (attrs.count("complete"))
    throw RunFileError("attribute \"complete\" is reserved for the run file itself");
  const hid_t id = H5Fcreate(partial.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  RunFile f(path, check(id, "cannot create " + partial));
  f.set_attribute("complete", std::int64_t{0});
  h5::write_attribute(f.file_, "written_by", std::string(h5::kWrittenBy));
  for (const auto& [name, value] : attrs) h5::write_attribute(f.file_, name, value);
  h5::create_group(f.file_, "snapshots");
  h5::create_group(f.file_, "profiles");
  h5::create_group(f.file_, "series");
  f.flush();
  return f;
}

RunFile RunFile::reopen(const std::string& path, double t_resume) {
  const std::string partial = partial_path(path);
  if (!fs::exists(partial))
    throw RunFileError("cannot resume: " + partial + " does not exist" +
                       (fs::exists(path) ? " (" + path + " is a finished run)" : ""));
  h5::quiet();
  hid_t id = -1;
  try {
    id = check(H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "cannot open " + partial);
  } catch (const RunFileError& e) {
    throw RunFileError(std::string(e.what()) +
                       " (the file was damaged, probably killed inside a write; start over "
                       "with --force)");
  }
  RunFile f(path, id);
  f.set_attribute("complete", std::int64_t{0});
  f.snapshots_ = trim_group(f.file_, "snapshots", t_resume);
  f.profiles_ = trim_group(f.file_, "profiles", t_resume);
  f.flush();
  return f;
}

void RunFile::set_attribute(const std::string& name, const AttributeValue& value) {
  if (file_ < 0) throw RunFileError("run file " + path_ + " is already finished");
  h5::write_attribute(file_, name, value);
}

void RunFile::write_snapshot(std::uint64_t step, double time, const Particles& p,
                             const ParticleFilter& keep) {
  if (file_ < 0) throw RunFileError("run file " + path_ + " is already finished");
  std::vector<std::size_t> idx;
  idx.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!keep || keep(p, i)) idx.push_back(i);
  auto pick = [&](const std::vector<double>& a) {
    std::vector<double> out(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) out[k] = a[idx[k]];
    return out;
  };
  Handle snaps = h5::open_group(file_, "snapshots");
  if (h5::exists(snaps.get(), kIncomplete))
    check(H5Ldelete(snaps.get(), kIncomplete, H5P_DEFAULT), "cannot clear snapshot scratch");
  {
    Handle g = h5::create_group(snaps.get(), kIncomplete);
    const std::pair<const char*, const std::vector<double>*> arrays[] = {
        {"x", &p.x},   {"y", &p.y},   {"z", &p.z},   {"vx", &p.vx},         {"vy", &p.vy},
        {"vz", &p.vz}, {"wx", &p.wx}, {"wy", &p.wy}, {"wz", &p.wz}, {"radius", &p.radius}};
    for (const auto& [name, a] : arrays) h5::write_fixed(g.get(), name, pick(*a));
    for (const auto& [name, a] : arrays) h5::describe(g.get(), "snapshots", name);
    std::vector<std::int32_t> species(idx.size());
    std::vector<std::int64_t> index(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      species[k] = p.species[idx[k]];
      index[k] = static_cast<std::int64_t>(idx[k]);
    }
    h5::write_fixed(g.get(), "species", species);
    h5::write_fixed(g.get(), "index", index);
    h5::describe(g.get(), "snapshots", "species");
    h5::describe(g.get(), "snapshots", "index");
    h5::write_attribute(g.get(), "step", static_cast<std::int64_t>(step));
    h5::write_attribute(g.get(), "time", time);
  }
  const std::string name = numbered(snapshots_);
  check(H5Lmove(snaps.get(), kIncomplete, snaps.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        "cannot name snapshot " + name);
  ++snapshots_;
  flush();
}

void RunFile::write_profile(double time, const std::vector<double>& x,
                            const std::vector<double>& c_small,
                            const std::vector<double>& c_large) {
  if (file_ < 0) throw RunFileError("run file " + path_ + " is already finished");
  if (c_small.size() != x.size() || c_large.size() != x.size())
    throw RunFileError("write_profile: x, c_small and c_large have lengths " +
                       std::to_string(x.size()) + ", " + std::to_string(c_small.size()) + ", " +
                       std::to_string(c_large.size()) + "; they must be equal");
  Handle profiles = h5::open_group(file_, "profiles");
  if (h5::exists(profiles.get(), kIncomplete))
    check(H5Ldelete(profiles.get(), kIncomplete, H5P_DEFAULT), "cannot clear profile scratch");
  {
    Handle g = h5::create_group(profiles.get(), kIncomplete);
    h5::write_fixed(g.get(), "x", x);
    h5::write_fixed(g.get(), "c_small", c_small);
    h5::write_fixed(g.get(), "c_large", c_large);
    for (const char* n : {"x", "c_small", "c_large"}) h5::describe(g.get(), "profiles", n);
    h5::write_attribute(g.get(), "time", time);
  }
  const std::string name = numbered(profiles_);
  check(H5Lmove(profiles.get(), kIncomplete, profiles.get(), name.c_str(), H5P_DEFAULT,
                H5P_DEFAULT),
        "cannot name profile " + name);
  ++profiles_;
  flush();
}

void RunFile::write_table(const std::string& group, const Columns& columns, const Attributes& group_attributes) {
  if (file_ < 0) throw RunFileError("run file " + path_ + " is already finished");
  if (group.empty() || group.find('/') != std::string::npos || group == "snapshots" ||
      group == "profiles")
    throw RunFileError("write_table: group \"" + group +
                       "\" must be one plain name other than snapshots and profiles");
  std::size_t n = columns.empty() ? 0 : columns.begin()->second.size();
  for (const auto& [name, col] : columns)
    if (col.size() != n)
      throw RunFileError("write_table /" + group + ": column " + name + " has " +
                         std::to_string(col.size()) + " rows, column " + columns.begin()->first +
                         " has " + std::to_string(n));
  Handle g = h5::exists(file_, group) ? h5::open_group(file_, group)
                                      : h5::create_group(file_, group);
  for (const auto& [name, col] : columns) {
    h5::write_replaceable(g.get(), name, col);
    h5::describe(g.get(), group, name);
  }
  for (const auto& [name, value] : group_attributes) h5::write_attribute(g.get(), name, value);
  flush();
}

void RunFile::write_series(const Columns& series) {
  for (const char* required : {"time", "segregation_index"})
    if (!series.count(required))
      throw RunFileError(std::string("write_series: the series must include \"") + required +
                         "\"");
  write_table("series", series);
}

void RunFile::flush() {
  if (file_ < 0) return;
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "cannot flush " + partial_path(path_));
}

void RunFile::finish() {
  if (file_ < 0) throw RunFileError("run file " + path_ + " is already finished");
  const std::string partial = partial_path(path_);
  set_attribute("complete", std::int64_t{1});
  flush();
  const hid_t id = std::exchange(file_, -1);
  check(H5Fclose(id), "cannot close " + partial);
  // Sidecar first, data file last: `<path>` appearing is the one sign of a finished run.
  write_xdmf(partial, xdmf_path(path_), fs::path(path_).filename().string());
  fsync_file(partial);
  std::error_code ec;
  fs::rename(partial, path_, ec);
  if (ec) throw RunFileError("cannot rename " + partial + " to " + path_ + ": " + ec.message());
}

}  // namespace dem
