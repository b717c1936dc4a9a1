#include "scenarios/scenario_loader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

#include "core/validation.hpp"

namespace totalsim::scenarios {
namespace {

/// Deepest nesting of lists and maps a scenario may have; the deepest key of the format,
/// arena.obstacles[i].position[j], is at depth 5. Bounds the recursion of RecordMarks below
/// yaml-cpp's own parser limit (2000).
constexpr int kMaxDepth = 16;
/// Longest map key (characters); the longest key of the format has 32.
constexpr std::size_t kMaxKeyLength = 64;
/// Total length of the key paths the loader remembers for messages (bytes): bounds the memory
/// of a tree whose aliases repeat long paths.
constexpr std::size_t kMaxPathBytes = std::size_t{64} << 20;

/// Text as it may appear in a one-line message: control characters, bytes that are not
/// printable ASCII (NUL, invalid UTF-8) as \xNN, and at most max_length characters of it
/// (then "... (N bytes)").
std::string Printable(std::string_view text, std::size_t max_length = 80) {
  std::string out;
  const std::size_t n = std::min(text.size(), max_length);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (n < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string Join(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string Indexed(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

/// One step of a key path: a map key, or an index into a list.
struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};

/// Parses "a.b[2].c" into segments; nullopt when malformed.
std::optional<std::vector<Segment>> ParsePath(std::string_view path) {
  std::vector<Segment> segments;
  std::size_t i = 0;
  const auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos || close == i + 1 || segments.empty())
        return std::nullopt;
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(path.data() + i + 1, path.data() + close, index);
      if (ec != std::errc() || end != path.data() + close) return std::nullopt;
      segments.push_back({"", index});
      i = close + 1;
      continue;
    }
    if (path[i] == '.') {
      if (segments.empty() || i + 1 == path.size()) return std::nullopt;
      ++i;
    } else if (!segments.empty()) {
      return std::nullopt;  // a key must follow '.' (or start the path)
    }
    const std::size_t start = i;
    while (i < path.size() && is_name_char(path[i])) ++i;
    if (i == start) return std::nullopt;
    segments.push_back({std::string(path.substr(start, i - start)), std::nullopt});
  }
  if (segments.empty()) return std::nullopt;
  return segments;
}

/// The parent of a key path: "a.b[2]" -> "a.b", "a.b" -> "a", "a" -> "".
std::string ParentPath(const std::string& path) {
  const std::size_t cut = path.find_last_of(".[");
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + Printable(node.Scalar()) + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
      return "no value";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// Where a key came from, and how to build a message that points there.
class Context {
 public:
  Context(std::string source, const std::vector<Override>& overrides)
      : source_(std::move(source)), overrides_(overrides) {}

  /// Walks the tree once: remembers the mark of every key and list item, and rejects
  /// duplicate, non-scalar and overlong keys and nesting deeper than kMaxDepth.
  void RecordMarks(const YAML::Node& node, const std::string& path, int depth = 0) {
    if ((node.IsMap() || node.IsSequence()) && depth >= kMaxDepth) {
      throw ScenarioError(path, At(node.Mark().line + 1) + ": " + Printable(path) +
                                    ": nested more than " + std::to_string(kMaxDepth) +
                                    " levels deep (no scenario key is below level 5)");
    }
    if (node.IsMap()) {
      std::unordered_map<std::string, int> first_line;
      for (const auto& item : node) {
        const YAML::Node& key = item.first;
        const int line = key.Mark().line + 1;
        if (!key.IsScalar()) {
          throw ScenarioError(path, At(line) + ": " +
                                        (path.empty() ? "" : Printable(path, 200) + ": ") +
                                        "keys must be plain names, got " + Describe(key));
        }
        if (key.Scalar().size() > kMaxKeyLength) {
          throw ScenarioError(path, At(line) + ": " +
                                        (path.empty() ? "" : Printable(path, 200) + ": ") +
                                        "unknown key '" + Printable(key.Scalar(), 40) +
                                        "' (keys are at most " + std::to_string(kMaxKeyLength) +
                                        " characters)");
        }
        const std::string child = Join(path, key.Scalar());
        const auto [it, inserted] = first_line.emplace(key.Scalar(), line);
        if (!inserted) {
          throw ScenarioError(child, At(line) + ": " + Printable(child, 200) +
                                         ": duplicate key (first given at line " +
                                         std::to_string(it->second) + ")");
        }
        Remember(child, key.Mark());
        RecordMarks(item.second, child, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string child = Indexed(path, i);
        Remember(child, node[i].Mark());
        RecordMarks(node[i], child, depth + 1);
      }
    }
  }

  /// "FILE:LINE" of the key at path (or its nearest ancestor in the file), or
  /// "FILE (--set k=v)" when an override wrote that part of the tree.
  std::string Where(const std::string& path) const {
    std::string in_file = source_;
    bool in_marks = false;
    for (std::string p = path; !p.empty(); p = ParentPath(p)) {
      const auto found = marks_.find(p);
      if (found != marks_.end() && found->second.line >= 0) {
        in_file = At(found->second.line + 1);
        in_marks = p == path;
        break;
      }
    }
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string set = "--set " + Printable(it->path) + "=" + Printable(it->value);
      if (IsUnder(path, it->path)) return source_ + " (" + set + ")";
      if (IsUnder(it->path, path))
        return in_marks ? in_file + " (after " + set + ")" : source_ + " (" + set + ")";
    }
    return in_file;
  }

  /// Location of an override that could not be applied.
  [[noreturn]] void FailOverride(const Override& o, const std::string& path,
                                 const std::string& detail) const {
    throw ScenarioError(path, source_ + " (--set " + Printable(o.path) + "=" +
                                  Printable(o.value) + "): " +
                                  (path.empty() ? "" : Printable(path) + ": ") + detail);
  }

  /// Throws the error at path; the path is shown printable (it holds the user's keys).
  [[noreturn]] void Fail(const std::string& path, const std::string& detail) const {
    throw ScenarioError(path, Where(path) + ": " +
                                  (path.empty() ? "" : Printable(path, 200) + ": ") + detail);
  }

  const std::string& source() const { return source_; }

 private:
  /// True when path is ancestor_or_self or lies below it.
  static bool IsUnder(const std::string& path, const std::string& ancestor) {
    return path.size() >= ancestor.size() && path.compare(0, ancestor.size(), ancestor) == 0 &&
           (path.size() == ancestor.size() || path[ancestor.size()] == '.' ||
            path[ancestor.size()] == '[');
  }
  std::string At(int line) const { return source_ + ":" + std::to_string(line); }

  void Remember(const std::string& path, const YAML::Mark& mark) {
    path_bytes_ += path.size();
    if (path_bytes_ > kMaxPathBytes) {
      throw ScenarioError("", source_ + ": too large: its key paths add up to more than " +
                                  std::to_string(kMaxPathBytes >> 20) +
                                  " MiB (long keys repeated by YAML aliases?)");
    }
    marks_.emplace(path, mark);
  }

  std::size_t path_bytes_ = 0;
  std::string source_;
  std::vector<Override> overrides_;
  std::unordered_map<std::string, YAML::Mark> marks_;
};

double ReadDouble(const Context& ctx, const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value)) {
    ctx.Fail(path, "expected a number, got " + Describe(node));
  }
  return value;
}

int ReadInt(const Context& ctx, const YAML::Node& node, const std::string& path) {
  int value = 0;
  if (YAML::convert<int>::decode(node, value)) return value;
  // Also accept integral numbers written as decimals or exponents ("1e6", "2048.0").
  double real = 0.0;
  if (YAML::convert<double>::decode(node, real) && std::isfinite(real) &&
      real == std::floor(real) && std::abs(real) <= std::numeric_limits<int>::max()) {
    return static_cast<int>(real);
  }
  ctx.Fail(path, "expected an integer, got " + Describe(node));
}

std::uint64_t ReadUint64(const Context& ctx, const YAML::Node& node, const std::string& path) {
  std::uint64_t value = 0;
  if (!YAML::convert<std::uint64_t>::decode(node, value)) {
    ctx.Fail(path, "expected an integer in [0, 18446744073709551615], got " + Describe(node));
  }
  return value;
}

bool ReadBool(const Context& ctx, const YAML::Node& node, const std::string& path) {
  bool value = false;
  if (!YAML::convert<bool>::decode(node, value)) {
    ctx.Fail(path, "expected true or false, got " + Describe(node));
  }
  return value;
}

std::string ReadString(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) ctx.Fail(path, "expected a string, got " + Describe(node));
  return node.Scalar();
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const Context& ctx, const YAML::Node& node,
                                       const std::string& path) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
    ctx.Fail(path,
             "expected a list of " + std::to_string(N) + " numbers, got " +
                 (node.IsSequence() ? "a list of " + std::to_string(node.size()) : Describe(node)));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = ReadDouble(ctx, node[i], Indexed(path, i));
  return v;
}

