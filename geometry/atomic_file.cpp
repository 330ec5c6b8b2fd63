#include "geometry/atomic_file.h"

#include <atomic>
#include <string>
#include <system_error>
#include <unistd.h>

#include "core/error.h"

namespace condor {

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

void commit_temporary(const std::filesystem::path& temporary,
                      const std::filesystem::path& final_path) {
  std::error_code ec;
  std::filesystem::rename(temporary, final_path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(temporary, ec);
    throw InvalidInput(final_path.string() + ": cannot write the file (" + why + ")");
  }
}

}  // namespace condor
