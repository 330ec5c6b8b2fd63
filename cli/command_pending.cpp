// Subcommands whose implementation has not landed yet in this build. Each says so plainly and
// exits with code 1; none prints a result. Remove a function here when its command_*.cpp lands.
#include <iostream>

#include "cli/commands.h"

namespace condor::cli {
namespace {
[[maybe_unused]] int not_yet(const char* name) {
  std::cerr << "condor " << name << ": not available in this build of condor yet\n";
  return 1;
}
}  // namespace

}  // namespace condor::cli
