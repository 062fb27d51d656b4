// The sample worlds, after the paper's demos (lego, museum, space) plus the classic cubic
// lattice. Everything is generated from fixed numbers and a fixed-seed generator, so the
// files are the same on every run.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "figures.h"
#include "scene_builder.h"

namespace curvify::samples {

const std::array<const char*, 5> sample_names = {"lattice", "lego", "museum", "space", "walker"};

namespace {

// A small deterministic generator (the standard library's distributions differ between
// implementations, which would make the samples differ between machines).
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return double(state_ >> 11) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return int(uniform() * n); }

 private:
  std::uint64_t state_;
};

std::array<double, 4> yaw(double radians) {
  return {0, std::sin(radians / 2), 0, std::cos(radians / 2)};
}

// A cubic grid of beams, 4 cells a side, one colour per axis.
Scene make_lattice() {
  SceneBuilder b("lattice");
  const int stripes = b.checker_texture("lattice_stripes", 8, {235, 235, 235}, {150, 150, 150});
  const int mats[3] = {b.material("beam_x", {0.85, 0.25, 0.2, 1}, 0.0, 0.6, stripes),
                       b.material("beam_y", {0.25, 0.75, 0.3, 1}, 0.0, 0.6, stripes),
                       b.material("beam_z", {0.25, 0.4, 0.9, 1}, 0.0, 0.6, stripes)};
  const double cell = 1.0, thick = 0.04;
  const int n = 4;
  int meshes[3];
  for (int a = 0; a < 3; ++a) {
    Vec3d half = {thick, thick, thick};
    half[std::size_t(a)] = cell / 2;
    meshes[a] = b.box_mesh(std::string("beam_") + "xyz"[a], half, mats[a], 0.25);
  }
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int k = 0; k < n; ++k) {
          Vec3d t;
          const int u = (a + 1) % 3, v = (a + 2) % 3;
          t[std::size_t(a)] = (k - n / 2 + 0.5) * cell;
          t[std::size_t(u)] = (i - n / 2) * cell;
          t[std::size_t(v)] = (j - n / 2) * cell;
          b.node("beam_" + std::to_string(a) + "_" + std::to_string(i) + "_" + std::to_string(j) +
                     "_" + std::to_string(k),
                 meshes[a], t);
        }
  b.camera("view", {0.5, 0.35, 2.6}, {0, 0, 0}, 60, 20);
  b.point_light("lamp", {0.5, 0.5, 0.5}, {1, 1, 1}, 4);
  return std::move(b.scene());
}

// Brick structures on a large base plate.
Scene make_lego() {
  SceneBuilder b("lego");
  Lcg rng(7);
  const int studs = b.checker_texture("baseplate_studs", 16, {60, 140, 60}, {45, 120, 45});
  const int plate_mat = b.material("baseplate", {1, 1, 1, 1}, 0.0, 0.5, studs);
  const int plate = b.box_mesh("baseplate", {16, 0.1, 16}, plate_mat, 1.0);
  b.node("baseplate", plate, {0, -0.1, 0});
  const Rgba colors[] = {{0.8, 0.1, 0.1, 1},
                         {0.1, 0.3, 0.8, 1},
                         {0.95, 0.8, 0.1, 1},
                         {0.95, 0.95, 0.95, 1},
                         {0.1, 0.1, 0.1, 1}};
  int brick_mats[5];
  for (int i = 0; i < 5; ++i)
    brick_mats[i] = b.material("brick_" + std::to_string(i), colors[i], 0.0, 0.35);
  int bricks[5];
  for (int i = 0; i < 5; ++i)
    bricks[i] = b.box_mesh("brick_" + std::to_string(i), {1, 0.6, 0.5}, brick_mats[i]);
  for (int tower = 0; tower < 24; ++tower) {
    const double x = std::round(rng.uniform(-14, 14)), z = std::round(rng.uniform(-14, 14));
    const int height = 1 + rng.below(8);
    const int parent = b.node("tower_" + std::to_string(tower), -1, {x, 0, z},
                              yaw(rng.below(4) * std::numbers::pi / 2));
    for (int level = 0; level < height; ++level)
      b.node("brick_" + std::to_string(tower) + "_" + std::to_string(level), bricks[rng.below(5)],
             {level % 2 ? 0.5 : 0.0, 0.6 + 1.2 * level, 0},
             yaw(level % 2 ? std::numbers::pi / 2 : 0), {1, 1, 1}, parent);
  }
  b.camera("overview", {0, 6, 22}, {0, 0, 0}, 55, 100);
  b.point_light("sun_lamp", {0, 12, 0}, {1, 0.95, 0.9}, 300);
  return std::move(b.scene());
}

