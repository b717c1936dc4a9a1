#include "run/measurement_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <span>
#include <system_error>
#include <utility>

#include "core/number_format.hpp"
#include "core/printable.hpp"
#include "run/closed_loop.hpp"
#include "run/run_output.hpp"
#include "scenarios/schema.hpp"

namespace totalsim::scenarios {
namespace {

/// What ReadLogText says of a log file that is not there.
constexpr const char* kMissingLogFile =
    "missing; a measurement log is a directory holding setup.yaml, wheels.csv and bearings.csv "
    "(docs/measurements.md)";

namespace fs = std::filesystem;

/// A field as a message shows it: quoted, at most 40 characters (core/printable.hpp).
std::string Quoted(std::string_view text) { return "'" + Printable(text, 40) + "'"; }

/// The names, comma-separated.
std::string JoinColumns(std::span<const char* const> names) {
  std::string out;
  for (const char* name : names) {
    if (!out.empty()) out += ',';
    out += name;
  }
  return out;
}

std::string_view Trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// The rows of a CSV text with a header, fields found by the header's names.
class CsvRows {
 public:
  /// Reads the header; required names must be there, optional ones may be.
  CsvRows(std::string_view text, std::string name, std::span<const char* const> required,
          std::span<const char* const> optional)
      : text_(text), name_(std::move(name)) {
    if (text_.starts_with("\xEF\xBB\xBF")) text_.remove_prefix(3);  // a UTF-8 byte order mark
    const std::string expected = JoinColumns(required);
    if (!NextLine()) {
      throw MeasurementLogError(name_ + ": the file is empty; expected the header " + expected);
    }
    std::map<std::string, std::size_t, std::less<>> index;
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      if (!index.emplace(std::string(fields_[k]), k).second) {
        throw Error(fields_[k], "the header names the column twice");
      }
    }
    header_size_ = fields_.size();
    const auto find = [&](const char* column) -> std::optional<std::size_t> {
      const auto it = index.find(std::string_view(column));
      if (it == index.end()) return std::nullopt;
      return it->second;
    };
    for (const char* column : required) {
      const std::optional<std::size_t> k = find(column);
      if (!k) {
        throw Error(column, "missing column (the header must name " + expected + "; it has " +
                                std::string(Trimmed(line_)) + ")");
      }
      columns_.push_back(*k);
    }
    for (const char* column : optional) {
      const std::optional<std::size_t> k = find(column);
      columns_.push_back(k.value_or(kAbsent));
    }
    names_.assign(required.begin(), required.end());
    names_.insert(names_.end(), optional.begin(), optional.end());
  }

  /// The next row; false at the end. Blank lines are skipped.
  bool Next() {
    if (!NextLine()) return false;
    if (fields_.size() != header_size_) {
      throw MeasurementLogError(Where() + ": " + std::to_string(fields_.size()) +
                                " fields, the header has " + std::to_string(header_size_));
    }
    return true;
  }

  /// An empty vector with room for every row left in the text (no copy as it grows).
  template <typename Row>
  std::vector<Row> ReservedRows() const {
    std::vector<Row> out;
    const auto rest = text_.substr(std::min(offset_, text_.size()));
    out.reserve(static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n')) + 1);
    return out;
  }

  /// Whether column c (an index into required, then optional) is in the file.
  bool Has(std::size_t c) const { return columns_[c] != kAbsent; }

  /// Column c of the row as a finite number.
  double Number(std::size_t c) const {
    const std::string_view field = fields_[columns_[c]];
    double value = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
      throw Error(names_[c], Quoted(field) + " is not a number");
    }
    if (!std::isfinite(value)) throw Error(names_[c], Quoted(field) + " is not a finite number");
    return value;
  }

  /// Column c of the row as an integer.
  std::int64_t Integer(std::size_t c, const char* what) const {
    const std::string_view field = fields_[columns_[c]];
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (!field.empty() && ec == std::errc() && end == field.data() + field.size()) return value;
    Number(c);  // a number at all?
    throw Error(names_[c], Quoted(field) + " is not an integer " + what);
  }

  /// "FILE:LINE: COLUMN: detail", for the current row.
  MeasurementLogError Error(std::string_view column, const std::string& detail) const {
    return MeasurementLogError(Where() + ": " + std::string(column) + ": " + detail);
  }
  std::string Where() const { return name_ + ":" + std::to_string(line_number_); }
  const std::string& name() const { return name_; }
  const char* column_name(std::size_t c) const { return names_[c]; }

 private:
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

