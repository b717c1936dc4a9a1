#include "apps/totalsim/render_observer.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "apps/totalsim/scene_from_scenario.hpp"
#include "core/process.hpp"

namespace totalsim::app {
namespace {

namespace fs = std::filesystem;

/// Sample times are sums of physics steps; a picture time this close below a sample is due.
constexpr double kTimeTol_s = 1e-6;

render::RenderOptions ToOptions(const PicturePlan& plan, render::View view) {
  render::RenderOptions o;
  o.width = plan.width;
  o.height = plan.height;
  o.view = view;
  const scenarios::RenderOverlays& in = plan.overlays;
  o.overlays.grid = in.grid;
  o.overlays.legend = in.legend;
  o.overlays.beacon_labels = in.beacon_labels;
  o.overlays.critic_circle = in.critic_circle;
  o.overlays.sensor_ray = in.sensor_ray;
  o.overlays.rejected_fixes = in.rejected_fixes;
  o.overlays.scale_bar = in.scale_bar;
  o.overlays.axis_labels = in.axis_labels;
  return o;
}

std::string ShellQuote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

PicturePlan PicturePlan::FromScenario(const scenarios::Scenario& scenario, fs::path out_dir) {
  const scenarios::RenderConfig& r = scenario.render;
  PicturePlan plan;
  plan.out_dir = std::move(out_dir);
  plan.snapshots_s = r.snapshots_s;
  plan.snapshot_at_end = r.snapshot_at_end;
  plan.every_s = r.every_s;
  plan.frames_every_s = r.frames_every_s;
  plan.width = r.width;
  plan.height = r.height;
  plan.view = r.view;
  plan.overlays = r.overlays;
  plan.backend = r.backend;
  return plan;
}

render::ContextBackend PicturePlan::context_backend() const {
  switch (backend) {
    case scenarios::RenderBackend::kAuto:
      return render::ContextBackend::kAuto;
    case scenarios::RenderBackend::kOsmesa:
      return render::ContextBackend::kOsmesa;
    case scenarios::RenderBackend::kEgl:
      return render::ContextBackend::kEgl;
  }
  return render::ContextBackend::kAuto;
}

void PicturePlan::CheckBackend() const { render::CreateOffscreenContext(context_backend()); }

RunPictures::RunPictures(const scenarios::Scenario& scenario, PicturePlan plan)
    : scenario_(scenario), plan_(std::move(plan)), scene_(render::SceneFromScenario(scenario)) {
  pending_s_ = plan_.snapshots_s;
  std::sort(pending_s_.begin(), pending_s_.end(), std::greater<>());
}

RunPictures::~RunPictures() = default;

std::string RunPictures::SnapshotName(double t_s, const std::string& view_suffix) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%07.3fs%s.png", t_s, view_suffix.c_str());
  return name;
}

void RunPictures::AddSample(double t_s, const Pose2& X_WB_true, const Pose2& X_WB_est,
                            const Pose2& X_WB_odom) {
  t_s_ = t_s;
  X_WB_true_ = X_WB_true;
  truth_W_.push_back(X_WB_true.p);
  estimate_W_.push_back(X_WB_est.p);
  odometry_W_.push_back(X_WB_odom.p);
  position_error_m_ = (X_WB_est.p - X_WB_true.p).norm();
  heading_error_rad_ = std::abs(WrapToPi(X_WB_est.theta - X_WB_true.theta));
  odometry_error_m_ = (X_WB_odom.p - X_WB_true.p).norm();
  position_sq_sum_ += position_error_m_ * position_error_m_;
  heading_sq_sum_ += heading_error_rad_ * heading_error_rad_;
  ++samples_;

  const double due = t_s + kTimeTol_s;
  while (!pending_s_.empty() && pending_s_.back() <= due) {
    Snapshot(pending_s_.back());
    pending_s_.pop_back();
  }
  if (plan_.every_s > 0.0) {
    while (static_cast<double>(next_every_) * plan_.every_s <= due) {
      Snapshot(static_cast<double>(next_every_) * plan_.every_s);
      ++next_every_;
    }
  }
  if (plan_.frames_every_s > 0.0) {
    while (static_cast<double>(next_frame_) * plan_.frames_every_s <= due) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(next_frame_));
      const fs::path dir = plan_.out_dir / "frames";
      if (next_frame_ == 0) fs::create_directories(dir);
      Draw(plan_.view == scenarios::RenderView::kPerspective ? render::View::kPerspective
                                                             : render::View::kTop,
           dir / name);
      ++next_frame_;
    }
  }
}

void RunPictures::Finish() {
  if (plan_.snapshot_at_end && samples_ > 0) Snapshot(t_s_);
}