template <typename E>
E ReadEnum(const Context& ctx, const YAML::Node& node, const std::string& path,
           std::initializer_list<std::pair<const char*, E>> names) {
  std::string allowed;
  for (const auto& [name, value] : names) {
    if (node.IsScalar() && node.Scalar() == name) return value;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  }
  ctx.Fail(path, Describe(node) + " is not one of " + allowed);
}

/// A YAML map being read: checks up front that it holds only the allowed keys, then hands
/// out its values by key. A missing optional key leaves the struct default in place.
class MapIn {
 public:
  MapIn(const Context& ctx, const YAML::Node& node, std::string path,
        std::vector<std::string> allowed)
      : ctx_(ctx), node_(node), path_(std::move(path)), allowed_(std::move(allowed)) {
    if (node_.IsNull()) return;  // "section:" with nothing under it: all defaults
    if (!node_.IsMap()) ctx_.Fail(path_, "expected a map of keys, got " + Describe(node_));
    for (const auto& item : node_) {
      const std::string& key = item.first.Scalar();
      if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) UnknownKey(key);
    }
  }

  const Context& ctx() const { return ctx_; }
  std::string PathOf(std::string_view key) const { return Join(path_, key); }

  /// The value under key, or nullopt when the key is absent.
  std::optional<YAML::Node> Get(const std::string& key) const {
    if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
      throw std::logic_error("scenario loader: key '" + key + "' read but not declared");
    }
    if (!node_.IsMap()) return std::nullopt;
    const YAML::Node child = node_[key];
    if (!child.IsDefined()) return std::nullopt;
    return child;
  }

  /// The value under key; a clear error when it is absent.
  YAML::Node Require(const std::string& key) const {
    if (auto child = Get(key)) return *child;
    ctx_.Fail(PathOf(key), "required key is missing");
  }

  void Number(const std::string& key, double& out) const {
    if (auto n = Get(key)) out = ReadDouble(ctx_, *n, PathOf(key));
  }
  void OptionalNumber(const std::string& key, std::optional<double>& out) const {
    if (auto n = Get(key)) out = ReadDouble(ctx_, *n, PathOf(key));
  }
  /// Reads a `_deg` key into a field in radians.
  void AngleDeg(const std::string& key, double& out_rad) const {
    if (auto n = Get(key)) out_rad = DegToRad(ReadDouble(ctx_, *n, PathOf(key)));
  }
  void Integer(const std::string& key, int& out) const {
    if (auto n = Get(key)) out = ReadInt(ctx_, *n, PathOf(key));
  }
  void Bool(const std::string& key, bool& out) const {
    if (auto n = Get(key)) out = ReadBool(ctx_, *n, PathOf(key));
  }
  template <int N>
  void Vector(const std::string& key, Eigen::Matrix<double, N, 1>& out) const {
    if (auto n = Get(key)) out = ReadVector<N>(ctx_, *n, PathOf(key));
  }

 private:
  [[noreturn]] void UnknownKey(const std::string& key) const {
    std::string best;
    std::size_t best_distance = 3;  // suggest only close spellings
    std::string listed;
    for (const std::string& a : allowed_) {
      listed += (listed.empty() ? "" : ", ") + a;
      const std::size_t d = EditDistance(key, a);
      if (d < best_distance) {
        best_distance = d;
        best = a;
      }
    }
    // Located by the key as written, shown printable and short.
    const std::string shown = PathOf(Printable(key, 40));
    throw ScenarioError(shown, ctx_.Where(PathOf(key)) + ": " + shown + ": unknown key" +
                                   (best.empty() ? "" : " (did you mean " + best + "?)") +
                                   "; allowed here: " + listed);
  }

  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> allowed_;
};

