// `totalsim triangulate`: ToTal on bearing triplets given on the command line or streamed as CSV
// rows from standard input. The contract (columns, statuses, exit codes) is in kFooter below.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include "apps/totalsim/command.hpp"
#include "localization/geometry.hpp"
#include "localization/total.hpp"

namespace totalsim::app {
namespace {

using localization::BeaconTriplet;
using localization::BearingTriplet;
using localization::TotalOptions;
using localization::TotalSolver;
using localization::TriangulationResult;
using localization::TriangulationStatus;

constexpr const char* kPrefix = "totalsim triangulate";

constexpr const char* kFooter = R"(INPUT
  With --angles, one triangulation of the given bearings; standard input is not read.
  Otherwise CSV rows are read from standard input, one triangulation per row:
    a1,a2,a3                      with --beacons (the same beacons for every row)
    x1,y1,x2,y2,x3,y3,a1,a2,a3    without --beacons (a beacon set per row)
  ai is the bearing of beacon Bi (at xi,yi, metres) from the robot heading, counter-clockwise
  (clockwise with --clockwise), in radians (degrees with --degrees). Any multiple of a full turn
  may be added to a bearing. Spaces around fields, CRLF line endings and a leading '+' are
  accepted. Blank lines and lines whose first non-blank character is '#' are skipped.

OUTPUT (CSV on standard output)
  Header x,y,theta,inv_abs_d,status, then exactly one row per input row, in input order.
    x,y        robot position (m), same frame as the beacons
    theta      robot heading (rad, counter-clockwise from the x axis), in (-pi, pi]
    inv_abs_d  the paper's reliability measure 1/|D| (1/m^2): large = unreliable
    status     ok             a unique pose
               degenerate     no unique pose: robot on the circle through the three
                              beacons, or robot and beacons all on one line; x,y,theta are
                              empty, inv_abs_d is inf
               invalid_input  malformed row (wrong column count, not a number, trailing
                              garbage, nan/inf) or coincident beacons; every field but
                              status is empty, and standard error gets a message naming the
                              line number. Processing goes on with the next row.
  Numbers are printed with the fewest digits that read back to the same double.

EXIT STATUS
  0  every row was ok or degenerate
  1  at least one row was invalid_input
  2  usage error: unknown option, --angles without --beacons, or a --beacons/--angles
     value that is not a comma-separated list of 6/3 finite numbers. Coincident beacons in
     --beacons are not a usage error: a warning is printed once and every row is
     invalid_input (exit 1).

EXAMPLES
  totalsim triangulate --beacons 0,1,-0.866,-0.5,0.866,-0.5 --angles 90,210,330 --degrees
  printf '1.5708,3.6652,5.7596\n' | totalsim triangulate --beacons 0,1,-0.866,-0.5,0.866,-0.5
  totalsim triangulate --clockwise < rows_with_beacons.csv > poses.csv)";

/// Spaces, tabs and carriage returns around a field or a line.
std::string_view Trim(std::string_view text) {
  constexpr std::string_view kBlank = " \t\r";
  const std::size_t first = text.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(kBlank);
  return text.substr(first, last - first + 1);
}

/// Splits a comma-separated list into exactly out.size() finite numbers. On failure returns a
/// message such as "expected 3 numbers, got 2" or "field 2 \"1.0abc\" is not a number".
std::optional<std::string> ParseNumbers(std::string_view text, std::span<double> out) {
  std::size_t fields = 1;
  for (const char c : text) fields += c == ',' ? 1 : 0;
  if (fields != out.size()) {
    return "expected " + std::to_string(out.size()) + " numbers, got " + std::to_string(fields);
  }
  for (std::size_t n = 0; n < out.size(); ++n) {
    const std::size_t comma = text.find(',');
    const std::string_view raw = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);

    std::string_view field = Trim(raw);
    auto fail = [&](std::string_view what) {  // built only on failure: this loop is hot
      std::string message = "field " + std::to_string(n + 1);
      if (!field.empty()) message += " \"" + std::string(Trim(raw)) + "\"";
      return message.append(" ").append(what);
    };
    if (field.empty()) return fail("is empty");
    // from_chars takes no '+'; allow one before a digit or a point, as strtod does.
    if (field.size() > 1 && field.front() == '+' && field[1] != '-' && field[1] != '+') {
      field.remove_prefix(1);
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec == std::errc::result_out_of_range) return fail("is out of range");
    if (ec != std::errc{} || end != field.data() + field.size()) return fail("is not a number");
    if (!std::isfinite(value)) return fail("is not finite");
    out[n] = value;
  }
  return std::nullopt;
}

