// `totalsim render RUN_DIR [--view top|perspective|both] [--size WxH] [--out DIR] [--at T ...]
// [--frames [--fps F]] [--video OUT.mp4]`: draws the pictures of a finished run again from its
// scenario.yaml and trajectory.csv, without simulating.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "apps/totalsim/command.hpp"
#include "apps/totalsim/render_observer.hpp"
#include "scenarios/run_output.hpp"
#include "scenarios/scenario_loader.hpp"

namespace totalsim::app {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string run_dir;
  std::string out_dir;
  std::string view;
  std::string size;
  std::vector<std::string> at;
  bool frames = false;
  std::optional<double> fps;
  std::string video;
};

/// A usage error: its message is printed after "totalsim render: error: ".
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool ParseDouble(std::string_view text, double& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

/// "WxH" -> width, height, each in [16, 8192].
void ParseSize(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  const auto parse = [&](std::string_view part, int& out) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && end == part.data() + part.size() && out >= 16 && out <= 8192;
  };
  int w = 0;
  int h = 0;
  if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), w) ||
      !parse(std::string_view(text).substr(x + 1), h)) {
    throw BadInput("--size " + text + ": expected WIDTHxHEIGHT in pixels, each in [16, 8192], " +
                   "e.g. 1280x960");
  }
  width = w;
  height = h;
}

scenarios::RenderView ParseView(const std::string& text) {
  if (text == "top") return scenarios::RenderView::kTop;
  if (text == "perspective") return scenarios::RenderView::kPerspective;
  if (text == "both") return scenarios::RenderView::kBoth;
  throw BadInput("--view " + text + ": unknown view; one of top, perspective, both");
}

/// One row of trajectory.csv, the columns the pictures need.
struct Row {
  double t_s;
  Pose2 X_WB_true, X_WB_est, X_WB_odom;
};

/// Reads the pose columns of trajectory.csv by name (later issues append columns).
std::vector<Row> ReadTrajectory(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) throw BadInput(path.string() + ": empty or unreadable");
  std::vector<std::string> header;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    header.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const char* wanted[] = {"t",     "x_true",    "y_true", "theta_true", "x_est",
                          "y_est", "theta_est", "x_odom", "y_odom",     "theta_odom"};
  std::vector<std::size_t> column;
  for (const char* name : wanted) {
    std::size_t i = 0;
    while (i < header.size() && header[i] != name) ++i;
    if (i == header.size()) {
      throw BadInput(path.string() + ":1: no column '" + name + "' in the header");
    }
    column.push_back(i);
  }
  std::vector<Row> rows;
  std::vector<std::string_view> fields;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    fields.clear();
    const std::string_view text(line);
    for (std::size_t start = 0;;) {
      const std::size_t comma = text.find(',', start);
      fields.push_back(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    double v[10];
    for (int k = 0; k < 10; ++k) {
      if (column[k] >= fields.size() || !ParseDouble(fields[column[k]], v[k])) {
        throw BadInput(path.string() + ":" + std::to_string(line_no) + ": column '" + wanted[k] +
                       "' is not a number");
      }
    }
    rows.push_back(
        {v[0], Pose2{{v[1], v[2]}, v[3]}, Pose2{{v[4], v[5]}, v[6]}, Pose2{{v[7], v[8]}, v[9]}});
  }
  if (rows.empty()) throw BadInput(path.string() + ": no rows");
  return rows;
}

