// Subcommands whose implementation has not landed yet in this build. Each says so plainly and
// exits with code 1; none prints a result. Remove a function here when its command_*.cpp lands.
#include <iostream>

#include "cli/commands.h"

namespace condor::cli {
namespace {
int not_yet(const char* name) {
  std::cerr << "condor " << name << ": not available in this build of condor yet\n";
  return 1;
}
}  // namespace

int run_run(const RunOptions&) {
  return not_yet("run");
}
int run_voxelize(const VoxelizeOptions&) {
  return not_yet("voxelize");
}

}  // namespace condor::cli
