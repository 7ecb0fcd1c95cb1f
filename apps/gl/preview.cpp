// `linework preview MESH...`: the report's technique live, in a GLFW window. Orbit, pan and
// zoom with the mouse; keys switch the shading style and the outline options and overlay the
// exact lines on the GL quads; the frame time is shown in the title.
#ifdef LINEWORK_HAVE_GL

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "apps/gl/gl_commands.h"
#include "apps/numbers.h"
#include "apps/parse.h"
#include "apps/pipeline.h"
#include "geometry/error.h"
#include "geometry/math.h"
#include "lines/line_types.h"
#include "shading/gl/framebuffer.h"
#include "shading/gl/gl_context.h"
#include "shading/gl/gl_renderer.h"
#include "shading/gl/present.h"
#include "shading/gl/render_gl.h"

namespace lw {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const char* const kKeyHelp =
    "keys: 1-6 style (toon gooch hatch pixel flat diffuse), O outlines, B border quads, X exact overlay,\n"
    "      T overlay line types, +/- PctExtend, ]/[ EdgeWidth, R reset view, Esc quit;\n"
    "mouse: left drag orbit, right (or shift+left) drag pan, wheel zoom";

struct PreviewArgs {
  RenderSettings settings;
  std::vector<std::string> meshes;
  std::string size = "1024x768";
  std::string style = "toon";
  double pct_extend = GlOptions{}.pct_extend;
  double edge_width = GlOptions{}.edge_width_px;
  bool overlay = false;
  std::string palette;
  std::string screenshot;
  int screenshot_frames = 3;  // the first frame pays for llvmpipe's shader compilation
};

// The orbiting camera: eye on a sphere around the target.
struct Orbit {
  double azimuth = 45, elevation = 30, distance = 1;
  glm::dvec3 target{0.0};
};


// The exact line overlay: image-space chains drawn as 1-px GL line strips on top.
class Overlay {
 public:
  Overlay() {
    const char* vs = R"glsl(
#version 450 core
layout(location = 0) in vec2 ImagePosition;  // pixels, y down (geometry/camera.h)
uniform vec2 ViewportSize;
void main() {
  gl_Position = vec4(2.0 * ImagePosition.x / ViewportSize.x - 1.0, 1.0 - 2.0 * ImagePosition.y / ViewportSize.y, 0.0, 1.0);
}
)glsl";
    const char* fs = R"glsl(
#version 450 core
layout(location = 0) out vec4 FragColor;
uniform vec3 Color;
void main() { FragColor = vec4(Color, 1.0); }
)glsl";
    program_ = glCreateProgram();
    for (const auto& [stage, source] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
      const GLuint shader = glCreateShader(GLenum(stage));
      glShaderSource(shader, 1, &source, nullptr);
      glCompileShader(shader);
      glAttachShader(program_, shader);
      glDeleteShader(shader);
    }
    glLinkProgram(program_);
    GLint ok = GL_FALSE;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) throw GlError("GL: the overlay program does not link");
    glCreateVertexArrays(1, &vao_);
    glCreateBuffers(1, &buffer_);
    glEnableVertexArrayAttrib(vao_, 0);
    glVertexArrayAttribFormat(vao_, 0, 2, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao_, 0, 0);
    glVertexArrayVertexBuffer(vao_, 0, buffer_, 0, sizeof(glm::vec2));
  }
  ~Overlay() {
    glDeleteProgram(program_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteBuffers(1, &buffer_);
  }
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  void set_lines(const std::vector<Polyline>& lines) {
    std::vector<glm::vec2> points;  // GL_LINES pairs
    for (const Polyline& line : lines) {
      const std::size_t n = line.points.size();
      for (std::size_t i = 0; i + 1 < n; ++i) {
        points.emplace_back(glm::dvec2(line.points[i]));
        points.emplace_back(glm::dvec2(line.points[i + 1]));
      }
      if (line.closed && n > 2) {
        points.emplace_back(glm::dvec2(line.points[n - 1]));
        points.emplace_back(glm::dvec2(line.points[0]));
      }
    }
    count_ = GLsizei(points.size());
    glNamedBufferData(buffer_, GLsizeiptr(points.size() * sizeof(glm::vec2)), points.data(), GL_DYNAMIC_DRAW);
  }

  void draw(int width, int height) const {
    if (count_ == 0) return;
    glDisable(GL_DEPTH_TEST);
    glUseProgram(program_);
    glProgramUniform2f(program_, glGetUniformLocation(program_, "ViewportSize"), float(width), float(height));
    glProgramUniform3f(program_, glGetUniformLocation(program_, "Color"), 0.9f, 0.05f, 0.05f);
    glBindVertexArray(vao_);
    glDrawArrays(GL_LINES, 0, count_);
    glBindVertexArray(0);
  }

 private:
  GLuint program_ = 0, vao_ = 0, buffer_ = 0;
  GLsizei count_ = 0;
};