// Rooms with walls, doorways, pedestals and exhibits, lit by point lights.
void build_museum(SceneBuilder& b) {
  const int tiles = b.checker_texture("floor_tiles", 8, {200, 190, 170}, {120, 110, 100});
  const int floor_mat = b.material("floor", {1, 1, 1, 1}, 0.0, 0.8, tiles);
  const int wall_mat = b.material("wall", {0.9, 0.88, 0.82, 1}, 0.0, 0.9);
  const int stone = b.material("pedestal", {0.6, 0.6, 0.62, 1}, 0.0, 0.7);
  const int gold = b.material("gold", {1.0, 0.78, 0.34, 1}, 1.0, 0.3);
  const int glass = b.material("glass", {0.6, 0.8, 1.0, 0.35}, 0.0, 0.05);
  const double room = 8, height = 3.5, wall = 0.2, door = 1.6;
  const int floor = b.box_mesh("floor", {room * 1.5, 0.05, room / 2}, floor_mat, 2.0);
  b.node("floor", floor, {0, -0.05, 0});
  const int long_wall = b.box_mesh("long_wall", {room * 1.5, height / 2, wall / 2}, wall_mat);
  b.node("north_wall", long_wall, {0, height / 2, -room / 2});
  b.node("south_wall", long_wall, {0, height / 2, room / 2});
  // Three rooms along x; the partitions between them and the end walls have doorways.
  const double side = (room - door) / 4;
  const int wall_piece = b.box_mesh("wall_piece", {wall / 2, height / 2, side}, wall_mat);
  const int lintel = b.box_mesh("lintel", {wall / 2, 0.4, door / 2}, wall_mat);
  for (int i = 0; i < 4; ++i) {
    const double x = (i - 1.5) * room;
    const std::string id = std::to_string(i);
    b.node("partition_" + id + "_a", wall_piece, {x, height / 2, -room / 2 + side});
    b.node("partition_" + id + "_b", wall_piece, {x, height / 2, room / 2 - side});
    b.node("lintel_" + id, lintel, {x, height - 0.4, 0});
  }
  const int pedestal = b.box_mesh("pedestal", {0.4, 0.5, 0.4}, stone);
  const int orb = b.sphere_mesh("orb", 0.35, 16, 32, gold);
  const int vase = b.sphere_mesh("vase", 0.3, 12, 24, glass);
  for (int r = 0; r < 3; ++r) {
    const double x = (r - 1) * room;
    for (int k = 0; k < 4; ++k) {
      const double px = x + (k % 2 ? 1.8 : -1.8), pz = k < 2 ? -2 : 2;
      const std::string id = std::to_string(r) + "_" + std::to_string(k);
      const int p = b.node("pedestal_" + id, pedestal, {px, 0.5, pz});
      b.node("exhibit_" + id, (k + r) % 2 ? orb : vase, {0, 0.85, 0}, {0, 0, 0, 1}, {1, 1, 1}, p);
    }
    b.point_light("ceiling_lamp_" + std::to_string(r), {x, height - 0.3, 0}, {1, 0.92, 0.8}, 40);
  }
  b.camera("entrance", {-11, 1.6, 1.5}, {0, 1.2, 0}, 60, 60);
}

Scene make_museum() {
  SceneBuilder b("museum");
  build_museum(b);
  return std::move(b.scene());
}

// The museum with a figure walking a loop along the hall, through the doorways of the middle
// room, and a flag waving at the middle room's north wall; both animations last one lap.
Scene make_walker() {
  SceneBuilder b("walker");
  build_museum(b);
  const WalkLoop loop;
  add_walker(b, loop);
  add_flag(b, {-0.6, 0, -3.2}, loop.stride_seconds, loop.strides);
  // Across the middle room from its south wall (the walk passes left to right in the first
  // seconds, the flag behind), and close to the flag.
  b.camera("walk_view", {0, 1.5, 3.6}, {0, 1.1, 0}, 45, 60);
  b.camera("flag_view", {0.3, 2.1, -1.3}, {0, 2.45, -3.2}, 50, 60);
  return std::move(b.scene());
}