/// Which two beacons coincide, e.g. "B1 and B3", or empty if none do.
std::string CoincidentPair(const BeaconTriplet& p_WBi) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (p_WBi[i] == p_WBi[j]) {
      return "B" + std::to_string(std::min(i, j) + 1) + " and B" +
             std::to_string(std::max(i, j) + 1);
    }
  }
  return {};
}

BeaconTriplet BeaconsFrom(std::span<const double, 6> xy) {
  return {Eigen::Vector2d(xy[0], xy[1]), Eigen::Vector2d(xy[2], xy[3]),
          Eigen::Vector2d(xy[4], xy[5])};
}

/// Buffered CSV output on stdout: rows are appended to a block that goes out in one fwrite.
class CsvWriter {
 public:
  CsvWriter() { buffer_.reserve(kBlockBytes + 256); }

  void Header() { Append("x,y,theta,inv_abs_d,status\n"); }

  void Row(const TriangulationResult& result) {
    switch (result.status) {
      case TriangulationStatus::kOk:
        Number(result.p_WB.x());
        Append(",");
        Number(result.p_WB.y());
        Append(",");
        Number(WrapToPi(result.theta_WB));
        Append(",");
        Number(result.inv_abs_d);
        Append(",ok\n");
        break;
      case TriangulationStatus::kDegenerate:
        Append(",,,inf,degenerate\n");
        break;
      case TriangulationStatus::kInvalidInput:
        Append(",,,,invalid_input\n");
        break;
    }
    if (buffer_.size() >= kBlockBytes) Flush();
  }

  /// Writes what is buffered; false if stdout failed (full disk, closed pipe).
  bool Flush() {
    if (!buffer_.empty()) {
      const std::size_t written = std::fwrite(buffer_.data(), 1, buffer_.size(), stdout);
      ok_ = ok_ && written == buffer_.size();
      buffer_.clear();
    }
    ok_ = ok_ && std::fflush(stdout) == 0;
    return ok_;
  }

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 16;

  void Append(std::string_view text) { buffer_.append(text); }

  void Number(double value) {
    if (std::isinf(value)) {
      Append(value > 0 ? "inf" : "-inf");
      return;
    }
    std::array<char, 32> digits;  // shortest round-trip form of a double fits in 24 chars
    const auto [end, ec] = std::to_chars(digits.data(), digits.data() + digits.size(), value);
    buffer_.append(digits.data(), ec == std::errc{} ? end : digits.data());
  }

  std::string buffer_;
  bool ok_ = true;
};

struct Settings {
  std::string beacons_text;
  std::string angles_text;
  bool degrees = false;
  bool clockwise = false;
  CLI::Option* beacons_option = nullptr;
  CLI::Option* angles_option = nullptr;
};

void Warn(const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", kPrefix, message.c_str());
}

BearingTriplet ToRadians(const BearingTriplet& angles, bool degrees) {
  if (!degrees) return angles;
  return {DegToRad(angles[0]), DegToRad(angles[1]), DegToRad(angles[2])};
}