YAML::Node RequireList(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) ctx.Fail(path, "expected a list, got " + Describe(node));
  return node;
}

void LoadPhysics(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path, {"step_s", "gravity_m_s2", "solver_iterations"});
  in.Number("step_s", s.physics.step_s);
  in.Number("gravity_m_s2", s.physics.gravity_m_s2);
  in.Integer("solver_iterations", s.physics.solver_iterations);
}

ObstacleConfig LoadObstacle(const Context& ctx, const YAML::Node& node,
                                 const std::string& path) {
  using Type = ObstacleConfig::Type;
  if (!node.IsMap()) ctx.Fail(path, "expected a map of keys, got " + Describe(node));
  if (!node["type"].IsDefined())
    ctx.Fail(Join(path, "type"), "required key is missing (cylinder or box)");
  ObstacleConfig o;
  o.type = ReadEnum<Type>(ctx, node["type"], Join(path, "type"),
                          {{"cylinder", Type::kCylinder}, {"box", Type::kBox}});
  // Each type takes only the keys that mean something for it.
  const MapIn in =
      o.type == Type::kCylinder
          ? MapIn(ctx, node, path, {"type", "position", "radius_m", "height_m"})
          : MapIn(ctx, node, path, {"type", "position", "size_m", "height_m", "yaw_deg"});
  o.p_W = ReadVector<2>(ctx, in.Require("position"), in.PathOf("position"));
  in.Number("height_m", o.height_m);
  if (o.type == Type::kCylinder) {
    in.Number("radius_m", o.radius_m);
  } else {
    in.Vector<2>("size_m", o.size_m);
    in.AngleDeg("yaw_deg", o.yaw_rad);
  }
  return o;
}

void LoadArena(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path, {"size_m", "wall_height_m", "wall_thickness_m", "obstacles"});
  in.Vector<2>("size_m", s.arena.size_m);
  in.Number("wall_height_m", s.arena.wall_height_m);
  in.Number("wall_thickness_m", s.arena.wall_thickness_m);
  if (auto list = in.Get("obstacles")) {
    const std::string list_path = in.PathOf("obstacles");
    if (list->IsNull()) return;
    RequireList(ctx, *list, list_path);
    for (std::size_t i = 0; i < list->size(); ++i) {
      s.arena.obstacles.push_back(LoadObstacle(ctx, (*list)[i], Indexed(list_path, i)));
    }
  }
}

void LoadBeacons(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  RequireList(ctx, node, path);
  for (std::size_t i = 0; i < node.size(); ++i) {
    const MapIn in(ctx, node[i], Indexed(path, i), {"id", "position", "radius_m", "height_m"});
    BeaconConfig b;
    b.id = ReadInt(ctx, in.Require("id"), in.PathOf("id"));
    b.p_W = ReadVector<2>(ctx, in.Require("position"), in.PathOf("position"));
    in.Number("radius_m", b.radius_m);
    in.Number("height_m", b.height_m);
    s.beacons.push_back(b);
  }
}

void LoadRobot(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(
      ctx, node, path,
      {"start", "wheel_radius_m", "wheel_base_m", "wheel_width_m", "mass_kg", "wheel_mass_kg",
       "chassis_size_m", "chassis_clearance_m", "wheel_friction", "max_motor_torque_Nm",
       "max_wheel_speed_rad_s", "max_wheel_accel_rad_s2", "encoder_ticks_per_rev",
       "encoder_tick_noise_std", "odometry_wheel_variance_m2_per_m"});
  robot::RobotParams& r = s.robot;
  if (auto start = in.Get("start")) {
    const MapIn st(ctx, *start, in.PathOf("start"), {"x", "y", "theta_deg"});
    st.Number("x", s.start_W.p.x());
    st.Number("y", s.start_W.p.y());
    st.AngleDeg("theta_deg", s.start_W.theta);
  }
  in.Number("wheel_radius_m", r.wheel_radius_m);
  in.Number("wheel_base_m", r.wheel_base_m);
  in.Number("wheel_width_m", r.wheel_width_m);
  in.Number("mass_kg", r.mass_kg);
  in.Number("wheel_mass_kg", r.wheel_mass_kg);
  in.Vector<3>("chassis_size_m", r.chassis_size_m);
  in.Number("chassis_clearance_m", r.chassis_clearance_m);
  in.Number("wheel_friction", r.wheel_friction);
  in.Number("max_motor_torque_Nm", r.max_motor_torque_Nm);
  in.Number("max_wheel_speed_rad_s", r.max_wheel_speed_rad_s);
  in.Number("max_wheel_accel_rad_s2", r.max_wheel_accel_rad_s2);
  in.Integer("encoder_ticks_per_rev", r.encoder_ticks_per_rev);
  in.Number("encoder_tick_noise_std", r.encoder_tick_noise_std);
  in.Number("odometry_wheel_variance_m2_per_m", r.odometry_wheel_variance_m2_per_m);
}