// Planets, moons and spaceships spread over a large region, with a camera path.
Scene make_space() {
  SceneBuilder b("space");
  Lcg rng(42);
  const int bands = b.checker_texture("planet_bands", 6, {210, 160, 110}, {150, 100, 70});
  const int planet_mat = b.material("planet", {1, 1, 1, 1}, 0.0, 0.9, bands);
  const int moon_mat = b.material("moon", {0.7, 0.7, 0.72, 1}, 0.0, 1.0);
  const int hull_mat = b.material("hull", {0.8, 0.82, 0.85, 1}, 0.6, 0.4);
  const int engine_mat = b.material("engine", {0.2, 0.4, 1, 1}, 0.0, 0.5, -1, {0.3, 0.6, 2.0});
  const int sun_mat = b.material("sun", {1, 0.9, 0.6, 1}, 0.0, 1.0, -1, {4, 3.4, 2.2});
  const int planet = b.sphere_mesh("planet", 1.0, 24, 48, planet_mat);
  const int moon = b.sphere_mesh("moon", 1.0, 12, 24, moon_mat);
  const int hull = b.box_mesh("hull", {0.3, 0.15, 1.0}, hull_mat);
  const int engine = b.box_mesh("engine", {0.12, 0.12, 0.2}, engine_mat);
  const int sun = b.sphere_mesh("sun", 3.0, 24, 48, sun_mat);
  b.node("sun", sun, {0, 0, 0});
  b.point_light("sunlight", {0, 0, 0}, {1, 0.95, 0.85}, 2000);
  for (int i = 0; i < 8; ++i) {
    const double orbit = 10 + 9 * i, angle = rng.uniform(0, 2 * std::numbers::pi);
    const double size = rng.uniform(0.6, 2.5);
    const std::string id = std::to_string(i);
    const int p = b.node("planet_" + id, planet,
                         {orbit * std::cos(angle), rng.uniform(-2, 2), orbit * std::sin(angle)},
                         {0, 0, 0, 1}, {size, size, size});
    for (int m = 0; m < i % 3; ++m) {
      const double a = rng.uniform(0, 2 * std::numbers::pi), r = 2.0 + m;
      b.node("moon_" + id + "_" + std::to_string(m), moon, {r * std::cos(a), 0.3, r * std::sin(a)},
             {0, 0, 0, 1}, {0.25, 0.25, 0.25}, p);
    }
  }
  for (int s = 0; s < 6; ++s) {
    const std::string id = std::to_string(s);
    // Drawn in statements of their own: the order in which a call's arguments are evaluated
    // is unspecified (gcc and clang differ), and the samples must not depend on the compiler.
    const double heading = rng.uniform(0, 2 * std::numbers::pi);
    const double x = rng.uniform(-60, 60), y = rng.uniform(-6, 6), z = rng.uniform(-60, 60);
    const int ship = b.node("ship_" + id, hull, {x, y, z}, yaw(heading));
    b.node("engine_" + id + "_l", engine, {-0.3, 0, 1.1}, {0, 0, 0, 1}, {1, 1, 1}, ship);
    b.node("engine_" + id + "_r", engine, {0.3, 0, 1.1}, {0, 0, 0, 1}, {1, 1, 1}, ship);
  }
  const int cam = b.camera("flyby", {0, 4, 40}, {0, 0, 0}, 60, 400);
  b.translation_path(
      "camera_path", cam,
      {{0, 4, 40}, {30, 6, 20}, {40, 4, -10}, {10, 2, -40}, {-30, 4, -20}, {0, 4, 40}}, 20.0);
  return std::move(b.scene());
}

}  // namespace

Scene make_sample(const std::string& name) {
  if (name == "lattice") return make_lattice();
  if (name == "lego") return make_lego();
  if (name == "museum") return make_museum();
  if (name == "space") return make_space();
  if (name == "walker") return make_walker();
  throw Error("curvify-samples: unknown sample '" + name +
              "' (lattice, lego, museum, space, walker)");
}

}  // namespace curvify::samples