// Everything the window's callbacks change.
struct PreviewState {
  const Mesh* mesh = nullptr;
  const Topology* topology = nullptr;
  const RayScene* scene = nullptr;
  Bounds3 bounds;
  CameraSettings camera_settings;
  Orbit home, orbit;
  GlOptions options;
  std::string title_name;
  bool overlay = false;
  int overlay_types = 0;  // 0 contour+border, 1 the default types, 2 contours only
  bool overlay_dirty = true;
  double overlay_seconds = 0;
  std::size_t overlay_chains = 0;
  bool redraw = true;
  bool dragging_orbit = false, dragging_pan = false;
  double last_x = 0, last_y = 0;
  double frame_ms = 0;
  int samples = 1;  // of the offscreen framebuffer (--samples capped at GL_MAX_SAMPLES)
};

LineTypeSet overlay_line_types(int which) {
  if (which == 1) return default_line_types();
  if (which == 2) return LineTypeSet{}.add(LineType::contour);
  return gl_comparable_line_types();
}

const char* overlay_types_name(int which) { return which == 1 ? "default types" : which == 2 ? "contours" : "contour+border"; }

Camera current_camera(const PreviewState& s, int width, int height) {
  Camera intrinsics;
  intrinsics.projection = s.camera_settings.projection;
  intrinsics.fov_y_degrees = s.camera_settings.fov_y_degrees;
  intrinsics.width = std::max(width, 1);
  intrinsics.height = std::max(height, 1);
  const ViewAngles view{s.orbit.azimuth, s.orbit.elevation};
  Camera camera = look_at(s.orbit.target + s.orbit.distance * orbit_direction(view), s.orbit.target, orbit_up(view), intrinsics);
  fit_clip_planes(camera, s.bounds);
  return camera;
}

PreviewState& state_of(GLFWwindow* window) { return *static_cast<PreviewState*>(glfwGetWindowUserPointer(window)); }

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  PreviewState& s = state_of(window);
  static constexpr ShadeStyle kStyles[] = {ShadeStyle::toon, ShadeStyle::gooch, ShadeStyle::hatch,
                                           ShadeStyle::pixel, ShadeStyle::flat, ShadeStyle::diffuse};
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_6) s.options.shade.style = kStyles[key - GLFW_KEY_1];
  else if (key == GLFW_KEY_O) s.options.outlines = !s.options.outlines;
  else if (key == GLFW_KEY_B) s.options.border_quads = !s.options.border_quads;
  else if (key == GLFW_KEY_X) s.overlay = !s.overlay;
  else if (key == GLFW_KEY_T) {
    s.overlay_types = (s.overlay_types + 1) % 3;
    s.overlay_dirty = true;
  } else if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) s.options.pct_extend += 0.05;
  else if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) s.options.pct_extend = std::max(0.0, s.options.pct_extend - 0.05);
  else if (key == GLFW_KEY_RIGHT_BRACKET) s.options.edge_width_px += 0.5;
  else if (key == GLFW_KEY_LEFT_BRACKET) s.options.edge_width_px = std::max(0.5, s.options.edge_width_px - 0.5);
  else if (key == GLFW_KEY_R) {
    s.orbit = s.home;
    s.overlay_dirty = true;
  } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) glfwSetWindowShouldClose(window, GLFW_TRUE);
  else return;
  s.redraw = true;
}

void on_mouse_button(GLFWwindow* window, int button, int action, int mods) {
  PreviewState& s = state_of(window);
  const bool press = action == GLFW_PRESS;
  glfwGetCursorPos(window, &s.last_x, &s.last_y);
  const bool pan = button == GLFW_MOUSE_BUTTON_RIGHT || button == GLFW_MOUSE_BUTTON_MIDDLE ||
                   (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT));
  if (pan) s.dragging_pan = press;
  else if (button == GLFW_MOUSE_BUTTON_LEFT) s.dragging_orbit = press;
  if (!press) {
    s.dragging_orbit = s.dragging_pan = false;
    s.redraw = true;  // the overlay waits for the camera to rest
  }
}

