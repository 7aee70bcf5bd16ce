// The envelope every checkpoint is written in: a format version, whose run it is, and a
// checksum over all of it, so that a damaged, truncated, foreign or incompatible checkpoint is
// refused before any of its state is trusted (docs/reliability.md).
//
// Layout (this machine's byte order; checkpoints are read back where they were written):
//   8 bytes  magic "TMBLCKPT"
//   u32      format version (kCheckpointFormat)
//   u32      kind (CheckpointKind)
//   u64      body bytes: the identity and the payload
//   u64      FNV-1a 64 of the 24 bytes before it, then of the body
//   identity: u64 seed, u64 length + case text, u64 length + run id
//   payload  (the simulation's and the run's own state)
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dem {

constexpr std::uint32_t kCheckpointFormat = 1;

enum class CheckpointKind : std::uint32_t { rotation = 1, settling = 2 };

// Why a checkpoint was refused.
enum class CheckpointFault { damaged, truncated, foreign, incompatible };
const char* to_string(CheckpointFault f);

class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(CheckpointFault fault, const std::string& what);
  CheckpointFault fault() const { return fault_; }

 private:
  CheckpointFault fault_;
};

// Whose checkpoint it is.
struct CheckpointIdentity {
  std::uint64_t seed = 0;
  std::string case_text;  // the resolved case as TOML, its cost-only keys left out
  std::string run_id;     // the run file's run_id attribute
};

// FNV-1a, 64 bits: any change of one byte changes it (each step is a bijection of the state).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = 0xcbf29ce484222325ULL);

// How the caller compares a checkpoint's case text with its own: "" when they are the same case,
// else what differs. Without one, the texts must be equal.
using CaseComparison = std::function<std::string(const std::string& stored, const std::string& expected)>;

// Writes the envelope and payload to `path` + ".tmp" (fsync), then renames it onto `path`; with
// `keep_previous`, an existing `path` is kept as `path` + ".prev" (a hard link).
void write_checkpoint_file(const std::string& path, CheckpointKind kind, const CheckpointIdentity& id,
                           std::string_view payload, bool keep_previous = false);

// The payload of the checkpoint at `path` written for `expected`; throws CheckpointError saying
// which fault it has (for a foreign one, which key differs) and changes nothing on disk.
// A checkpoint that predates the envelope (it starts with one of `legacy_magics`) is returned
// whole, without checks, only when `expected.run_id` is empty: a run file from before run ids.
struct CheckpointPayload {
  std::string bytes;
  bool legacy = false;
};
CheckpointPayload read_checkpoint_file(const std::string& path, CheckpointKind kind,
                                       const CheckpointIdentity& expected,
                                       std::initializer_list<std::uint64_t> legacy_magics = {},
                                       const CaseComparison& compare = {});

// The identity a checkpoint's bytes claim, unchecked (tools and tests); throws CheckpointError
// when the bytes are not an envelope.
CheckpointIdentity checkpoint_identity_of(std::string_view file_bytes);

// The envelope of bytes already in memory (the property tests mutate them).
std::string checkpoint_bytes(CheckpointKind kind, const CheckpointIdentity& id, std::string_view payload);
std::string checkpoint_payload(std::string_view file_bytes, const std::string& name, CheckpointKind kind,
                               const CheckpointIdentity& expected, const CaseComparison& compare = {});

}  // namespace dem
