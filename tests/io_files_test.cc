// ReadFileBytes, WriteFileAtomic and ScenePrefix.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ErrorOf;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

// The InputError message of calling f, or "" if it does not throw one.
TEST(IoFilesTest, ReadsWholeFileWithNulBytes) {
  TempDir dir;
  const std::string bytes("a\0b\xff", 4);
  WriteText(dir / "f.bin", bytes);
  EXPECT_EQ(ReadFileBytes(dir / "f.bin"), bytes);
}

TEST(IoFilesTest, MissingFileAndFolderAreInputErrors) {
  TempDir dir;
  const std::string missing = dir / "nothing.png";
  std::string message = ErrorOf([&] { ReadFileBytes(missing); });
  EXPECT_TRUE(Has(message, missing));
  EXPECT_TRUE(Has(message, "not found"));
  message = ErrorOf([&] { ReadFileBytes(dir.path().string()); });
  EXPECT_TRUE(Has(message, "folder"));
}

TEST(IoFilesTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir / "out.txt";
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second, longer");
  EXPECT_EQ(ReadFileBytes(path), "second, longer");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  WriteFileAtomic(path, "");
  EXPECT_EQ(ReadFileBytes(path), "");
}

TEST(IoFilesTest, UnwritableFolderNamesThePath) {
  TempDir dir;
  const std::string path = dir / "no_such_folder/out.txt";
  const std::string message = ErrorOf([&] { WriteFileAtomic(path, "x"); });
  EXPECT_TRUE(Has(message, path));
  EXPECT_TRUE(Has(message, "cannot write"));
  // Renaming onto a folder fails: the temporary must be removed.
  std::filesystem::create_directory(dir / "taken");
  EXPECT_TRUE(Has(ErrorOf([&] { WriteFileAtomic(dir / "taken", "x"); }),
                  "cannot write"));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(IoFilesTest, ScenePrefix) {
  EXPECT_EQ(ScenePrefix("dir/box.depth.png"), "dir/box");
  EXPECT_EQ(ScenePrefix("box.depth.pgm"), "box");
  EXPECT_EQ(ScenePrefix("a/b.v2.depth.tif"), "a/b.v2");
  EXPECT_EQ(ScenePrefix("a/b.depth.tiff"), "a/b");
  EXPECT_EQ(ScenePrefix("../shared/abw/abw.test.0.range"),
            "../shared/abw/abw.test.0");
  EXPECT_EQ(ScenePrefix("dir/scan.png"), "dir/scan");
  EXPECT_EQ(ScenePrefix("dir.d/scan"), "dir.d/scan");
  EXPECT_EQ(ScenePrefix("dir/.hidden"), "dir/.hidden");
}

}  // namespace
}  // namespace rangebrep