void on_cursor(GLFWwindow* window, double x, double y) {
  PreviewState& s = state_of(window);
  const double dx = x - s.last_x, dy = y - s.last_y;
  s.last_x = x;
  s.last_y = y;
  if (!s.dragging_orbit && !s.dragging_pan) return;
  if (s.dragging_orbit) {
    s.orbit.azimuth -= 0.4 * dx;
    s.orbit.elevation = std::clamp(s.orbit.elevation + 0.4 * dy, -89.5, 89.5);
  } else {
    int width = 0, height = 0;
    glfwGetWindowSize(window, &width, &height);
    const Camera c = current_camera(s, width, height);
    const double world_per_px = 2.0 * s.orbit.distance * std::tan(0.5 * radians(c.fov_y_degrees)) / std::max(height, 1);
    const glm::dvec3 right(c.world_from_camera[0]), up(c.world_from_camera[1]);
    s.orbit.target += (-dx * right + dy * up) * world_per_px;
  }
  s.overlay_dirty = true;
  s.redraw = true;
}

void on_scroll(GLFWwindow* window, double, double dy) {
  PreviewState& s = state_of(window);
  s.orbit.distance *= std::pow(0.9, dy);
  s.overlay_dirty = true;
  s.redraw = true;
}

void update_title(GLFWwindow* window, const PreviewState& s) {
  char title[512];
  std::snprintf(title, sizeof title, "linework preview: %s | %s | outlines %s, borders %s, PctExtend %.2f, EdgeWidth %.1f px | %.1f ms%s%s",
                s.title_name.c_str(), shade_style_name(s.options.shade.style), s.options.outlines ? "on" : "off",
                s.options.border_quads ? "on" : "off", s.options.pct_extend, s.options.edge_width_px, s.frame_ms,
                s.overlay ? " | exact " : "", s.overlay ? overlay_types_name(s.overlay_types) : "");
  std::string full = title;
  full += " | " + std::to_string(s.samples) + (s.samples > 1 ? " samples" : " sample");
  if (has_pixel_pass(s.options.shade))
    full += ", blocks " + std::to_string(std::max(effective_pixel_block(s.options.shade), 1)) + " px";
  if (s.overlay) {
    char extra[128];
    std::snprintf(extra, sizeof extra, " (%zu chains, %.2f s)", s.overlay_chains, s.overlay_seconds);
    full += extra;
  }
  glfwSetWindowTitle(window, full.c_str());
}

// The window's offscreen targets: the scene is drawn multisampled into `drawn` and resolved
// into `resolved` (one sample, a texture the present pass reads), remade when the window's
// framebuffer changes size or the frame's sample count changes. With one sample it is drawn
// into `resolved` directly.
struct WindowTargets {
  std::optional<GlFramebuffer> drawn, resolved;

  const GlFramebuffer& draw_target() const { return drawn ? *drawn : *resolved; }
  void fit(int width, int height, int samples) {
    if (resolved && resolved->width() == width && resolved->height() == height &&
        (drawn ? drawn->samples() : 1) == samples)
      return;
    drawn.reset();
    resolved.emplace(width, height, 1, GL_RGBA32F);
    if (samples > 1) drawn.emplace(width, height, samples, GL_RGBA32F);
  }
};

// One frame of the scene into the window, with `samples` samples: the image the headless
// renderer makes (render_gl_image) when the pixel pass runs, else drawn offscreen and resolved
// on the GPU (no read-back); then shown sRGB-encoded.
void draw_scene(const GlRenderer& renderer, const Camera& camera, const GlOptions& options, int samples,
                WindowTargets& targets, GlPresenter& presenter) {
  if (has_pixel_pass(options.shade)) {
    GlOptions frame = options;
    frame.shade.samples = samples;
    const Image image = render_gl_image(renderer, camera, frame);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    presenter.show(image);
    return;
  }
  targets.fit(camera.width, camera.height, samples);
  const glm::vec4 clear(options.shade.background, 1.0f);
  draw_into(targets.draw_target(), renderer, camera, options, GlOutput::shaded, clear);
  if (targets.drawn) resolve_into(*targets.drawn, *targets.resolved);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  presenter.show(targets.resolved->color_texture(), camera.width, camera.height);
}

