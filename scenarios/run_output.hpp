#pragma once
/// The files of a run directory: trajectory.csv, true.tum, estimate.tum, odometry.tum and
/// summary.json. Each is written under a temporary name in the same directory and renamed
/// into place only when complete, so a reader never sees a half-written file; rows stream to
/// disk during the run, so memory stays flat however long it is.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "localization/geometry.hpp"

namespace totalsim::scenarios {

/// A run directory or file could not be created, written or renamed.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file written under a temporary name next to its final path and renamed onto it by
/// Commit(). Destroying it uncommitted removes the temporary file.
class AtomicFile {
 public:
  /// Creates DIR/.NAME.tmp-PID. Throws OutputError naming the path when that fails.
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes. Throws OutputError on a write error (disk full, ...).
  void Write(std::string_view bytes);
  /// Flushes, closes and renames onto the final path. Throws OutputError on failure.
  void Commit();

  const std::filesystem::path& final_path() const { return final_path_; }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  std::FILE* file_ = nullptr;
};

/// Appends the shortest decimal text that reads back as exactly v (std::to_chars); "nan",
/// "inf" and "-inf" for non-finite values.
void AppendNumber(std::string& out, double v);
void AppendNumber(std::string& out, std::int64_t v);

/// One row of the trajectory: the true, estimated and odometry poses of the base B in W, and
/// the raw encoder counts.
struct TrajectorySample {
  double t_s = 0.0;
  Pose2 X_WB_true;
  Pose2 X_WB_est;
  Pose2 X_WB_odom;
  std::int64_t ticks_left = 0;
  std::int64_t ticks_right = 0;
};

/// The column names of trajectory.csv, in order; observers may append more after these.
inline constexpr const char* kTrajectoryColumns[] = {
    "t",         "x_true", "y_true", "theta_true", "x_est",      "y_est",
    "theta_est", "x_odom", "y_odom", "theta_odom", "ticks_left", "ticks_right"};

/// The streaming writers of one run directory.
class RunOutput {
 public:
  /// Creates dir (and its parents) and opens every file under its temporary name.
  /// extra_columns are appended to the trajectory.csv header. Throws OutputError.
  RunOutput(const std::filesystem::path& dir, const std::vector<std::string>& extra_columns);

  /// Writes one trajectory.csv row and one line of each TUM file. extra holds the values of
  /// the extra columns, in order (same length as extra_columns).
  void WriteSample(const TrajectorySample& sample, const std::vector<double>& extra);

  /// Writes summary.json and renames every file into place.
  void Commit(std::string_view summary_json);

 private:
  std::filesystem::path dir_;
  std::string row_;
  AtomicFile csv_;
  AtomicFile true_tum_;
  AtomicFile estimate_tum_;
  AtomicFile odometry_tum_;
  AtomicFile summary_;
};

}  // namespace totalsim::scenarios
