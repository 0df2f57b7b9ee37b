// A failed write names the file asked for and the system's reason, and leaves nothing behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "bestpick/core/error.hpp"
#include "bestpick/core/file_io.hpp"
#include "test_util.hpp"

namespace bestpick {
namespace {

namespace fs = std::filesystem;

// The temporary name the next write of `target` will use: TemporaryPathBeside counts up by one per call.
std::string NextTemporaryOf(const std::string& target) {
  const std::string now = TemporaryPathBeside(target);
  const fs::path path(now);
  const std::string stem = path.stem().string();  // ".picks.tmp<pid>-<n>"
  const std::size_t dash = stem.rfind('-');
  const int next = std::stoi(stem.substr(dash + 1)) + 1;
  return (path.parent_path() / (stem.substr(0, dash + 1) + std::to_string(next) + path.extension().string())).string();
}

std::string MessageOf(const std::string& target, const std::string& bytes) {
  try {
    WriteFileAtomic(target, bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// /dev/full takes no byte (ENOSPC): a link to it at the temporary name makes the write hit a full disk.
TEST(FileIo, FullDiskNamesTheTargetAndTheReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  testing::ScratchDir dir;
  const std::string target = dir.file("picks.json");
  fs::create_symlink("/dev/full", NextTemporaryOf(target));
  const std::string message = MessageOf(target, std::string(1 << 16, 'x'));
  EXPECT_EQ(message, target + ": write failed: No space left on device");
  EXPECT_EQ(message.find(".tmp"), std::string::npos) << message;
  EXPECT_EQ(dir.num_entries(), 0);  // the temporary (here the link) is gone, and no target appeared
}

TEST(FileIo, FailedWriteKeepsTheOlderFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  testing::ScratchDir dir;
  const std::string target = dir.file("picks.json");
  dir.write("picks.json", "older");
  fs::create_symlink("/dev/full", NextTemporaryOf(target));
  EXPECT_NE(MessageOf(target, "new").find("No space left on device"), std::string::npos);
  EXPECT_EQ(ReadFile(target), "older");
  EXPECT_EQ(dir.num_entries(), 1);
}

TEST(FileIo, ReadOnlyFolderNamesTheTargetAndTheReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into a read-only folder";
  testing::ScratchDir dir;
  fs::create_directory(dir.file("locked"));
  const std::string target = dir.file("locked/picks.json");
  ::chmod(dir.file("locked").c_str(), 0555);
  const std::string message = MessageOf(target, "x");
  ::chmod(dir.file("locked").c_str(), 0755);
  EXPECT_EQ(message, target + ": cannot open for writing: Permission denied");
  EXPECT_TRUE(fs::is_empty(dir.file("locked")));
}

// The same message as the read-only folder's, with a reason even root meets.
TEST(FileIo, MissingFolderNamesTheTargetAndTheReason) {
  testing::ScratchDir dir;
  const std::string target = dir.file("gone/picks.json");
  EXPECT_EQ(MessageOf(target, "x"), target + ": cannot open for writing: No such file or directory");
  EXPECT_EQ(dir.num_entries(), 0);
}

TEST(FileIo, RenameFailureNamesTheTarget) {
  testing::ScratchDir dir;
  fs::create_directories(dir.file("picks.json/inside"));  // a folder where the file should go
  const std::string message = MessageOf(dir.file("picks.json"), "x");
  EXPECT_EQ(message.rfind(dir.file("picks.json") + ": cannot write: ", 0), 0u) << message;
  EXPECT_EQ(message.find(".tmp"), std::string::npos) << message;
  EXPECT_EQ(dir.num_entries(), 1);
}

}  // namespace
}  // namespace bestpick
