// --window: an interactive GLFW window. The camera moves by isometries in its own frame
// (C <- C * T(exp(v)) to fly, C <- C * Rot(q) to look), i.e. by parallel transport, so it flies
// straight along geodesics in every geometry.
#include "view.h"

#ifdef CURVIFY_VIEW_WINDOW
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>

namespace curvify::view {

#ifndef CURVIFY_VIEW_WINDOW
int run_window(const Options&, Scene, const WarningSink&, const WarningSink&) {
  throw Failure{kNoGl, "--window: this build has no GLFW"};
}
#else

namespace {

struct State {
  Scene source;  // what was loaded (curved): conversions start from it
  Scene scene;
  std::unique_ptr<Renderer> renderer;
  PosedScene posed;
  Bounds bounds;
  View view;
  Geometry geometry = Geometry::euclidean;
  double radius = 1;
  bool dragging = false;
  double mouse_x = 0, mouse_y = 0;
  int screenshots = 0;
  bool measure_exposure = true;  // auto exposure: measured on the first frame and after a switch
  double time = 0;               // the animations' time, seconds (from --time)
  bool playing = true;           // space pauses and resumes
};

// A --keys name as a GLFW key; GLFW_KEY_UNKNOWN for "" (a frame without a key).
int glfw_key(const std::string& name) {
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '1' && name[0] <= '4') return GLFW_KEY_1 + (name[0] - '1');
  if (name == "+") return GLFW_KEY_EQUAL;
  if (name == "-") return GLFW_KEY_MINUS;
  if (name == "esc") return GLFW_KEY_ESCAPE;
  if (name == "space") return GLFW_KEY_SPACE;
  return GLFW_KEY_UNKNOWN;
}

Quat axis_angle(double x, double y, double z, double angle) {
  const double s = std::sin(angle / 2);
  return {x * s, y * s, z * s, std::cos(angle / 2)};
}

// Rebuilds the scene in geometry g with radius R, keeping the camera's eye and view direction
// in source coordinates.
void switch_geometry(State& st, const Options& o, Geometry g, double R, const WarningSink& warn) {
  if (!can_convert()) {
    warn("switching geometry needs curvify_convert, which this build lacks");
    return;
  }
  const Geometry old = st.posed.geometry;
  const Point4 eye = st.view.world_from_camera * origin();
  const Point4 ahead = st.view.world_from_camera * exp_map(old, Vec3{0, 0, -st.view.focus});
  const Vec3 eye_src = log_map(old, eye) * st.posed.radius;
  const Vec3 ahead_src = log_map(old, ahead) * st.posed.radius;
  try {
    st.scene = convert_to(st.source, g, o, R, warn);
  } catch (const Failure& f) {
    warn(f.message);
    return;
  }
  st.renderer = std::make_unique<Renderer>(st.scene, warn);
  st.posed = pose_scene(st.scene, st.time, warn);
  st.bounds = scene_bounds(st.scene, st.posed);
  const double yfov = st.view.yfov;
  st.view = look_at_view(st.posed, eye_src, ahead_src, Vec3{0, 1, 0}, yfov, st.bounds);
  st.geometry = g;
  st.radius = st.posed.radius;
  st.measure_exposure = true;
}

// The window's settings for an image file: EXR holds the linear radiance, unscaled.
RenderSettings for_file(RenderSettings s, const std::filesystem::path& file) {
  if (linear_output(file)) s.tone_map = ToneMap::linear, s.exposure = 1;
  return s;
}

void screenshot(State& st, const Options& o, const RenderSettings& settings,
                const WarningSink& warn, const WarningSink& info) {
  std::filesystem::path file = o.output;
  if (file.empty()) {
    char name[64];
    std::snprintf(name, sizeof name, "curvify-view-%04d.png", st.screenshots++);
    file = name;
  }
  try {
    write_image(st.renderer->render(st.posed, st.view, for_file(settings, file)), file);
    info("screenshot written to " + file.string());
  } catch (const Error& e) {
    warn(e.what());
  }
}

// The keyboard of one frame: keys held and keys pressed (edge-triggered), and --keys' scripted
// key of the frame, as if held during it (and pressed, for the keys that act once).
class Keys {
 public:
  explicit Keys(GLFWwindow* window) : window_(window) {}
  void next_frame(int scripted) { scripted_ = scripted; }
  bool held(int key) const { return glfwGetKey(window_, key) == GLFW_PRESS || scripted_ == key; }
  bool pressed(int key) {
    const bool down = glfwGetKey(window_, key) == GLFW_PRESS;
    const bool edge = down && !was_down_[key];
    was_down_[key] = down;
    return edge || scripted_ == key;
  }

