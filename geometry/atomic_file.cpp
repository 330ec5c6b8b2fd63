#include "geometry/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <utility>

#include "core/error.h"

namespace condor {
namespace {

// A fresh name next to `final_path` (same folder, so the rename is atomic); creates the folder.
std::filesystem::path temporary_path_for(const std::filesystem::path& final_path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = final_path.parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InvalidInput(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  }
  std::filesystem::path tmp = final_path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  // Keep the extension last: some writers (assimp) look at it.
  tmp += final_path.extension();
  return tmp;
}

void remove_quietly(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::remove(file, ec);
}

}  // namespace

void write_file_atomically_via(const std::filesystem::path& file,
                               const std::function<void(const std::filesystem::path&)>& write) {
  const std::filesystem::path tmp = temporary_path_for(file);
  try {
    write(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw InvalidInput(file.string() + ": cannot write the file (" + ec.message() + ")");
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
}

void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write) {
  write_file_atomically_via(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InvalidInput(file.string() + ": cannot write (" + std::strerror(errno) + ")");
    write(out);
    out.flush();
    if (!out) throw InvalidInput(file.string() + ": write failed (disk full?)");
  });
}

void write_file_atomically(const std::filesystem::path& file, std::string_view bytes) {
  write_file_atomically(file, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

StagedFile::StagedFile(const std::filesystem::path& file,
                       const std::function<void(std::ostream&)>& write)
    : file_(file), tmp_(temporary_path_for(file)) {
  try {
    std::ofstream out(tmp_, std::ios::binary | std::ios::trunc);
    if (!out) throw InvalidInput(file.string() + ": cannot write (" + std::strerror(errno) + ")");
    write(out);
    out.flush();
    if (!out) throw InvalidInput(file.string() + ": write failed (disk full?)");
  } catch (...) {
    remove_quietly(tmp_);
    throw;
  }
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : file_(std::move(other.file_)), tmp_(std::exchange(other.tmp_, {})) {}

StagedFile& StagedFile::operator=(StagedFile&& other) noexcept {
  if (this != &other) {
    if (!tmp_.empty()) remove_quietly(tmp_);
    file_ = std::move(other.file_);
    tmp_ = std::exchange(other.tmp_, {});
  }
  return *this;
}

StagedFile::~StagedFile() {
  if (!tmp_.empty()) remove_quietly(tmp_);
}

void StagedFile::commit() {
  CONDOR_CHECK(!tmp_.empty());
  std::error_code ec;
  std::filesystem::rename(tmp_, file_, ec);
  if (ec) throw InvalidInput(file_.string() + ": cannot write the file (" + ec.message() + ")");
  tmp_.clear();
}

std::string read_file(const std::filesystem::path& file, std::uintmax_t max_bytes,
                      std::string_view what) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InvalidInput(file.string() + ": is a folder, not a file");
  if (!std::filesystem::is_regular_file(file, ec))
    throw InvalidInput(file.string() + ": no such file");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_bytes)
    throw InvalidInput(file.string() + ": " + std::to_string(size) + " bytes is too large for " +
                       std::string(what));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidInput(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InvalidInput(file.string() + ": cannot read (" + std::strerror(errno) + ")");
  return ss.str();
}

}  // namespace condor
