#pragma once
// Output files are written atomically (SPEC §2): to a temporary name in the same folder, flushed,
// then renamed over the final name. An interrupted or failing run therefore never leaves a
// half-written file under a final name and never destroys an earlier run's file.

#include <filesystem>
#include <functional>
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

/// Read a whole file. Throws InvalidInput naming the file if it cannot be read.
std::string read_file(const std::filesystem::path& file);

}  // namespace condor