  /// The next non-blank line, split at commas into trimmed fields.
  bool NextLine() {
    while (offset_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', offset_), text_.size());
      line_ = text_.substr(offset_, end - offset_);
      offset_ = end + 1;
      ++line_number_;
      if (Trimmed(line_).empty()) continue;
      fields_.clear();
      std::size_t start = 0;
      for (;;) {
        const std::size_t comma = line_.find(',', start);
        fields_.push_back(Trimmed(line_.substr(start, comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
      return true;
    }
    return false;
  }

  std::string_view text_;
  std::string name_;
  std::size_t offset_ = 0;
  std::int64_t line_number_ = 0;
  std::string_view line_;
  std::vector<std::string_view> fields_;
  std::size_t header_size_ = 0;
  std::vector<std::size_t> columns_;
  std::vector<const char*> names_;
};

/// a mod m in [0, m) for m > 0.
std::int64_t FloorMod(std::int64_t a, std::int64_t m) {
  const std::int64_t r = a % m;
  return r < 0 ? r + m : r;
}

/// d as the difference of two readings of a `bits`-bit counter: in [-2^(bits-1), 2^(bits-1)).
std::int64_t WrappedDifference(std::int64_t d, int bits) {
  const std::int64_t m = std::int64_t{1} << bits;
  const std::int64_t half = m / 2;
  return FloorMod(FloorMod(d, m) + half, m) - half;
}

/// Unwraps the counts of one encoder column, row by row.
class CountUnwrapper {
 public:
  CountUnwrapper(std::optional<int> bits, int ticks_per_rev, std::string setup_name)
      : bits_(bits), ticks_per_rev_(ticks_per_rev), setup_name_(std::move(setup_name)) {}

  std::int64_t Next(const CsvRows& rows, std::size_t column) {
    const std::int64_t raw = rows.Integer(column, "count");
    const char* name = rows.column_name(column);
    if (bits_) {
      const std::int64_t m = std::int64_t{1} << *bits_;
      if (raw < -m / 2 || raw >= m) {
        throw rows.Error(name, std::to_string(raw) + " does not fit the " + std::to_string(*bits_) +
                                   "-bit counter of robot.encoder_counter_bits (counts in [" +
                                   std::to_string(-m / 2) + ", " + std::to_string(m - 1) + "])");
      }
    }
    if (first_) {
      first_ = false;
      previous_raw_ = unwrapped_ = raw;
      return unwrapped_;
    }
    std::int64_t d = 0;
    if (__builtin_sub_overflow(raw, previous_raw_, &d)) {
      throw rows.Error(name, std::to_string(previous_raw_) + " -> " + std::to_string(raw) +
                                 ": the jump does not fit a 64-bit count");
    }
    if (bits_) {
      d = WrappedDifference(d, *bits_);
    } else if (std::abs(static_cast<double>(d)) > 0.5 * ticks_per_rev_) {
      // 32 first: a 32-bit counter's wrap is also one of 16 bits, modulo 2^16.
      for (const int bits : {32, 16}) {
        const std::int64_t w = WrappedDifference(d, bits);
        if (w == d || std::abs(static_cast<double>(w)) > 0.5 * ticks_per_rev_) continue;
        throw rows.Error(
            name, std::to_string(previous_raw_) + " -> " + std::to_string(raw) + " jumps by " +
                      std::to_string(d) + " ticks in one row, more than half a wheel revolution (" +
                      std::to_string(ticks_per_rev_ / 2) + " ticks): a " + std::to_string(bits) +
                      "-bit counter that wraps (" + (w > 0 ? "+" : "") + std::to_string(w) +
                      " ticks)? Set robot.encoder_counter_bits: " + std::to_string(bits) + " in " +
                      setup_name_);
      }
    }
    previous_raw_ = raw;
    if (__builtin_add_overflow(unwrapped_, d, &unwrapped_)) {
      throw rows.Error(name, "the count, unwrapped, does not fit 64 bits");
    }
    return unwrapped_;
  }

 private:
  std::optional<int> bits_;
  int ticks_per_rev_;
  std::string setup_name_;
  bool first_ = true;
  std::int64_t previous_raw_ = 0;
  std::int64_t unwrapped_ = 0;
};

/// "later than" (wheels: strictly increasing) or "earlier than" (bearings: non-decreasing)
/// checks of a time column.
void RequireOrdered(const CsvRows& rows, std::size_t column, double t, double previous,
                    bool strictly) {
  if (strictly ? t > previous : t >= previous) return;
  throw rows.Error(rows.column_name(column),
                   ShortestText(t) + (strictly ? " is not later than" : " is earlier than") +
                       " the previous row's " + ShortestText(previous) +
                       " (rows must be in time order)");
}

std::vector<WheelsRow> ParseWheels(std::string_view text, const std::string& name,
                                   const Scenario& setup, const std::string& setup_name) {
  CsvRows rows(text, name, kWheelsColumns, {});
  CountUnwrapper left(setup.robot.encoder_counter_bits, setup.robot.encoder_ticks_per_rev,
                      setup_name);
  CountUnwrapper right(setup.robot.encoder_counter_bits, setup.robot.encoder_ticks_per_rev,
                       setup_name);
  std::vector<WheelsRow> out = rows.ReservedRows<WheelsRow>();
  while (rows.Next()) {
    WheelsRow row;
    row.t_s = rows.Number(0);
    if (!out.empty()) RequireOrdered(rows, 0, row.t_s, out.back().t_s, true);
    row.left_ticks = left.Next(rows, 1);
    row.right_ticks = right.Next(rows, 2);
    out.push_back(row);
  }
  if (out.empty()) {
    throw MeasurementLogError(name + ": no rows after the header; the odometry needs at least one");
  }
  return out;
}

std::vector<BearingRow> ParseBearings(std::string_view text, const std::string& name,
                                      const Scenario& setup, const std::string& setup_name,
                                      bool* has_received) {
  constexpr std::size_t kRequired = std::size(kBearingsColumns) - 1;
  CsvRows rows(text, name, std::span(kBearingsColumns, kRequired),
               std::span(kBearingsColumns + kRequired, 1));
  *has_received = rows.Has(4);
  std::string ids;
  for (const BeaconConfig& b : setup.beacons) {
    if (!ids.empty()) ids += ", ";
    ids += std::to_string(b.id);
  }
  std::vector<BearingRow> out = rows.ReservedRows<BearingRow>();
  while (rows.Next()) {
    BearingRow row;
    row.t_s = rows.Number(0);
    if (!out.empty()) RequireOrdered(rows, 0, row.t_s, out.back().t_s, false);
    const std::int64_t id = rows.Integer(1, "beacon id");
    const auto known = std::find_if(setup.beacons.begin(), setup.beacons.end(),
                                    [&](const BeaconConfig& b) { return b.id == id; });
    if (known == setup.beacons.end()) {
      throw rows.Error("beacon_id", std::to_string(id) + " is not a beacon of " + setup_name +
                                        " (its beacons: " + ids + ")");
    }
    row.beacon_id = known->id;
    row.bearing_rad = rows.Number(2);
    row.turret_tick = rows.Number(3);
    if (*has_received) {
      row.t_received_s = rows.Number(4);
      if (row.t_received_s < row.t_s) {
        throw rows.Error("t_received_s", ShortestText(row.t_received_s) +
                                             " is earlier than the row's t_s " +
                                             ShortestText(row.t_s) +
                                             " (a detection is received after it is measured)");
      }
      if (!out.empty()) RequireOrdered(rows, 4, row.t_received_s, out.back().t_received_s, false);
    }
    out.push_back(row);
  }
  return out;
}

void AppendTime(std::string& out, double t_s) { AppendShortest(out, t_s); }

}  // namespace

std::string ReadLogText(const fs::path& path, const std::string& missing) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw MeasurementLogError(path.string() + ": " + missing);
  // Read in one piece into a string of the file's size (a stream copy through a stringbuf
  // was a quarter of a replay's time); a file that grows meanwhile is read to its size at
  // the opening.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (size < 0) throw MeasurementLogError(path.string() + ": cannot be read");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(text.data(), size);
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw MeasurementLogError(path.string() + ": cannot be read");
  return text;
}

MeasurementLog ParseMeasurementLog(std::string_view setup_yaml, std::string_view wheels_csv,
                                   std::string_view bearings_csv, const std::string& setup_name,
                                   const std::string& wheels_name, const std::string& bearings_name,
                                   const std::vector<Override>& overrides) {
  MeasurementLog log;
  log.setup = LoadMeasurementSetupString(setup_yaml, setup_name, overrides);
  log.wheels = ParseWheels(wheels_csv, wheels_name, log.setup, setup_name);
  log.bearings =
      ParseBearings(bearings_csv, bearings_name, log.setup, setup_name, &log.has_received_times);
  return log;
}

MeasurementLog ReadMeasurementLog(const fs::path& dir, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw MeasurementLogError(dir.string() +
                              ": not a directory; a measurement log is a directory holding "
                              "setup.yaml, wheels.csv and bearings.csv (docs/measurements.md)");
  }
  const fs::path setup = dir / kSetupFile;
  const fs::path wheels = dir / kWheelsFile;
  const fs::path bearings = dir / kBearingsFile;
  const std::string setup_text = ReadLogText(setup, kMissingLogFile);
  const std::string wheels_text = ReadLogText(wheels, kMissingLogFile);
  const std::string bearings_text = ReadLogText(bearings, kMissingLogFile);
  return ParseMeasurementLog(setup_text, wheels_text, bearings_text, setup.string(),
                             wheels.string(), bearings.string(), overrides);
}

std::string MeasurementSetupYaml(const Scenario& scenario) {
  return "# The setup of this measurement log (docs/measurements.md): what a localizer needs of\n"
         "# the scenario " +
         scenario.name + ", and nothing of the simulated truth.\n" +
         schema::WriteMeasurementSetupYaml(scenario);
}

std::string WheelsCsvHeader() { return JoinColumns(kWheelsColumns) + "\n"; }

std::string BearingsCsvHeader() { return JoinColumns(kBearingsColumns) + "\n"; }

std::string WheelsCsvRow(const WheelsRow& row, const std::optional<int>& counter_bits) {
  const auto count = [&](std::int64_t ticks) {
    return counter_bits ? FloorMod(ticks, std::int64_t{1} << *counter_bits) : ticks;
  };
  std::string out;
  AppendTime(out, row.t_s);
  out += ',';
  AppendInteger(out, count(row.left_ticks));
  out += ',';
  AppendInteger(out, count(row.right_ticks));
  out += '\n';
  return out;
}

std::string BearingsCsvRow(const BearingRow& row) {
  std::string out;
  AppendTime(out, row.t_s);
  out += ',';
  AppendInteger(out, row.beacon_id);
  out += ',';
  AppendShortest(out, row.bearing_rad);
  out += ',';
  AppendShortest(out, row.turret_tick);
  out += ',';
  AppendTime(out, row.t_received_s);
  out += '\n';
  return out;
}

MeasurementRecorder::MeasurementRecorder(const Scenario& scenario,
                                         const std::optional<fs::path>& stage,
                                         const fs::path& shown_dir, MeasurementLog* log)
    : counter_bits_(scenario.robot.encoder_counter_bits), log_(log) {
  const std::string setup_text = MeasurementSetupYaml(scenario);
  if (log_) {
    log_->setup = scenario;
    log_->has_received_times = true;
  }
  if (!stage) return;
  const auto open = [&](const char* name) {
    const fs::path relative = fs::path(kMeasurementsDir) / name;
    return std::make_unique<AtomicFile>(*stage / relative, shown_dir / relative);
  };
  std::error_code ec;
  fs::create_directories(*stage / kMeasurementsDir, ec);
  if (ec) {
    throw OutputError((shown_dir / kMeasurementsDir).string() + ": cannot create: " + ec.message());
  }
  wheels_ = open(kWheelsFile);
  bearings_ = open(kBearingsFile);
  setup_ = open(kSetupFile);
  truth_ = open(kTruthFile);
  wheels_->Write(WheelsCsvHeader());
  bearings_->Write(BearingsCsvHeader());
  setup_->Write(setup_text);
  truth_->Write(kTumHeader);
}

MeasurementRecorder::~MeasurementRecorder() = default;

std::vector<std::string> MeasurementRecorder::FileNames() {
  std::vector<std::string> names;
  for (const char* name : {kBearingsFile, kWheelsFile, kSetupFile, kTruthFile})
    names.push_back(std::string(kMeasurementsDir) + "/" + name);
  return names;
}

void MeasurementRecorder::OnStart(RunState& state) { Record(state); }

void MeasurementRecorder::OnStep(RunState& state) { Record(state); }

void MeasurementRecorder::Record(const RunState& state) {
  const WheelsRow wheels{state.t_s, state.robot.left_ticks(), state.robot.right_ticks()};
  if (log_) log_->wheels.push_back(wheels);
  if (wheels_) wheels_->Write(WheelsCsvRow(wheels, counter_bits_));
  if (truth_) {
    AppendTumLine(row_, state.t_s, state.X_WB_true);
    truth_->Write(row_);
  }
  for (std::size_t i = 0; i < state.detections.size(); ++i) {
    const BeaconDetection& d = state.detections[i];
    const BearingRow row{d.t_s, d.beacon_id, d.phi_rad, state.detection_turret_ticks[i], state.t_s};
    if (log_) log_->bearings.push_back(row);
    if (bearings_) bearings_->Write(BearingsCsvRow(row));
  }
}

void MeasurementRecorder::OnFinish(const RunState& /*state*/, RunSummary& /*summary*/) {
  for (AtomicFile* file : {wheels_.get(), bearings_.get(), setup_.get(), truth_.get()})
    if (file) file->Commit();
}

}  // namespace totalsim::scenarios
