// ModuleSearchPath and LoadModule, on the real PCD module (PUSHGRASP_IO_PCL_MODULE, its build-tree
// file). Each test runs in its own process (gtest_discover_tests), so setenv stays in the test.

#include "pushgrasp/io/module_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

using ::testing::HasSubstr;

const fs::path kBuildModule = PUSHGRASP_IO_PCL_MODULE;

// A fresh folder under the system's temporary directory, removed at the end of the test.
class ModuleLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv(kModuleDirEnv);
    dir_ = fs::temp_directory_path() / ("pushgrasp_module_loader_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ModuleLoaderTest, SearchesBesideTheLibraryThenTheBuildTree) {
  const auto paths = ModuleSearchPath(kBuildModule);
  ASSERT_EQ(paths.size(), 2u);
#if PUSHGRASP_IO_SHARED
  // libpushgrasp_io.so is in the build tree's io folder, beside the module: <that
  // folder>/pushgrasp/.
  EXPECT_EQ(paths[0], kBuildModule.parent_path() / "pushgrasp" / kBuildModule.filename());
#else
  // io is inside this executable: <libdir>/pushgrasp/ relative to its folder.
  EXPECT_EQ(paths[0].parent_path().filename(), "pushgrasp");
#endif
  EXPECT_EQ(paths[1], kBuildModule);
}

TEST_F(ModuleLoaderTest, TheEnvironmentFolderComesFirst) {
  setenv(kModuleDirEnv, dir_.c_str(), 1);
  const auto paths = ModuleSearchPath(kBuildModule);
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(paths[0], dir_ / kBuildModule.filename());
  EXPECT_EQ(paths[2], kBuildModule);
}

TEST_F(ModuleLoaderTest, LoadsTheFirstFileThatExists) {
  fs::copy_file(kBuildModule, dir_ / kBuildModule.filename());
  setenv(kModuleDirEnv, dir_.c_str(), 1);
  const LoadedModule m = LoadModule(kBuildModule, "pushgrasp_io_pcl_module");
  EXPECT_EQ(m.path, dir_ / kBuildModule.filename());
  EXPECT_NE(m.entry, nullptr);

  unsetenv(kModuleDirEnv);
  EXPECT_EQ(LoadModule(kBuildModule, "pushgrasp_io_pcl_module").path, kBuildModule);
}

TEST_F(ModuleLoaderTest, TheErrorNamesEveryFileTriedAndWhy) {
  setenv(kModuleDirEnv, dir_.c_str(), 1);
  const fs::path missing = "/nonexistent/libpushgrasp_missing.so";
  try {
    LoadModule(missing, "entry");
    FAIL() << "no module exists";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    for (const fs::path& p : ModuleSearchPath(missing)) {
      EXPECT_THAT(what, HasSubstr(p.string() + ": no such file"));
    }
    EXPECT_THAT(what, HasSubstr(kModuleDirEnv));
  }
}

TEST_F(ModuleLoaderTest, AFileThatIsNotAModuleIsSkipped) {
  // Not a shared object in the environment's folder; a module without the entry in the build tree.
  std::FILE* f = std::fopen((dir_ / kBuildModule.filename()).c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("not an ELF file\n", f);
  std::fclose(f);
  setenv(kModuleDirEnv, dir_.c_str(), 1);
  try {
    LoadModule(kBuildModule, "no_such_entry");
    FAIL() << "no candidate exports the entry";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr((dir_ / kBuildModule.filename()).string() + ": "));
    EXPECT_THAT(what, HasSubstr(kBuildModule.string() + ": no symbol no_such_entry"));
  }
}

}  // namespace
}  // namespace pushgrasp