void LoadController(const Context& ctx, const YAML::Node& node, const std::string& path,
                    Scenario& s) {
  using robot::FeedbackSource;
  const MapIn in(
      ctx, node, path,
      {"waypoints", "speed_m_s", "max_turn_rate_rad_s", "heading_gain", "waypoint_tolerance_m",
       "loop", "turn_in_place_threshold_rad", "approach_distance_m", "feedback"});
  robot::ControllerParams& c = s.controller;
  const std::string wp_path = in.PathOf("waypoints");
  const YAML::Node waypoints = RequireList(ctx, in.Require("waypoints"), wp_path);
  c.waypoints_W.clear();
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    c.waypoints_W.push_back(ReadVector<2>(ctx, waypoints[i], Indexed(wp_path, i)));
  }
  in.Number("speed_m_s", c.speed_m_s);
  in.Number("max_turn_rate_rad_s", c.max_turn_rate_rad_s);
  in.Number("heading_gain", c.heading_gain);
  in.Number("waypoint_tolerance_m", c.waypoint_tolerance_m);
  in.Bool("loop", c.loop);
  in.Number("turn_in_place_threshold_rad", c.turn_in_place_threshold_rad);
  in.Number("approach_distance_m", c.approach_distance_m);
  if (auto f = in.Get("feedback")) {
    c.feedback = ReadEnum<FeedbackSource>(ctx, *f, in.PathOf("feedback"),
                                          {{"truth", FeedbackSource::kTruth},
                                           {"odometry", FeedbackSource::kOdometry},
                                           {"estimate", FeedbackSource::kEstimate}});
  }
}

void LoadExpect(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path,
                 {"position_rmse_m", "heading_rmse_deg", "final_waypoint_error_m",
                  "final_position_error_m", "final_heading_error_deg", "fix_position_rmse_m",
                  "fix_heading_rmse_deg", "min_fixes_accepted", "kidnap_recovery_s"});
  in.OptionalNumber("position_rmse_m", s.expect.position_rmse_m);
  in.OptionalNumber("heading_rmse_deg", s.expect.heading_rmse_deg);
  in.OptionalNumber("final_waypoint_error_m", s.expect.final_waypoint_error_m);
  in.OptionalNumber("final_position_error_m", s.expect.final_position_error_m);
  in.OptionalNumber("final_heading_error_deg", s.expect.final_heading_error_deg);
  in.OptionalNumber("fix_position_rmse_m", s.expect.fix_position_rmse_m);
  in.OptionalNumber("fix_heading_rmse_deg", s.expect.fix_heading_rmse_deg);
  in.OptionalNumber("min_fixes_accepted", s.expect.min_fixes_accepted);
  in.OptionalNumber("kidnap_recovery_s", s.expect.kidnap_recovery_s);
}

void LoadSensor(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path,
                 {"enabled", "rotation_hz", "direction", "rays_per_rev", "encoder_ticks_per_rev",
                  "angle_noise_std_deg", "max_range_m", "height_m", "x_m", "y_m",
                  "miss_probability", "initial_angle_deg"});
  bool enabled = true;
  in.Bool("enabled", enabled);
  sensor::SensorParams p;
  in.Number("rotation_hz", p.rotation_hz);
  if (auto d = in.Get("direction")) {
    p.direction = ReadEnum<RotationDirection>(
        ctx, *d, in.PathOf("direction"),
        {{"ccw", RotationDirection::kCounterClockwise}, {"cw", RotationDirection::kClockwise}});
  }
  in.Integer("rays_per_rev", p.rays_per_rev);
  in.Integer("encoder_ticks_per_rev", p.encoder_ticks_per_rev);
  in.Number("angle_noise_std_deg", p.angle_noise_std_deg);
  in.Number("max_range_m", p.max_range_m);
  in.Number("height_m", p.height_m);
  in.Number("x_m", p.x_m);
  in.Number("y_m", p.y_m);
  in.Number("miss_probability", p.miss_probability);
  in.Number("initial_angle_deg", p.initial_angle_deg);
  if (enabled) {
    s.sensor = p;
  } else {
    s.sensor.reset();
  }
}

