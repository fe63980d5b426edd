// SPDX-License-Identifier: MIT
// WriteFileAtomic: old file or complete new one, never a truncated one.
#include "motif/stream/atomic_file.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "support/temp_dir.h"

namespace motif::stream {
namespace {

namespace fs = std::filesystem;

using motif::testing::ReadFile;

// One folder per test, named after it.
struct TestDir : motif::testing::TempDir {
  TestDir() : TempDir(std::string("atomic_") + ::testing::UnitTest::GetInstance()->current_test_info()->name()) {}
};

TEST(AtomicFile, CreatesAndReplacesWithoutLeavingTemporaries) {
  TestDir dir;
  const fs::path out = dir.path / "out.json";
  ASSERT_TRUE(WriteFileAtomic(out.string(), "first").ok());
  EXPECT_EQ(ReadFile(out), "first");
  ASSERT_TRUE(WriteFileAtomic(out.string(), "second, longer").ok());
  EXPECT_EQ(ReadFile(out), "second, longer");
  ASSERT_TRUE(WriteFileAtomic(out.string(), "").ok());
  EXPECT_EQ(ReadFile(out), "");
  EXPECT_EQ(dir.TempFiles(), 0);
}

TEST(AtomicFile, SymlinkStaysALinkAndDevicesAreWrittenInPlace) {
  TestDir dir;
  const fs::path target = dir.path / "target.json", link = dir.path / "link.json";
  ASSERT_TRUE(WriteFileAtomic(target.string(), "old").ok());
  fs::create_symlink(target, link);
  ASSERT_TRUE(WriteFileAtomic(link.string(), "new").ok());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(ReadFile(target), "new");
  ASSERT_TRUE(WriteFileAtomic("/dev/null", "nothing").ok());
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(AtomicFile, ErrorsNameThePath) {
  TestDir dir;
  const auto missing = WriteFileAtomic((dir.path / "no" / "such" / "out.json").string(), "x");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().ToString().find("out.json: cannot open for writing"), std::string::npos);
  const auto folder = WriteFileAtomic(dir.path.string(), "x");
  ASSERT_FALSE(folder.ok());
  EXPECT_EQ(dir.TempFiles(), 0);
}

// A writer killed while the bytes are going out leaves the old file in place. (Writing in place
// would have truncated it by then; the test waits for the temporary file, so it also fails if
// there is none.)
TEST(AtomicFile, KilledWriterLeavesTheOldFile) {
  TestDir dir;
  const fs::path out = dir.path / "out.json";
  ASSERT_TRUE(WriteFileAtomic(out.string(), "old").ok());
  const std::string big(std::size_t{64} << 20, 'x');
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    (void)WriteFileAtomic(out.string(), big);
    _exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    seen = dir.TempFiles() > 0;
    if (!seen) std::this_thread::yield();
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(seen) << "no temporary file appeared";
  const std::string now = ReadFile(out);
  EXPECT_TRUE(now == "old" || now == big) << now.size() << " bytes";
}

}  // namespace
}  // namespace motif::stream
