// The OBJ + MTL reader's internal header: the records it builds while reading, the statement
// tokenizer both formats share, and the ObjReader class whose members live in
// obj_parse.cpp (OBJ statements), mtl.cpp (MTL materials, textures and file references) and
// obj_scene.cpp (the glTF scene made from what was read).
//
// Wavefront OBJ (Appendix B1 of the Advanced Visualizer manual) and MTL (Appendix B2) map to
// the one in-memory scene as follows:
// - each `o`/`g` group becomes one mesh and one node (a group name reappearing later adds to
//   the same mesh); within a mesh, one primitive per material (`usemtl`) and per kind
//   (faces -> TRIANGLES, `l` -> LINES, `p` -> POINTS);
// - vertices are deduplicated per primitive on the (v, vt, vn) triple; POSITION always,
//   TEXCOORD_0 / NORMAL where the faces give them, COLOR_0 from `v x y z r g b`;
//   texture coordinates are flipped (glTF's origin is top-left: t = 1 - t_obj);
// - n-gons are triangulated by polygon_triangulation.cpp; smoothing groups are ignored and no
//   normals are made up;
// - MTL -> glTF metallic-roughness: Kd/map_Kd -> base colour, d (or 1 - Tr) -> alpha (BLEND
//   below 1), Ns -> roughness = sqrt(2 / (Ns + 2)) (the Blinn-Phong exponent to Beckmann
//   roughness match of Walter et al., "Microfacet models for refraction", 2007), Pr/Pm when
//   given, metallic 0 otherwise, map_Bump/bump/norm (-bm) -> normal texture, Ke/map_Ke ->
//   emissive (KHR_materials_emissive_strength above 1), -s/-o -> KHR_texture_transform,
//   -clamp on -> a CLAMP_TO_EDGE sampler; everything else is kept in material.extras["mtl"].
//
// The file is mapped and parsed in one pass (std::from_chars for numbers, no iostreams);
// memory is linear in its size and bounded by ReadOptions::max_bytes.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "curvify/io.h"
#include "polygon_triangulation.h"

namespace curvify::io::obj {

namespace fs = std::filesystem;
using detail::Point3;

constexpr std::uint32_t no_index = 0xffffffffu;

// Bytes a polygon corner may cost while it is triangulated (CGAL's triangulation included);
// a face larger than max_bytes / this is refused.
constexpr std::uint64_t bytes_per_polygon_corner = 512;

inline std::string in_quotes(std::string_view s) {
  return "'" + std::string(s) + "'";
}

// ---- tokens (OBJ and MTL statements alike) --------------------------------------------------

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token (empty at the end of the line).
inline std::string_view next_token(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && is_space(s[i])) ++i;
  std::size_t j = i;
  while (j < s.size() && !is_space(s[j])) ++j;
  const std::string_view token = s.substr(i, j - i);
  s.remove_prefix(j);
  return token;
}

enum class NumberStatus { ok, end, bad };

// Parses a float token: std::from_chars, plus a leading '+' and values that underflow.
inline NumberStatus parse_number(std::string_view token, double& value) {
  if (token.empty() || token.front() == '#') return NumberStatus::end;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  if (end != last || (error != std::errc() && error != std::errc::result_out_of_range)) {
    return NumberStatus::bad;
  }
  if (error == std::errc::result_out_of_range) {
    // from_chars leaves the value unset; strtod gives the denormal (underflow) or inf.
    value = std::strtod(std::string(first, last).c_str(), nullptr);
    if (!std::isfinite(value)) return NumberStatus::bad;
  }
  return NumberStatus::ok;
}

// ---- vertices -------------------------------------------------------------------------------

// One corner of a face: indices into the file's v, vt and vn arrays (no_index when absent).
struct Corner {
  std::uint32_t v = no_index, vt = no_index, vn = no_index;
  bool operator==(const Corner&) const = default;
};

