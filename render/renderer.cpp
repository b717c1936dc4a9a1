#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/validation.hpp"
#include "render/detail/font_atlas.hpp"
#include "render/detail/gl.hpp"
#include "render/detail/mesh_builder.hpp"
#include "render/style.hpp"

namespace totalsim::render {

using detail::FontFace;
using detail::OverlayMesh;
using detail::WorldMesh;

namespace {

// Text sizes and line widths in layout units (output pixels of a 720 px high picture).
constexpr double kTitlePx = 20.0;
constexpr double kBodyPx = 14.0;
constexpr double kSmallPx = 12.0;
constexpr double kLabelPx = 13.0;
constexpr double kPanelPad = 20.0;
constexpr double kTruthWidth = 3.4;
constexpr double kPathWidth = 2.4;
constexpr double kGridMinorWidth = 1.0;
constexpr double kGridMajorWidth = 1.6;
constexpr double kCircleWidth = 1.5;
constexpr double kRayWidth = 1.8;
constexpr double kEdgeWidth = 1.5;
constexpr double kBeaconMinRadius = 7.0;
constexpr double kDash = 9.0;
constexpr double kDashGap = 6.0;
constexpr double kCriticDash = 7.0;
constexpr double kCriticGap = 6.0;
/// Lambert shading of the perspective view: this fraction of the colour is ambient.
constexpr float kAmbient = 0.5f;

const char* const kWorldVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_clip;
out vec3 v_normal;
out vec4 v_color;
void main() {
  gl_Position = u_clip * vec4(a_pos, 1.0);
  v_normal = a_normal;
  v_color = a_color;
}
)";

const char* const kWorldFs = R"(#version 330 core
in vec3 v_normal;
in vec4 v_color;
uniform int u_lit;
uniform vec3 u_light;
uniform float u_ambient;
out vec4 o_color;
void main() {
  vec3 c = v_color.rgb;
  if (u_lit != 0) {
    float d = max(dot(normalize(v_normal), u_light), 0.0);
    c *= u_ambient + (1.0 - u_ambient) * d;
  }
  o_color = vec4(c, v_color.a);
}
)";

const char* const kOverlayVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_inv_size;
out vec2 v_uv;
out vec4 v_color;
void main() {
  // Pixel y grows downwards; the renderer flips the whole picture so rows read top first.
  gl_Position = vec4(a_pos * u_inv_size * 2.0 - 1.0, 0.0, 1.0);
  v_uv = a_uv;
  v_color = a_color;
}
)";

const char* const kOverlayFs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 o_color;
void main() {
  float coverage = v_uv.x < 0.0 ? 1.0 : texelFetch(u_atlas, ivec2(floor(v_uv)), 0).r;
  o_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("render: shader compilation failed: ") + log);
  }
  return shader;
}

GLuint LinkProgram(const char* vs, const char* fs) {
  const GLuint v = CompileShader(GL_VERTEX_SHADER, vs);
  const GLuint f = CompileShader(GL_FRAGMENT_SHADER, fs);
  const GLuint program = glCreateProgram();
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("render: shader link failed: ") + log);
  }
  return program;
}

/// The circle through three points; false if they are (nearly) collinear.
bool Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                  Eigen::Vector2d* centre, double* radius) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() + ac.squaredNorm();
  if (std::abs(d) <= 1e-9 * scale) return false;
  const Eigen::Vector2d o{(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
                          (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d};
  *centre = a + o;
  *radius = o.norm();
  return true;
}

/// Robot body frame B to world.
Eigen::Vector2d ToWorld(const Pose2& X_WB, const Eigen::Vector2d& p_B) {
  const double c = std::cos(X_WB.theta);
  const double s = std::sin(X_WB.theta);
  return X_WB.p + Eigen::Vector2d(c * p_B.x() - s * p_B.y(), s * p_B.x() + c * p_B.y());
}

/// The largest of 1, 2, 5 times a power of ten not above limit.
double NiceLength(double limit) {
  const double p = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= limit) return m * p;
  }
  return p;
}

std::string FormatNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    bool zero = s.find_first_not_of("-0.") == std::string::npos;
    if (zero) s.erase(0, 1);
  }
  // A typographic minus sign reads better than a hyphen in figures.
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

/// "B<id>". (Built with insert: GCC 12 gives a false -Wrestrict on "B" + std::to_string.)
std::string BeaconLabel(int id) {
  std::string s = std::to_string(id);
  s.insert(0, 1, 'B');
  return s;
}

enum class Align { kLeft, kCentre, kRight };

/// Framebuffers of one size and sample count: the draw target (multisampled or not, at output
/// size times the supersampling factor, with depth), an intermediate single-sampled buffer when
/// both multisampling and supersampling are on, and the output-size buffer that is read back.
struct Targets {
  int width = 0;  // target pixels (output size times supersampling)
  int height = 0;
  int out_width = 0;
  int out_height = 0;
  int samples = 0;
  GLuint draw_fbo = 0;
  GLuint draw_color = 0;
  GLuint draw_depth = 0;
  GLuint mid_fbo = 0;  // resolved at target size (multisampled and supersampled only)
  GLuint mid_color = 0;
  GLuint final_fbo = 0;  // 0 if the draw target is already the output
  GLuint final_color = 0;

  void Release() {
    const GLuint fbos[] = {draw_fbo, mid_fbo, final_fbo};
    for (GLuint f : fbos) {
      if (f != 0) glDeleteFramebuffers(1, &f);
    }
    const GLuint rbs[] = {draw_color, draw_depth, mid_color, final_color};
    for (GLuint r : rbs) {
      if (r != 0) glDeleteRenderbuffers(1, &r);
    }
    *this = Targets{};
  }
};

GLuint MakeRenderbuffer(GLenum format, int samples, int w, int h) {
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
  }
  return rb;
}

GLuint MakeFbo(GLuint color, GLuint depth) {
  GLuint fbo = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  if (depth != 0) {
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  }
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("render: framebuffer incomplete (status " + std::to_string(status) +
                             ")");
  }
  return fbo;
}

}  // namespace

