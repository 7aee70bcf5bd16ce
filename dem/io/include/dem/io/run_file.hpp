// One HDF5 file per run (docs/case-files.md, "Run output"). While a run is going the file is
// `<path>.partial` with root attribute complete = 0; finish() sets complete = 1, writes the XDMF
// sidecar and renames the file to `<path>` last, so a run that died never leaves a file that
// looks complete.
//
// Layout: root attributes (parameters, derived quantities, case TOML, provenance, complete),
// /snapshots/NNNNNN/{x,y,z,vx,vy,vz,wx,wy,wz,radius,species,index} (attributes time, step),
// /profiles/NNNNNN/{x,c_small,c_large} (attribute time), /series/<name>, /<group>/<column>.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "dem/engine/particles.hpp"
#include "h5/error.hpp"

namespace dem {

// A run file that cannot be written, read or trusted (HDF5's own message included).
using RunFileError = h5::Error;

using AttributeValue = h5::AttributeValue;
using Attributes = std::map<std::string, AttributeValue>;
using Columns = std::map<std::string, std::vector<double>>;

// Which particles a snapshot holds; empty = all. free_particles_only() skips the rough wall.
using ParticleFilter = std::function<bool(const Particles&, std::size_t)>;
ParticleFilter free_particles_only();

class RunFile {
 public:
  // Starts `<path>.partial` (complete = 0) with the given root attributes. Refuses, naming the
  // path and --force, when `<path>` or `<path>.partial` exists and !force; with force, removes
  // the old `<path>`, its sidecar and any `.partial` first.
  static RunFile create(const std::string& path, bool force, const Attributes& attrs);
  // Reopens `<path>.partial` of a run that died, dropping every snapshot and profile with
  // time > t_resume (they are written again by the resumed run).
  static RunFile reopen(const std::string& path, double t_resume);

  RunFile(RunFile&& other) noexcept;
  RunFile& operator=(RunFile&& other) noexcept;
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;
  // Without finish(): flushes and closes, leaving only `<path>.partial` with complete = 0.
  ~RunFile();

  // Adds or replaces a root attribute.
  void set_attribute(const std::string& name, const AttributeValue& value);
  // /snapshots/NNNNNN (NNNNNN = snapshot count so far); `index` holds each particle's index in p.
  void write_snapshot(std::uint64_t step, double time, const Particles& p,
                      const ParticleFilter& keep = {});
  // /profiles/NNNNNN/{x, c_small, c_large}; the three arrays must have equal lengths.
  void write_profile(double time, const std::vector<double>& x,
                     const std::vector<double>& c_small, const std::vector<double>& c_large);
  // /series/<name>, each replacing its previous content; must hold `time` and
  // `segregation_index`, all of one length.
  void write_series(const Columns& series);
  // /<group>/<name> for a generic table of equal-length columns (e.g. /drift), replacing; the
  // group's attributes (e.g. the count behind an empty table) replace earlier ones of that name.
  void write_table(const std::string& group, const Columns& columns, const Attributes& group_attributes = {});
  // Makes everything written so far durable on disk (call at checkpoints).
  void flush();
  // complete = 1, close, XDMF sidecar, then rename `<path>.partial` → `<path>`.
  void finish();

  const std::string& path() const { return path_; }
  std::size_t snapshot_count() const { return snapshots_; }
  std::size_t profile_count() const { return profiles_; }

 private:
  RunFile(std::string path, std::int64_t file_id);
  void close() noexcept;
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
  std::size_t snapshots_ = 0, profiles_ = 0;
};

// `<path minus .h5>.xmf`: the XDMF sidecar name for a run file.
std::string xdmf_path(const std::string& h5_path);
// Writes the XDMF sidecar describing every snapshot of an HDF5 run file (complete or partial);
// `h5_name_in_xmf` is how the sidecar refers to the data file (normally its final base name).
void write_xdmf(const std::string& h5_file, const std::string& xmf_path,
                const std::string& h5_name_in_xmf);

// Readers (tests, analysis, resume). `file` is the path of an existing .h5 or .h5.partial.
std::vector<double> read_series(const std::string& file, const std::string& name);
std::vector<double> read_dataset(const std::string& file, const std::string& dataset);
std::vector<std::int32_t> read_int_dataset(const std::string& file, const std::string& dataset);
std::string read_attribute_string(const std::string& file, const std::string& name);
double read_attribute_double(const std::string& file, const std::string& name);  // ints too
std::int64_t read_attribute_int(const std::string& file, const std::string& name);
bool has_attribute(const std::string& file, const std::string& name);
struct SnapshotInfo {
  std::string group;   // "/snapshots/000003"
  std::uint64_t step;
  double time;
  std::size_t particles;
};
std::vector<SnapshotInfo> list_snapshots(const std::string& file);

}  // namespace dem
