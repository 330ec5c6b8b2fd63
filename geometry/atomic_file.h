#pragma once
// Every file condor writes goes through here: to a temporary name in the target folder, flushed,
// then renamed over the final name. An interrupted or failing run therefore never leaves a
// half-written file under a final name and never destroys an earlier run's file
// (docs/outputs.md, "Atomic writes").

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>

namespace condor {

/// Write `bytes` to `file` atomically; creates the parent folder if needed.
/// Throws InvalidInput naming the file if it cannot be written (permissions, full disk).
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

/// Stream into a temporary file through `write`, then rename it to `file`. If `write` throws,
/// the temporary file is removed and `file` is untouched. Throws InvalidInput as above.
void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(std::ostream&)>& write);

/// Write `file` atomically through a library that takes a file name (assimp, OpenVDB): `write`
/// is called with a temporary path next to `file` (its extension kept last, since some writers
/// look at it) and must create that file; it is then renamed to `file`. If `write` throws, the
/// temporary file is removed and `file` is untouched.
void write_file_atomically_via(const std::filesystem::path& file,
                               const std::function<void(const std::filesystem::path&)>& write);

/// A file written now under a temporary name next to `file` (as write_file_atomically writes it)
/// and renamed to `file` by commit(): so that a file can be made beside other work and still
/// replace the earlier one only once the whole run has succeeded. If `write` throws, nothing is
/// left and the exception propagates; if commit() is never called, the temporary file is removed.
class StagedFile {
 public:
  StagedFile() = default;
  StagedFile(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write);
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&& other) noexcept;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();
  /// Rename the temporary file to its final name. Throws InvalidInput naming the file if it cannot.
  void commit();

 private:
  std::filesystem::path file_, tmp_;
};

/// Read a whole file. Throws InvalidInput naming the file if it is missing, a folder, unreadable
/// or larger than `max_bytes` (`what` names the kind of file in that message: "a design file").
std::string read_file(const std::filesystem::path& file,
                      std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max(),
                      std::string_view what = "this file");

}  // namespace condor
