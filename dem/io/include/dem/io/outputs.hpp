// The one rule every writer follows before it writes a file (docs/reliability.md): an existing
// file is replaced only with --force, and then only when it is a regular file this program wrote;
// an input is never written onto, by any path; a missing folder is created; a run's output is
// written by one process at a time.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dem {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// How a file is recognised as one this program wrote.
enum class OutputKind {
  hdf5,     // root attribute written_by = "tumbler" (or, from before it, a run file's or a
            // prediction's own attributes)
  png,      // a PNG with the tEXt chunk Software = "tumbler" (mark_png)
  text,     // it starts with the header the writer writes (`header`)
  sidecar,  // beside a run file being replaced that was recognised: any regular file
};

struct OutputClaim {
  OutputClaim(std::string p, OutputKind k, std::string h = {}) : path(std::move(p)), kind(k), header(std::move(h)) {}
  std::string path;
  OutputKind kind;
  std::string header;  // OutputKind::text: what the writer's files start with
};

// Before writing: throws OutputError naming the file and the reason when the output would
// overwrite without `force`, replace something this program did not write (a directory, a device,
// another program's file), or land on one of `inputs`. Creates the missing folder. Writes nothing
// else.
void claim_output(const OutputClaim& out, bool force, const std::vector<std::string>& inputs = {});
// The same for an output folder (pipeline, verify --quick): it may exist; it must be a folder.
void claim_output_dir(const std::string& dir, const std::vector<std::string>& inputs = {});

// Whether `path` is a file of the kind this program writes (claim_output's test).
bool written_by_tumbler(const std::string& path, OutputKind kind, const std::string& header = "");

// Marks a PNG as this program's: a tEXt chunk Software = "tumbler" before its IEND chunk.
// Every picture the project writes goes through it (write_png, the gnuplot plots, the reduced
// model's plots in app/), so that --force may replace it and nothing else.
std::string png_with_software_text(std::string png_bytes);
void mark_png(const std::string& path);  // in place, through a temporary file

// Holds `<path>.lock` with an exclusive flock for the object's life: a second run writing the
// same output is refused (naming the path), not left to corrupt the first. The lock goes with
// the process, also when it is killed.
class OutputLock {
 public:
  explicit OutputLock(const std::string& path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

}  // namespace dem
