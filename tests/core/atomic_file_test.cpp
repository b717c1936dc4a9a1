// Tests of core/atomic_file.* and core/hash.hpp: files that appear complete or not at all, and
// the FNV-1a fingerprints.
#include "core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "cli_support.hpp"
#include "core/hash.hpp"

namespace totalsim {
namespace {

namespace fs = std::filesystem;

std::size_t CountEntries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFileTest, TheFinalFileAppearsOnlyAtCommit) {
  const testing::TempDir tmp("totalsim_atomic_file");
  const fs::path path = tmp.path() / "out.txt";
  testing::WriteFile(path, "old");
  {
    AtomicFile file(path);
    file.Write("new ");
    file.Write("content");
    EXPECT_EQ(testing::ReadFile(path), "old");  // not replaced yet
    EXPECT_TRUE(fs::exists(file.temp_path()));
    EXPECT_EQ(file.temp_path().parent_path(), path.parent_path());
    file.Commit();
  }
  EXPECT_EQ(testing::ReadFile(path), "new content");
  EXPECT_EQ(CountEntries(tmp.path()), 1u);  // no temporary left
}

TEST(AtomicFileTest, AnUncommittedFileLeavesTheOldOneAndNoTemporary) {
  const testing::TempDir tmp("totalsim_atomic_file");
  const fs::path path = tmp.path() / "out.txt";
  testing::WriteFile(path, "old");
  {
    AtomicFile file(path);
    file.Write("half");
  }
  EXPECT_EQ(testing::ReadFile(path), "old");
  EXPECT_EQ(CountEntries(tmp.path()), 1u);
}

TEST(AtomicFileTest, AnUnwritableDirectoryNamesThePathAndTheReason) {
  try {
    AtomicFile file("/nonexistent_dir_for_test/out.txt");
    FAIL() << "no error";
  } catch (const OutputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent_dir_for_test/out.txt"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  }
}

TEST(AtomicFileTest, WriteFileAtomicallyReplacesTheWholeFile) {
  const testing::TempDir tmp("totalsim_atomic_file");
  const fs::path path = tmp.path() / "a.json";
  WriteFileAtomically(path, "{\"x\": 1}\n");
  WriteFileAtomically(path, "{}\n");
  EXPECT_EQ(testing::ReadFile(path), "{}\n");
}

TEST(TemporaryFilesTest, TheOwnerIsParsedFromBothNameForms) {
  EXPECT_EQ(TemporaryFileOwner(".summary.json.tmp-1234"), 1234);
  EXPECT_EQ(TemporaryFileOwner("snapshot.png.tmp-77"), 77);
  EXPECT_EQ(TemporaryFileOwner("summary.json"), -1);
  EXPECT_EQ(TemporaryFileOwner(".tmp-12"), -1);
  EXPECT_EQ(TemporaryFileOwner("a.tmp-12x"), -1);
}

TEST(TemporaryFilesTest, OnlyTemporariesOfDeadProcessesAreRemoved) {
  const testing::TempDir tmp("totalsim_atomic_file");
  // A pid far above pid_max (4194304 at most on Linux) belongs to no process.
  testing::WriteFile(tmp.path() / ".a.csv.tmp-999999999", "x");
  const std::string mine = ".b.csv.tmp-" + std::to_string(::getpid());
  testing::WriteFile(tmp.path() / mine, "x");
  testing::WriteFile(tmp.path() / "keep.csv", "x");
  EXPECT_EQ(RemoveStaleTemporaries(tmp.path()), 1);
  EXPECT_FALSE(fs::exists(tmp.path() / ".a.csv.tmp-999999999"));
  EXPECT_TRUE(fs::exists(tmp.path() / mine));
  EXPECT_TRUE(fs::exists(tmp.path() / "keep.csv"));
  EXPECT_EQ(RemoveStaleTemporaries(tmp.path() / "missing"), 0);
}

TEST(Fnv1a64Test, MatchesThePublishedTestVectors) {
  // Offset basis for the empty input; single characters from the FNV reference test suite.
  EXPECT_EQ(Fnv1a64Hex(""), "0xcbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "0xaf63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "0x85944171f73967e8");
}

TEST(Fnv1a64Test, IncrementalHashingEqualsHashingTheWhole) {
  Fnv1a64Hash hash;
  hash.Add("foo");
  hash.Add("");
  hash.Add("bar");
  EXPECT_EQ(hash.hex(), Fnv1a64Hex("foobar"));
}

}  // namespace
}  // namespace totalsim
