#include "dem/engine/checkpoint_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace dem {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'T', 'M', 'B', 'L', 'C', 'K', 'P', 'T'};
constexpr std::size_t kHeader = 8 + 4 + 4 + 8 + 8;  // magic, format, kind, body bytes, checksum

template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void append_text(std::string& out, const std::string& s) {
  append(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

// Reads from the checked bytes; a short read is a damaged checkpoint (the checksum matched, so
// the writer wrote it so: another program's file).
struct Cursor {
  std::string_view bytes;
  std::size_t at = 0;
  const std::string& name;
  template <class T>
  T take() {
    if (bytes.size() - at < sizeof(T)) throw CheckpointError(CheckpointFault::damaged, name + ": checkpoint is damaged (identity cut short)");
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string take_text() {
    const auto n = take<std::uint64_t>();
    if (n > bytes.size() - at) throw CheckpointError(CheckpointFault::damaged, name + ": checkpoint is damaged (identity cut short)");
    std::string s(bytes.substr(at, n));
    at += n;
    return s;
  }
};

}  // namespace

const char* to_string(CheckpointFault f) {
  switch (f) {
    case CheckpointFault::damaged: return "damaged";
    case CheckpointFault::truncated: return "truncated";
    case CheckpointFault::foreign: return "foreign";
    case CheckpointFault::incompatible: return "incompatible";
  }
  return "?";
}

CheckpointError::CheckpointError(CheckpointFault fault, const std::string& what)
    : std::runtime_error(what), fault_(fault) {}

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string checkpoint_bytes(CheckpointKind kind, const CheckpointIdentity& id, std::string_view payload) {
  std::string body;
  append(body, id.seed);
  append_text(body, id.case_text);
  append_text(body, id.run_id);
  body += payload;
  std::string out(kMagic, sizeof kMagic);
  append(out, kCheckpointFormat);
  append(out, static_cast<std::uint32_t>(kind));
  append(out, static_cast<std::uint64_t>(body.size()));
  append(out, fnv1a64(body, fnv1a64(out)));  // over the header before it, then the body
  return out + body;
}

std::string checkpoint_payload(std::string_view file, const std::string& name, CheckpointKind kind,
                               const CheckpointIdentity& expected, const CaseComparison& compare) {
  using F = CheckpointFault;
  if (file.size() < sizeof kMagic || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(file.size() < sizeof kMagic ? F::truncated : F::foreign,
                          name + ": not a tumbler checkpoint (" +
                              (file.size() < sizeof kMagic ? "truncated to " + std::to_string(file.size()) + " bytes"
                                                           : std::string("no TMBLCKPT header")) + ")");
  if (file.size() < kHeader)
    throw CheckpointError(F::truncated, name + ": checkpoint is truncated (" + std::to_string(file.size()) +
                                            " bytes, shorter than its header)");
  std::uint32_t format = 0, stored_kind = 0;
  std::uint64_t body_bytes = 0, checksum = 0;
  std::memcpy(&format, file.data() + 8, 4);
  std::memcpy(&stored_kind, file.data() + 12, 4);
  std::memcpy(&body_bytes, file.data() + 16, 8);
  std::memcpy(&checksum, file.data() + 24, 8);
  const std::string_view body = file.substr(kHeader);
  // The checksum first (it covers the format, kind and length fields too): a flipped bit there is
  // damage, not an incompatibility.
  if (fnv1a64(body, fnv1a64(file.substr(0, kHeader - 8))) != checksum) {
    if (body.size() < body_bytes)
      throw CheckpointError(F::truncated, name + ": checkpoint is truncated (" + std::to_string(file.size()) +
                                              " bytes; its header promises " + std::to_string(kHeader + body_bytes) + ")");
    throw CheckpointError(F::damaged, name + ": checkpoint is damaged (checksum mismatch)");
  }
  if (format != kCheckpointFormat)
    throw CheckpointError(F::incompatible, name + ": checkpoint format " + std::to_string(format) +
                                               "; this build reads format " + std::to_string(kCheckpointFormat));
  if (stored_kind != static_cast<std::uint32_t>(kind))
    throw CheckpointError(F::foreign, name + ": checkpoint of another kind (" +
                                          (stored_kind == 1 ? "rotation" : stored_kind == 2 ? "settling" : "unknown") +
                                          "; expected " + (kind == CheckpointKind::rotation ? "rotation" : "settling") + ")");
  Cursor c{body, 0, name};
  CheckpointIdentity id;
  id.seed = c.take<std::uint64_t>();
  id.case_text = c.take_text();
  id.run_id = c.take_text();
  if (body.size() != body_bytes) throw CheckpointError(F::damaged, name + ": checkpoint is damaged (its size)");
  if (id.seed != expected.seed)
    throw CheckpointError(F::foreign, name + ": checkpoint of another run: run.seed (" + std::to_string(id.seed) +
                                          " in the checkpoint, " + std::to_string(expected.seed) + " in this run's case)");
  if (id.case_text != expected.case_text) {
    // The same case may be written differently by another build (a new key with its default):
    // the caller's comparison decides; without one, the texts must be equal.
    const std::string differs = compare ? compare(id.case_text, expected.case_text) : "its case text differs from this run's";
    if (!differs.empty()) throw CheckpointError(F::foreign, name + ": checkpoint of another case: " + differs);
  }
  if (id.run_id != expected.run_id)
    throw CheckpointError(F::foreign, name + ": checkpoint of another run file (run_id " + id.run_id +
                                          "; the run file's is " + expected.run_id + ")");
  return std::string(body.substr(c.at));
}

CheckpointIdentity checkpoint_identity_of(std::string_view file) {
  const std::string name = "checkpoint";
  if (file.size() < kHeader || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(CheckpointFault::foreign, "not a tumbler checkpoint (no TMBLCKPT header)");
  Cursor c{file.substr(kHeader), 0, name};
  CheckpointIdentity id;
  id.seed = c.take<std::uint64_t>();
  id.case_text = c.take_text();
  id.run_id = c.take_text();
  return id;
}

void write_checkpoint_file(const std::string& path, CheckpointKind kind, const CheckpointIdentity& id,
                           std::string_view payload, bool keep_previous) {
  const std::string tmp = path + ".tmp";
  const std::string bytes = checkpoint_bytes(kind, id, payload);
  // On disk (fsync) before it replaces anything: a crash leaves the old checkpoint or the new.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write checkpoint " + tmp + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error("writing checkpoint " + tmp + " failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error("writing checkpoint " + tmp + " failed: " + std::strerror(errno));
  // The one it replaces stays as .prev: a second name for it (a hard link), so that there is a
  // .ckpt at every moment; the rename then replaces .ckpt in one step.
  if (keep_previous && fs::exists(path)) {
    std::error_code ec;
    fs::remove(path + ".prev", ec);
    fs::create_hard_link(path, path + ".prev", ec);
  }
  fs::rename(tmp, path);
}

CheckpointPayload read_checkpoint_file(const std::string& path, CheckpointKind kind, const CheckpointIdentity& expected,
                                       std::initializer_list<std::uint64_t> legacy_magics, const CaseComparison& compare) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read checkpoint " + path);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw std::runtime_error("reading checkpoint " + path + " failed");
  std::uint64_t head = 0;
  if (bytes.size() >= sizeof head) std::memcpy(&head, bytes.data(), sizeof head);
  for (const std::uint64_t m : legacy_magics)
    if (head == m) {
      if (!expected.run_id.empty())
        throw CheckpointError(CheckpointFault::foreign,
                              path + ": checkpoint without identity (written before format 1) cannot belong to this run file (run_id " +
                                  expected.run_id + ")");
      return {std::move(bytes), true};
    }
  return {checkpoint_payload(bytes, path, kind, expected, compare), false};
}

}  // namespace dem