struct Renderer::Impl {
  std::unique_ptr<OffscreenContext> context;
  detail::FontAtlas font;
  GLuint world_program = 0;
  GLuint overlay_program = 0;
  GLuint world_vao = 0;
  GLuint world_vbo = 0;
  GLuint overlay_vao = 0;
  GLuint overlay_vbo = 0;
  GLuint atlas_texture = 0;
  int atlas_uploaded_size = 0;
  GLint max_samples = 0;
  Targets targets;
  AntiAliasing last_aa;

  // Per-frame state.
  WorldMesh ground;   // floor layer: painter's order, no depth test
  WorldMesh solids;   // 3-D bodies: depth tested
  WorldMesh markers;  // on top of the bodies: painter's order
  OverlayMesh overlay;
  Layout layout;
  Camera camera;
  double ss = 1.0;    // world target pixels per output pixel (supersampling)
  double unit = 1.0;  // output pixels per layout unit (the overlay is drawn at output size)

  Impl(std::unique_ptr<OffscreenContext> ctx, const RendererConfig& config)
      : context(std::move(ctx)), font(config.font_path, config.bold_font_path) {
    context->MakeCurrent();
    world_program = LinkProgram(kWorldVs, kWorldFs);
    overlay_program = LinkProgram(kOverlayVs, kOverlayFs);
    glGenVertexArrays(1, &world_vao);
    glGenBuffers(1, &world_vbo);
    glBindVertexArray(world_vao);
    glBindBuffer(GL_ARRAY_BUFFER, world_vbo);
    const auto ws = static_cast<GLsizei>(sizeof(detail::WorldVertex));
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, ws, reinterpret_cast<void*>(0));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, ws, reinterpret_cast<void*>(12));
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, ws, reinterpret_cast<void*>(24));
    for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);
    glGenVertexArrays(1, &overlay_vao);
    glGenBuffers(1, &overlay_vbo);
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    const auto os = static_cast<GLsizei>(sizeof(detail::OverlayVertex));
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, os, reinterpret_cast<void*>(0));
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, os, reinterpret_cast<void*>(8));
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, os, reinterpret_cast<void*>(16));
    for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);
    glBindVertexArray(0);
    glGenTextures(1, &atlas_texture);
    glBindTexture(GL_TEXTURE_2D, atlas_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    GLint max_texture_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &max_texture_samples);
    max_samples = std::min(max_samples, max_texture_samples);
  }

  ~Impl() {
    context->MakeCurrent();
    targets.Release();
    glDeleteTextures(1, &atlas_texture);
    glDeleteBuffers(1, &world_vbo);
    glDeleteBuffers(1, &overlay_vbo);
    glDeleteVertexArrays(1, &world_vao);
    glDeleteVertexArrays(1, &overlay_vao);
    glDeleteProgram(world_program);
    glDeleteProgram(overlay_program);
  }

  // ---- sizes ----
  /// Layout units to output pixels (overlay).
  double U(double units) const { return units * unit; }
  /// Layout units to world metres in the plot (top view: exact; perspective: at the centre).
  double M(double units) const { return units * layout.ui_px / output_ppm; }
  int FontPx(double units) const {
    return static_cast<int>(std::max(7.0, std::round(units * layout.ui_px)));
  }
  double output_ppm = 1.0;  // output pixels per metre (top view exact; perspective at centre)

  // ---- text ----
  double MeasureText(const std::u32string& text, FontFace face, int px) {
    long pen = 0;
    unsigned prev = 0;
    for (char32_t cp : text) {
      const detail::Glyph& g = font.Get(face, px, cp);
      pen += font.Kerning(face, px, prev, g.index) + g.advance_26_6;
      prev = g.index;
    }
    return static_cast<double>(pen) / 64.0;
  }
  double MeasureText(const std::string& text, FontFace face, int px) {
    return MeasureText(detail::DecodeUtf8(text), face, px);
  }
  /// Shortens text with an ellipsis to fit max_width target pixels.
  std::u32string FitText(const std::string& text, FontFace face, int px, double max_width) {
    std::u32string s = detail::DecodeUtf8(text);
    if (MeasureText(s, face, px) <= max_width) return s;
    while (!s.empty() && MeasureText(s + U"\u2026", face, px) > max_width) s.pop_back();
    return s + U"\u2026";
  }
  /// Draws text with its baseline at y; returns its width (target pixels).
  double DrawText(const std::u32string& text, double x, double baseline, FontFace face, int px,
                  Rgba8 color, Align align = Align::kLeft) {
    const double width = MeasureText(text, face, px);
    if (align == Align::kCentre) x -= width / 2.0;
    if (align == Align::kRight) x -= width;
    long pen = static_cast<long>(std::lround(x * 64.0));
    const double base = std::round(baseline);
    unsigned prev = 0;
    for (char32_t cp : text) {
      const detail::Glyph& g = font.Get(face, px, cp);
      pen += font.Kerning(face, px, prev, g.index);
      if (g.width > 0 && g.height > 0) {
        const double gx = std::round(static_cast<double>(pen) / 64.0) + g.bearing_x;
        overlay.Glyph(gx, base - g.bearing_y, g.width, g.height, g.atlas_x, g.atlas_y, color);
      }
      pen += g.advance_26_6;
      prev = g.index;
    }
    return width;
  }
  double DrawText(const std::string& text, double x, double baseline, FontFace face, int px,
                  Rgba8 color, Align align = Align::kLeft) {
    return DrawText(detail::DecodeUtf8(text), x, baseline, face, px, color, align);
  }
  /// An anti-aliased shape from the atlas, centred on c (output pixels).
  void DrawSprite(detail::Sprite kind, const Eigen::Vector2d& c, double size, double stroke,
                  Rgba8 color) {
    const int size_px = std::max(2, static_cast<int>(std::lround(size)));
    const detail::Glyph& g =
        font.GetSprite(kind, size_px, std::max(1, static_cast<int>(std::lround(stroke))));
    overlay.Glyph(std::round(c.x()) + g.bearing_x, std::round(c.y()) - g.bearing_y, g.width,
                  g.height, g.atlas_x, g.atlas_y, color);
  }

  /// A label centred on a point (output pixels) on a translucent white plate.
  void DrawPlateLabel(const std::string& text, const Eigen::Vector2d& centre, FontFace face, int px,
                      Rgba8 color) {
    const detail::FontMetrics fm = font.Metrics(face, px);
    const double w = MeasureText(text, face, px);
    const double h = fm.ascender - fm.descender;
    const double pad = U(3.0);
    const double x0 = std::round(centre.x() - w / 2.0);
    const double top = std::round(centre.y() - h / 2.0);
    overlay.Rect(x0 - pad, top - pad * 0.5, x0 + w + pad, top + h + pad * 0.5,
                 Rgba8{255, 255, 255, 210});
    DrawText(text, x0, top + fm.ascender, face, px, color);
  }

  // ---- scene geometry ----
  void AddFloor(const SceneDescription& scene, const RenderOptions& options, bool top) {
    const Eigen::Vector2d size = scene.arena.size_m;
    const double t = scene.arena.wall_thickness_m;
    if (!top) {
      constexpr double kApron = 0.3;  // m of floor shown around the walls
      ground.FlatRect({0, 0}, size + Eigen::Vector2d::Constant(2 * (t + kApron)), 0, 0,
                      Style::kApron);
    }
    ground.FlatRect({0, 0}, size, 0, 0, Style::kGround);
    if (!options.overlays.grid) return;
    const double minor_px = 0.1 * output_ppm;
    const bool minor = minor_px >= 5.0;
    // From above, widths are whole target pixels and lines sit on the pixel grid: crisp lines
    // (and smaller PNGs) instead of two half-covered pixel columns.
    const double px_m = 1.0 / (output_ppm * ss);  // metres per target pixel
    const double w_minor =
        top ? std::max(1.0, std::round(U(kGridMinorWidth) * ss)) * px_m : M(kGridMinorWidth);
    const double w_major =
        top ? std::max(1.0, std::round(U(kGridMajorWidth) * ss)) * px_m : M(kGridMajorWidth);
    // Integer tenths of a metre keep the lines exactly on the metric grid.
    for (int axis = 0; axis < 2; ++axis) {
      const double half = size[axis] / 2.0;
      const double other = size[1 - axis] / 2.0;
      const int k0 = static_cast<int>(std::ceil(-half * 10.0 - 1e-9));
      const int k1 = static_cast<int>(std::floor(half * 10.0 + 1e-9));
      for (int pass = 0; pass < 2; ++pass) {  // minor lines first, majors over them
        for (int k = k0; k <= k1; ++k) {
          const bool major = k % 10 == 0;
          if (major != (pass == 1) || (!major && !minor)) continue;
          const double width = major ? w_major : w_minor;
          const double v = top ? SnapToPixels(k / 10.0, axis, width) : k / 10.0;
          Eigen::Vector2d a;
          Eigen::Vector2d b;
          a[axis] = v;
          b[axis] = v;
          a[1 - axis] = -other;
          b[1 - axis] = other;
          // Grid lines from above cover whole pixels: no fringe, which would blur them.
          const double fringe = ground.fringe();
          if (top) ground.SetFringe(0.0);
          ground.FlatSegment(a, b, width, 0, major ? Style::kGridMajor : Style::kGridMinor);
          ground.SetFringe(fringe);
        }
      }
    }
  }

  /// Moves a top-view line at world coordinate v (along axis 0 = x, 1 = y) so that a line of
  /// this width (m) covers whole target pixels.
  double SnapToPixels(double v, int axis, double width) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p[axis] = v;
    const double px = camera.ProjectToPixel(p)[axis] * ss;
    const double w_px = std::round(width * output_ppm * ss);
    const double odd = std::fmod(w_px, 2.0) == 1.0 ? 0.5 : 0.0;
    const double snapped = std::round(px - odd) + odd;
    const double sign = axis == 0 ? 1.0 : -1.0;  // image y grows downwards
    return v + sign * (snapped - px) / (output_ppm * ss);
  }

  /// The four walls as (centre, size) footprints.
  static std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> Walls(
      const SceneDescription& scene) {
    const Eigen::Vector2d s = scene.arena.size_m;
    const double t = scene.arena.wall_thickness_m;
    return {{{0, (s.y() + t) / 2}, {s.x() + 2 * t, t}},
            {{0, -(s.y() + t) / 2}, {s.x() + 2 * t, t}},
            {{(s.x() + t) / 2, 0}, {t, s.y()}},
            {{-(s.x() + t) / 2, 0}, {t, s.y()}}};
  }

  /// Critic circle and the three paths. Widths are in pixels from above; in perspective they
  /// are the widths at the middle of the arena.
  void AddPaths(const SceneDescription& scene, const FrameState& frame,
                const RenderOptions& options) {
    if (options.overlays.critic_circle && scene.beacons.size() >= 3) {
      Eigen::Vector2d c;
      double r = 0.0;
      if (Circumcircle(scene.beacons[0].p_W, scene.beacons[1].p_W, scene.beacons[2].p_W, &c, &r)) {
        std::vector<Eigen::Vector2d> circle;
        const int n = std::clamp(static_cast<int>(r * output_ppm), 64, 720);
        for (int i = 0; i < n; ++i) {
          const double a = kTwoPi * i / n;
          circle.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
        ground.FlatDashedPolyline(circle, M(kCircleWidth), 0, M(kCriticDash), M(kCriticGap),
                                  Style::kCriticCircle, true);
      }
    }
    ground.FlatPolyline(frame.truth_W, M(kTruthWidth), 0, Style::kTruth);
    ground.FlatDashedPolyline(frame.odometry_W, M(kPathWidth), 0, M(kDash), M(kDashGap),
                              Style::kOdometry);
    ground.FlatPolyline(frame.estimate_W, M(kPathWidth), 0, Style::kEstimate);
  }

  void AddRejected(const FrameState& frame, const RenderOptions& options, WorldMesh* mesh) {
    if (!options.overlays.rejected_fixes) return;
    for (const Eigen::Vector2d& p : frame.rejected_W) {
      mesh->FlatCross(p, M(9.0), M(2.0), 0, Style::kRejectedFix);
    }
  }

  bool HasRay(const FrameState& frame, const RenderOptions& options) const {
    return options.overlays.sensor_ray && frame.sensor_ray.has_value();
  }

  void BuildTop(const SceneDescription& scene, const FrameState& frame,
                const RenderOptions& options) {
    AddFloor(scene, options, true);
    for (const auto& [c, size] : Walls(scene)) ground.FlatRect(c, size, 0, 0, Style::kWall);
    const double edge = M(kEdgeWidth);
    for (const ObstacleConfig& o : scene.arena.obstacles) {
      if (o.type == ObstacleConfig::Type::kCylinder) {
        const int seg = detail::CircleSegments(o.radius_m * output_ppm * ss);
        ground.FlatDisc(o.p_W, o.radius_m, 0, seg, Style::kObstacleEdge);
        ground.FlatDisc(o.p_W, std::max(0.0, o.radius_m - edge), 0, seg, Style::kObstacle);
      } else {
        ground.FlatRect(o.p_W, o.size_m, o.yaw_rad, 0, Style::kObstacleEdge);
        ground.FlatRect(o.p_W, (o.size_m - Eigen::Vector2d::Constant(2 * edge)).cwiseMax(0.0),
                        o.yaw_rad, 0, Style::kObstacle);
      }
    }
    AddPaths(scene, frame, options);

    // The robot, seen from above: wheels, chassis with a light front wedge, turret.
    const RobotGeometry& g = scene.robot;
    const Pose2& X = frame.X_WB;
    for (double side : {-1.0, 1.0}) {
      markers.FlatRect(ToWorld(X, {0.0, side * g.wheel_base_m / 2.0}),
                       {2.0 * g.wheel_radius_m, g.wheel_width_m}, X.theta, 0, Style::kWheel);
    }
    const Eigen::Vector2d chassis = g.chassis_size_m.head<2>();
    markers.FlatRect(X.p, chassis, X.theta, 0, Style::kChassisEdge);
    markers.FlatRect(X.p, (chassis - Eigen::Vector2d::Constant(2 * edge)).cwiseMax(0.0), X.theta, 0,
                     Style::kChassis);
    const double l = chassis.x();
    const double w = chassis.y();
    markers.Triangle(
        {ToWorld(X, {0.44 * l, 0}).x(), ToWorld(X, {0.44 * l, 0}).y(), 0},
        {ToWorld(X, {0.14 * l, 0.3 * w}).x(), ToWorld(X, {0.14 * l, 0.3 * w}).y(), 0},
        {ToWorld(X, {0.14 * l, -0.3 * w}).x(), ToWorld(X, {0.14 * l, -0.3 * w}).y(), 0},
        Eigen::Vector3d::UnitZ(), Style::kChassisFront);
    const int tseg = detail::CircleSegments(g.turret_radius_m * output_ppm * ss);
    markers.FlatDisc(X.p, g.turret_radius_m + edge, 0, tseg, Style::kTurretEdge);
    markers.FlatDisc(X.p, g.turret_radius_m, 0, tseg, Style::kTurret);

    if (HasRay(frame, options)) {
      const double a = X.theta + frame.sensor_ray->theta_BS_rad;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const double start = std::min(g.turret_radius_m + edge, frame.sensor_ray->length_m);
      const Eigen::Vector2d end = X.p + dir * frame.sensor_ray->length_m;
      markers.FlatSegment(X.p + dir * start, end, M(kRayWidth), 0, Style::kSensorRay);
      markers.FlatDisc(end, M(2.6), 0, 16, Style::kSensorRay);
    }
    AddRejected(frame, options, &markers);

    for (const BeaconConfig& b : scene.beacons) {
      const double r = std::max(b.radius_m, M(kBeaconMinRadius));
      const int seg = detail::CircleSegments((r + edge) * output_ppm * ss);
      markers.FlatDisc(b.p_W, r + M(1.6), 0, seg, Style::kMarkerEdge);
      markers.FlatDisc(b.p_W, r, 0, seg, BeaconColor(b.id));
    }
  }

  void BuildPerspective(const SceneDescription& scene, const FrameState& frame,
                        const RenderOptions& options) {
    AddFloor(scene, options, false);
    for (const auto& [c, size] : Walls(scene)) {
      solids.Box(c, 0, {size.x(), size.y(), scene.arena.wall_height_m}, 0, Style::kWall3d);
    }
    for (const ObstacleConfig& o : scene.arena.obstacles) {
      if (o.type == ObstacleConfig::Type::kCylinder) {
        ground.FlatDisc(o.p_W, o.radius_m * 1.15, 0, 48, Style::kShadow);
        solids.Cylinder({o.p_W.x(), o.p_W.y(), 0}, {o.p_W.x(), o.p_W.y(), o.height_m}, o.radius_m,
                        48, Style::kObstacle);
      } else {
        ground.FlatRect(o.p_W, o.size_m * 1.1, o.yaw_rad, 0, Style::kShadow);
        solids.Box(o.p_W, 0, {o.size_m.x(), o.size_m.y(), o.height_m}, o.yaw_rad, Style::kObstacle);
      }
    }
    AddPaths(scene, frame, options);
    AddRejected(frame, options, &ground);

    const RobotGeometry& g = scene.robot;
    const Pose2& X = frame.X_WB;
    const Eigen::Vector2d chassis = g.chassis_size_m.head<2>();
    ground.FlatRect(X.p, chassis + Eigen::Vector2d::Constant(0.04), X.theta, 0, Style::kShadow);
    for (double side : {-1.0, 1.0}) {
      const double y = side * g.wheel_base_m / 2.0;
      const Eigen::Vector2d a = ToWorld(X, {0, y - g.wheel_width_m / 2});
      const Eigen::Vector2d b = ToWorld(X, {0, y + g.wheel_width_m / 2});
      solids.Cylinder({a.x(), a.y(), g.wheel_radius_m}, {b.x(), b.y(), g.wheel_radius_m},
                      g.wheel_radius_m, 32, Style::kWheel);
    }
    solids.Box(X.p, g.chassis_clearance_m, g.chassis_size_m, X.theta, Style::kChassis);
    const double top_z = g.chassis_clearance_m + g.chassis_size_m.z();
    const double l = chassis.x();
    const double w = chassis.y();
    const double zf = top_z + 0.002;
    const Eigen::Vector2d f0 = ToWorld(X, {0.44 * l, 0});
    const Eigen::Vector2d f1 = ToWorld(X, {0.14 * l, 0.3 * w});
    const Eigen::Vector2d f2 = ToWorld(X, {0.14 * l, -0.3 * w});
    solids.Triangle({f0.x(), f0.y(), zf}, {f1.x(), f1.y(), zf}, {f2.x(), f2.y(), zf},
                    Eigen::Vector3d::UnitZ(), Style::kChassisFront);
    const double turret_top = top_z + g.turret_height_m;
    solids.Cylinder({X.p.x(), X.p.y(), top_z}, {X.p.x(), X.p.y(), turret_top}, g.turret_radius_m,
                    32, Style::kTurret);
    if (HasRay(frame, options)) {
      const double a = X.theta + frame.sensor_ray->theta_BS_rad;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const double z = top_z + g.turret_height_m / 2.0;
      const Eigen::Vector2d p0 =
          X.p + dir * std::min(g.turret_radius_m, frame.sensor_ray->length_m);
      const Eigen::Vector2d p1 = X.p + dir * frame.sensor_ray->length_m;
      solids.Cylinder({p0.x(), p0.y(), z}, {p1.x(), p1.y(), z}, M(kRayWidth) / 2.0, 8,
                      Style::kSensorRay);
    }
    for (const BeaconConfig& b : scene.beacons) {
      const double r = std::max(b.radius_m, M(4.0));
      ground.FlatDisc(b.p_W, r * 2.2, 0, 32, Style::kShadow);
      solids.Cylinder({b.p_W.x(), b.p_W.y(), 0}, {b.p_W.x(), b.p_W.y(), b.height_m}, r, 32,
                      BeaconColor(b.id));
    }
  }

  // ---- 2-D overlay: axis labels, beacon labels, side panel ----
  void AddAxisLabels(const SceneDescription& scene, const RenderOptions& options) {
    if (!options.overlays.axis_labels || options.view != View::kTop) return;
    const int px = FontPx(kSmallPx);
    const detail::FontMetrics fm = font.Metrics(FontFace::kRegular, px);
    const double step = [&] {
      for (double s : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
        if (s * output_ppm >= 36.0 * layout.ui_px) return s;
      }
      return 1000.0;
    }();
    const Eigen::Vector2d half = scene.arena.size_m / 2.0;
    const double t = scene.arena.wall_thickness_m;
    for (int axis = 0; axis < 2; ++axis) {
      const int k0 = static_cast<int>(std::ceil(-half[axis] / step - 1e-9));
      const int k1 = static_cast<int>(std::floor(half[axis] / step + 1e-9));
      for (int k = k0; k <= k1; ++k) {
        const double v = k * step;
        const std::string text = FormatNumber(v, 0) + (k == k1 ? " m" : "");
        if (axis == 0) {
          const Eigen::Vector2d p = camera.ProjectToPixel({v, -half.y() - t, 0});
          DrawText(text, p.x(), p.y() + U(6.0) + fm.ascender, FontFace::kRegular, px,
                   Style::kPanelSubtleText, Align::kCentre);
        } else {
          const Eigen::Vector2d p = camera.ProjectToPixel({-half.x() - t, v, 0});
          DrawText(text, p.x() - U(7.0), p.y() + fm.ascender / 2.0 - 1, FontFace::kRegular, px,
                   Style::kPanelSubtleText, Align::kRight);
        }
      }
    }
  }

  void AddBeaconLabels(const SceneDescription& scene, const RenderOptions& options) {
    if (!options.overlays.beacon_labels) return;
    const int px = FontPx(kLabelPx);
    const detail::FontMetrics fm = font.Metrics(FontFace::kBold, px);
    for (const BeaconConfig& b : scene.beacons) {
      const std::string text = BeaconLabel(b.id);
      const double w = MeasureText(text, FontFace::kBold, px) + U(6.0);
      const double h = fm.ascender - fm.descender + U(3.0);
      Eigen::Vector2d centre;
      if (options.view == View::kTop) {
        // Outwards from the arena centre, clear of the marker.
        const Eigen::Vector2d p = camera.ProjectToPixel({b.p_W.x(), b.p_W.y(), 0});
        Eigen::Vector2d dir = b.p_W.norm() > 1e-6 ? Eigen::Vector2d(b.p_W.x(), -b.p_W.y())
                                                  : Eigen::Vector2d(1.0, -1.0);
        dir.normalize();
        const double r =
            std::max(b.radius_m * output_ppm, kBeaconMinRadius * layout.ui_px) + U(1.6 + 5.0);
        const double reach = std::abs(dir.x()) * w / 2.0 + std::abs(dir.y()) * h / 2.0;
        centre = p + dir * (r + reach);
      } else {
        const Eigen::Vector2d p = camera.ProjectToPixel({b.p_W.x(), b.p_W.y(), b.height_m});
        centre = p - Eigen::Vector2d(0.0, U(6.0) + h / 2.0);
      }
      DrawPlateLabel(text, centre, FontFace::kBold, px, Style::kPanelText);
    }
  }

  /// A legend sample: a short horizontal line (optionally dashed) centred on y.
  void LegendLine(double x, double y, double len, double width, Rgba8 c, double dash = 0) {
    if (dash <= 0) {
      overlay.Segment({x, y}, {x + len, y}, width, c);
      return;
    }
    for (double s = 0; s < len; s += dash * 1.7) {
      overlay.Segment({x + s, y}, {x + std::min(len, s + dash), y}, width, c);
    }
  }

  void AddPanel(const SceneDescription& scene, const FrameState& frame,
                const RenderOptions& options) {
    if (!options.side_panel) return;
    const PixelRect& pr = layout.panel;
    const double x0 = pr.x;
    const double x1 = pr.x + pr.w;
    const double y1 = pr.y + pr.h;
    // (The panel background is a scissored clear in Frame(): cheaper than a blended quad.)
    overlay.Rect(x0, pr.y, x0 + std::max(1.0, std::round(U(1.0))), y1, Style::kPanelRule);
    const double left = x0 + U(kPanelPad);
    const double max_w = x1 - left - U(kPanelPad);
    double y = pr.y + U(kPanelPad);

    auto line = [&](const std::string& text, FontFace face, double size, Rgba8 color,
                    double gap_after) {
      const int px = FontPx(size);
      const detail::FontMetrics fm = font.Metrics(face, px);
      y += fm.ascender;
      DrawText(FitText(text, face, px, max_w), left, y, face, px, color);
      y += -fm.descender + gap_after;
    };
    auto rule = [&] {
      y += U(6.0);
      overlay.Rect(left, std::round(y), x1 - U(kPanelPad), std::round(y) + std::max(1.0, U(1.0)),
                   Style::kPanelRule);
      y += U(12.0);
    };

    line(frame.title.empty() ? std::string("totalsim") : frame.title, FontFace::kBold, kTitlePx,
         Style::kPanelText, U(4.0));
    char time[64];
    std::snprintf(time, sizeof(time), "t = %.2f s", frame.time_s);
    line(time, FontFace::kRegular, kBodyPx, Style::kPanelSubtleText, U(4.0));
    for (const std::string& text : frame.text_lines) {
      line(text, FontFace::kRegular, kBodyPx, Style::kPanelText, U(3.0));
    }

    if (options.overlays.legend) {
      rule();
      const int px = FontPx(kBodyPx);
      const detail::FontMetrics fm = font.Metrics(FontFace::kRegular, px);
      const double row = (fm.ascender - fm.descender) + U(7.0);
      const double sample = U(30.0);
      const double text_x = left + sample + U(10.0);
      auto entry = [&](const std::string& label, auto&& draw_sample) {
        const double mid = y + row / 2.0;
        draw_sample(left, mid);
        DrawText(FitText(label, FontFace::kRegular, px, x1 - U(kPanelPad) - text_x), text_x,
                 std::round(mid + (fm.ascender + fm.descender) / 2.0), FontFace::kRegular, px,
                 Style::kPanelText);
        y += row;
      };
      entry("truth",
            [&](double x, double m) { LegendLine(x, m, sample, U(kTruthWidth), Style::kTruth); });
      entry("estimate",
            [&](double x, double m) { LegendLine(x, m, sample, U(kPathWidth), Style::kEstimate); });
      entry("odometry", [&](double x, double m) {
        LegendLine(x, m, sample, U(kPathWidth), Style::kOdometry, U(kDash));
      });
      if (options.overlays.critic_circle && scene.beacons.size() >= 3) {
        entry("critic circle", [&](double x, double m) {
          LegendLine(x, m, sample, U(kCircleWidth), Style::kCriticCircle, U(kCriticDash));
        });
      }
      if (HasRay(frame, options)) {
        entry("sensor ray", [&](double x, double m) {
          LegendLine(x, m, sample, U(kRayWidth), Style::kSensorRay);
        });
      }
      if (options.overlays.rejected_fixes && !frame.rejected_W.empty()) {
        entry("rejected fix", [&](double x, double m) {
          DrawSprite(detail::Sprite::kCross, {x + sample / 2.0, m}, U(9.0), U(2.0),
                     Style::kRejectedFix);
        });
      }
      constexpr std::size_t kMaxBeaconRows = 8;
      for (std::size_t i = 0; i < scene.beacons.size() && i < kMaxBeaconRows; ++i) {
        const BeaconConfig& b = scene.beacons[i];
        const std::string label = BeaconLabel(b.id) + "  (" + FormatNumber(b.p_W.x(), 2) + ", " +
                                  FormatNumber(b.p_W.y(), 2) + ") m";
        entry(label, [&](double x, double m) {
          const Eigen::Vector2d c{x + sample / 2.0, m};
          DrawSprite(detail::Sprite::kDisc, c, 2.0 * U(6.6), 0, Style::kMarkerEdge);
          DrawSprite(detail::Sprite::kDisc, c, 2.0 * U(5.0), 0, BeaconColor(b.id));
        });
      }
      if (scene.beacons.size() > kMaxBeaconRows) {
        line("+ " + std::to_string(scene.beacons.size() - kMaxBeaconRows) + " more beacons",
             FontFace::kRegular, kSmallPx, Style::kPanelSubtleText, 0);
      }
    }

    // Bottom of the panel: the grid spacing and, from above, the scale bar.
    const int small = FontPx(kSmallPx);
    const detail::FontMetrics sm = font.Metrics(FontFace::kRegular, small);
    double yb = y1 - U(kPanelPad);
    if (options.overlays.grid) {
      const bool minor = 0.1 * output_ppm >= 5.0 || options.view == View::kPerspective;
      DrawText(
          FitText(minor ? "grid: 1 m, minor 0.1 m" : "grid: 1 m", FontFace::kRegular, small, max_w),
          left, std::round(yb + sm.descender), FontFace::kRegular, small, Style::kPanelSubtleText);
      yb -= (sm.ascender - sm.descender) + U(8.0);
    }
    if (options.view == View::kTop && options.overlays.scale_bar) {
      const double length_m = NiceLength(max_w * 0.8 / output_ppm);
      const double len_px = std::round(length_m * output_ppm);
      const double bar_y = std::round(yb - U(4.0));
      const double thick = std::max(2.0, std::round(U(3.0)));
      overlay.Rect(left, bar_y - thick, left + len_px, bar_y, Style::kPanelText);
      overlay.Rect(left, bar_y - U(10.0), left + std::max(1.0, U(1.5)), bar_y, Style::kPanelText);
      overlay.Rect(left + len_px - std::max(1.0, U(1.5)), bar_y - U(10.0), left + len_px, bar_y,
                   Style::kPanelText);
      const std::string label = length_m >= 1.0 ? FormatNumber(length_m, 0) + " m"
                                                : FormatNumber(length_m * 100.0, 0) + " cm";
      DrawText(label, left + len_px / 2.0, bar_y - U(14.0), FontFace::kRegular, small,
               Style::kPanelText, Align::kCentre);
    }
  }

  // ---- GL ----
  void EnsureTargets(int out_w, int out_h, int factor, int samples) {
    const int w = out_w * factor;
    const int h = out_h * factor;
    if (targets.width == w && targets.height == h && targets.samples == samples &&
        targets.out_width == out_w && targets.out_height == out_h) {
      return;
    }
    targets.Release();
    targets.width = w;
    targets.height = h;
    targets.out_width = out_w;
    targets.out_height = out_h;
    targets.samples = samples;
    targets.draw_color = MakeRenderbuffer(GL_RGBA8, samples, w, h);
    targets.draw_depth = MakeRenderbuffer(GL_DEPTH_COMPONENT24, samples, w, h);
    targets.draw_fbo = MakeFbo(targets.draw_color, targets.draw_depth);
    if (samples > 1 && factor > 1) {
      targets.mid_color = MakeRenderbuffer(GL_RGBA8, 1, w, h);
      targets.mid_fbo = MakeFbo(targets.mid_color, 0);
    }
    if (samples > 1 || factor > 1) {
      targets.final_color = MakeRenderbuffer(GL_RGBA8, 1, out_w, out_h);
      targets.final_fbo = MakeFbo(targets.final_color, 0);
    }
  }

  void UploadAtlas() {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, atlas_texture);
    if (!font.dirty() && atlas_uploaded_size == font.size()) return;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, font.size(), font.size(), 0, GL_RED, GL_UNSIGNED_BYTE,
                 font.pixels().data());
    atlas_uploaded_size = font.size();
    font.ClearDirty();
  }

  void Frame(const SceneDescription& scene, const FrameState& frame, const RenderOptions& options,
             Image* out) {
    context->MakeCurrent();
    const bool top = options.view == View::kTop;
    const bool analytic = top && options.analytic_antialiasing;
    int samples = options.msaa_samples > 1 && !analytic ? options.msaa_samples : 0;
    int factor = options.supersampling;
    if (samples > max_samples) {
      samples = 0;
      factor = std::max(factor, 2);
    }
    last_aa = {samples, factor, analytic};
    ss = factor;
    layout = ComputeLayout(options);
    unit = layout.ui_px;
    camera = ComputeCamera(scene, options);
    if (top) {
      output_ppm = camera.pixels_per_metre;
    } else {
      // Pixels per metre at the middle of the arena, across the line of sight.
      const Eigen::Vector3d c{0.0, 0.0, 0.0};
      const double az = options.azimuth_deg * kPi / 180.0;
      const Eigen::Vector3d across{-std::sin(az), std::cos(az), 0.0};
      output_ppm = (camera.ProjectToPixel(c + across) - camera.ProjectToPixel(c)).norm();
    }

    ground.Clear();
    solids.Clear();
    markers.Clear();
    // One target pixel of alpha ramp along every flat outline (top view, analytic AA).
    const double fringe_m = analytic ? 1.0 / (output_ppm * ss) : 0.0;
    ground.SetFringe(fringe_m);
    markers.SetFringe(fringe_m);
    overlay.Clear();
    if (top) {
      BuildTop(scene, frame, options);
    } else {
      BuildPerspective(scene, frame, options);
    }
    AddAxisLabels(scene, options);
    AddBeaconLabels(scene, options);
    AddPanel(scene, frame, options);

    EnsureTargets(options.width, options.height, factor, samples);
    UploadAtlas();

    // Upload the three world layers into one buffer.
    std::vector<detail::WorldVertex>& all = ground.vertices();
    const auto n_ground = static_cast<GLsizei>(all.size());
    all.insert(all.end(), solids.vertices().begin(), solids.vertices().end());
    const auto n_solids = static_cast<GLsizei>(all.size()) - n_ground;
    all.insert(all.end(), markers.vertices().begin(), markers.vertices().end());
    const auto n_markers = static_cast<GLsizei>(all.size()) - n_ground - n_solids;
    glBindBuffer(GL_ARRAY_BUFFER, world_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(detail::WorldVertex)),
                 all.data(), GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(overlay.vertices().size() * sizeof(detail::OverlayVertex)),
                 overlay.vertices().data(), GL_STREAM_DRAW);

    // Rows are flipped (clip y negated) so that GL row 0 is the top of the picture:
    // glViewport/glScissor take top-down rows and glReadPixels returns rows top first.
    //
    // Pass 1, the world, multisampled and/or supersampled, inside the plot area only.
    const int px0 = static_cast<int>(std::lround(camera.viewport.x));
    const int py0 = static_cast<int>(std::lround(camera.viewport.y));
    const int pw = static_cast<int>(std::lround(camera.viewport.w));
    const int ph = static_cast<int>(std::lround(camera.viewport.h));
    const int vx = px0 * factor;
    const int vy = py0 * factor;
    const int vw = pw * factor;
    const int vh = ph * factor;
    const bool resolve = targets.final_fbo != 0;
    const GLuint out_fbo = resolve ? targets.final_fbo : targets.draw_fbo;
    const Rgba8 clear = options.side_panel ? Style::kPanel : Style::kBackground;
    glDisable(GL_CULL_FACE);
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(clear.r / 255.0f, clear.g / 255.0f, clear.b / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, targets.draw_fbo);
    glEnable(GL_SCISSOR_TEST);
    glScissor(vx, vy, vw, vh);
    glViewport(vx, vy, vw, vh);
    const Rgba8 plot_bg = top ? Style::kBackground : Style::kSky;
    glClearColor(plot_bg.r / 255.0f, plot_bg.g / 255.0f, plot_bg.b / 255.0f, 1.0f);
    glClearDepth(1.0);
    // Only the perspective view tests depth; clearing a multisampled depth buffer is not free.
    glClear(top ? GL_COLOR_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
    flip(1, 1) = -1.0;
    const Eigen::Matrix4f clip = (flip * camera.ViewProjection()).cast<float>();
    glUseProgram(world_program);
    glUniformMatrix4fv(glGetUniformLocation(world_program, "u_clip"), 1, GL_FALSE, clip.data());
    glUniform1f(glGetUniformLocation(world_program, "u_ambient"), kAmbient);
    // Key light from 30 degrees beside the camera: the two families of visible vertical faces
    // and the tops get three different shades.
    const double light_az = options.azimuth_deg * kPi / 180.0 + DegToRad(30.0);
    const double light_el = DegToRad(50.0);
    glUniform3f(glGetUniformLocation(world_program, "u_light"),
                static_cast<float>(std::cos(light_el) * std::cos(light_az)),
                static_cast<float>(std::cos(light_el) * std::sin(light_az)),
                static_cast<float>(std::sin(light_el)));
    const GLint lit = glGetUniformLocation(world_program, "u_lit");
    glBindVertexArray(world_vao);
    glDisable(GL_DEPTH_TEST);
    glUniform1i(lit, 0);
    // Blending only where something is translucent: the perspective floor has shadows, analytic
    // anti-aliasing has alpha fringes; otherwise the top view's floor layer is opaque.
    if (top && !analytic) {
      glDisable(GL_BLEND);
    } else {
      glEnable(GL_BLEND);
    }
    glDrawArrays(GL_TRIANGLES, 0, n_ground);
    if (n_solids > 0) {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
      glUniform1i(lit, top ? 0 : 1);
      glDrawArrays(GL_TRIANGLES, n_ground, n_solids);
      glDisable(GL_DEPTH_TEST);
    }
    glEnable(GL_BLEND);
    glUniform1i(lit, 0);
    glDrawArrays(GL_TRIANGLES, n_ground + n_solids, n_markers);
    glDisable(GL_SCISSOR_TEST);

    // Resolve the plot area into the output-size buffer.
    if (samples > 1) {
      const GLuint dst = factor > 1 ? targets.mid_fbo : targets.final_fbo;
      glBindFramebuffer(GL_READ_FRAMEBUFFER, targets.draw_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, dst);
      glBlitFramebuffer(vx, vy, vx + vw, vy + vh, vx, vy, vx + vw, vy + vh, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
    }
    if (factor > 1) {
      // A 2:1 bilinear blit samples the corner shared by each 2x2 block: an exact box filter.
      glBindFramebuffer(GL_READ_FRAMEBUFFER, samples > 1 ? targets.mid_fbo : targets.draw_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, targets.final_fbo);
      glBlitFramebuffer(vx, vy, vx + vw, vy + vh, px0, py0, px0 + pw, py0 + ph, GL_COLOR_BUFFER_BIT,
                        GL_LINEAR);
    }

    // Pass 2, at output size: panel, legend, labels. Text is anti-aliased by FreeType's
    // coverage and the legend's round shapes by the atlas sprites, so no multisampling needed.
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    glViewport(0, 0, options.width, options.height);
    glEnable(GL_BLEND);
    glUseProgram(overlay_program);
    glUniform2f(glGetUniformLocation(overlay_program, "u_inv_size"), 1.0f / options.width,
                1.0f / options.height);
    glUniform1i(glGetUniformLocation(overlay_program, "u_atlas"), 0);
    glBindVertexArray(overlay_vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(overlay.vertices().size()));
    glBindVertexArray(0);
    const GLuint read_fbo = out_fbo;
    out->Resize(options.width, options.height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, options.width, options.height, GL_RGBA, GL_UNSIGNED_BYTE, out->rgba.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
      throw std::runtime_error("render: OpenGL error " + std::to_string(error));
    }
  }
};

