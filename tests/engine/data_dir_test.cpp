// Where the program's data is (engine/data_dir.h). The installed case, a moved prefix's own
// share/uavsim, is consumer.install_and_build's (tests/consumer/run-test).
#include "uavsim/engine/data_dir.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace uavsim::engine {
namespace {

namespace fs = std::filesystem;

/// Sets UAVSIM_DATA_DIR for one test and puts back what it was.
class DataDirEnv {
 public:
  explicit DataDirEnv(const char* value) {
    if (const char* old = std::getenv("UAVSIM_DATA_DIR")) old_ = old;
    Set(value);
  }
  ~DataDirEnv() { Set(old_ ? old_->c_str() : nullptr); }

 private:
  static void Set(const char* value) {
    if (value) {
      setenv("UAVSIM_DATA_DIR", value, 1);
    } else {
      unsetenv("UAVSIM_DATA_DIR");
    }
  }

  std::optional<std::string> old_;
};

TEST(DataDir, IsTheEnvironmentsFolderWhenSet) {
  DataDirEnv env("/somewhere/else");
  EXPECT_EQ(DataDir(), fs::path("/somewhere/else"));
  EXPECT_EQ(AssetsDir(), fs::path("/somewhere/else/assets"));
  EXPECT_EQ(ReportScript(), fs::path("/somewhere/else/scripts/report"));
}

TEST(DataDir, IsTheSourceTreeForAProgramNotInstalled) {
  DataDirEnv env(nullptr);
  // A test program lives in the build tree, with no share/uavsim beside its bin folder.
  EXPECT_TRUE(fs::is_regular_file(AssetsDir() / "models" / "quadrotor.obj")) << AssetsDir();
  EXPECT_TRUE(fs::is_regular_file(ReportScript())) << ReportScript();
  EXPECT_TRUE(fs::is_regular_file(DataDir() / "CMakeLists.txt")) << DataDir();
}

TEST(DataDir, AnEmptyEnvironmentValueCountsAsUnset) {
  DataDirEnv empty("");
  const fs::path with_empty = DataDir();
  DataDirEnv unset(nullptr);
  EXPECT_EQ(with_empty, DataDir());
}

}  // namespace
}  // namespace uavsim::engine
