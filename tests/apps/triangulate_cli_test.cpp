// Tests of `totalsim triangulate` (apps/totalsim/triangulate_command.cpp): the real binary runs
// on files in a temporary folder; its CSV is checked against the poses the bearings were made
// from, its statuses, messages and exit codes against the contract in its --help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "test_tolerances.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace totalsim::testing;  // NOLINT(google-build-using-namespace)

// Bearings are written with 17 significant digits (exact) and the answer read back from a
// round-trip format, so only ToTal's own rounding is left: the shared tolerances of
// tests/test_tolerances.hpp apply, the position one relative to the beacon spread (every layout
// here fits in a 4 m x 4 m square: a spread of at most 4 sqrt(2) < 6 m).
constexpr double kMaxSpreadM = 6.0;
constexpr double kPositionTolM = totalsim::test::kPositionTolRel * kMaxSpreadM;
constexpr double kHeadingTolRad = totalsim::test::kHeadingTolRad;
constexpr double kPi = 3.14159265358979323846;

/// One parsed output row; empty fields are NaN.
struct OutRow {
  double x, y, theta, inv_abs_d;
  std::string status;
  std::array<std::string, 4> raw;
};

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

double ParseField(const std::string& field) {
  if (field.empty()) return std::nan("");
  if (field == "inf") return HUGE_VAL;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  EXPECT_TRUE(ec == std::errc{} && end == field.data() + field.size()) << "\"" << field << "\"";
  return value;
}

/// Checks the header and returns the rows of the program's CSV.
std::vector<OutRow> ParseCsv(const std::string& out) {
  std::vector<std::string> lines = Split(out, '\n');
  EXPECT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "") << "the output must end with a newline";
  lines.pop_back();
  if (lines.empty()) {
    ADD_FAILURE() << "no header";
    return {};
  }
  EXPECT_EQ(lines[0], "x,y,theta,inv_abs_d,status");
  std::vector<OutRow> rows;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const std::vector<std::string> f = Split(lines[n], ',');
    EXPECT_EQ(f.size(), 5u) << lines[n];
    if (f.size() != 5) continue;
    rows.push_back({ParseField(f[0]),
                    ParseField(f[1]),
                    ParseField(f[2]),
                    ParseField(f[3]),
                    f[4],
                    {f[0], f[1], f[2], f[3]}});
  }
  return rows;
}

std::string Format(double value) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.17g", value);
  return text.data();
}

using Beacons = std::array<Eigen::Vector2d, 3>;

/// The paper's configuration 1: a regular triangle inscribed in the unit circle.
const Beacons kRegular{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(-0.866, -0.5),
                       Eigen::Vector2d(0.866, -0.5)};
constexpr const char* kRegularArg = "0,1,-0.866,-0.5,0.866,-0.5";

struct Pose {
  Eigen::Vector2d p;
  double theta;
};

/// Bearings of the beacons from a pose, counter-clockwise, wrapped to (-pi, pi].
std::array<double, 3> Bearings(const Beacons& b, const Pose& pose) {
  std::array<double, 3> phi{};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d d = b[i] - pose.p;
    phi[i] = std::remainder(std::atan2(d.y(), d.x()) - pose.theta, 2.0 * kPi);
  }
  return phi;
}

/// Random poses in the paper's 4 m x 4 m square, away from the critic (unit) circle of kRegular
/// and from the beacons.
std::vector<Pose> RandomPoses(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  std::vector<Pose> poses;
  while (static_cast<int>(poses.size()) < count) {
    const Eigen::Vector2d p(coord(rng), coord(rng));
    if (std::abs(p.norm() - 1.0) < 0.1) continue;
    poses.push_back({p, heading(rng)});
  }
  return poses;
}

void ExpectRowIs(const OutRow& row, const Pose& truth, const std::string& where) {
  ASSERT_EQ(row.status, "ok") << where;
  EXPECT_NEAR(row.x, truth.p.x(), kPositionTolM) << where;
  EXPECT_NEAR(row.y, truth.p.y(), kPositionTolM) << where;
  EXPECT_LT(std::abs(std::remainder(row.theta - truth.theta, 2.0 * kPi)), kHeadingTolRad) << where;
  EXPECT_GT(row.theta, -kPi) << where;
  EXPECT_LE(row.theta, kPi) << where;
  EXPECT_TRUE(std::isfinite(row.inv_abs_d) && row.inv_abs_d > 0.0) << where;
}

void ExpectInvalidRow(const OutRow& row, const std::string& where) {
  EXPECT_EQ(row.status, "invalid_input") << where;
  for (const std::string& field : row.raw) EXPECT_EQ(field, "") << where;
}

