// The in-memory scene that every reader fills and every writer consumes (the gltfpack
// pattern). It is a glTF document plus the decoded data of each of its accessors: whatever
// is not geometry (materials, animations, extensions, extras, ...) travels untouched in the
// document, and geometry is edited as tightly packed arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiny_gltf.h>  // the document types only; the implementation lives in curvify_tinygltf

namespace curvify {

// What went wrong, as data: the tools turn kinds into exit codes and limits into the advice
// that names their own flags (the library never names a command-line option).
enum class ErrorKind {
  input,   // the input is malformed, unsupported or inconsistent (the default)
  budget,  // a limit was reached: see Error::limit()
  io,      // the file system: a file missing, unreadable or unwritable
};
// The limit a budget error met.
enum class Limit {
  none,
  triangles,  // the triangle cap (ConvertOptions::max_triangles)
  memory,     // the cap that the memory budget implies (ConvertOptions::max_memory)
  bytes,      // the bytes a file may have or decode to (ReadOptions::max_bytes)
};
// Where in the input: the file, and inside it the object or line. Either may be empty.
struct ErrorPlace {
  std::string file;   // "duck.gltf"
  std::string where;  // "accessors[7]", "meshes[0].primitives[1]", "line 12"
};

// Every library error: one line that names the file and the place, e.g.
// "duck.gltf: accessors[7]: count 4096 x stride 12 reads past bufferViews[2] (40960 bytes)".
// what() is place.file, place.where and detail joined by ": ".
class Error : public std::runtime_error {
 public:
  // A message that already carries its place as text.
  explicit Error(const std::string& message, ErrorKind kind = ErrorKind::input)
      : Error(kind, {}, message) {}
  Error(ErrorKind kind, ErrorPlace place, std::string detail, Limit limit = Limit::none);

  ErrorKind kind() const noexcept { return kind_; }
  Limit limit() const noexcept { return limit_; }
  const ErrorPlace& place() const noexcept { return place_; }
  // The message without the place.
  const std::string& detail() const noexcept { return detail_; }

 private:
  ErrorKind kind_;
  Limit limit_;
  ErrorPlace place_;
  std::string detail_;
};

// Caller bugs (a broken precondition of the library, not bad input): aborts with the
// condition and its place. Bad input throws Error instead.
#define CURVIFY_CHECK(condition)                                                       \
  do {                                                                                 \
    if (!(condition)) ::curvify::detail::check_failed(#condition, __FILE__, __LINE__); \
  } while (0)
namespace detail {
[[noreturn]] void check_failed(const char* condition, const char* file, int line);
}

// Receives one-line warnings ("duck.obj: line 12: material 'red' not found"); the library
// never prints, the tools decide.
using WarningSink = std::function<void(const std::string&)>;

// Number of components of a glTF accessor type (TINYGLTF_TYPE_VEC3 -> 3, MAT4 -> 16); 0 for
// a value that is not an accessor type.
int component_count(int accessor_type);
// Size in bytes of one component (TINYGLTF_COMPONENT_TYPE_FLOAT -> 4); 0 for a value that is
// not a component type.
int component_size(int component_type);

// The data of one accessor, decoded from its buffer view: interleaving, byte offsets,
// sparse substitution and Draco are gone; component type and normalization are as declared
// in the file (KHR_mesh_quantization data is dequantized to float on read).
struct AccessorData {
  int component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  int type = TINYGLTF_TYPE_VEC3;
  bool normalized = false;
  std::size_t count = 0;
  std::vector<std::uint8_t> bytes;  // count * element_size() bytes, no padding

  int components() const { return component_count(type); }
  std::size_t element_size() const {
    return std::size_t(components()) * std::size_t(component_size(component_type));
  }
  // Component c of element i as a double; normalized integers map to [0,1] or [-1,1]
  // (glTF's rules: c / 255 for UNSIGNED_BYTE, max(c / 127, -1) for BYTE, ...).
  // Requires i < count and 0 <= c < components(); throws Error otherwise.
  double get(std::size_t i, int c) const;
  // Stores v converted to the component type: rounded and clamped to its range for
  // integers, quantized after clamping to [0,1] or [-1,1] for normalized ones. Same
  // preconditions as get().
  void set(std::size_t i, int c, double v);

  // Float data (type components per element) -> AccessorData of that type. values.size()
  // must be a multiple of component_count(type); throws Error otherwise.
  static AccessorData from_floats(int type, std::span<const float> values);
  // Unsigned integer indices -> SCALAR UNSIGNED_INT data.
  static AccessorData from_indices(std::span<const std::uint32_t> indices);
  // All values widened to double, element-major (count * components()).
  std::vector<double> to_doubles() const;
  // SCALAR unsigned integer data (UNSIGNED_BYTE, _SHORT or _INT, not normalized) as
  // uint32 (for indices); throws Error for any other kind of data.
  std::vector<std::uint32_t> to_indices() const;
};

// A scene: `document` holds the whole glTF model; `data[i]` holds the values of
// `document.accessors[i]`. After a read:
// - document.buffers and document.bufferViews are empty, every accessor has bufferView -1,
//   byteOffset 0 and no sparse part (its values are in data[i]);
// - document.images[i].image holds the image file's original bytes (never decoded or
//   re-encoded), image.mimeType is set, uri is the original relative file name (or empty);
// - primitives are triangle lists (strips and fans are converted), points and lines as read;
// - KHR_draco_mesh_compression and KHR_mesh_quantization have been decoded and removed from
//   the primitives and from extensionsUsed/extensionsRequired.
// Writers lay out buffers anew from `data` and the images.
struct Scene {
  tinygltf::Model document;
  std::vector<AccessorData> data;
  std::filesystem::path source;  // the file it was read from, for messages

  // Appends an accessor with the given data and returns its index.
  int add_accessor(AccessorData values, const std::string& name = {});
  // The data of an accessor index, with a clear error when it is out of range.
  const AccessorData& accessor(int index) const;
  AccessorData& accessor(int index);
};

// The triangles of a TRIANGLE_STRIP or TRIANGLE_FAN primitive (its index values, or 0..n-1) as a
// TRIANGLES list, after the glTF 2.0 spec (3.7.2.1): strip triangle i = (v_i, v_{i+1+i%2},
// v_{i+2-i%2}), fan triangle i = (v_{i+1}, v_{i+2}, v_0); empty for fewer than 3 vertices.
// Other modes are returned as they are.
std::vector<std::uint32_t> triangle_list(int mode, const std::vector<std::uint32_t>& vertices);

// Throws Error unless every index in the document is in range (nodes, meshes, accessors,
// bufferViews, buffers, materials, textures, images, samplers, skins, cameras, lights,
// scenes, animation samplers) and the nodes form disjoint trees (no cycle, no node with two
// parents). Looks at the document only, not at any data. `what` prefixes messages.
void check_document(const tinygltf::Model& document, const std::string& what);

// Throws Error unless the scene is consistent: data.size() == document.accessors.size(),
// every accessor's count/type/componentType matches its data, every index in the document
// (nodes, meshes, accessors, materials, textures, images, samplers, skins, cameras, scenes)
// is in range, the node graph has no cycles (check_document), the attributes of each
// primitive have one vertex count and its index values are below it. `what` prefixes
// messages (a file name).
void check_scene(const Scene& scene, const std::string& what);

}  // namespace curvify
