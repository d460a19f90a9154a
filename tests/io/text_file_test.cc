#include "pushgrasp/io/text_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pushgrasp/io/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("pushgrasp_text_file_" + std::to_string(getpid()) + name);
}

std::string ErrorOf(const fs::path& path, std::uintmax_t max_bytes) {
  try {
    ReadTextFile(path, max_bytes);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(TextFileTest, ReadsAWholeFileWithinTheLimit) {
  const fs::path path = Temp("ok.txt");
  std::ofstream(path) << "a: 1\nb: 2\n";
  EXPECT_EQ(ReadTextFile(path, 10), "a: 1\nb: 2\n");
  EXPECT_THAT(ErrorOf(path, 9), HasSubstr("larger than the limit of 9 bytes"));
  fs::remove(path);
}

TEST(TextFileTest, EndlessAndMissingFilesAreIoErrors) {
  // --config /dev/zero used to read until memory ran out.
  EXPECT_THAT(ErrorOf("/dev/zero", kMaxTextFileBytes), HasSubstr("/dev/zero: larger than"));
  EXPECT_THAT(ErrorOf(Temp("missing.txt"), 100), HasSubstr("no such file"));
  EXPECT_THAT(ErrorOf(fs::temp_directory_path(), 100), HasSubstr("is a directory"));
  const fs::path loop = Temp("loop");
  fs::remove(loop);
  fs::create_symlink(loop, loop);
  EXPECT_THAT(ErrorOf(loop, 100), HasSubstr(loop.string()));
  fs::remove(loop);
  EXPECT_THAT(ErrorOf(std::string(5000, 'x'), 100), HasSubstr("xxx"));
}

TEST(TextFileTest, LongValuesAreQuotedShort) {
  EXPECT_EQ(QuoteForMessage("abc"), "'abc'");
  const std::string quoted = QuoteForMessage(std::string(50'000'000, 'x'));
  EXPECT_LT(quoted.size(), 100u);
  EXPECT_THAT(quoted, HasSubstr("(50000000 characters)"));
}

}  // namespace
}  // namespace pushgrasp