class TriangulateCliTest : public ::testing::Test {
 protected:
  /// Runs `totalsim triangulate ARGS... < stdin_text` and collects its output and exit code.
  CliResult Run(const std::vector<std::string>& args, const std::string& stdin_text = "") {
    const fs::path in = dir_ / "stdin.csv";
    WriteFile(in, stdin_text);
    std::vector<std::string> argv{"triangulate"};
    argv.insert(argv.end(), args.begin(), args.end());
    return RunCli(argv, in);
  }

  const TempDir tmp_{"totalsim_cli"};
  const fs::path dir_ = tmp_.path();
};

TEST_F(TriangulateCliTest, BeaconsOptionRowsGiveBackTheTruePosesInOrder) {
  const std::vector<Pose> poses = RandomPoses(11, 500);
  std::string input;
  for (const Pose& pose : poses) {
    const auto phi = Bearings(kRegular, pose);
    input += Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]) + "\n";
  }
  const CliResult run = Run({"--beacons", kRegularArg}, input);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), poses.size());
  for (std::size_t n = 0; n < rows.size(); ++n)
    ExpectRowIs(rows[n], poses[n], "row " + std::to_string(n));
}

TEST_F(TriangulateCliTest, PerRowBeaconsGiveBackTheTruePoses) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  std::vector<Pose> poses;
  std::string input;
  while (poses.size() < 300) {
    Beacons b;
    for (auto& p : b) p = {coord(rng), coord(rng)};
    const Pose pose{{coord(rng), coord(rng)}, coord(rng)};
    // Keep well-shaped layouts and poses far from their critic circle.
    const Eigen::Vector2d u = b[1] - b[0], v = b[2] - b[0];
    const double d = 2.0 * (u.x() * v.y() - u.y() * v.x());
    if (std::abs(d) < 1.0) continue;
    const Eigen::Vector2d centre =
        b[0] + Eigen::Vector2d(v.y() * u.squaredNorm() - u.y() * v.squaredNorm(),
                               u.x() * v.squaredNorm() - v.x() * u.squaredNorm()) /
                   d;
    const double radius = (b[0] - centre).norm();
    if (std::abs((pose.p - centre).norm() - radius) < 0.1 * radius || radius > 5.0) continue;
    const auto phi = Bearings(b, pose);
    for (const auto& p : b) input += Format(p.x()) + "," + Format(p.y()) + ",";
    input += Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]) + "\n";
    poses.push_back(pose);
  }
  const CliResult run = Run({}, input);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), poses.size());
  for (std::size_t n = 0; n < rows.size(); ++n)
    ExpectRowIs(rows[n], poses[n], "row " + std::to_string(n));
}

TEST_F(TriangulateCliTest, DegreesAndClockwise) {
  const std::vector<Pose> poses = RandomPoses(33, 100);
  std::string degrees, clockwise, both;
  for (const Pose& pose : poses) {
    const auto phi = Bearings(kRegular, pose);
    const double k = 180.0 / kPi;
    degrees += Format(phi[0] * k) + "," + Format(phi[1] * k) + "," + Format(phi[2] * k) + "\n";
    clockwise += Format(-phi[0]) + "," + Format(-phi[1]) + "," + Format(-phi[2]) + "\n";
    both += Format(-phi[0] * k) + "," + Format(-phi[1] * k) + "," + Format(-phi[2] * k) + "\n";
  }
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--beacons", kRegularArg, "--degrees"}, degrees},
      {{"--beacons", kRegularArg, "--clockwise"}, clockwise},
      {{"--clockwise", "--beacons", kRegularArg, "--degrees"}, both}};
  for (const auto& [args, input] : cases) {
    const CliResult run = Run(args, input);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    const std::vector<OutRow> rows = ParseCsv(run.out);
    ASSERT_EQ(rows.size(), poses.size());
    // Degrees-to-radians rounding costs an ulp of each bearing: far below the tolerance.
    for (std::size_t n = 0; n < rows.size(); ++n) {
      ExpectRowIs(rows[n], poses[n], args.back() + " row " + std::to_string(n));
    }
  }
}

TEST_F(TriangulateCliTest, TurretBearingsFromZeroTo360Degrees) {
  // A rotating turret reports bearings in [0, 360): any multiple of a full turn is allowed.
  const std::vector<Pose> poses = RandomPoses(44, 100);
  std::string input;
  for (const Pose& pose : poses) {
    auto phi = Bearings(kRegular, pose);
    for (double& a : phi) a = a < 0 ? a + 2.0 * kPi : a;
    const double k = 180.0 / kPi;
    input += Format(phi[0] * k) + "," + Format(phi[1] * k) + "," + Format(phi[2] * k) + "\n";
  }
  const CliResult run = Run({"--beacons", kRegularArg, "--degrees"}, input);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), poses.size());
  for (std::size_t n = 0; n < rows.size(); ++n)
    ExpectRowIs(rows[n], poses[n], "row " + std::to_string(n));
}

