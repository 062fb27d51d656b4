// Command line -> Options, with every bad combination rejected by a one-line reason.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "view.h"

namespace curvify::view {

namespace {

std::vector<double> numbers(const std::string& text, const char* option) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(v))
      throw Failure{kUsage, std::string(option) + ": '" + text + "' is not a list of numbers"};
    out.push_back(v);
  }
  return out;
}

Vec3 vec3(const std::string& text, const char* option) {
  const std::vector<double> v = numbers(text, option);
  if (v.size() != 3)
    throw Failure{kUsage, std::string(option) + " wants X,Y,Z, got '" + text + "'"};
  return {v[0], v[1], v[2]};
}

Geometry geometry(const std::string& name, const char* option) {
  const std::optional<Geometry> g = parse_geometry(name);
  if (!g)
    throw Failure{kUsage, std::string(option) + ": '" + name +
                              "' is not euclidean, elliptic, spherical or hyperbolic"};
  return *g;
}

}  // namespace

std::vector<std::string> parse_key_script(const std::string& script) {
  static const std::set<std::string> known = {"w", "a", "s", "d", "q", "e",   "1", "2",
                                              "3", "4", "+", "-", "p", "esc", ".", "space"};
  std::vector<std::string> frames;
  std::stringstream items(script);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::string key = item;
    long repeat = 1;
    if (const auto star = item.find('*'); star != std::string::npos) {
      key = item.substr(0, star);
      const std::string count = item.substr(star + 1);
      char* end = nullptr;
      repeat = std::strtol(count.c_str(), &end, 10);
      if (count.empty() || *end || repeat < 1 || repeat > 100000)
        throw Failure{kUsage, "--keys: '" + item + "': the count after * must be 1 to 100000"};
    }
    for (char& c : key) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (!known.count(key))
      throw Failure{kUsage,
                    "--keys: unknown key '" + key + "' (w a s d q e 1-4 + - p esc space .)"};
    frames.insert(frames.end(), std::size_t(repeat), key == "." ? std::string() : key);
  }
  return frames;
}