void LoadLocalization(const Context& ctx, const YAML::Node& node, const std::string& path,
                      Scenario& s) {
  using localization::FusionMode;
  using localization::TripletSelection;
  const MapIn in(ctx, node, path,
                 {"fusion", "max_inv_abs_d", "innovation_gate_chi2", "bearing_noise_std_deg",
                  "bearing_reuse_inflation", "fix_position_std_floor", "fix_heading_std_floor",
                  "max_bearing_age_s", "rolling_scan_compensation", "triplet_selection",
                  "odometry_noise", "initial_pose_known", "initial_position_std",
                  "initial_heading_std", "reinit_after_rejections", "odometry_buffer_capacity"});
  localization::LocalizerParams& l = s.localization;
  if (auto f = in.Get("fusion")) {
    l.fusion = ReadEnum<FusionMode>(ctx, *f, in.PathOf("fusion"),
                                    {{"ekf", FusionMode::kEkf},
                                     {"total_only", FusionMode::kTotalOnly},
                                     {"odometry_only", FusionMode::kOdometryOnly}});
  }
  in.Number("max_inv_abs_d", l.max_inv_abs_d);
  in.Number("innovation_gate_chi2", l.innovation_gate_chi2);
  if (auto n = in.Get("bearing_noise_std_deg")) {
    s.localization_bearing_noise_std =
        DegToRad(ReadDouble(ctx, *n, in.PathOf("bearing_noise_std_deg")));
  }
  in.Number("bearing_reuse_inflation", l.bearing_reuse_inflation);
  in.Number("fix_position_std_floor", l.fix_position_std_floor);
  in.Number("fix_heading_std_floor", l.fix_heading_std_floor);
  in.Number("max_bearing_age_s", l.max_bearing_age_s);
  in.Bool("rolling_scan_compensation", l.rolling_scan_compensation);
  if (auto t = in.Get("triplet_selection")) {
    l.triplet_selection =
        ReadEnum<TripletSelection>(ctx, *t, in.PathOf("triplet_selection"),
                                   {{"min_inv_abs_d", TripletSelection::kMinInvAbsD},
                                    {"most_recent", TripletSelection::kMostRecent}});
  }
  if (auto o = in.Get("odometry_noise")) {
    const MapIn on(
        ctx, *o, in.PathOf("odometry_noise"),
        {"position_var_per_m", "position_var_per_rad", "heading_var_per_m", "heading_var_per_rad"});
    on.Number("position_var_per_m", l.odometry_noise.position_var_per_m);
    on.Number("position_var_per_rad", l.odometry_noise.position_var_per_rad);
    on.Number("heading_var_per_m", l.odometry_noise.heading_var_per_m);
    on.Number("heading_var_per_rad", l.odometry_noise.heading_var_per_rad);
  }
  in.Bool("initial_pose_known", l.initial_pose_known);
  in.Number("initial_position_std", l.initial_position_std);
  in.Number("initial_heading_std", l.initial_heading_std);
  in.Integer("reinit_after_rejections", l.reinit_after_rejections);
  in.Integer("odometry_buffer_capacity", l.odometry_buffer_capacity);
}

void LoadKidnap(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path, {"t_s", "x", "y", "theta_deg"});
  KidnapConfig k;
  k.t_s = ReadDouble(ctx, in.Require("t_s"), in.PathOf("t_s"));
  k.to_W.p.x() = ReadDouble(ctx, in.Require("x"), in.PathOf("x"));
  k.to_W.p.y() = ReadDouble(ctx, in.Require("y"), in.PathOf("y"));
  in.AngleDeg("theta_deg", k.to_W.theta);
  s.kidnap = k;
}

void LoadOutput(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path, {"sample_hz"});
  in.Number("sample_hz", s.output.sample_hz);
}

void LoadRender(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  const MapIn in(ctx, node, path,
                 {"snapshots", "every_s", "frames", "width", "height", "view", "overlays",
                  "backend"});
  RenderConfig& r = s.render;
  if (auto list = in.Get("snapshots")) {
    const std::string list_path = in.PathOf("snapshots");
    RequireList(ctx, *list, list_path);
    r.snapshots_s.clear();
    r.snapshot_at_end = false;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const YAML::Node item = (*list)[i];
      if (item.IsScalar() && item.Scalar() == "end") {
        r.snapshot_at_end = true;
      } else if (double t = 0.0; YAML::convert<double>::decode(item, t)) {
        r.snapshots_s.push_back(t);
      } else {
        ctx.Fail(Indexed(list_path, i),
                 "expected a time in seconds or the word end, got " + Describe(item));
      }
    }
  }
  in.Number("every_s", r.every_s);
  if (auto frames = in.Get("frames")) {
    const MapIn f(ctx, *frames, in.PathOf("frames"), {"every_s"});
    f.Number("every_s", r.frames_every_s);
  }
  in.Integer("width", r.width);
  in.Integer("height", r.height);
  if (auto v = in.Get("view")) {
    r.view = ReadEnum<RenderView>(ctx, *v, in.PathOf("view"),
                                  {{"top", RenderView::kTop},
                                   {"perspective", RenderView::kPerspective},
                                   {"both", RenderView::kBoth}});
  }
  if (auto b = in.Get("backend")) {
    r.backend = ReadEnum<RenderBackend>(ctx, *b, in.PathOf("backend"),
                                        {{"auto", RenderBackend::kAuto},
                                         {"osmesa", RenderBackend::kOsmesa},
                                         {"egl", RenderBackend::kEgl}});
  }
  if (auto list = in.Get("overlays")) {
    const std::string list_path = in.PathOf("overlays");
    RenderOverlays& o = r.overlays;
    const std::pair<const char*, bool*> names[] = {
        {"grid", &o.grid},
        {"legend", &o.legend},
        {"beacon_labels", &o.beacon_labels},
        {"critic_circle", &o.critic_circle},
        {"sensor_ray", &o.sensor_ray},
        {"rejected_fixes", &o.rejected_fixes},
        {"scale_bar", &o.scale_bar},
        {"axis_labels", &o.axis_labels}};
    for (const auto& [name, flag] : names) *flag = false;
    if (!list->IsNull()) RequireList(ctx, *list, list_path);
    for (std::size_t i = 0; list->IsSequence() && i < list->size(); ++i) {
      std::string allowed;
      bool found = false;
      for (const auto& [name, flag] : names) {
        allowed += (allowed.empty() ? "" : ", ") + std::string(name);
        if ((*list)[i].IsScalar() && (*list)[i].Scalar() == name) *flag = found = true;
      }
      if (!found) ctx.Fail(Indexed(list_path, i), Describe((*list)[i]) + " is not one of " + allowed);
    }
  }
}

