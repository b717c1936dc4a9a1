#pragma once
#include <span>
/// Pictures of a run, for `totalsim run` (live, as a RunObserver) and `totalsim render` (again,
/// from a finished run's scenario.yaml and trajectory.csv). Both feed the same RunPictures with
/// the trajectory samples, so a picture drawn live and one drawn again from the files are the
/// same bytes.
///
/// Files, in the output directory:
///   snapshot_<T>s.png                one per snapshot time T, "%07.3f" (snapshot_030.000s.png);
///   snapshot_<T>s_top.png / _perspective.png   the same with view both;
///   frames/frame_NNNNN.png           the frame sequence, numbered from 00000 at t = 0.
/// A picture at time T is drawn at the first trajectory sample at or after T (within 1 us), with
/// the paths of every sample up to it; the end snapshot at the last sample.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "render/renderer.hpp"
#include "scenarios/render_config.hpp"
#include "scenarios/runner.hpp"
#include "scenarios/scenario.hpp"

namespace totalsim::app {

/// What to draw and where, resolved from RenderConfig and the command line.
struct PicturePlan {
  std::filesystem::path out_dir;    ///< snapshots go here, frames into out_dir/frames
  std::vector<double> snapshots_s;  ///< single snapshots (s), any order
  bool snapshot_at_end = true;      ///< one more at the last sample
  double every_s = 0.0;             ///< a snapshot every every_s (s) from every_s; 0 = off
  double frames_every_s = 0.0;      ///< a frame every frames_every_s (s) from 0; 0 = off
  int width = 1280;                 ///< (px)
  int height = 960;                 ///< (px)
  scenarios::RenderView view = scenarios::RenderView::kTop;
  scenarios::RenderOverlays overlays;
  scenarios::RenderBackend backend = scenarios::RenderBackend::kAuto;

  /// The renderer's name for the plan's back end.
  render::ContextBackend context_backend() const;
  /// Creates (and drops) a context of the plan's back end: throws std::runtime_error naming the
  /// Debian packages when it is not available, so a command can fail before any work.
  void CheckBackend() const;

  /// The plan of a scenario's render: section, writing into out_dir.
  static PicturePlan FromScenario(const scenarios::Scenario& scenario,
                                  std::filesystem::path out_dir);

  /// Frames per simulated second of --frames when --fps is not given (run and render).
  static constexpr double kDefaultFramesPerSimSecond = 10.0;

  /// Why --fps / --frames cannot draw frames every frames_every_s over duration_s (more than
  /// scenarios::kMaxFrames frames, the limit the render: section has too), or nullptr when they can.
  static const char* FrameCountError(double frames_every_s, double duration_s) {
    if (frames_every_s <= 0.0) return nullptr;
    return duration_s / frames_every_s + 1.0 > scenarios::kMaxFrames
               ? "more than 100000 frames over the run: lower --fps"
               : nullptr;
  }
};

/// The trajectory so far and the pictures of it. Create once per run; the GL context is made
/// on the first picture, so a plan that draws nothing costs nothing.
class RunPictures {
 public:
  RunPictures(const scenarios::Scenario& scenario, PicturePlan plan);
  ~RunPictures();
  RunPictures(const RunPictures&) = delete;
  RunPictures& operator=(const RunPictures&) = delete;

  /// Adds one trajectory sample and draws every picture due at t_s. Samples come in time
  /// order. Throws std::runtime_error (naming the file) when a picture cannot be written.
  void AddSample(double t_s, const Pose2& X_WB_true, const Pose2& X_WB_est, const Pose2& X_WB_odom);
  /// The live overlays of the latest sample (a run with a sensor): the beam angle relative to
  /// the chassis (rad) and its drawn length (m), and the rejected fixes so far (m, in W).
  void SetOverlays(std::optional<double> beam_rad, double beam_length_m,
                   std::span<const Eigen::Vector2d> rejected_W);
  /// Draws the end snapshot (if planned) at the last sample. Call once, after the last sample.
  void Finish();

  /// Every file written so far, in order.
  const std::vector<std::filesystem::path>& written() const { return written_; }
  /// Wall time spent rendering and writing PNGs (s).
  double render_wall_s() const { return render_wall_s_; }
  /// The back end that drew the pictures ("osmesa", "egl"); empty before the first picture.
  std::string backend_used() const;

  /// The file name of the snapshot at t_s (view: the suffix for view both, else empty).
  static std::string SnapshotName(double t_s, const std::string& view_suffix);

 private:
  void Snapshot(double label_t_s);
  void Draw(render::View view, const std::filesystem::path& path);
  render::FrameState Frame() const;

  const scenarios::Scenario& scenario_;
  PicturePlan plan_;
  render::SceneDescription scene_;
  std::unique_ptr<render::Renderer> renderer_;
  std::vector<double> pending_s_;  ///< snapshot times not yet drawn, descending
  std::int64_t next_every_ = 1;    ///< index of the next every_s snapshot
  std::int64_t next_frame_ = 0;
  std::set<std::string> names_;  ///< snapshot names drawn (no duplicates)

  double t_s_ = 0.0;
  Pose2 X_WB_true_;
  std::optional<render::SensorRay> sensor_ray_;
  std::vector<Eigen::Vector2d> rejected_W_;
  std::vector<Eigen::Vector2d> truth_W_, estimate_W_, odometry_W_;
  std::int64_t samples_ = 0;
  double position_sq_sum_ = 0.0, heading_sq_sum_ = 0.0;  // estimate vs truth (m^2, rad^2)
  double position_error_m_ = 0.0, heading_error_rad_ = 0.0, odometry_error_m_ = 0.0;
  std::vector<std::filesystem::path> written_;
  double render_wall_s_ = 0.0;
};

/// The RunObserver of `totalsim run`: feeds every sample of the run to a RunPictures.
class RenderObserver : public scenarios::RunObserver {
 public:
  explicit RenderObserver(PicturePlan plan) : plan_(std::move(plan)) {}
  void OnStart(scenarios::RunState& state) override;
  void OnSample(const scenarios::RunState& state, std::vector<double>& values) override;
  void OnFinish(const scenarios::RunState& state, scenarios::RunSummary& summary) override;
  const RunPictures* pictures() const { return pictures_.get(); }
  /// The pictures written so far, relative to the plan's out_dir ('/' separated).
  std::vector<std::string> RelativeNames() const;

 private:
  PicturePlan plan_;
  std::unique_ptr<RunPictures> pictures_;
};

/// The back end of a --backend value ("auto", "osmesa", "egl"); nullopt for any other text.
std::optional<scenarios::RenderBackend> ParseRenderBackend(const std::string& name);

/// True when `ffmpeg` is an executable file in a directory of PATH.
bool FfmpegOnPath();

/// Assembles dir/frames/frame_%05d.png into video_path (H.264, yuv420p) with ffmpeg at fps
/// frames per second of video. Throws std::runtime_error when ffmpeg fails.
void AssembleVideo(const std::filesystem::path& frames_dir, double fps,
                   const std::filesystem::path& video_path);

}  // namespace totalsim::app
