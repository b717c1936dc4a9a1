#pragma once
/// The files of a run directory: trajectory.csv, true.tum, estimate.tum, odometry.tum and
/// summary.json. Each is written under a temporary name in the same directory and renamed
/// into place only when complete, so a reader never sees a half-written file; rows stream to
/// disk during the run, so memory stays flat however long it is.
///
/// Temporary names: ".NAME.tmp-PID" (AtomicFile) and "NAME.tmp-PID" (render/png_io). A process
/// killed outright (SIGKILL, power loss) leaves them behind; RemoveStaleTemporaries() deletes
/// those whose process is gone, and every reader here ignores them.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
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
  /// Creates DIR/.NAME.tmp-PID. Throws OutputError naming the final path, the temporary one
  /// and the reason (strerror) when that fails.
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes. Throws OutputError naming the final path and the reason on a write error
  /// (disk full, file size limit, ...); the final path is then left as it was.
  void Write(std::string_view bytes);
  /// Flushes, closes and renames onto the final path. Throws OutputError on failure, after
  /// removing the temporary file; the final path is then left as it was.
  void Commit();

  const std::filesystem::path& final_path() const { return final_path_; }
  const std::filesystem::path& temp_path() const { return temp_path_; }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  std::FILE* file_ = nullptr;
};

/// The process id in a temporary file name "[.]NAME.tmp-PID", or -1 when name is not one.
long TemporaryFileOwner(const std::string& name);

/// Deletes the regular files of dir named as temporaries ("[.]NAME.tmp-PID") whose process no
/// longer exists (kill(PID, 0) fails with ESRCH): leftovers of a killed run. Temporaries of live
/// processes (another shard writing into the same directory) and of this process are kept.
/// Returns how many were deleted; a missing or unreadable dir deletes nothing.
int RemoveStaleTemporaries(const std::filesystem::path& dir);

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
  /// A file of the run directory whose whole content is known before the run (scenario.yaml).
  struct ExtraFile {
    std::string name;
    std::string bytes;
  };

  /// Creates dir (and its parents), deletes its stale temporaries (and those of dir/frames)
  /// and opens every file under its temporary name, extra_files written in full already.
  /// extra_columns are appended to the trajectory.csv header. Throws OutputError naming the
  /// path and the reason: dir exists and is not a directory, a parent is a file, no
  /// permission, disk full.
  RunOutput(const std::filesystem::path& dir, const std::vector<std::string>& extra_columns,
            const std::vector<ExtraFile>& extra_files = {});

  /// Writes one trajectory.csv row and one line of each TUM file. extra holds the values of
  /// the extra columns, in order (same length as extra_columns).
  void WriteSample(const TrajectorySample& sample, const std::vector<double>& extra);

  /// Writes summary.json and renames every file into place: trajectory.csv, the TUM files,
  /// the extra files, summary.json last (so a summary.json at least as new as trajectory.csv
  /// means the whole set was renamed).
  void Commit(std::string_view summary_json);

 private:
  std::filesystem::path dir_;
  std::string row_;
  AtomicFile csv_;
  AtomicFile true_tum_;
  AtomicFile estimate_tum_;
  AtomicFile odometry_tum_;
  std::vector<std::unique_ptr<AtomicFile>> extra_files_;
  AtomicFile summary_;
};

}  // namespace totalsim::scenarios
