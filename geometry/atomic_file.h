#pragma once
// Atomic output (SPEC §2): write under a temporary name in the target folder, then rename over
// the final name, so an interrupted run never leaves a half-written file under a final name.

#include <filesystem>

namespace condor {

/// A fresh temporary name next to `final_path` (same folder, so rename is atomic). Creates the
/// folder if needed; throws InvalidInput naming the folder if it cannot.
std::filesystem::path temporary_path_for(const std::filesystem::path& final_path);

/// Rename `temporary` to `final_path`, replacing it. On failure removes `temporary` and throws
/// InvalidInput naming `final_path`.
void commit_temporary(const std::filesystem::path& temporary,
                      const std::filesystem::path& final_path);

}  // namespace condor
