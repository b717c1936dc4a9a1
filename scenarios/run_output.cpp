#include "scenarios/run_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>
#include <utility>

namespace totalsim::scenarios {
namespace {

constexpr std::size_t kFileBufferBytes = 1 << 16;

std::filesystem::path CreatedDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(dir, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
    throw OutputError("cannot create the output directory " + dir.string() +
                      ": it exists and is not a directory");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw OutputError("cannot create the output directory " + dir.string() + ": " +
                      (ec ? ec.message() : "a file of that name exists"));
  }
  RemoveStaleTemporaries(dir);
  RemoveStaleTemporaries(dir / "frames");
  return dir;
}

/// One line of a TUM trajectory: "timestamp tx ty tz qx qy qz qw", the yaw as a quaternion
/// about Z, on the ground plane (tz = 0).
void AppendTumLine(std::string& out, double t_s, const Pose2& X) {
  out.clear();
  AppendNumber(out, t_s);
  for (double v :
       {X.p.x(), X.p.y(), 0.0, 0.0, 0.0, std::sin(0.5 * X.theta), std::cos(0.5 * X.theta)}) {
    out += ' ';
    AppendNumber(out, v);
  }
  out += '\n';
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict, bug 105329) on "." + std::string.
  std::string temp_name = ".";
  temp_name += final_path_.filename().string();
  temp_name += ".tmp-";
  temp_name += std::to_string(::getpid());
  temp_path_ = final_path_.parent_path() / temp_name;
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw OutputError("cannot write " + final_path_.string() + " (creating its temporary file " +
                      temp_name + "): " + std::strerror(errno));
  }
  std::setvbuf(file_, nullptr, _IOFBF, kFileBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
  }
}

void AtomicFile::Write(std::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw OutputError("cannot write " + final_path_.string() + ": " + std::strerror(errno) +
                      " (nothing was replaced)");
  }
}

void AtomicFile::Commit() {
  const bool flushed = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (!flushed || !closed) {
    std::filesystem::remove(temp_path_, ec);
    throw OutputError("cannot write " + final_path_.string() + ": " +
                      std::strerror(saved_errno) + " (nothing was replaced)");
  }
  std::filesystem::rename(temp_path_, final_path_, ec);
  if (ec) {
    std::filesystem::remove(temp_path_, ec);
    throw OutputError("cannot rename " + temp_path_.string() + " to " + final_path_.string() +
                      ": " + ec.message());
  }
}

long TemporaryFileOwner(const std::string& name) {
  const std::string_view marker = ".tmp-";
  const std::size_t at = name.rfind(marker);
  if (at == std::string::npos || at == 0) return -1;
  const std::size_t digits = at + marker.size();
  if (digits == name.size() || digits + 10 < name.size()) return -1;
  long pid = 0;
  const auto [end, ec] = std::from_chars(name.data() + digits, name.data() + name.size(), pid);
  if (ec != std::errc() || end != name.data() + name.size() || pid <= 0) return -1;
  return pid;
}

int RemoveStaleTemporaries(const std::filesystem::path& dir) {
  int removed = 0;
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec);
  if (ec) return 0;
  for (const std::filesystem::directory_entry& entry : it) {
    const long pid = TemporaryFileOwner(entry.path().filename().string());
    if (pid < 0 || pid == static_cast<long>(::getpid())) continue;
    if (!entry.is_regular_file(ec)) continue;
    // EPERM: the process exists (another user's); only ESRCH says it is gone.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  out.append(buffer.data(), result.ptr);
}

void AppendNumber(std::string& out, std::int64_t v) {
  std::array<char, 24> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  out.append(buffer.data(), result.ptr);
}

RunOutput::RunOutput(const std::filesystem::path& dir,
                     const std::vector<std::string>& extra_columns,
                     const std::vector<ExtraFile>& extra_files)
    : dir_(CreatedDirectory(dir)),
      csv_(dir_ / "trajectory.csv"),
      true_tum_(dir_ / "true.tum"),
      estimate_tum_(dir_ / "estimate.tum"),
      odometry_tum_(dir_ / "odometry.tum"),
      summary_(dir_ / "summary.json") {
  std::string header;
  for (const char* column : kTrajectoryColumns) {
    header += header.empty() ? "" : ",";
    header += column;
  }
  for (const std::string& column : extra_columns) header += "," + column;
  header += '\n';
  csv_.Write(header);
  const std::string tum_header = "# timestamp tx ty tz qx qy qz qw\n";
  true_tum_.Write(tum_header);
  estimate_tum_.Write(tum_header);
  odometry_tum_.Write(tum_header);
  for (const ExtraFile& extra : extra_files) {
    extra_files_.push_back(std::make_unique<AtomicFile>(dir_ / extra.name));
    extra_files_.back()->Write(extra.bytes);
  }
}

void RunOutput::WriteSample(const TrajectorySample& s, const std::vector<double>& extra) {
  row_.clear();
  AppendNumber(row_, s.t_s);
  for (const Pose2* X : {&s.X_WB_true, &s.X_WB_est, &s.X_WB_odom}) {
    for (double v : {X->p.x(), X->p.y(), X->theta}) {
      row_ += ',';
      AppendNumber(row_, v);
    }
  }
  row_ += ',';
  AppendNumber(row_, s.ticks_left);
  row_ += ',';
  AppendNumber(row_, s.ticks_right);
  for (double v : extra) {
    row_ += ',';
    AppendNumber(row_, v);
  }
  row_ += '\n';
  csv_.Write(row_);

  AppendTumLine(row_, s.t_s, s.X_WB_true);
  true_tum_.Write(row_);
  AppendTumLine(row_, s.t_s, s.X_WB_est);
  estimate_tum_.Write(row_);
  AppendTumLine(row_, s.t_s, s.X_WB_odom);
  odometry_tum_.Write(row_);
}

void RunOutput::Commit(std::string_view summary_json) {
  summary_.Write(summary_json);
  csv_.Commit();
  true_tum_.Commit();
  estimate_tum_.Commit();
  odometry_tum_.Commit();
  for (const std::unique_ptr<AtomicFile>& extra : extra_files_) extra->Commit();
  summary_.Commit();
}

}  // namespace totalsim::scenarios