 private:
  GLFWwindow* window_;
  bool was_down_[GLFW_KEY_LAST + 1] = {};
  int scripted_ = GLFW_KEY_UNKNOWN;
};

GLFWwindow* open_window(const Options& o) {
  if (!glfwInit()) throw Failure{kNoGl, "--window: cannot initialize GLFW (no display?)"};
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, o.samples > 1 ? o.samples : 0);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "curvify-view", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw Failure{kNoGl, "--window: cannot create an OpenGL 3.3 core window"};
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  return window;
}

// The window is a display, like PNG output, whatever --output names; it draws no AOV.
RenderSettings window_settings(const Options& o) {
  RenderSettings settings = settings_of(o);
  settings.exposure = o.exposure.value_or(1);
  settings.tone_map = ToneMap::aces_filmic;
  settings.depth_aov = false;
  return settings;
}

// Fly: a translation in the camera's frame (w a s d q e, shift for speed); look: a rotation
// there (dragging with the left button).
void fly_and_look(State& st, const Options& o, const Keys& keys, GLFWwindow* window, double dt) {
  const Geometry g = st.posed.geometry;
  double speed = std::max(st.bounds.radius, 0.05) * 0.6 * dt;
  if (glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS) speed *= 4;
  Vec3 move;
  if (keys.held(GLFW_KEY_W)) move.z -= speed;
  if (keys.held(GLFW_KEY_S)) move.z += speed;
  if (keys.held(GLFW_KEY_A)) move.x -= speed;
  if (keys.held(GLFW_KEY_D)) move.x += speed;
  if (keys.held(GLFW_KEY_Q)) move.y -= speed;
  if (keys.held(GLFW_KEY_E)) move.y += speed;
  if (length(move) > 0)
    st.view.world_from_camera = st.view.world_from_camera * translation(g, exp_map(g, move));
  double mx = 0, my = 0;
  glfwGetCursorPos(window, &mx, &my);
  const bool drag = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (drag && st.dragging) {
    const double k = st.view.yfov / std::max(o.height, 1);
    st.view.world_from_camera = st.view.world_from_camera *
                                rotation(axis_angle(0, 1, 0, -(mx - st.mouse_x) * k)) *
                                rotation(axis_angle(1, 0, 0, -(my - st.mouse_y) * k));
  }
  st.dragging = drag, st.mouse_x = mx, st.mouse_y = my;
  // Keep the frame an isometry to double precision after many small steps.
  const Point4 eye = project_to_geometry(g, (st.view.world_from_camera * origin()).v);
  const Tangent4 ahead = st.view.world_from_camera * Tangent4{{0, 0, -1, 0}};
  const Tangent4 up = st.view.world_from_camera * Tangent4{{0, 1, 0, 0}};
  st.view.world_from_camera =
      look_at(g, eye, exp_at(g, eye, normalized(g, project_to_tangent(g, eye, ahead.v))), up);
}

