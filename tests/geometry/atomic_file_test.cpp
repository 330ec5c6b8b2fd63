#include "geometry/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>

#include "core/error.h"

namespace condor {
namespace {

namespace fs = std::filesystem;

// A fresh folder holding `name` with the text "earlier run".
fs::path folder_with_earlier_file(const std::string& test, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("condor-atomic-file-" + test);
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_file_atomically(dir / name, "earlier run");
  return dir;
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(StagedFile, ReplacesTheEarlierFileOnlyWhenCommitted) {
  const fs::path dir = folder_with_earlier_file("commit", "cells.vtu");
  StagedFile staged(dir / "cells.vtu", [](std::ostream& out) { out << "this run"; });
  // Written under another name: the earlier file is as it was until the commit.
  EXPECT_EQ(read_file(dir / "cells.vtu"), "earlier run");
  EXPECT_EQ(files_in(dir), 2u);
  staged.commit();
  EXPECT_EQ(read_file(dir / "cells.vtu"), "this run");
  EXPECT_EQ(files_in(dir), 1u);
  fs::remove_all(dir);
}

TEST(StagedFile, NeverCommittedLeavesTheEarlierFileAndNoTemporary) {
  const fs::path dir = folder_with_earlier_file("abandon", "cells.vtu");
  {
    StagedFile staged(dir / "cells.vtu", [](std::ostream& out) { out << "this run"; });
    StagedFile moved = std::move(staged);  // the temporary belongs to one object only
    EXPECT_EQ(files_in(dir), 2u);
  }
  EXPECT_EQ(read_file(dir / "cells.vtu"), "earlier run");
  EXPECT_EQ(files_in(dir), 1u);
  fs::remove_all(dir);
}

TEST(StagedFile, AWriterThatThrowsLeavesNothing) {
  const fs::path dir = folder_with_earlier_file("throw", "cells.vtu");
  EXPECT_THROW(StagedFile(dir / "cells.vtu",
                          [](std::ostream& out) {
                            out << "half";
                            throw std::runtime_error("the writer failed");
                          }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "cells.vtu"), "earlier run");
  EXPECT_EQ(files_in(dir), 1u);
  fs::remove_all(dir);
}

TEST(StagedFile, AFolderThatCannotBeWrittenIsAnInputError) {
  const fs::path dir = folder_with_earlier_file("folder", "cells.vtu");
  // A plain file where the folder should be: the temporary file cannot be made.
  EXPECT_THROW(StagedFile(dir / "cells.vtu" / "inner.vtu", [](std::ostream&) {}), InvalidInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace condor
