#include "engine/io/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

TEST(WriteFileAtomic, ReplacesContentAndLeavesNoTemporaryFiles) {
  const auto dir = testing::TempDir();
  const std::string path = (dir / "a.txt").string();
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second, longer");
  EXPECT_EQ(ReadTextFile(path), "second, longer");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(WriteFileAtomic, UnwritablePlaceNamesTheFile) {
  const auto dir = testing::TempDir();
  const std::string path = (dir / "no" / "such" / "dir" / "x.yaml").string();
  try {
    WriteFileAtomic(path, "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

TEST(ReadTextFile, MissingFileNamesTheFile) {
  const std::string msg = testing::InputErrorOf([] { ReadTextFile("/nonexistent/clicks.json"); });
  EXPECT_NE(msg.find("/nonexistent/clicks.json: cannot read"), std::string::npos) << msg;
}

}  // namespace
}  // namespace mt