// 1-4 switch the geometry, + and - the radius, esc closes, space pauses the animations (which
// advance by dt while playing).
void scene_keys(State& st, const Options& o, Keys& keys, GLFWwindow* window, double dt,
                const WarningSink& warn) {
  const Geometry geometries[4] = {Geometry::euclidean, Geometry::elliptic, Geometry::spherical,
                                  Geometry::hyperbolic};
  for (int i = 0; i < 4; ++i)
    if (keys.pressed(GLFW_KEY_1 + i) && geometries[i] != st.geometry)
      switch_geometry(st, o, geometries[i], st.radius, warn);
  if (keys.pressed(GLFW_KEY_EQUAL) || keys.pressed(GLFW_KEY_KP_ADD))
    switch_geometry(st, o, st.geometry, st.radius * 1.25, warn);
  if (keys.pressed(GLFW_KEY_MINUS) || keys.pressed(GLFW_KEY_KP_SUBTRACT))
    switch_geometry(st, o, st.geometry, st.radius / 1.25, warn);
  if (keys.pressed(GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(window, GLFW_TRUE);
  if (keys.pressed(GLFW_KEY_SPACE)) st.playing = !st.playing;
  if (st.playing && !st.scene.document.animations.empty()) {
    st.time += dt;
    st.posed = pose_scene(st.scene, st.time, {});
  }
}

void show_frame_rate(GLFWwindow* window, const State& st, double dt) {
  char title[160];
  std::snprintf(title, sizeof title, "curvify-view  %s  R=%.3g  %.1f fps",
                std::string(geometry_name(st.posed.geometry)).c_str(), st.posed.radius,
                dt > 0 ? 1 / dt : 0.0);
  glfwSetWindowTitle(window, title);
}

// The frame loop until the window closes or --exit-after frames are drawn (then --output is
// written).
void run_frames(State& st, const Options& o, GLFWwindow* window, const WarningSink& warn,
                const WarningSink& info) {
  RenderSettings settings = window_settings(o);
  const bool auto_exposed = !o.exposure && o.shading == Shading::lit;
  auto last = std::chrono::steady_clock::now();
  double title_timer = 0;
  int frames = 0;
  Keys keys(window);
  while (!glfwWindowShouldClose(window)) {
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    double dt = std::min(std::chrono::duration<double>(now - last).count(), 0.1);
    last = now;
    int scripted = GLFW_KEY_UNKNOWN;
    if (!o.keys.empty()) {
      dt = 1.0 / 30;  // scripted runs are reproducible: no wall-clock step
      if (std::size_t(frames) < o.keys.size()) scripted = glfw_key(o.keys[std::size_t(frames)]);
    }
    keys.next_frame(scripted);
    fly_and_look(st, o, keys, window, dt);
    scene_keys(st, o, keys, window, dt, warn);

    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    settings.width = std::max(fw, 1);
    settings.height = std::max(fh, 1);
    if (auto_exposed && st.measure_exposure) {
      settings.exposure = auto_exposure(*st.renderer, st.posed, st.view, settings);
      st.measure_exposure = false;
    }
    if (keys.pressed(GLFW_KEY_P)) screenshot(st, o, settings, warn, info);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glEnable(GL_FRAMEBUFFER_SRGB);
    st.renderer->draw(st.posed, st.view, settings);
    glfwSwapBuffers(window);
    ++frames;

    title_timer += dt;
    if (title_timer > 0.5) show_frame_rate(window, st, dt), title_timer = 0;
    if (o.exit_after && frames >= o.exit_after) {
      if (!o.output.empty()) {
        try {
          write_image(st.renderer->render(st.posed, st.view, for_file(settings, o.output)),
                      o.output);
        } catch (const Error& e) {
          throw Failure{kOutput, e.what()};
        }
      }
      break;
    }
  }
}

}  // namespace

int run_window(const Options& o, Scene scene, const WarningSink& warn, const WarningSink& info) {
  GLFWwindow* window = open_window(o);
  try {
    State st;
    st.source = scene;
    st.scene = std::move(scene);
    st.renderer = std::make_unique<Renderer>(st.scene, warn);
    st.time = o.time;
    st.posed = pose_scene(st.scene, o.time, warn);
    st.bounds = scene_bounds(st.scene, st.posed);
    st.view = choose_view(o, st.scene, st.posed, st.bounds);
    st.geometry = st.posed.geometry;
    st.radius = st.posed.radius;
    glfwSetWindowUserPointer(window, &st);
    run_frames(st, o, window, warn, info);
    st.renderer.reset();
  } catch (const Failure&) {
    glfwDestroyWindow(window);
    glfwTerminate();
    throw;
  } catch (const Error& e) {
    glfwDestroyWindow(window);
    glfwTerminate();
    throw Failure{kInput, e.what()};
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return kOk;
}
#endif

}  // namespace curvify::view
