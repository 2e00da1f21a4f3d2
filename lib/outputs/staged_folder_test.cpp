// StagedWrites(folder), the emit stage's all-or-nothing set: the folder is replaced as a whole, a user's
// other entries (files, folders, links) come along, and a failed set leaves the folder and its parent as
// they were.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "atomic_file.h"
#include "test_support.h"

namespace nk {
namespace {

namespace fs = std::filesystem;

size_t entries(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

TEST(StagedFolder, ReplacesItsFilesTogetherAndKeepsTheUsersOwn) {
  const test::ScratchDir dir("staged_keep");
  const std::string out = dir / "out";
  fs::create_directories(out + "/mine");
  test::write_file(out, "a.txt", "old a");
  test::write_file(out, "notes.txt", "mine");
  test::write_file(out + "/mine", "deep.txt", "deeper");
  fs::create_symlink("notes.txt", out + "/link");
  {
    StagedWrites files(out);
    files.write_text(out + "/a.txt", "new a");
    files.write_text(out + "/b.txt", "new b");
    EXPECT_EQ(test::read_file(out + "/a.txt"), "old a");  // nothing visible before the commit
    EXPECT_FALSE(fs::exists(out + "/b.txt"));
    files.commit();
  }
  EXPECT_EQ(test::read_file(out + "/a.txt"), "new a");
  EXPECT_EQ(test::read_file(out + "/b.txt"), "new b");
  EXPECT_EQ(test::read_file(out + "/notes.txt"), "mine");
  EXPECT_EQ(test::read_file(out + "/mine/deep.txt"), "deeper");
  EXPECT_EQ(fs::read_symlink(out + "/link"), "notes.txt");
  EXPECT_EQ(entries(out), 5u);
  EXPECT_EQ(entries(dir.path), 1u);  // the staging folder and the previous folder are gone
}

TEST(StagedFolder, AFailedWriteLeavesEverythingAsItWas) {
  const test::ScratchDir dir("staged_fail");
  const std::string out = dir / "out";
  fs::create_directories(out);
  test::write_file(out, "a.txt", "old a");
  {
    StagedWrites files(out);
    files.write_text(out + "/a.txt", "new a");
    EXPECT_THROW(files.write(out + "/b.exr", [](const std::string&) { throw std::runtime_error("disk full"); }),
                 std::runtime_error);
  }  // destroyed uncommitted, as an exception leaves it
  EXPECT_EQ(test::read_file(out + "/a.txt"), "old a");
  EXPECT_EQ(entries(out), 1u);
  EXPECT_EQ(entries(dir.path), 1u);
}

TEST(StagedFolder, CreatesAMissingFolderAndRefusesFilesElsewhere) {
  const test::ScratchDir dir("staged_new");
  const std::string out = dir / "new/out";
  StagedWrites files(out);
  EXPECT_THROW(files.write_text(dir / "elsewhere.txt", "x"), std::logic_error);
  files.write_text(out + "/a.txt", "a");
  EXPECT_THROW(files.write_text(out + "/a.txt", "again"), std::logic_error);
  files.commit();
  EXPECT_EQ(test::read_file(out + "/a.txt"), "a");
  EXPECT_EQ(entries(dir / "new"), 1u);
}

// `nkc compile --out .`: the working directory is not swapped away from under the process (its files are
// replaced one by one instead), so that the folder the user is in still shows the outputs.
TEST(StagedFolder, TheWorkingDirectoryIsWrittenInPlace) {
  const test::ScratchDir dir("staged_cwd");
  const fs::path before = fs::current_path();
  fs::current_path(dir.path);
  {
    StagedWrites files(".");
    files.write_text("./a.txt", "a");
    files.commit();
  }
  EXPECT_EQ(test::read_file("a.txt"), "a");  // read through the working directory: the same folder
  EXPECT_TRUE(fs::equivalent(fs::current_path(), dir.path));
  fs::current_path(before);
  EXPECT_EQ(entries(dir.path), 1u);
}

}  // namespace
}  // namespace nk
