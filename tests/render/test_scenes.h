// Tiny curved scenes with ground truth worked out by hand: geodesic spheres and geodesic planes
// built in memory by porting with the kernel (the converter is not needed), plus the helpers
// that measure rendered images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curvify/kernel.h"
#include "curvify/render.h"
#include "curvify/scene.h"

namespace curvify::testing {

// An empty curved scene: root extension (geometry, radius in source units), one glTF scene.
Scene curved_scene(Geometry g, double radius);

// A material: base colour, metallic 0 and the given roughness. Returns its index.
int add_material(Scene& s, double r, double gr, double b, double roughness = 1);

// A geodesic sphere of radius r (curved units) around the origin: UV-sphere vertices at exactly
// distance r, radial normals carried by parallel transport. Returns the mesh index.
int add_sphere(Scene& s, double r, int material, int slices = 192, int stacks = 96);

// A piece of the geodesic plane z = 0 through the origin, facing +z, with corners at
// exp((+-a, +-a, 0)) (curved units), as n x n cells. Exact: its vertices lie in the 4D
// hyperplane z = 0, so the drawn triangles lie in the geodesic plane. Returns the mesh index.
int add_plane(Scene& s, double a, int material, int n = 16);

// A root node drawing `mesh` at the curved isometry M. Returns the node index.
int add_node(Scene& s, int mesh, const Isometry& M);

// Two triangles a cell of a (rows + 1) x (cols + 1) vertex grid stored row by row, wound
// (i, j), (i + 1, j), (i + 1, j + 1) and (i, j), (i + 1, j + 1), (i, j + 1).
std::vector<std::uint32_t> grid_indices(int rows, int cols);

// A KHR_lights_punctual point light at the origin of the isometry M. Returns the node index.
int add_point_light(Scene& s, const Isometry& M, double intensity);

// The translation taking the origin to exp(X) (curved units).
Isometry move(Geometry g, const Vec3& X);

// A camera at M * origin looking along M's -z.
View camera(const Isometry& M, double yfov_radians, double near, double far);

// Coverage measurements of a white-on-black image (the red channel).
double covered_area(const Image& image);           // in pixels
double row_coverage(const Image& image, int row);  // in pixels

// The expected angular radius of a geodesic sphere of radius r seen from distance d
// (docs/math.md): asin(sinh r / sinh d), asin(sin r / sin d), asin(r / d).
double angular_radius(Geometry g, double r, double d);

// The image-plane radius in pixels of a cone of half angle alpha around the view axis.
double pixels_of_angle(double alpha, double yfov, int height);

// Plain Euclidean models for the command-line tests (source units, centred at the origin, one
// primitive with POSITION and flat or smooth NORMAL): a unit box, a sphere of radius 0.6, and an
// L-shaped bracket (a CAD-like part of two boxes). White (roughness 0.5), or without a material
// (the glTF default: white, metallic 1, roughness 1).
enum class PlainModel { box, sphere, bracket };
Scene plain_model(PlainModel model, bool with_material = true);
const char* plain_model_name(PlainModel model);

// A perspective camera node at `eye` (source units) looking at `target` with up +y; zfar 0:
// infinite. Returns the camera's index.
int add_camera(Scene& s, const Vec3& eye, const Vec3& target, double yfov, double znear,
               double zfar);

// True when EGL gives an OpenGL 3.3 context; else `why` says why (tests skip).
bool gl_available(std::string& why);

}  // namespace curvify::testing