int Run(const Settings& settings) {
  TotalOptions options;
  if (settings.clockwise) options.rotation = localization::SensorRotation::kClockwise;

  std::unique_ptr<TotalSolver> shared_solver;  // one solver for --beacons, built once
  if (*settings.beacons_option) {
    std::array<double, 6> xy{};
    if (auto error = ParseNumbers(settings.beacons_text, xy)) {
      Warn("--beacons \"" + settings.beacons_text + "\": " + *error);
      return kExitUsage;
    }
    shared_solver = std::make_unique<TotalSolver>(BeaconsFrom(xy), options);
    if (!shared_solver->beacons_valid()) {
      Warn("--beacons \"" + settings.beacons_text + "\": " +
           CoincidentPair(shared_solver->beacons()) + " coincide; every row will be invalid_input");
    }
  }

  CsvWriter out;
  if (*settings.angles_option) {
    BearingTriplet angles{};
    if (auto error = ParseNumbers(settings.angles_text, angles)) {
      Warn("--angles \"" + settings.angles_text + "\": " + *error);
      return kExitUsage;
    }
    const TriangulationResult result = shared_solver->Solve(ToRadians(angles, settings.degrees));
    out.Header();
    out.Row(result);
    if (!out.Flush()) {
      Warn("cannot write to standard output");
      return kExitUsage;
    }
    return result.status == TriangulationStatus::kInvalidInput ? kExitCheckFailed : kExitOk;
  }

  // Untie cin from cout and from C stdio: getline then reads in blocks, not char by char.
  std::ios_base::sync_with_stdio(false);
  std::cin.tie(nullptr);

  out.Header();
  bool any_invalid = false;
  std::string line;
  std::array<double, 9> numbers{};
  const std::size_t columns = shared_solver ? 3 : 9;
  const std::span<double> row(numbers.data(), columns);
  for (long line_number = 1; std::getline(std::cin, line); ++line_number) {
    std::string_view text = line;
    if (line_number == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // BOM
    text = Trim(text);
    if (text.empty() || text.front() == '#') continue;

    TriangulationResult result;  // kInvalidInput unless solved
    auto where = [line_number] { return "line " + std::to_string(line_number) + ": "; };
    if (auto error = ParseNumbers(text, row)) {
      Warn(where() + *error);
    } else if (shared_solver) {
      result =
          shared_solver->Solve(ToRadians({numbers[0], numbers[1], numbers[2]}, settings.degrees));
    } else {
      const BeaconTriplet beacons = BeaconsFrom(std::span<const double, 6>(numbers.data(), 6));
      result = localization::Triangulate(
          beacons, ToRadians({numbers[6], numbers[7], numbers[8]}, settings.degrees), options);
      if (result.status == TriangulationStatus::kInvalidInput) {
        const std::string pair = CoincidentPair(beacons);
        Warn(where() + (pair.empty() ? std::string("invalid input") : pair + " coincide"));
      }
    }
    any_invalid = any_invalid || result.status == TriangulationStatus::kInvalidInput;
    out.Row(result);
  }
  const bool read_failed = std::cin.bad();
  if (!out.Flush()) {
    Warn("cannot write to standard output");
    return kExitUsage;
  }
  if (read_failed) {
    Warn("error reading standard input");
    return kExitUsage;
  }
  return any_invalid ? kExitCheckFailed : kExitOk;
}

}  // namespace

/// Registers `totalsim triangulate` on root. The returned run() reads the parsed options, so
/// it must be called only after root.parse() succeeded; it returns the exit status.
Command AddTriangulateCommand(CLI::App& root) {
  auto settings = std::make_shared<Settings>();
  Command command;
  CLI::App* app = root.add_subcommand(
      "triangulate",
      "Robot pose from the bearings of three beacons (ToTal), one pose per CSV row of standard "
      "input, or for the bearings given with --angles.");
  app->footer(kFooter);
  settings->beacons_option =
      app->add_option("--beacons", settings->beacons_text,
                      "Beacon positions X1,Y1,X2,Y2,X3,Y3 (m) for every row; the rows are then "
                      "a1,a2,a3");
  settings->angles_option =
      app->add_option("--angles", settings->angles_text,
                      "Triangulate the bearings A1,A2,A3 of B1,B2,B3 only (needs --beacons); "
                      "stdin is not read")
          ->needs(settings->beacons_option);
  app->add_flag("--degrees", settings->degrees, "Bearings are in degrees (output stays radians)");
  app->add_flag("--clockwise", settings->clockwise,
                "Bearings are measured clockwise from the heading");
  command.app = app;
  command.run = [settings] { return Run(*settings); };
  return command;
}

}  // namespace totalsim::app