TEST_F(TriangulateCliTest, AnglesOptionGivesExactlyOneRowAndIgnoresStdin) {
  const Pose truth{{0.3, -0.4}, 0.25};
  const auto phi = Bearings(kRegular, truth);
  const std::string angles = Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]);
  const CliResult run = Run({"--beacons", kRegularArg, "--angles=" + angles}, "1,2,3\n4,5,6\n");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), 1u);
  ExpectRowIs(rows[0], truth, "--angles");

  // The paper's example: the centre of the regular triangle, heading 0, in degrees.
  const CliResult centre = Run({"--beacons", kRegularArg, "--angles", "90,210,330", "--degrees"});
  EXPECT_EQ(centre.exit_code, 0) << centre.err;
  const std::vector<OutRow> one = ParseCsv(centre.out);
  ASSERT_EQ(one.size(), 1u);
  // kRegular's 0.866 is sqrt(3)/2 to 4 digits, which moves the centre by about 1.5e-5 m.
  EXPECT_EQ(one[0].status, "ok");
  EXPECT_NEAR(one[0].x, 0.0, 1e-4);
  EXPECT_NEAR(one[0].y, 0.0, 1e-4);
  EXPECT_NEAR(one[0].theta, 0.0, 1e-4);
}

TEST_F(TriangulateCliTest, BlankCommentCrlfAndSpacesAreAccepted) {
  const std::vector<Pose> poses = RandomPoses(55, 4);
  std::vector<std::string> rows;
  for (const Pose& pose : poses) {
    const auto phi = Bearings(kRegular, pose);
    rows.push_back(Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]));
  }
  const auto phi3 = Bearings(kRegular, poses[3]);
  // A leading '+' is accepted; a full turn makes the bearing positive (an ulp of rounding).
  const double a3_positive = phi3[2] < 0.0 ? phi3[2] + 2.0 * kPi : phi3[2];
  const std::string input = "# a1,a2,a3\n\n   \n" + rows[0] + "\r\n  # indented comment\r\n\t" +
                            rows[1] + "  \n" + "\r\n" + rows[2] + "\n" + " " + Format(phi3[0]) +
                            " ,\t" + Format(phi3[1]) + " , +" + Format(a3_positive) +
                            "\r";  // last line: no final newline
  const CliResult run = Run({"--beacons", kRegularArg}, input);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::vector<OutRow> out = ParseCsv(run.out);
  ASSERT_EQ(out.size(), 4u);
  for (std::size_t n = 0; n < out.size(); ++n)
    ExpectRowIs(out[n], poses[n], "row " + std::to_string(n));
}

TEST_F(TriangulateCliTest, EmptyInputGivesTheHeaderOnly) {
  const CliResult run = Run({"--beacons", kRegularArg}, "# nothing\n\n");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, "x,y,theta,inv_abs_d,status\n");
}

TEST_F(TriangulateCliTest, MalformedRowsAreReportedByLineAndLoseNothing) {
  const std::vector<Pose> poses = RandomPoses(66, 3);
  std::vector<std::string> good;
  for (const Pose& pose : poses) {
    const auto phi = Bearings(kRegular, pose);
    good.push_back(Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]));
  }
  const std::string input = "# header comment\n" +  // line 1
                            good[0] + "\n" +        // line 2
                            "1,2\n" +               // line 3: too few
                            "\n" +                  // line 4: blank
                            "1.0abc,2,3\n" +        // line 5: trailing garbage
                            good[1] + "\n" +        // line 6
                            "0.1,nan,0.3\n" +       // line 7: not finite
                            "0.1,0.2,inf\n" +       // line 8: not finite
                            "1,2,3,4\n" +           // line 9: too many
                            "0.1,,0.3\n" +          // line 10: empty field
                            "x,y,z\n" +             // line 11: not numbers
                            good[2] + "\n";         // line 12
  const CliResult run = Run({"--beacons", kRegularArg}, input);
  EXPECT_EQ(run.exit_code, 1);
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), 10u);
  ExpectRowIs(rows[0], poses[0], "line 2");
  for (const int n : {1, 2, 4, 5, 6, 7, 8}) ExpectInvalidRow(rows[n], "row " + std::to_string(n));
  ExpectRowIs(rows[3], poses[1], "line 6");
  ExpectRowIs(rows[9], poses[2], "line 12");

  EXPECT_THAT(run.err, HasSubstr("totalsim triangulate: line 3: expected 3 numbers, got 2"));
  EXPECT_THAT(run.err, HasSubstr("line 5: field 1 \"1.0abc\" is not a number"));
  EXPECT_THAT(run.err, HasSubstr("line 7: field 2 \"nan\" is not finite"));
  EXPECT_THAT(run.err, HasSubstr("line 8: field 3 \"inf\" is not finite"));
  EXPECT_THAT(run.err, HasSubstr("line 9: expected 3 numbers, got 4"));
  EXPECT_THAT(run.err, HasSubstr("line 10: field 2 is empty"));
  EXPECT_THAT(run.err, HasSubstr("line 11: field 1 \"x\" is not a number"));
  for (const char* fine : {"line 1:", "line 2:", "line 4:", "line 6:", "line 12:"}) {
    EXPECT_THAT(run.err, ::testing::Not(HasSubstr(fine)));
  }
}