void LoadPlace(const Context& ctx, const YAML::Node& node, const std::string& path, Scenario& s) {
  using Region = PlaceConfig::Region;
  using Uncovered = PlaceConfig::Uncovered;
  const MapIn in(ctx, node, path,
                 {"objective_percentile", "uncovered", "uncovered_penalty_m",
                  "max_uncovered_fraction", "heading_weight_m_per_rad", "min_separation_m",
                  "region", "circle_x_m", "circle_y_m", "circle_radius_m", "beacon_count",
                  "grid_step_m", "workspace", "starts", "local_starts", "max_evals",
                  "max_time_s"});
  PlaceConfig& p = s.place;
  in.Number("objective_percentile", p.objective_percentile);
  if (auto u = in.Get("uncovered")) {
    p.uncovered = ReadEnum<Uncovered>(
        ctx, *u, in.PathOf("uncovered"),
        {{"penalty", Uncovered::kPenalty}, {"constraint", Uncovered::kConstraint}});
  }
  in.Number("uncovered_penalty_m", p.uncovered_penalty_m);
  in.Number("max_uncovered_fraction", p.max_uncovered_fraction);
  in.Number("heading_weight_m_per_rad", p.heading_weight_m_per_rad);
  in.Number("min_separation_m", p.min_separation_m);
  if (auto r = in.Get("region")) {
    p.region = ReadEnum<Region>(ctx, *r, in.PathOf("region"),
                                {{"walls", Region::kWalls}, {"circle", Region::kCircle}});
  }
  in.Number("circle_x_m", p.circle_x_m);
  in.Number("circle_y_m", p.circle_y_m);
  in.Number("circle_radius_m", p.circle_radius_m);
  if (auto n = in.Get("beacon_count")) p.beacon_count = ReadInt(ctx, *n, in.PathOf("beacon_count"));
  in.Number("grid_step_m", p.grid_step_m);
  if (auto w = in.Get("workspace")) {
    const std::string w_path = in.PathOf("workspace");
    const YAML::Node polygons = RequireList(ctx, *w, w_path);
    p.workspace.clear();
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const std::string polygon_path = Indexed(w_path, i);
      const YAML::Node vertices = RequireList(ctx, polygons[i], polygon_path);
      std::vector<Eigen::Vector2d> polygon;
      for (std::size_t k = 0; k < vertices.size(); ++k) {
        polygon.push_back(ReadVector<2>(ctx, vertices[k], Indexed(polygon_path, k)));
      }
      p.workspace.push_back(std::move(polygon));
    }
  }
  in.Integer("starts", p.starts);
  in.Integer("local_starts", p.local_starts);
  in.Integer("max_evals", p.max_evals);
  in.Number("max_time_s", p.max_time_s);
}

/// A top-level section of the file. Adding a section (sensor:, localization:, render:) is one
/// loader function and one row here.
struct Section {
  const char* key;
  bool required;
  void (*load)(const Context&, const YAML::Node&, const std::string& path, Scenario&);
};

constexpr Section kSections[] = {
    {"physics", false, LoadPhysics},      {"arena", false, LoadArena},
    {"beacons", true, LoadBeacons},       {"robot", false, LoadRobot},
    {"controller", true, LoadController}, {"expect", false, LoadExpect},
    {"output", false, LoadOutput},        {"render", false, LoadRender},
    {"sensor", false, LoadSensor},        {"localization", false, LoadLocalization},
    {"kidnap", false, LoadKidnap},        {"place", false, LoadPlace},
};

void LoadTop(const Context& ctx, const YAML::Node& root, Scenario& s) {
  std::vector<std::string> keys = {"name", "seed", "duration_s"};
  for (const Section& section : kSections) keys.emplace_back(section.key);
  const MapIn in(ctx, root, "", keys);
  if (auto n = in.Get("name")) s.name = ReadString(ctx, *n, "name");
  if (auto n = in.Get("seed")) s.seed = ReadUint64(ctx, *n, "seed");
  in.Number("duration_s", s.duration_s);
  for (const Section& section : kSections) {
    const std::optional<YAML::Node> node =
        section.required ? std::optional<YAML::Node>(in.Require(section.key)) : in.Get(section.key);
    if (node) section.load(ctx, *node, section.key, s);
  }
}

/// Writes one override into the tree, creating maps on the way; list items must exist.
void ApplyOverride(const Context& ctx, YAML::Node& root, const Override& o) {
  if (o.value.size() > kMaxOverrideBytes) {
    ctx.FailOverride(o, o.path,
                     "the value is " + std::to_string(o.value.size()) + " bytes, at most " +
                         std::to_string(kMaxOverrideBytes) + " are allowed");
  }
  const auto segments = ParsePath(o.path);
  if (!segments) {
    ctx.FailOverride(o, Printable(o.path),
                     "malformed key path in --set (expected e.g. robot.wheel_radius_m or "
                     "arena.obstacles[0].radius_m)");
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::DeepRecursion& e) {
    ctx.FailOverride(o, o.path,
                     "the value is not valid YAML: nested too deeply (the parser stops at " +
                         std::to_string(e.depth()) + " levels)");
  } catch (const YAML::Exception& e) {
    ctx.FailOverride(o, o.path,
                     "the value '" + Printable(o.value) + "' is not valid YAML: " + e.msg);
  }
  YAML::Node node = root;
  std::string path;
  for (std::size_t k = 0; k < segments->size(); ++k) {
    const Segment& seg = (*segments)[k];
    const bool last = k + 1 == segments->size();
    if (seg.index) {
      const std::size_t i = *seg.index;
      if (!node.IsSequence())
        ctx.FailOverride(
            o, path,
            "is " + Describe(node) + ", not a list, so [" + std::to_string(i) + "] does not apply");
      if (i >= node.size()) {
        ctx.FailOverride(
            o, Indexed(path, i),
            "no such item; " + path + " has " + std::to_string(node.size()) + " item(s)");
      }
      path = Indexed(path, i);
      if (last) {
        node[i] = value;
        return;
      }
      YAML::Node child = node[i];
      node.reset(child);
    } else {
      if (!node.IsMap() && !node.IsNull()) {
        ctx.FailOverride(
            o, path,
            "is " + Describe(node) + ", not a map, so key '" + seg.key + "' does not apply");
      }
      path = Join(path, seg.key);
      if (last) {
        node[seg.key] = value;
        return;
      }
      YAML::Node child = node[seg.key];
      if (!child.IsDefined()) node[seg.key] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[seg.key]);
      node.reset(child);
    }
  }
}