void RunPictures::Snapshot(double label_t_s) {
  using scenarios::RenderView;
  const bool both = plan_.view == RenderView::kBoth;
  if (!names_.insert(SnapshotName(label_t_s, "")).second) return;
  if (plan_.view == RenderView::kTop || both) {
    Draw(render::View::kTop, plan_.out_dir / SnapshotName(label_t_s, both ? "_top" : ""));
  }
  if (plan_.view == RenderView::kPerspective || both) {
    Draw(render::View::kPerspective,
         plan_.out_dir / SnapshotName(label_t_s, both ? "_perspective" : ""));
  }
}

void RunPictures::Draw(render::View view, const fs::path& path) {
  const auto start = std::chrono::steady_clock::now();
  if (!renderer_) {
    renderer_ = std::make_unique<render::Renderer>(
        render::CreateOffscreenContext(plan_.context_backend()));
  }
  renderer_->RenderToPng(scene_, Frame(), ToOptions(plan_, view), path.string());
  render_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  written_.push_back(path);
}

std::string RunPictures::backend_used() const {
  return renderer_ ? render::ToString(renderer_->context().backend()) : std::string();
}

void RunPictures::SetOverlays(std::optional<double> beam_rad, double beam_length_m,
                              std::span<const Eigen::Vector2d> rejected_W) {
  sensor_ray_.reset();
  if (beam_rad) sensor_ray_ = render::SensorRay{*beam_rad, beam_length_m};
  // The list only grows (or drops its oldest half): copy when it changed, not every sample.
  const bool changed = rejected_W.size() != rejected_W_.size() ||
                       (!rejected_W.empty() && rejected_W.back() != rejected_W_.back());
  if (changed) rejected_W_.assign(rejected_W.begin(), rejected_W.end());
}

render::FrameState RunPictures::Frame() const {
  render::FrameState frame;
  frame.sensor_ray = sensor_ray_;
  frame.rejected_W = rejected_W_;
  frame.time_s = t_s_;
  frame.X_WB = X_WB_true_;
  frame.truth_W = truth_W_;
  frame.estimate_W = estimate_W_;
  frame.odometry_W = odometry_W_;
  frame.title = scenario_.name;
  const double n = static_cast<double>(std::max<std::int64_t>(samples_, 1));
  char line[128];
  std::snprintf(line, sizeof line, "est. error  %.1f mm  %.2f\u00b0", 1e3 * position_error_m_,
                RadToDeg(heading_error_rad_));
  frame.text_lines.emplace_back(line);
  std::snprintf(line, sizeof line, "est. RMSE  %.1f mm  %.2f\u00b0",
                1e3 * std::sqrt(position_sq_sum_ / n), RadToDeg(std::sqrt(heading_sq_sum_ / n)));
  frame.text_lines.emplace_back(line);
  std::snprintf(line, sizeof line, "odometry  %.1f mm", 1e3 * odometry_error_m_);
  frame.text_lines.emplace_back(line);
  return frame;
}

void RenderObserver::OnStart(scenarios::RunState& state) {
  pictures_ = std::make_unique<RunPictures>(state.scenario, plan_);
}

void RenderObserver::OnSample(const scenarios::RunState& state, std::vector<double>&) {
  pictures_->AddSample(state.t_s, state.X_WB_true, state.X_WB_est, state.X_WB_odom);
  pictures_->SetOverlays(state.sensor_beam_rad, state.sensor_range_m, state.rejected_fixes_W);
}

void RenderObserver::OnFinish(const scenarios::RunState&, scenarios::RunSummary& summary) {
  pictures_->Finish();
  for (std::string& name : RelativeNames()) summary.output_files.push_back(std::move(name));
  const std::string backend = pictures_->backend_used();
  summary.extra["render_backend"] = backend.empty() ? nlohmann::json() : nlohmann::json(backend);
}

std::vector<std::string> RenderObserver::RelativeNames() const {
  std::vector<std::string> names;
  if (!pictures_) return names;
  for (const fs::path& path : pictures_->written())
    names.push_back(path.lexically_relative(plan_.out_dir).generic_string());
  return names;
}

std::optional<scenarios::RenderBackend> ParseRenderBackend(const std::string& name) {
  using scenarios::RenderBackend;
  for (const RenderBackend b : {RenderBackend::kAuto, RenderBackend::kOsmesa, RenderBackend::kEgl}) {
    if (name == scenarios::RenderBackendName(b)) return b;
  }
  return std::nullopt;
}

bool FfmpegOnPath() { return FindOnPath("ffmpeg").has_value(); }

void AssembleVideo(const fs::path& frames_dir, double fps, const fs::path& video_path) {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  // yuv420p needs even sizes: pad by one pixel when odd.
  const std::string command =
      "ffmpeg -nostdin -y -loglevel error -framerate " + std::string(rate) + " -i " +
      ShellQuote((frames_dir / "frame_%05d.png").string()) +
      " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p " +
      ShellQuote(video_path.string());
  const int status = std::system(command.c_str());
  if (status != 0) {
    throw std::runtime_error("ffmpeg failed (status " + std::to_string(status) + ") writing " +
                             video_path.string());
  }
}

}  // namespace totalsim::app