struct GlfwSession {
  GlfwSession() {
    glfwSetErrorCallback([](int code, const char* message) { std::fprintf(stderr, "linework preview: GLFW error %d: %s\n", code, message); });
    if (!glfwInit()) throw GlError("GLFW: cannot initialise (no display? set DISPLAY, e.g. run Xvfb :99 and DISPLAY=:99)");
  }
  ~GlfwSession() { glfwTerminate(); }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
};

void run_preview(PreviewArgs& a) {
  RenderSettings& rs = a.settings;
  for (const auto& m : a.meshes) rs.meshes.emplace_back(m);
  const ImageSize size = parse_size("--size", a.size);
  if (!a.screenshot.empty()) check_outputs({a.screenshot});
  const Mesh mesh = load_meshes(rs);
  const Topology topology = build_topology(mesh);
  const RayScene scene(mesh);

  PreviewState s;
  s.mesh = &mesh;
  s.topology = &topology;
  s.scene = &scene;
  s.bounds = mesh_bounds(mesh);
  s.camera_settings = rs.camera;
  s.options.shade = rs.shade;
  s.options.shade.style = parse_shade_style(a.style.c_str());
  if (!a.palette.empty()) apply_palette(a.palette, s.options.shade.pixelate);
  // Shaded once per pixel: multisampling still anti-aliases every edge, at about a third of
  // the frame time of shading every sample on llvmpipe (toon bands inside stay hard).
  s.options.sample_shading = SampleShading::per_pixel;
  s.options.pct_extend = a.pct_extend;
  s.options.edge_width_px = a.edge_width;
  s.overlay = a.overlay;
  s.title_name = std::filesystem::path(a.meshes.at(0)).filename().string();
  {
    rs.camera.view_given = true;  // the orbit starts at its named view, not at a file's camera
    const Camera framed = make_camera(rs.camera, mesh, size.width, size.height);
    ViewAngles angles = named_view(rs.camera.view);
    if (rs.camera.azimuth_degrees) angles.azimuth_degrees = *rs.camera.azimuth_degrees;
    if (rs.camera.elevation_degrees) angles.elevation_degrees = *rs.camera.elevation_degrees;
    s.home.azimuth = angles.azimuth_degrees;
    s.home.elevation = std::clamp(angles.elevation_degrees, -89.5, 89.5);
    // The orbit turns about the point on the framed camera's axis nearest the mesh's centre,
    // so the first frame is the framed view (make_camera centres the projected drawing, which
    // puts the bounds' centre off the axis; orbiting about it cropped the teapot's spout).
    const glm::dvec3 eye = camera_eye(framed), forward = camera_forward(framed);
    s.home.distance = std::max(glm::dot(s.bounds.center() - eye, forward), 1e-9);
    s.home.target = eye + s.home.distance * forward;
    s.orbit = s.home;
  }

  GlfwSession glfw;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // The window needs no samples, depth or sRGB of its own: the scene is drawn into framebuffer
  // objects (WindowTargets) and shown sRGB-encoded by the present pass.
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);
  GLFWwindow* window = glfwCreateWindow(size.width, size.height, "linework preview", nullptr, nullptr);
  if (!window) throw GlError("GLFW: cannot open a window with an OpenGL 4.5 core context");
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window, &s);
  glfwSetKeyCallback(window, on_key);
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) {
    state_of(w).redraw = true;
    state_of(w).overlay_dirty = true;
  });
  if (a.screenshot.empty()) std::fprintf(stderr, "linework preview: %s\n%s\n", current_gl_description().c_str(), kKeyHelp);
  // --samples beyond what the driver can do is capped, and the user told so once.
  const int samples = msaa_samples(rs.shade.samples);
  s.samples = samples;
  say_if_samples_capped("linework preview", rs.shade.samples);

  {
    // GL objects live inside this scope, so they go before the context does.
    const GlRenderer renderer(mesh, topology, s.options.shade);
    Overlay overlay;
    GlPresenter presenter;
    WindowTargets targets;
    int frames = 0;
    while (!glfwWindowShouldClose(window)) {
      if (!s.redraw && a.screenshot.empty()) glfwWaitEvents();
      glfwPollEvents();
      if (!s.redraw && a.screenshot.empty()) continue;
      s.redraw = false;
      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      if (width <= 0 || height <= 0) continue;
      const Camera camera = current_camera(s, width, height);
      const bool resting = !s.dragging_orbit && !s.dragging_pan;
      if (s.overlay && s.overlay_dirty && resting) {
        const auto t = Clock::now();
        const std::vector<Polyline> lines =
            exact_visible_lines(mesh, topology, scene, camera, overlay_line_types(s.overlay_types));
        s.overlay_seconds = seconds_since(t);
        s.overlay_chains = lines.size();
        overlay.set_lines(lines);
        s.overlay_dirty = false;
      }

      const auto t = Clock::now();
      // One sample while the camera moves (llvmpipe draws 4 samples at a third of the rate),
      // all of them once it rests: releasing the mouse redraws.
      draw_scene(renderer, camera, s.options, resting ? samples : 1, targets, presenter);
      if (s.overlay && !s.overlay_dirty) overlay.draw(width, height);
      glFinish();
      s.frame_ms = 1000.0 * seconds_since(t);
      update_title(window, s);

      if (!a.screenshot.empty() && ++frames < a.screenshot_frames) {
        glfwSwapBuffers(window);
        continue;
      }
      if (!a.screenshot.empty()) {
        Image shot = read_framebuffer(0, width, height);
        // The default framebuffer holds the sRGB-encoded bytes; Image is linear.
        for (glm::vec4& p : shot.pixels) p = glm::vec4(linear_from_srgb(p.r), linear_from_srgb(p.g), linear_from_srgb(p.b), 1.0f);
        write_image(shot, a.screenshot);
        std::fprintf(stderr, "linework preview: wrote %s (%dx%d, %.1f ms per frame)\n", a.screenshot.c_str(), width,
                     height, s.frame_ms);
        break;
      }
      glfwSwapBuffers(window);
    }
  }
  glfwDestroyWindow(window);
}

}  // namespace