/// Struct field names that differ from their YAML key (the YAML says the frame or unit the
/// user writes, the struct the one the code uses).
std::string ToYamlPath(const std::string& field_path) {
  static const std::pair<std::string_view, std::string_view> kRenames[] = {
      {"p_W", "position"},
      {"waypoints_W", "waypoints"},
      {"yaw_rad", "yaw_deg"},
      {"start_W", "start"},
      {"bearing_noise_std", "bearing_noise_std_deg"}};
  const auto segments = ParsePath(field_path);
  if (!segments) return field_path;
  std::string out;
  for (const Segment& seg : *segments) {
    if (seg.index) {
      out = Indexed(out, *seg.index);
      continue;
    }
    std::string_view key = seg.key;
    for (const auto& [from, to] : kRenames) {
      if (key == from) key = to;
    }
    out = Join(out, key);
  }
  return out;
}

/// The node at a key path of the tree, if there is one.
std::optional<YAML::Node> NodeAt(const YAML::Node& root, const std::string& path) {
  const auto segments = ParsePath(path);
  if (!segments) return std::nullopt;
  YAML::Node node = root;
  for (const Segment& seg : *segments) {
    YAML::Node child;
    if (seg.index) {
      if (!node.IsSequence() || *seg.index >= node.size()) return std::nullopt;
      child.reset(node[*seg.index]);
    } else {
      if (!node.IsMap() || !node[seg.key].IsDefined()) return std::nullopt;
      child.reset(node[seg.key]);
    }
    node.reset(child);
  }
  return node;
}

/// Replaces a leading re-formatted number ("-0.050000000000000003 is out of range", or a
/// `_deg` value that went through radians and back: "360.00000000000006") by the text the user
/// wrote ("-0.05 is out of range").
std::string WithUserValue(const std::string& detail, const std::optional<YAML::Node>& node) {
  if (!node || !node->IsScalar()) return detail;
  double value = 0.0;
  if (!YAML::convert<double>::decode(*node, value)) return detail;
  const std::size_t space = detail.find(' ');
  if (space == std::string::npos) return detail;
  double shown = 0.0;
  const auto [end, ec] = std::from_chars(detail.data(), detail.data() + space, shown);
  if (ec != std::errc() || end != detail.data() + space) return detail;
  // A degree value converted to radians and back differs in its last bits at most.
  const bool close = std::isfinite(value) && std::isfinite(shown) &&
                     std::abs(shown - value) <= 1e-12 * std::abs(value);
  const bool same = shown == value || (std::isnan(shown) && std::isnan(value)) || close;
  if (!same) return detail;
  return node->Scalar() + detail.substr(space);
}

/// "render.snapshots[i]" of RenderConfig::snapshots_s (the times only) as the index into the
/// YAML list, which also holds the word end; any other path unchanged.
std::string SnapshotYamlPath(const YAML::Node& root, const std::string& path) {
  constexpr std::string_view kPrefix = "render.snapshots[";
  if (path.rfind(kPrefix, 0) != 0) return path;
  const std::optional<YAML::Node> list = NodeAt(root, "render.snapshots");
  std::size_t wanted = 0;
  const auto [end, ec] = std::from_chars(path.data() + kPrefix.size(),
                                         path.data() + path.size(), wanted);
  if (!list || !list->IsSequence() || ec != std::errc()) return path;
  for (std::size_t i = 0, times = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    if (item.IsScalar() && item.Scalar() == "end") continue;
    if (times++ == wanted) return "render.snapshots[" + std::to_string(i) + "]";
  }
  return path;
}

}  // namespace

Override ParseOverride(std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw ScenarioError("", "--set " + Printable(assignment) +
                                ": expected key.path=value, e.g. robot.wheel_radius_m=0.04");
  }
  const std::string_view value = assignment.substr(eq + 1);
  if (value.size() > kMaxOverrideBytes) {
    throw ScenarioError("", "--set " + Printable(assignment) + ": the value is " +
                                std::to_string(value.size()) + " bytes, at most " +
                                std::to_string(kMaxOverrideBytes) + " are allowed");
  }
  return {std::string(assignment.substr(0, eq)), std::string(value)};
}

