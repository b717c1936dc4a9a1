// Tests of `totalsim place` (apps/totalsim/place_command.cpp): the real binary on a small
// symmetric scenario in a temporary folder; its files, their contents and its exit codes are
// checked against the contract in its --help.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace totalsim::testing;  // NOLINT(google-build-using-namespace)

/// Three beacons bunched on a 1.5 m circle, a disc-shaped workspace (a square here, smaller
/// than the circle), a short run for --validate. Line numbers matter.
constexpr const char* kPlaceScenario =
    "name: place_cli\n"                                                       // 1
    "duration_s: 1\n"                                                         // 2
    "arena: {size_m: [4, 4]}\n"                                               // 3
    "beacons:\n"                                                              // 4
    "  - {id: 1, position: [1.5, 0]}\n"                                       // 5
    "  - {id: 2, position: [1.299038, 0.75]}\n"                               // 6
    "  - {id: 3, position: [0.75, 1.299038]}\n"                               // 7
    "robot: {start: {x: 0, y: 0, theta_deg: 0}}\n"                            // 8
    "controller: {waypoints: [[0.3, 0]]}\n"                                   // 9
    "sensor: {rotation_hz: 10}\n"                                             // 10
    "place:\n"                                                                // 11
    "  region: circle\n"                                                      // 12
    "  circle_radius_m: 1.5\n"                                                // 13
    "  grid_step_m: 0.2\n"                                                    // 14
    "  starts: 8\n"                                                           // 15
    "  workspace: [[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]]\n";  // 16

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadFile(path)); }

TEST(PlaceCliTest, WritesARunnableScenarioReportsAndPictures) {
  const TempDir tmp;
  const fs::path input = tmp.path() / "in.yaml";
  WriteFile(input, kPlaceScenario);
  const fs::path out = tmp.path() / "out";
  const CliResult r = RunCli({"place", input.string(), "--out", out.string(), "--max-evals", "80",
                              "--validate", "1", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("objective"));
  EXPECT_EQ(r.err.find("gnuplot"), std::string::npos) << "gnuplot stays quiet: " << r.err;
  const nlohmann::json report = ReadJson(out / "report.json");
  for (const auto& f : report.at("files")) EXPECT_TRUE(fs::exists(out / f.get<std::string>())) << f;
  EXPECT_TRUE(fs::exists(out / "placement.png"));
  EXPECT_TRUE(fs::exists(out / "convergence.png"));
  EXPECT_LE(report["after"]["objective_m"].get<double>(),
            report["before"]["objective_m"].get<double>());
  EXPECT_LE(report["evaluations"].get<int>(), 80);
  EXPECT_EQ(report["beacons_after"].size(), 3u);
  EXPECT_EQ(report["validate"]["before"]["runs"].get<int>(), 1);
  EXPECT_EQ(report["validate"]["after"]["runs"].get<int>(), 1);
  EXPECT_THAT(ReadFile(out / "report.md"), HasSubstr("Closed loop"));
  // Runnable as it is: `totalsim run` loads it (exit 2 would be bad input).
  const CliResult run = RunCli({"run", (out / "placement.yaml").string(), "--out",
                                (tmp.path() / "run").string(), "--no-render", "-q"});
  EXPECT_NE(run.exit_code, 2) << run.err;
  EXPECT_TRUE(fs::exists(tmp.path() / "run" / "summary.json"));
  // A second place into its own folder replaces its own files.
  const CliResult again = RunCli(
      {"place", input.string(), "--out", out.string(), "--max-evals", "20", "--no-plots", "-q"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST(PlaceCliTest, SameSeedSameLayoutForAnyThreadCount) {
  const TempDir tmp;
  const fs::path input = tmp.path() / "in.yaml";
  WriteFile(input, kPlaceScenario);
  std::vector<std::string> placed;
  for (const char* threads : {"1", "2"}) {
    const fs::path out = tmp.path() / (std::string("t") + threads);
    const CliResult r = RunCli({"place", input.string(), "--out", out.string(), "--max-evals", "60",
                                "--threads", threads, "--no-plots", "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "") << "-q prints no result line";
    placed.push_back(ReadFile(out / "placement.yaml"));
  }
  EXPECT_EQ(placed[0], placed[1]);
}

TEST(PlaceCliTest, NeverReplacesAFileItDidNotWrite) {
  const TempDir tmp;
  const fs::path input = tmp.path() / "in.yaml";
  WriteFile(input, kPlaceScenario);
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  WriteFile(out / "placement.yaml", "mine\n");
  const CliResult r = RunCli({"place", input.string(), "--out", out.string(), "--no-plots"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr((out / "placement.yaml").string()));
  EXPECT_THAT(r.err, HasSubstr("not written by totalsim place"));
  EXPECT_EQ(ReadFile(out / "placement.yaml"), "mine\n");
  EXPECT_FALSE(fs::exists(out / "report.json"));
}

TEST(PlaceCliTest, RefusesToReplaceItsInput) {
  const TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const fs::path input = tmp.path() / "in.yaml";
  WriteFile(input, kPlaceScenario);
  ASSERT_EQ(RunCli({"place", input.string(), "--out", out.string(), "--max-evals", "10",
                    "--no-plots", "-q"})
                .exit_code,
            0);
  const std::string before = ReadFile(out / "placement.yaml");
  const CliResult r = RunCli({"place", (out / "placement.yaml").string(), "--out", out.string(),
                              "--max-evals", "10", "--no-plots"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("is the input scenario"));
  EXPECT_EQ(ReadFile(out / "placement.yaml"), before);
}

TEST(PlaceCliTest, BadInputExitsTwoWithFileLineAndKey) {
  const TempDir tmp;
  const fs::path input = tmp.path() / "in.yaml";
  std::string text = kPlaceScenario;
  text.replace(text.find("starts: 8"), 9, "starts: 0");
  WriteFile(input, text);
  const CliResult r = RunCli({"place", input.string(), "--out", (tmp.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(input.string() + ":15"));
  EXPECT_THAT(r.err, HasSubstr("place.starts: 0 is out of range [1, 100000]"));
  WriteFile(input, kPlaceScenario);
  const CliResult beacons =
      RunCli({"place", input.string(), "--out", (tmp.path() / "o").string(), "--beacons", "2"});
  EXPECT_EQ(beacons.exit_code, 2);
  EXPECT_THAT(beacons.err, HasSubstr("--beacons 2 is out of range [3, 64]"));
  EXPECT_FALSE(fs::exists(tmp.path() / "o"));
}

TEST(PlaceCliTest, HelpNamesTheOptionsAndTheFiles) {
  const CliResult r = RunCli({"place", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"--max-evals", "--max-time", "--beacons", "--validate", "--threads",
                           "placement.yaml", "report.json", "placement.png", "EXIT STATUS"}) {
    EXPECT_THAT(r.out, HasSubstr(word));
  }
}

}  // namespace