void add_preview_command(CLI::App& app) {
  auto args = std::make_shared<PreviewArgs>();
  PreviewArgs& a = *args;
  RenderSettings& s = a.settings;
  CLI::App* cmd = app.add_subcommand(
      "preview", std::string("Interactive OpenGL preview with the report's geometry-shader outlines (GLFW window)\n") + kKeyHelp);
  cmd->add_option("mesh", a.meshes, "Mesh file(s): " + supported_mesh_formats())->required();
  cmd->add_option("--size", a.size, "Window size WIDTHxHEIGHT (default 1024x768)");
  cmd->add_option("--style", a.style, "Shading: toon, gooch, hatch, pixel, flat or diffuse (default toon)");
  cmd->add_option("--pct-extend", a.pct_extend, "PctExtend: fraction of each edge added at both ends (default 0.1)")
      ->check(finite_range(0.0, 10.0));
  cmd->add_option("--edge-width", a.edge_width, "EdgeWidth in pixels (default 2)")->check(finite_range(0.1, 100.0));
  cmd->add_option("--samples", s.shade.samples,
                  "MSAA samples of the offscreen framebuffer (default 4; capped at the driver's GL_MAX_SAMPLES, "
                  "said on stderr); one sample while the mouse drags")
      ->check(finite_range(1, 64));
  cmd->add_option("--pixel-size", s.shade.pixelate.block_px,
                  "Pixel art: block size in window pixels (default 8 for style pixel, key 4; any other style is "
                  "pixelated too when given); outlines on the block grid, one block wide")
      ->check(finite_range(1, 4096));
  cmd->add_option("--palette", a.palette,
                  "Pixel art: N, a palette of N colours chosen from each frame (median cut; the line colour "
                  "kept in it), or FILE, a GIMP .gpl or hex list (one rrggbb a line)");
  cmd->add_flag("--overlay", a.overlay, "Start with the exact lines overlaid (key X)");
  cmd->add_option("--screenshot", a.screenshot, "Draw a few frames, write the last to this image file and exit");
  cmd->add_option("--screenshot-frames", a.screenshot_frames, "Frames drawn before the screenshot (default 3)")
      ->check(finite_range(1, 1000));
  add_orbit_camera_options(cmd, s, "Starting view (default iso)");
  cmd->callback([args]() { run_preview(*args); });
}

}  // namespace lw

#endif  // LINEWORK_HAVE_GL
