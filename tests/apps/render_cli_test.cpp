// `totalsim run` pictures and `totalsim render`, end to end: the real binary on a short run of
// the default scenario at a small picture size.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace totalsim::testing;  // NOLINT(google-build-using-namespace)

/// Width and height from a PNG's signature and IHDR chunk; {-1, -1} when it is not a PNG.
std::pair<int, int> PngSize(const fs::path& path) {
  const std::string bytes = ReadFile(path);
  static const std::string kSignature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 33 || bytes.compare(0, 8, kSignature) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return {-1, -1};
  }
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return static_cast<int>(v);
  };
  return {be32(16), be32(20)};
}

std::vector<std::string> Pngs(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".png") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class RenderCliTest : public ::testing::Test {
 protected:
  /// Runs `totalsim ARGS...` with stdout and stderr captured; env adds or replaces variables
  /// (VAR=value).
  CliResult Cli(const std::vector<std::string>& args, const std::string& env = "") const {
    return RunCli(args, {}, env.empty() ? std::vector<std::string>{} : std::vector{env});
  }

  /// A 2 s run of the default scenario with snapshots at 1 s and the end, 320x240.
  CliResult RunShort(const fs::path& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {
        "run",   std::string(TOTALSIM_SOURCE_DIR) + "/scenarios/square_loop.yaml",
        "--out", out.string(),
        "--set", "duration_s=2",
        "--set", "expect={}",
        "--set", "render={snapshots: [1, end], width: 320, height: 240}"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Cli(args);
  }

  const TempDir tmp_{"totalsim_render_cli"};
  const fs::path dir_ = tmp_.path();
};

TEST_F(RenderCliTest, RunWritesSnapshotsOfTheConfiguredSize) {
  const fs::path out = dir_ / "run";
  const CliResult r = RunShort(out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Pngs(out),
            (std::vector<std::string>{"snapshot_001.000s.png", "snapshot_002.000s.png"}));
  for (const std::string& name : Pngs(out)) {
    EXPECT_EQ(PngSize(out / name), std::make_pair(320, 240)) << name;
  }
  EXPECT_TRUE(fs::is_regular_file(out / "scenario.yaml"));
}

TEST_F(RenderCliTest, RenderingDoesNotChangeTheRun) {
  const fs::path with = dir_ / "with";
  const fs::path without = dir_ / "without";
  ASSERT_EQ(RunShort(with).exit_code, 0);
  const CliResult r = RunShort(without, {"--no-render"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Pngs(without).empty());
  const std::string csv = ReadFile(without / "trajectory.csv");
  EXPECT_GT(csv.size(), 1000u);
  EXPECT_EQ(ReadFile(with / "trajectory.csv"), csv);
}

TEST_F(RenderCliTest, EffectiveScenarioRunsAgainToTheSameTrajectory) {
  const fs::path first = dir_ / "first";
  ASSERT_EQ(RunShort(first, {"--no-render", "--seed", "7"}).exit_code, 0);
  const std::string yaml = ReadFile(first / "scenario.yaml");
  EXPECT_THAT(yaml, HasSubstr("seed: 7"));
  EXPECT_THAT(yaml, HasSubstr("duration_s: 2"));
  const fs::path again = dir_ / "again";
  const CliResult r =
      Cli({"run", (first / "scenario.yaml").string(), "--out", again.string(), "--no-render"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadFile(again / "trajectory.csv"), ReadFile(first / "trajectory.csv"));
}

TEST_F(RenderCliTest, RenderDrawsAgainFromTheRunFiles) {
  const fs::path run = dir_ / "run";
  ASSERT_EQ(RunShort(run).exit_code, 0);
  const fs::path out = dir_ / "pictures";
  const CliResult r =
      Cli({"render", run.string(), "--out", out.string(), "--size", "320x240", "--view", "both"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Pngs(out), (std::vector<std::string>{
                           "snapshot_001.000s_perspective.png", "snapshot_001.000s_top.png",
                           "snapshot_002.000s_perspective.png", "snapshot_002.000s_top.png"}));
  for (const std::string& name : Pngs(out)) {
    EXPECT_EQ(PngSize(out / name), std::make_pair(320, 240)) << name;
  }
  // Drawn from the same samples, a top view drawn again is the live snapshot, byte for byte.
  const fs::path again = dir_ / "again";
  ASSERT_EQ(Cli({"render", run.string(), "--out", again.string(), "--at", "1"}).exit_code, 0);
  EXPECT_EQ(ReadFile(again / "snapshot_001.000s.png"), ReadFile(run / "snapshot_001.000s.png"));
}

TEST_F(RenderCliTest, RenderWritesFrames) {
  const fs::path run = dir_ / "run";
  ASSERT_EQ(RunShort(run, {"--no-render"}).exit_code, 0);
  const CliResult r =
      Cli({"render", run.string(), "--at", "end", "--size", "64x48", "--frames", "--fps", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 2 frames per simulated second over [0, 2] s: t = 0, 0.5, 1, 1.5, 2.
  EXPECT_EQ(Pngs(run / "frames"),
            (std::vector<std::string>{"frame_00000.png", "frame_00001.png", "frame_00002.png",
                                      "frame_00003.png", "frame_00004.png"}));
  EXPECT_EQ(PngSize(run / "frames" / "frame_00004.png"), std::make_pair(64, 48));
}

TEST_F(RenderCliTest, BadInputIsAOneLineErrorWithExitTwo) {
  const CliResult missing = Cli({"render", (dir_ / "nope").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nope: no such run directory"));

  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  const CliResult no_files = Cli({"render", empty.string()});
  EXPECT_EQ(no_files.exit_code, 2);
  EXPECT_THAT(no_files.err, HasSubstr("scenario.yaml: missing"));

  const fs::path run = dir_ / "run";
  ASSERT_EQ(RunShort(run, {"--no-render"}).exit_code, 0);
  const CliResult size = Cli({"render", run.string(), "--size", "320by240"});
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_THAT(size.err, HasSubstr("--size 320by240"));
  const CliResult view = Cli({"render", run.string(), "--view", "side"});
  EXPECT_EQ(view.exit_code, 2);
  EXPECT_THAT(view.err, HasSubstr("--view side: unknown view"));
  const CliResult at = Cli({"render", run.string(), "--at", "5"});
  EXPECT_EQ(at.exit_code, 2);
  EXPECT_THAT(at.err, HasSubstr("--at 5"));
  for (const CliResult* e : {&missing, &no_files, &size, &view, &at}) {
    EXPECT_EQ(std::count(e->err.begin(), e->err.end(), '\n'), 1) << e->err;
  }
  EXPECT_TRUE(Pngs(run).empty());
}

TEST_F(RenderCliTest, DamagedRunFilesAndUnwritableOutAreOneLineErrors) {
  const fs::path run = dir_ / "run";
  ASSERT_EQ(RunShort(run, {"--no-render"}).exit_code, 0);
  const std::string trajectory = ReadFile(run / "trajectory.csv");
  const auto expect_error = [&](const std::string& what, const std::string& expected,
                                const fs::path& out) {
    SCOPED_TRACE(what);
    const CliResult r = Cli({"render", run.string(), "--out", out.string(), "--size", "64x48"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(expected));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  const fs::path out = dir_ / "pictures";
  // Cut in the middle of a row, as when the file vanished while it was being read: the error
  // names the file and the line.
  const std::size_t cut = trajectory.rfind('\n', trajectory.size() / 2) + 10;
  WriteFile(run / "trajectory.csv", trajectory.substr(0, cut));
  const std::string last_line =
      std::to_string(std::count(trajectory.begin(), trajectory.begin() + cut, '\n') + 1);
  expect_error("truncated", "trajectory.csv:" + last_line + ":", out);
  WriteFile(run / "trajectory.csv", std::string("\x7f" "ELF\0\0\xff\xfe binary", 16));
  expect_error("binary", "trajectory.csv:1:", out);
  WriteFile(run / "trajectory.csv", trajectory);
  const fs::path file = dir_ / "a_file";
  WriteFile(file, "x");
  expect_error("--out under a file", file.string(), file / "pictures");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCliTest, VideoWithoutFfmpegFailsBeforeAnyWork) {
  const fs::path out = dir_ / "run";
  const CliResult r = Cli({"run", std::string(TOTALSIM_SOURCE_DIR) + "/scenarios/square_loop.yaml",
                           "--out", out.string(), "--video", (dir_ / "run.mp4").string()},
                          "PATH=/nonexistent");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("ffmpeg is not on PATH"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderCliTest, BadRenderSectionNamesTheKey) {
  const CliResult r = RunShort(dir_ / "run", {"--set", "render.view=side"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("render.view: 'side' is not one of top, perspective, both"));
  const CliResult late = RunShort(dir_ / "run", {"--set", "render.snapshots=[5]"});
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_THAT(late.err, HasSubstr("render.snapshots[0]: 5 is after the end of the run"));
}

}  // namespace