TEST_F(TriangulateCliTest, DegenerateRowHasInfAndEmptyPose) {
  // Robot and beacons all on the x axis: every bearing difference is 0, no unique position.
  const std::string pi = Format(kPi);
  const CliResult run = Run({"--beacons", "0,0,1,0,2,0"}, pi + "," + pi + "," + pi + "\n");
  EXPECT_EQ(run.exit_code, 0) << "degenerate is not an error";
  EXPECT_EQ(run.out, "x,y,theta,inv_abs_d,status\n,,,inf,degenerate\n");
}

TEST_F(TriangulateCliTest, CoincidentBeacons) {
  // Per-row beacons: that row is invalid_input, with its line number; the next row is solved.
  const Pose truth{{0.5, 0.2}, -1.0};
  const auto phi = Bearings(kRegular, truth);
  const std::string angles = Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]);
  const CliResult run =
      Run({}, "1,1,2,2,1,1,0.1,0.2,0.3\n" + std::string(kRegularArg) + "," + angles + "\n");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("line 1: B1 and B3 coincide"));
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), 2u);
  ExpectInvalidRow(rows[0], "coincident");
  ExpectRowIs(rows[1], truth, "after the coincident row");

  // --beacons: not a usage error; one warning, then every row is invalid_input.
  const CliResult shared = Run({"--beacons", "0,0,0,0,1,1"}, "0.1,0.2,0.3\n0.4,0.5,0.6\n");
  EXPECT_EQ(shared.exit_code, 1);
  EXPECT_THAT(shared.err, HasSubstr("--beacons \"0,0,0,0,1,1\": B1 and B2 coincide"));
  const std::vector<OutRow> invalid = ParseCsv(shared.out);
  ASSERT_EQ(invalid.size(), 2u);
  ExpectInvalidRow(invalid[0], "shared 0");
  ExpectInvalidRow(invalid[1], "shared 1");
}

TEST_F(TriangulateCliTest, UsageErrorsExitWith2AndWriteNoRows) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--beacons", "1,2,3"}, "--beacons \"1,2,3\": expected 6 numbers, got 3"},
      {{"--beacons", "0,1,-0.866,-0.5,0.866,y"}, "field 6 \"y\" is not a number"},
      {{"--beacons", "0,1,-0.866,-0.5,0.866,nan"}, "field 6 \"nan\" is not finite"},
      {{"--beacons", kRegularArg, "--angles", "1,2"},
       "--angles \"1,2\": expected 3 numbers, got 2"},
      {{"--beacons", kRegularArg, "--angles", "1,2,3x"}, "field 3 \"3x\" is not a number"},
      {{"--angles", "1,2,3"}, "--beacons"},
      {{"--bogus"}, "--bogus"},
      {{"--beacons"}, "--beacons"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult run = Run(args, "0.1,0.2,0.3\n");
    EXPECT_EQ(run.exit_code, 2) << message;
    EXPECT_EQ(run.out, "") << message;
    EXPECT_THAT(run.err, HasSubstr(message));
  }
}

TEST_F(TriangulateCliTest, HelpDocumentsTheContract) {
  const CliResult run = Run({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  for (const char* text :
       {"--beacons", "--angles", "--degrees", "--clockwise", "a1,a2,a3",
        "x1,y1,x2,y2,x3,y3,a1,a2,a3", "x,y,theta,inv_abs_d,status", "ok", "degenerate",
        "invalid_input", "EXIT STATUS", "EXAMPLES", "line number"}) {
    EXPECT_THAT(run.out, HasSubstr(text));
  }
}

TEST_F(TriangulateCliTest, ManyRowsOneOutputRowEach) {
  const std::vector<Pose> poses = RandomPoses(77, 20000);
  std::string input;
  for (const Pose& pose : poses) {
    const auto phi = Bearings(kRegular, pose);
    input += Format(phi[0]) + "," + Format(phi[1]) + "," + Format(phi[2]) + "\n";
  }
  const CliResult run = Run({"--beacons", kRegularArg}, input);
  EXPECT_EQ(run.exit_code, 0);
  const std::vector<OutRow> rows = ParseCsv(run.out);
  ASSERT_EQ(rows.size(), poses.size());
  for (std::size_t n = 0; n < rows.size(); ++n)
    ExpectRowIs(rows[n], poses[n], "row " + std::to_string(n));
}

}  // namespace