namespace {

/// Throws unless the tree, aliases expanded, holds at most kMaxScenarioValues values. An explicit
/// stack, not recursion; stops counting at the limit, so an alias bomb costs little.
void RequireBoundedSize(const YAML::Node& root, const std::string& source_name,
                        const char* what) {
  std::vector<YAML::Node> stack{root};
  std::size_t count = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (++count > kMaxScenarioValues) {
      throw ScenarioError("", source_name + ": " + what + " more than " +
                                  std::to_string(kMaxScenarioValues) +
                                  " values (YAML aliases expanded); that is the limit");
    }
    if (node.IsMap()) {
      for (const auto& item : node) {
        stack.push_back(item.first);
        stack.push_back(item.second);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) stack.push_back(item);
    }
  }
}

void RequireBoundedText(std::uintmax_t bytes, const std::string& source_name) {
  if (bytes > kMaxScenarioBytes) {
    throw ScenarioError("", source_name + ": " + std::to_string(bytes) +
                                " bytes, larger than the " +
                                std::to_string(kMaxScenarioBytes >> 20) + " MiB (" +
                                std::to_string(kMaxScenarioBytes) +
                                " bytes) a scenario file may have");
  }
}

/// Parses the text, checks its overall shape, records the key marks and applies the overrides.
YAML::Node ParseTree(Context& ctx, std::string_view yaml, const std::string& source_name,
                     const std::vector<Override>& overrides) {
  RequireBoundedText(yaml.size(), source_name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError("", source_name + ":" + std::to_string(e.mark.line + 1) +
                                ": YAML syntax error: nested too deeply (the parser stops at " +
                                std::to_string(e.depth()) + " levels)");
  } catch (const YAML::Exception& e) {
    throw ScenarioError("", source_name + ":" + std::to_string(e.mark.line + 1) +
                                ": YAML syntax error: " + Printable(e.msg, 200));
  }
  if (root.IsNull()) {
    throw ScenarioError("", source_name + ": the file is empty; a scenario is a map of keys");
  }
  if (!root.IsMap()) {
    throw ScenarioError("", source_name + ":" + std::to_string(root.Mark().line + 1) +
                                ": a scenario is a map of keys, got " + Describe(root));
  }
  RequireBoundedSize(root, source_name, "the file holds");
  ctx.RecordMarks(root, "");
  for (const Override& o : overrides) ApplyOverride(ctx, root, o);
  if (!overrides.empty()) RequireBoundedSize(root, source_name, "with the --set overrides, holds");
  return root;
}

/// A file descriptor that closes itself.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string ReadScenarioFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO without a writer must not wait for one (it is rejected below).
  const Fd fd(::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) {
      throw ScenarioError("", name + ": no such scenario file");
    }
    throw ScenarioError("", name + ": cannot open the file: " + std::strerror(error));
  }
  // Checked on the open descriptor, so the file cannot change kind between check and read.
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw ScenarioError("", name + ": cannot read the file: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw ScenarioError("", name + ": is a directory, not a scenario file");
  if (!S_ISREG(st.st_mode)) {
    throw ScenarioError("", name + ": not a regular file (a FIFO, device or socket); a scenario "
                                   "is read from a regular file");
  }
  RequireBoundedText(static_cast<std::uintmax_t>(st.st_size), name);
  // Reads at most one byte more than the limit: a file that grows while it is read is caught.
  const auto expected = static_cast<std::size_t>(st.st_size);
  std::string text(std::min(expected, kMaxScenarioBytes) + 1, '\0');
  std::size_t size = 0;
  for (;;) {
    if (size == text.size()) {
      if (size > kMaxScenarioBytes) break;
      text.resize(std::min(2 * size, kMaxScenarioBytes + 1));
    }
    const ssize_t got = ::read(fd.get(), text.data() + size, text.size() - size);
    if (got < 0) {
      const int error = errno;
      if (error == EINTR) continue;
      throw ScenarioError("", name + ": cannot read the file: " + std::strerror(error));
    }
    if (got == 0) break;
    size += static_cast<std::size_t>(got);
  }
  text.resize(size);
  RequireBoundedText(size, name);
  return text;
}

Scenario LoadScenarioString(std::string_view yaml, const std::string& source_name,
                            const std::vector<Override>& overrides, const LoadOptions& options) {
  Context ctx(source_name, overrides);
  const YAML::Node root = ParseTree(ctx, yaml, source_name, overrides);

  Scenario scenario;
  LoadTop(ctx, root, scenario);
  try {
    scenario.Validate();
  } catch (const ValidationError& e) {
    const std::string path = ToYamlPath(e.field());
    ctx.Fail(path, WithUserValue(e.Detail(), NodeAt(root, path)));
  }
  for (const ScenarioNote& note : FitToDuration(scenario)) {
    if (!options.notes || (note.render && !options.render)) continue;
    const std::string path = SnapshotYamlPath(root, ToYamlPath(note.field));
    const std::string detail = ValidationError(note.field, note.message).Detail();
    options.notes->push_back(ctx.Where(path) + ": " + Printable(path, 200) + ": " +
                             WithUserValue(detail, NodeAt(root, path)));
  }
  return scenario;
}

Scenario LoadScenarioFile(const std::filesystem::path& path,
                          const std::vector<Override>& overrides, const LoadOptions& options) {
  return LoadScenarioString(ReadScenarioFile(path), path.string(), overrides, options);
}

std::string EffectiveScenarioYamlString(std::string_view yaml, const std::string& source_name,
                                        const std::vector<Override>& overrides) {
  LoadScenarioString(yaml, source_name, overrides);  // the same checks as a run
  Context ctx(source_name, overrides);
  const YAML::Node root = ParseTree(ctx, yaml, source_name, overrides);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string EffectiveScenarioYaml(const std::filesystem::path& path,
                                  const std::vector<Override>& overrides) {
  return EffectiveScenarioYamlString(ReadScenarioFile(path), path.string(), overrides);
}

}  // namespace totalsim::scenarios
