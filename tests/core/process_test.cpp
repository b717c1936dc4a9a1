// Tests of core/process.*: the one PATH rule of the commands' external programs, and spawning.
#include "core/process.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "cli_support.hpp"

namespace totalsim::scenarios {
namespace {

namespace fs = std::filesystem;

/// Sets PATH for the test's duration and restores it after.
class PathGuard {
 public:
  explicit PathGuard(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    if (value) {
      ::setenv("PATH", value->c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }
  ~PathGuard() {
    if (old_) {
      ::setenv("PATH", old_->c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }

 private:
  std::optional<std::string> old_;
};

void MakeFile(const fs::path& path, bool executable) {
  std::ofstream(path) << "#!/bin/sh\n";
  ::chmod(path.c_str(), executable ? 0755 : 0644);
}

TEST(FindOnPathTest, TakesTheFirstExecutableRegularFileInPathOrder) {
  const testing::TempDir tmp("totalsim_find_on_path");
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b", c = tmp.path() / "c";
  fs::create_directories(a);
  fs::create_directories(b);
  fs::create_directories(c);
  MakeFile(a / "tool", /*executable=*/false);  // not executable: passed over
  fs::create_directories(b / "tool");          // a directory: passed over
  MakeFile(c / "tool", /*executable=*/true);
  MakeFile(b / "other", /*executable=*/true);
  const PathGuard path(a.string() + ":" + b.string() + ":" + c.string());
  EXPECT_EQ(FindOnPath("tool"), (c / "tool").string());
  EXPECT_EQ(FindOnPath("other"), (b / "other").string());
  EXPECT_EQ(FindOnPath("missing"), std::nullopt);
}

TEST(FindOnPathTest, AnEmptyEntryIsTheCurrentDirectory) {
  const testing::TempDir tmp("totalsim_find_on_path");
  MakeFile(tmp.path() / "here", /*executable=*/true);
  const fs::path before = fs::current_path();
  fs::current_path(tmp.path());
  {
    const PathGuard path(std::string("/nonexistent::"));
    EXPECT_EQ(FindOnPath("here"), std::string("./here"));
  }
  fs::current_path(before);
}

TEST(FindOnPathTest, NoPathFindsNothing) {
  const PathGuard path(std::nullopt);
  EXPECT_EQ(FindOnPath("sh"), std::nullopt);
}

}  // namespace
}  // namespace totalsim::scenarios
