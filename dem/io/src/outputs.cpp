#include "dem/io/outputs.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "h5/h5.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

constexpr char kPngSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
constexpr char kSoftware[] = "Software\0tumbler";  // the tEXt chunk's keyword, NUL, text

std::string head_of(const std::string& path, std::size_t n) {
  std::ifstream f(path, std::ios::binary);
  std::string s(n, '\0');
  f.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(f.gcount()));
  return s;
}

bool hdf5_by_tumbler(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  try {
    const h5::Handle f = h5::open_file(path, false);
    const auto has = [&](const char* name) { return H5Aexists(f.get(), name) > 0; };
    if (has("written_by")) {
      const auto v = h5::read_attribute(f.get(), "written_by");
      return std::holds_alternative<std::string>(v) && std::get<std::string>(v).rfind("tumbler", 0) == 0;
    }
    // Written before the attribute: a run file, or a reduced-model prediction.
    return (has("case_toml") && has("git_revision")) || (has("pattern") && has("solver_stats"));
  } catch (const h5::Error&) {
    return false;
  }
}

std::string whole(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

bool png_by_tumbler(const std::string& path) {
  const std::string bytes = whole(path);
  return bytes.size() > 8 && bytes.compare(0, 8, kPngSignature, 8) == 0 &&
         bytes.find("tEXt" + std::string(kSoftware, sizeof kSoftware - 1)) != std::string::npos;
}

void put_be32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}

// The folder `path` goes into, created when missing; refused when it is not a folder.
void make_folder_of(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) throw OutputError("cannot create the folder " + dir.string() + " for " + path + ": " + ec.message());
  } else if (!fs::is_directory(dir, ec)) {
    throw OutputError(path + ": " + dir.string() + " is not a folder");
  }
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

bool written_by_tumbler(const std::string& path, OutputKind kind, const std::string& header) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  switch (kind) {
    case OutputKind::hdf5: return hdf5_by_tumbler(path);
    case OutputKind::png: return png_by_tumbler(path);
    case OutputKind::text: {
      return !header.empty() && head_of(path, header.size()) == header;
    }
    case OutputKind::sidecar: return true;
  }
  return false;
}

void claim_output(const OutputClaim& out, bool force, const std::vector<std::string>& inputs) {
  const fs::path p(out.path);
  for (const std::string& in : inputs)
    if (!in.empty() && same_file(p, in))
      throw OutputError(out.path + " is an input of this command (" + in + "); refusing to write onto it");
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) throw OutputError(out.path + " is a folder; refusing to replace it (name a file)");
    if (!fs::is_regular_file(st)) throw OutputError(out.path + " is not a regular file (a device or socket?); refusing to replace it");
    if (!force) throw OutputError(out.path + " exists; refusing to overwrite it (use --force to replace it)");
    if (!written_by_tumbler(out.path, out.kind, out.header))
      throw OutputError(out.path + " exists and was not written by tumbler (it is not the kind of file this command writes); "
                        "refusing to replace it, also with --force");
  }
  make_folder_of(out.path);
}

void claim_output_dir(const std::string& dir, const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs)
    if (!in.empty() && same_file(dir, in)) throw OutputError(dir + " is an input of this command; refusing to write into it");
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir)) throw OutputError(dir + " exists and is not a folder; refusing to replace it");
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the folder " + dir + ": " + ec.message());
}

std::string png_with_software_text(std::string png) {
  // A PNG ends with its IEND chunk: length 0, "IEND", CRC (12 bytes).
  if (png.size() < 8 + 12 || png.compare(0, 8, kPngSignature, 8) != 0 || png.compare(png.size() - 8, 4, "IEND") != 0)
    throw std::runtime_error("not a PNG stream (no IEND chunk at its end)");
  const std::string body = "tEXt" + std::string(kSoftware, sizeof kSoftware - 1);
  std::string chunk;
  put_be32(chunk, static_cast<std::uint32_t>(body.size() - 4));
  chunk += body;
  put_be32(chunk, static_cast<std::uint32_t>(::crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  png.insert(png.size() - 12, chunk);
  return png;
}

void mark_png(const std::string& path) {
  const std::string marked = png_with_software_text(whole(path)), tmp = path + ".mark.tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(marked.data(), static_cast<std::streamsize>(marked.size()));
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

OutputLock::OutputLock(const std::string& path) : lock_path_(path + ".lock") {
  make_folder_of(path);
  // The holder removes the file when it is done: a lock taken on a file that was removed (or
  // replaced) meanwhile is no lock, and is taken again on the file the path now names.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError("cannot create the lock " + lock_path_ + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw OutputError(path + " is being written by another tumbler process (it holds " + lock_path_ +
                        "); refusing to write it at the same time");
    }
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      return;
    ::close(fd_);
    fd_ = -1;
  }
  throw OutputError("cannot take the lock " + lock_path_ + ": it keeps being replaced");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

}  // namespace dem