Renderer::Renderer(const RendererConfig& config)
    : Renderer(CreateOffscreenContext(config.backend), config) {}

Renderer::Renderer(std::unique_ptr<OffscreenContext> context, const RendererConfig& config) {
  if (context == nullptr) throw std::invalid_argument("Renderer: context is null");
  impl_ = std::make_unique<Impl>(std::move(context), config);
}

Renderer::~Renderer() = default;

void Renderer::Render(const SceneDescription& scene, const FrameState& frame,
                      const RenderOptions& options, Image* out) {
  try {
    scene.Validate();
  } catch (const ValidationError& e) {
    throw e.Nested("scene");
  }
  try {
    frame.Validate();
  } catch (const ValidationError& e) {
    throw e.Nested("frame");
  }
  try {
    options.Validate();
  } catch (const ValidationError& e) {
    throw e.Nested("options");
  }
  impl_->Frame(scene, frame, options, out);
}

Image Renderer::Render(const SceneDescription& scene, const FrameState& frame,
                       const RenderOptions& options) {
  Image image;
  Render(scene, frame, options, &image);
  return image;
}

void Renderer::RenderToPng(const SceneDescription& scene, const FrameState& frame,
                           const RenderOptions& options, const std::string& path,
                           const PngOptions& png) {
  Image image;
  Render(scene, frame, options, &image);
  WritePng(path, image, png);
}

const OffscreenContext& Renderer::context() const { return *impl_->context; }

AntiAliasing Renderer::last_antialiasing() const { return impl_->last_aa; }

void RenderSnapshot(const SceneDescription& scene, const FrameState& frame,
                    const RenderOptions& options, const std::string& path,
                    const RendererConfig& config) {
  Renderer renderer(config);
  renderer.RenderToPng(scene, frame, options, path);
}

}  // namespace totalsim::render
