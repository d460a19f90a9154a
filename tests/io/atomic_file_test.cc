#include "pushgrasp/io/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushgrasp_atomic_file_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAndReplaces) {
  const fs::path path = dir_ / "a.txt";
  WriteTextFile(path, "first");
  EXPECT_EQ(ReadBytes(path), "first");
  WriteTextFile(path, std::string("se\0cond", 7));
  EXPECT_EQ(ReadBytes(path), std::string("se\0cond", 7));
  EXPECT_THAT(Entries(), ::testing::ElementsAre("a.txt"));
}

TEST_F(AtomicFileTest, TemporaryFileIsBesideTheTarget) {
  const fs::path path = dir_ / "b.bin";
  fs::path seen;
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    seen = tmp;
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(path));
    std::ofstream(tmp) << "x";
  });
  EXPECT_EQ(seen.parent_path(), path.parent_path());
  EXPECT_NE(seen, path);
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(ReadBytes(path), "x");
}

TEST_F(AtomicFileTest, ThrowingWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path path = dir_ / "keep.txt";
  WriteTextFile(path, "old content");
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](const fs::path& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw std::logic_error("writer failed");
                                   }),
               std::logic_error);
  EXPECT_EQ(ReadBytes(path), "old content");
  EXPECT_THAT(Entries(), ::testing::ElementsAre("keep.txt"));

  EXPECT_THROW(WriteFileAtomically(dir_ / "new.txt", [](const fs::path&) { throw IoError("no"); }),
               IoError);
  EXPECT_FALSE(fs::exists(dir_ / "new.txt"));
  EXPECT_THAT(Entries(), ::testing::ElementsAre("keep.txt"));
}

TEST_F(AtomicFileTest, UnwritableTargetsAreIoErrorsNamingThePath) {
  const fs::path missing_dir = dir_ / "no" / "such" / "dir.txt";
  try {
    WriteTextFile(missing_dir, "x");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr(missing_dir.string()));
  }
  const fs::path directory = dir_ / "occupied";
  fs::create_directories(directory / "child");
  try {
    WriteTextFile(directory, "x");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rename"));
  }
  EXPECT_TRUE(fs::is_directory(directory / "child"));
  EXPECT_THAT(Entries(), ::testing::ElementsAre("occupied"));
  EXPECT_THROW(WriteTextFile(fs::path(dir_.string() + "/"), "x"), IoError);
}

TEST_F(AtomicFileTest, NewFilesGetUmaskPermissions) {
  const mode_t old = umask(022);
  WriteTextFile(dir_ / "p.txt", "x");
  umask(old);
  EXPECT_EQ(fs::status(dir_ / "p.txt").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
}

TEST_F(AtomicFileTest, ConcurrentWritersNeverMixContents) {
  const fs::path path = dir_ / "shared.txt";
  const std::string a(100000, 'a'), b(50000, 'b');
  std::thread ta([&] {
    for (int i = 0; i < 50; ++i) WriteTextFile(path, a);
  });
  std::thread tb([&] {
    for (int i = 0; i < 50; ++i) {
      WriteTextFile(path, b);
      const std::string now = ReadBytes(path);
      EXPECT_TRUE(now == a || now == b);
    }
  });
  ta.join();
  tb.join();
  const std::string last = ReadBytes(path);
  EXPECT_TRUE(last == a || last == b);
  EXPECT_THAT(Entries(), ::testing::ElementsAre("shared.txt"));
}

}  // namespace
}  // namespace pushgrasp