// Open-addressing map from corners to vertex indices of one primitive. It holds only the
// vertices that ObjReader::position_owner_ does not (see ObjReader::add_vertex). Defined here,
// in the class, so that the per-corner lookups of the parser's hot loop inline.
class VertexMap {
 public:
  bool empty() const { return entries_ == 0; }
  // The vertex index of `corner`, or no_index.
  std::uint32_t find(const Corner& corner, const std::vector<Corner>& vertices) const {
    if (entries_ == 0) return no_index;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = hash(corner) & mask;; i = (i + 1) & mask) {
      const std::uint32_t slot = slots_[i];
      if (slot == no_index || vertices[slot] == corner) return slot;
    }
  }
  // Adds vertex `index` (vertices[index], not in the map yet).
  void insert(std::uint32_t index, const std::vector<Corner>& vertices) {
    if (2 * (entries_ + 1) > slots_.size()) grow(vertices);
    place(index, vertices);
    ++entries_;
  }
  void release() {
    std::vector<std::uint32_t>().swap(slots_);
    entries_ = 0;
  }

 private:
  static std::size_t hash(const Corner& c) {
    std::uint64_t h = std::uint64_t(c.v) * 0x9E3779B97F4A7C15ull ^
                      std::uint64_t(c.vt) * 0xC2B2AE3D27D4EB4Full ^
                      std::uint64_t(c.vn) * 0x165667B19E3779F9ull;
    h ^= h >> 31;
    return std::size_t(h * 0xD6E8FEB86659FD93ull >> 20);
  }
  void place(std::uint32_t index, const std::vector<Corner>& vertices) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(vertices[index]) & mask;
    while (slots_[i] != no_index) i = (i + 1) & mask;
    slots_[i] = index;
  }
  void grow(const std::vector<Corner>& vertices) {
    std::vector<std::uint32_t> old(std::max<std::size_t>(64, slots_.size() * 2), no_index);
    old.swap(slots_);
    for (const std::uint32_t index : old) {
      if (index != no_index) place(index, vertices);
    }
  }
  std::vector<std::uint32_t> slots_;
  std::size_t entries_ = 0;
};

struct PrimitiveBuilder {
  int mode = TINYGLTF_MODE_TRIANGLES;
  std::string material;  // usemtl name, empty for none
  std::vector<Corner> vertices;
  std::vector<std::uint32_t> indices;
  VertexMap map;
  std::size_t with_texcoord = 0, with_normal = 0;  // vertices that have vt / vn

  std::uint32_t append(const Corner& corner) {
    with_texcoord += corner.vt != no_index;
    with_normal += corner.vn != no_index;
    vertices.push_back(corner);
    return std::uint32_t(vertices.size() - 1);
  }
};

struct Group {
  std::string name;
  std::vector<std::size_t> primitives;  // into ObjReader::primitives_, in order of appearance
};

// ---- MTL ------------------------------------------------------------------------------------

struct TextureRef {
  std::string path;   // as written, with '/' separators
  fs::path folder;    // folder of the MTL file it was written in
  std::string where;  // "cube.mtl: line 12" for messages
  std::array<double, 3> scale{1, 1, 1}, offset{0, 0, 0};
  bool transformed = false;
  bool clamp = false;
  std::optional<double> bump_multiplier;
};

struct MtlMaterial {
  std::string name;
  std::string where;
  std::optional<std::array<double, 3>> diffuse, emissive;
  std::optional<double> dissolve, transparency, shininess, roughness, metallic;
  std::optional<TextureRef> diffuse_map, bump_map, normal_map, emissive_map;
  tinygltf::Value::Object extras;  // every statement not mapped to glTF, by keyword
};

// ---- the reader -----------------------------------------------------------------------------

class ObjReader {
 public:
  ObjReader(const fs::path& file, const ReadOptions& options)
      : file_(file), options_(options), name_(file.filename().string()) {
    root_ = fs::absolute(file.parent_path().empty() ? fs::path(".") : file.parent_path())
                .lexically_normal();
    max_polygon_corners_ =
        std::max<std::uint64_t>(1024, options.max_bytes / bytes_per_polygon_corner);
  }