int Render(const RenderArgs& args) {
  const fs::path run_dir(args.run_dir);
  const fs::path yaml_path = run_dir / "scenario.yaml";
  const fs::path csv_path = run_dir / "trajectory.csv";
  int width = 0;
  int height = 0;
  std::optional<scenarios::RenderView> view;
  try {
    if (!args.size.empty()) ParseSize(args.size, width, height);
    if (!args.view.empty()) view = ParseView(args.view);
    if (!args.video.empty() && !FfmpegOnPath()) {
      throw BadInput("--video " + args.video +
                     ": ffmpeg is not on PATH (install it, or use --frames alone)");
    }
    if (!fs::is_directory(run_dir)) {
      throw BadInput(args.run_dir + ": no such run directory");
    }
    for (const fs::path& p : {yaml_path, csv_path}) {
      if (!fs::is_regular_file(p)) {
        throw BadInput(p.string() + ": missing (RUN_DIR must be written by totalsim run)");
      }
    }
  } catch (const BadInput& e) {
    std::cerr << "totalsim render: error: " << e.what() << "\n";
    return kExitUsage;
  }

  scenarios::Scenario scenario;
  std::vector<Row> rows;
  PicturePlan plan;
  try {
    scenario = scenarios::LoadScenarioFile(yaml_path);
    rows = ReadTrajectory(csv_path);
    plan = PicturePlan::FromScenario(scenario,
                                     args.out_dir.empty() ? run_dir : fs::path(args.out_dir));
    if (view) plan.view = *view;
    if (width > 0) {
      plan.width = width;
      plan.height = height;
    }
    if (!args.at.empty()) {
      plan.snapshots_s.clear();
      plan.snapshot_at_end = false;
      plan.every_s = 0.0;
      plan.frames_every_s = 0.0;
      for (const std::string& text : args.at) {
        double t = 0.0;
        if (text == "end") {
          plan.snapshot_at_end = true;
        } else if (ParseDouble(text, t) && t >= 0.0 && t <= rows.back().t_s + 1e-6) {
          plan.snapshots_s.push_back(t);
        } else {
          char last[32];
          std::snprintf(last, sizeof last, "%.6g", rows.back().t_s);
          throw BadInput("--at " + text + ": expected a time in [0, " + last +
                         "] s (the run's last sample) or end");
        }
      }
    }
    if (args.frames || !args.video.empty() || args.fps) {
      plan.frames_every_s = 1.0 / args.fps.value_or(PicturePlan::kDefaultFramesPerSimSecond);
    }
    if (const char* error = PicturePlan::FrameCountError(plan.frames_every_s, rows.back().t_s)) {
      throw BadInput("--fps " + std::to_string(1.0 / plan.frames_every_s) + ": " + error);
    }
  } catch (const scenarios::ScenarioError& e) {
    std::cerr << "totalsim render: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const BadInput& e) {
    std::cerr << "totalsim render: error: " << e.what() << "\n";
    return kExitUsage;
  }

  std::error_code ec;
  fs::create_directories(plan.out_dir, ec);
  if (ec) {
    std::cerr << "totalsim render: error: " << plan.out_dir.string()
              << ": cannot create the directory: " << ec.message() << "\n";
    return kExitUsage;
  }
  RunPictures pictures(scenario, plan);
  for (const Row& row : rows)
    pictures.AddSample(row.t_s, row.X_WB_true, row.X_WB_est, row.X_WB_odom);
  pictures.Finish();
  if (!args.video.empty()) {
    AssembleVideo(plan.out_dir / "frames", 1.0 / plan.frames_every_s, args.video);
  }
  std::printf("%s: drew %zu picture(s) into %s in %.0f ms\n", scenario.name.c_str(),
              pictures.written().size(), plan.out_dir.string().c_str(),
              1e3 * pictures.render_wall_s());
  return kExitOk;
}

}  // namespace

Command AddRenderCommand(CLI::App& root) {
  auto args = std::make_shared<RenderArgs>();
  Command command;
  command.app = root.add_subcommand(
      "render",
      "Draw the pictures of a finished run again from RUN_DIR/scenario.yaml and trajectory.csv, "
      "without simulating: the render: section's snapshots, or those of --at. Exit 0 on success, "
      "2 on bad input.");
  CLI::App& app = *command.app;
  app.add_option("run_dir", args->run_dir, "Run directory written by totalsim run")->required();
  app.add_option("--out,-o", args->out_dir, "Where to write the pictures (default: RUN_DIR)");
  app.add_option("--view", args->view, "top, perspective or both (default: the scenario's)");
  app.add_option("--size", args->size, "WIDTHxHEIGHT in pixels (default: the scenario's)");
  app.add_option("--at", args->at,
                 "Snapshot times in simulated seconds, or end (--at 10 30 end); replaces the "
                 "scenario's snapshots");
  app.add_flag("--frames", args->frames, "Also write OUT/frames/frame_00000.png ... (see --fps)");
  app.add_option("--fps", args->fps, "Frames per simulated second of --frames (default 10)")
      ->check(CLI::Range(1e-3, 1000.0));
  app.add_option("--video", args->video,
                 "Assemble the frames into this H.264 file with ffmpeg (implies --frames; exit 2 "
                 "before any work when ffmpeg is not on PATH)");
  command.run = [args] { return Render(*args); };
  return command;
}

}  // namespace totalsim::app