// Long by design: one declaration a command-line option, in --help's order (docs/viewer.md),
// then their checks.
Options parse_options(int argc, char** argv) {
  Options o;
  CLI::App app{
      "curvify-view: renders a curved-space glTF (from curvify) to an image, the way the "
      "paper's pipeline draws it.\n"
      "Exit codes (docs/exit-codes.md): 0 ok, 1 usage, 3 input (unreadable, not curved, no "
      "such camera), 4 cannot write the output, 5 no OpenGL."};
  app.set_version_flag("--version", std::string("curvify-view 0.1.0"));
  std::string size = "512x512", background, shading = "lit", eye, target, up, geometry_name, aov,
              compare, exposure = "auto";
  app.add_option("file", o.input, "Input .gltf/.glb (curved; or Euclidean with --geometry)")
      ->required();
  app.add_option("-o,--output", o.output,
                 "Output image: .png/.jpg (sRGB 8-bit), .exr (linear float), .gif");
  app.add_option("--size", size, "Image size WxH")->capture_default_str();
  app.add_option("--background", background,
                 "Background R,G,B[,A], linear 0..1 (default 0.05,0.05,0.06,1)");
  app.add_option("--samples", o.samples, "MSAA samples per pixel")->capture_default_str();
  app.add_option("--shading", shading, "lit | unlit | normals | depth")->capture_default_str();
  app.add_option("--ambient", o.ambient, "Ambient light, times the base colour")
      ->capture_default_str();
  app.add_option("--exposure", exposure,
                 "auto, or a number: scales lit radiance before the ACES filmic tone map of "
                 ".png/.jpg/.gif output (auto: the 95th percentile of the lit luminance maps to "
                 "1; .exr stays linear and unscaled)")
      ->capture_default_str();
  app.add_option("--fog", o.fog,
                 "Fog: colour tends to the background as 1 - exp(-path/DIST), source units");
  app.add_option("--camera", o.camera, "The file's camera, by index or name");
  app.add_option("--eye", eye, "Eye X,Y,Z in source coordinates (ported with the file's mapping)");
  app.add_option("--target", target, "Target X,Y,Z in source coordinates");
  app.add_option("--up", up, "Up X,Y,Z (default 0,1,0)");
  app.add_option("--fov", o.fov_degrees,
                 "Vertical field of view, degrees (default 45, or the camera's)");
  app.add_option("--near", o.near, "Near plane, geodesic distance in source units");
  app.add_option("--far", o.far, "Far plane, geodesic distance in source units");
  app.add_option("--geometry", geometry_name,
                 "Convert a Euclidean input in-process: euclidean|elliptic|spherical|hyperbolic");
  app.add_option("--radius", o.radius, "Curvature radius for --geometry/--compare (source units)");
  app.add_option("--fit", o.fit,
                 "Instead of --radius: the farthest vertex at this curved distance");
  app.add_option("--refine", o.refine,
                 "Refinement of the in-process conversion: adaptive|compact|uniform|none (the "
                 "converter's default)");
  app.add_option("--aov", aov,
                 "depth: add a float Z channel (.exr) with the geodesic distance "
                 "from the eye in source units (+inf where nothing is hit)");
  app.add_option("--compare", compare,
                 "Side-by-side grid of geometries, e.g. euclidean,elliptic,hyperbolic");
  app.add_option("--columns", o.columns, "Grid columns for --compare (default: one row)");
  app.add_option("--frames", o.frames, "Render N frames: numbered images, or one animated .gif");
  app.add_flag("--orbit", o.orbit, "Frames orbit the scene's centre");
  app.add_flag("--fly", o.fly, "Frames fly through the scene along the view direction");
  app.add_option("--fps", o.fps, "Frames per second of --frames (animation time step, GIF rate)")
      ->capture_default_str();
  app.add_option("--time", o.time, "Pose glTF animations at T seconds")->capture_default_str();
  app.add_flag("--window", o.window,
               "Open a window: WASD/QE fly, drag to look, 1-4 geometry, +/- radius, "
               "P screenshot (to -o), space pauses animations (they play from --time), Esc quits");
  app.add_option("--exit-after", o.exit_after, "With --window: close after N frames");
  std::string keys;
  app.add_option("--keys", keys,
                 "With --window: scripted key presses, one a frame, e.g. 'w*10,2,p': "
                 "w a s d q e (held for the frame), 1-4, +, -, p, esc, space, '.' (no key); "
                 "KEY*N repeats it N frames; moves then use a fixed 1/30 s step");
  app.add_flag("-q,--quiet", o.quiet, "No warnings and no informational lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::exit(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    std::exit(app.exit(e));
  } catch (const CLI::ParseError& e) {
    throw Failure{kUsage, e.what()};
  }

  if (std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 1 || o.height < 1 ||
      o.width > 16384 || o.height > 16384)
    throw Failure{kUsage, "--size wants WxH within 1..16384, got '" + size + "'"};
  if (!background.empty()) {
    const std::vector<double> b = numbers(background, "--background");
    if (b.size() != 3 && b.size() != 4)
      throw Failure{kUsage, "--background wants R,G,B or R,G,B,A, got '" + background + "'"};
    for (std::size_t i = 0; i < b.size(); ++i) o.background[i] = float(b[i]);
  }
  if (o.samples < 1 || o.samples > 64) throw Failure{kUsage, "--samples must be 1..64"};
  if (exposure != "auto") {
    const std::vector<double> e = numbers(exposure, "--exposure");
    if (e.size() != 1 || !(e[0] > 0))
      throw Failure{kUsage, "--exposure wants auto or a positive number, got '" + exposure + "'"};
    o.exposure = e[0];
  }
  const std::optional<Shading> s = parse_shading(shading);
  if (!s) throw Failure{kUsage, "--shading: '" + shading + "' is not lit, unlit, normals or depth"};
  o.shading = *s;
  if (!eye.empty()) o.eye = vec3(eye, "--eye");
  if (!target.empty()) o.target = vec3(target, "--target");
  if (!up.empty()) o.up = vec3(up, "--up");
  if (o.eye.has_value() != o.target.has_value())
    throw Failure{kUsage, "--eye and --target go together"};
  if (o.up && !o.eye) throw Failure{kUsage, "--up needs --eye and --target"};
  if (o.eye && !o.camera.empty()) throw Failure{kUsage, "--camera and --eye exclude each other"};
  if (o.fov_degrees && !(*o.fov_degrees > 0 && *o.fov_degrees < 180))
    throw Failure{kUsage, "--fov must be in (0, 180) degrees"};
  if (o.near && !(*o.near > 0)) throw Failure{kUsage, "--near must be positive"};
  if (o.far && !(*o.far > 0)) throw Failure{kUsage, "--far must be positive"};
  if (o.near && o.far && *o.far <= *o.near) throw Failure{kUsage, "--far must exceed --near"};
  if (!geometry_name.empty()) o.geometry = geometry(geometry_name, "--geometry");
  if (o.radius && !(*o.radius > 0)) throw Failure{kUsage, "--radius must be positive"};
  if (o.fit && !(*o.fit > 0)) throw Failure{kUsage, "--fit must be positive"};
  if (o.radius && o.fit) throw Failure{kUsage, "--radius and --fit exclude each other"};
  if (!aov.empty()) {
    if (aov != "depth") throw Failure{kUsage, "--aov: only 'depth' is available"};
    o.depth_aov = true;
  }
  if (!compare.empty()) {
    std::stringstream in(compare);
    std::string part;
    while (std::getline(in, part, ',')) o.compare.push_back(geometry(part, "--compare"));
    if (o.compare.empty()) throw Failure{kUsage, "--compare wants a list of geometries"};
    if (o.geometry) throw Failure{kUsage, "--compare and --geometry exclude each other"};
    if (!o.camera.empty()) throw Failure{kUsage, "--compare takes --eye/--target, not --camera"};
  }
  if (!o.refine.empty() && o.refine != "adaptive" && o.refine != "compact" &&
      o.refine != "uniform" && o.refine != "none")
    throw Failure{kUsage, "--refine: '" + o.refine + "' is not adaptive, compact, uniform or none"};
  if (!o.refine.empty() && !o.geometry && o.compare.empty() && !o.window)
    throw Failure{kUsage, "--refine applies to --geometry, --compare or --window"};
  if (o.columns < 0) throw Failure{kUsage, "--columns must be positive"};
  if (o.frames < 0) throw Failure{kUsage, "--frames must be positive"};
  if (o.orbit && o.fly) throw Failure{kUsage, "--orbit and --fly exclude each other"};
  if ((o.orbit || o.fly) && o.frames == 0) throw Failure{kUsage, "--orbit/--fly need --frames N"};
  if (!(o.fps > 0)) throw Failure{kUsage, "--fps must be positive"};
  if (o.exit_after < 0) throw Failure{kUsage, "--exit-after must be positive"};
  if (o.exit_after && !o.window) throw Failure{kUsage, "--exit-after needs --window"};
  if (!keys.empty()) {
    if (!o.window) throw Failure{kUsage, "--keys needs --window"};
    o.keys = parse_key_script(keys);
  }
  if (!o.window && o.output.empty())
    throw Failure{kUsage, "an output is required: -o OUT.png|.jpg|.exr"};

  std::string ext = o.output.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (!o.output.empty() && ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".exr" &&
      ext != ".gif")
    throw Failure{kUsage, "output '" + o.output.string() + "': use .png, .jpg, .exr or .gif"};
  if (o.depth_aov && ext != ".exr") throw Failure{kUsage, "--aov depth needs an .exr output"};
  if (ext == ".gif" && o.frames == 0 && !o.window)
    throw Failure{kUsage, "a .gif output needs --frames N (use .png for one image)"};
  if (o.frames && !o.compare.empty())
    throw Failure{kUsage, "--frames and --compare exclude each other"};
  if (o.window && (o.frames || !o.compare.empty()))
    throw Failure{kUsage, "--window excludes --frames and --compare"};
  return o;
}

}  // namespace curvify::view