  Scene read();

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw Error(ErrorKind::input, {name_, "line " + std::to_string(line_)}, message);
  }
  // A limit of ReadOptions::max_bytes reached: a budget error, for the tool to advise on.
  [[noreturn]] void fail_over_budget(const std::string& message) const {
    throw Error(ErrorKind::budget, {name_, "line " + std::to_string(line_)}, message, Limit::bytes);
  }
  void warn(const std::string& message) const {
    if (options_.warn) options_.warn(message);
  }

  // OBJ statements (obj_parse.cpp).
  void reserve(std::string_view text);
  void parse(std::string_view text);
  void parse_statement(std::string_view line);
  void parse_vertex(std::string_view rest);
  void parse_floats(std::string_view rest, std::string_view keyword, std::size_t min_count,
                    std::size_t max_count, double* values, std::size_t& count);
  void parse_corners(std::string_view rest, std::string_view what);
  void add_face();
  void add_line();
  void add_points();
  std::size_t primitive(int mode);
  std::uint32_t add_vertex(std::size_t primitive, const Corner& corner);
  void check_decoded_size();
  void warn_notes() const;

  // MTL materials, textures and file references (mtl.cpp).
  void load_materials();
  void parse_mtl(std::string_view text, const fs::path& mtl_file, const std::string& mtl_name,
                 std::vector<MtlMaterial>& materials);
  bool map_mtl_statement(MtlMaterial& material, std::string_view keyword, std::string_view& rest,
                         const fs::path& folder, const std::string& where);
  std::optional<std::vector<double>> mtl_numbers(std::string_view keyword, std::string_view rest,
                                                 const std::string& where, std::size_t min_count,
                                                 std::size_t max_count) const;
  TextureRef parse_texture(std::string_view keyword, std::string_view rest, const fs::path& folder,
                           const std::string& where);
  int make_material(const MtlMaterial& mtl);
  void set_texture(const TextureRef& ref, const std::string& material, tinygltf::TextureInfo& info);
  int texture_index(const TextureRef& ref, const std::string& material);
  std::optional<fs::path> resolve(const std::string& written, const fs::path& folder,
                                  const std::string& where, const std::string& what);

  // The scene (obj_scene.cpp).
  void build_scene();
  void make_strings_utf8();

  fs::path file_;
  const ReadOptions& options_;
  std::string name_;  // file name for messages
  fs::path root_;     // the OBJ's folder: external references must stay inside it
  std::uint64_t max_polygon_corners_ = 0;
  std::size_t line_ = 0;

  std::vector<float> positions_, texcoords_, normals_, colors_;
  std::vector<std::uint8_t> has_color_;  // per position, once any position has a colour
  std::size_t position_count_ = 0, texcoord_count_ = 0, normal_count_ = 0;

  std::vector<Group> groups_;
  std::unordered_map<std::string, std::size_t> group_index_;
  std::vector<PrimitiveBuilder> primitives_;
  std::string object_name_, group_name_, material_name_;
  std::optional<std::size_t> current_group_;
  std::array<std::optional<std::size_t>, 3> current_primitive_;  // points, lines, triangles
  // Per position: the primitive and vertex that last used it. Files mostly use a position in
  // one primitive with one (vt, vn), so this dense, mostly sequentially accessed array finds
  // nearly every vertex; the per-primitive hash maps hold the rest.
  struct PositionOwner {
    std::uint32_t primitive = no_index, vertex = no_index;
  };
  std::vector<PositionOwner> position_owner_;
  std::uint64_t decoded_vertices_ = 0, decoded_indices_ = 0;

  std::vector<Corner> corners_;  // of the statement being read
  std::vector<std::uint32_t> local_, triangles_;
  std::vector<Point3> polygon_;

  std::vector<std::pair<std::string, std::size_t>> mtllibs_;  // as written, line
  std::map<std::string, int> material_index_;

  // Warnings about statements, one per kind: message -> (count, first line).
  std::map<std::string, std::pair<std::size_t, std::size_t>> notes_;
  void note(const std::string& message) {
    auto& seen = notes_[message];
    if (seen.first++ == 0) seen.second = line_;
  }

  Scene scene_;
  tinygltf::Model& document_ = scene_.document;
  std::map<std::string, int> image_index_;             // resolved path -> image
  std::map<std::pair<int, bool>, int> texture_index_;  // image, clamp -> texture
  int clamp_sampler_ = -1;
};

}  // namespace curvify::io::obj
