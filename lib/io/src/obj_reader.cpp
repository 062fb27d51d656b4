// OBJ + MTL reader: Wavefront OBJ (Appendix B1 of the Advanced Visualizer manual) and MTL
// (Appendix B2) into the one in-memory scene.
//
// Mapping:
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
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "curvify/io.h"
#include "io_internal.h"
#include "polygon_triangulation.h"

namespace curvify {
namespace {

namespace fs = std::filesystem;
using detail::Point3;

constexpr std::uint32_t no_index = 0xffffffffu;

// Bytes a polygon corner may cost while it is triangulated (CGAL's triangulation included);
// a face larger than max_bytes / this is refused.
constexpr std::uint64_t bytes_per_polygon_corner = 512;

std::string in_quotes(std::string_view s) {
  return "'" + std::string(s) + "'";
}

// Reads a file that may be missing (nullopt); larger than max_bytes is an error.
std::optional<std::vector<std::uint8_t>> read_optional_file(const fs::path& file,
                                                            std::uint64_t max_bytes,
                                                            const std::string& what) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return std::nullopt;
  return io::read_file(file, max_bytes, what);
}

// ---- tokens -------------------------------------------------------------------------------

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated token (empty at the end of the line).
std::string_view next_token(std::string_view& s) {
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
NumberStatus parse_number(std::string_view token, double& value) {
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

// ---- vertices -----------------------------------------------------------------------------

// One corner of a face: indices into the file's v, vt and vn arrays (no_index when absent).
struct Corner {
  std::uint32_t v = no_index, vt = no_index, vn = no_index;
  bool operator==(const Corner&) const = default;
};

// Open-addressing map from corners to vertex indices of one primitive. It holds only the
// vertices that ObjReader::position_owner_ does not (see ObjReader::add_vertex).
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

// ---- MTL ----------------------------------------------------------------------------------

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

// ---- the reader ---------------------------------------------------------------------------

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
    throw Error(name_ + ": line " + std::to_string(line_) + ": " + message);
  }
  void warn(const std::string& message) const {
    if (options_.warn) options_.warn(message);
  }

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

  void load_materials();
  void make_strings_utf8();
  void parse_mtl(std::string_view text, const fs::path& mtl_file, const std::string& mtl_name,
                 std::vector<MtlMaterial>& materials);
  TextureRef parse_texture(std::string_view keyword, std::string_view rest, const fs::path& folder,
                           const std::string& where);
  int make_material(const MtlMaterial& mtl);
  void set_texture(const TextureRef& ref, const std::string& material, tinygltf::TextureInfo& info);
  int texture_index(const TextureRef& ref, const std::string& material);
  std::optional<fs::path> resolve(const std::string& written, const fs::path& folder,
                                  const std::string& where, const std::string& what);

  void build_scene();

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

void add_extension_used(tinygltf::Model& document, const std::string& name, bool required) {
  auto add = [&](std::vector<std::string>& list) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  add(document.extensionsUsed);
  if (required) add(document.extensionsRequired);
}

Scene ObjReader::read() {
  {
    // Mapped rather than read: no copy, no zero-filled buffer (for a 200 MB file those cost
    // more than parsing it).
    const io::MappedFile text(file_, options_.max_bytes, name_,
                              io::MappedFile::Access::sequential);
    reserve(text.text());
    parse(text.text());
  }
  // Statement-level warnings, once per kind, in order of their first line.
  std::vector<std::pair<std::size_t, std::string>> notes;
  for (const auto& [message, seen] : notes_) {
    notes.emplace_back(
        seen.second,
        message + (seen.first > 1 ? " (" + std::to_string(seen.first) + " times)" : std::string()));
  }
  std::sort(notes.begin(), notes.end());
  for (const auto& [line, message] : notes) {
    warn(name_ + ": line " + std::to_string(line) + ": " + message);
  }
  load_materials();
  build_scene();
  make_strings_utf8();
  return std::move(scene_);
}

// Names and file names come from the OBJ and MTL bytes as written, often Latin-1 from
// older exporters; glTF's JSON must be UTF-8, so such strings are read as Latin-1.
void ObjReader::make_strings_utf8() {
  std::string example;
  auto fix = [&](std::string& s) {
    std::string utf8 = io::to_utf8(s);
    if (utf8 == s) return;
    if (example.empty()) example = utf8;
    s = std::move(utf8);
  };
  // Extras hold MTL statements kept as strings (and keys as written).
  std::function<void(tinygltf::Value&)> fix_value = [&](tinygltf::Value& v) {
    if (v.IsString()) {
      fix(v.Get<std::string>());
    } else if (v.IsArray()) {
      for (auto& e : v.Get<tinygltf::Value::Array>()) fix_value(e);
    } else if (v.IsObject()) {
      tinygltf::Value::Object fixed;
      for (auto& [key, e] : v.Get<tinygltf::Value::Object>()) {
        std::string k = key;
        fix(k);
        fix_value(e);
        fixed.emplace(std::move(k), std::move(e));
      }
      v = tinygltf::Value(std::move(fixed));
    }
  };
  for (auto& n : document_.nodes) fix(n.name);
  for (auto& m : document_.meshes) fix(m.name);
  for (auto& m : document_.materials) {
    fix(m.name);
    fix_value(m.extras);
  }
  for (auto& i : document_.images) {
    fix(i.name);
    fix(i.uri);
  }
  for (auto& t : document_.textures) fix(t.name);
  for (auto& a : document_.accessors) fix(a.name);
  if (!example.empty())
    warn(name_ + ": names or file names that are not UTF-8 were read as Latin-1 (e.g. " +
         in_quotes(example) + ")");
}

// Counts the v, vt and vn statements to size their arrays exactly once: growing them by
// doubling copies them and may leave up to twice the memory they need.
void ObjReader::reserve(std::string_view text) {
  std::size_t v = 0, vt = 0, vn = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (end - p >= 2 && p[0] == 'v') {
      v += p[1] == ' ' || p[1] == '\t';
      vt += p[1] == 't';
      vn += p[1] == 'n';
    }
    const void* newline = std::memchr(p, '\n', std::size_t(end - p));
    p = newline == nullptr ? end : static_cast<const char*>(newline) + 1;
  }
  positions_.reserve(3 * v);
  texcoords_.reserve(2 * vt);
  normals_.reserve(3 * vn);
  position_owner_.reserve(v);
}

void ObjReader::parse(std::string_view text) {
  std::string joined;  // a statement continued over several lines with a trailing '\'
  std::size_t position = 0;
  std::size_t next_line = 1;
  while (position < text.size()) {
    line_ = next_line;
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++next_line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    // A trailing '\' continues the statement (not a comment: "# C:\models\" is common).
    if (!line.empty() && line.back() == '\\' && trim(line).front() != '#') {
      joined.assign(line.substr(0, line.size() - 1));
      while (position < text.size()) {
        end = text.find('\n', position);
        if (end == std::string_view::npos) end = text.size();
        std::string_view more = text.substr(position, end - position);
        position = end + 1;
        ++next_line;
        if (!more.empty() && more.back() == '\r') more.remove_suffix(1);
        const bool continued = !more.empty() && more.back() == '\\';
        joined += ' ';
        joined.append(continued ? more.substr(0, more.size() - 1) : more);
        if (!continued) break;
      }
      line = joined;
    }
    parse_statement(line);
  }
}

void ObjReader::parse_statement(std::string_view line) {
  std::string_view rest = line;
  const std::string_view keyword = next_token(rest);
  if (keyword.empty() || keyword.front() == '#') return;
  if (keyword == "v") return parse_vertex(rest);
  if (keyword == "vt") {
    double uvw[3];
    std::size_t count = 0;
    parse_floats(rest, keyword, 1, 3, uvw, count);
    const double t = count >= 2 ? uvw[1] : 0.0;
    texcoords_.push_back(float(uvw[0]));
    texcoords_.push_back(float(1.0 - t));
    ++texcoord_count_;
    return;
  }
  if (keyword == "vn") {
    double xyz[3];
    std::size_t count = 0;
    parse_floats(rest, keyword, 3, 3, xyz, count);
    normals_.insert(normals_.end(), {float(xyz[0]), float(xyz[1]), float(xyz[2])});
    ++normal_count_;
    return;
  }
  if (keyword == "f") {
    parse_corners(rest, "face");
    return add_face();
  }
  if (keyword == "l") {
    parse_corners(rest, "line");
    return add_line();
  }
  if (keyword == "p") {
    parse_corners(rest, "point");
    return add_points();
  }
  if (keyword == "o" || keyword == "g") {
    std::string name(trim(rest));
    if (keyword == "g") {
      // A face may belong to several groups ("g back cube"): one mesh per name list.
      std::string collapsed;
      std::string_view names = rest;
      for (std::string_view token = next_token(names); !token.empty(); token = next_token(names)) {
        if (!collapsed.empty()) collapsed += ' ';
        collapsed += token;
      }
      group_name_ = collapsed == "default" ? std::string() : collapsed;
    } else {
      object_name_ = name;
      group_name_.clear();
    }
    current_group_.reset();
    current_primitive_ = {};
    return;
  }
  if (keyword == "usemtl") {
    material_name_ = std::string(trim(rest));
    current_primitive_ = {};
    return;
  }
  if (keyword == "mtllib") {
    mtllibs_.emplace_back(std::string(trim(rest)), line_);
    return;
  }
  if (keyword == "s") return;  // smoothing groups: normals come from vn only
  note("unsupported statement " + in_quotes(keyword.substr(0, 32)) + " ignored");
}

void ObjReader::parse_floats(std::string_view rest, std::string_view keyword, std::size_t min_count,
                             std::size_t max_count, double* values, std::size_t& count) {
  count = 0;
  for (;;) {
    const std::string_view token = next_token(rest);
    double value = 0;
    const NumberStatus status = parse_number(token, value);
    if (status == NumberStatus::end) break;
    if (status == NumberStatus::bad) {
      fail("bad number " + in_quotes(token.substr(0, 40)) + " in '" + std::string(keyword) +
           "' statement");
    }
    if (!std::isfinite(value)) {
      fail("'" + std::string(keyword) + "' value " + in_quotes(token.substr(0, 40)) +
           " is not a finite number");
    }
    if (std::abs(value) > double(std::numeric_limits<float>::max())) {
      fail("'" + std::string(keyword) + "' value " + in_quotes(token.substr(0, 40)) +
           " does not fit a float");
    }
    if (count == max_count) {
      note("values beyond the " + std::to_string(max_count) + " of a '" + std::string(keyword) +
           "' statement ignored");
      break;
    }
    values[count++] = value;
  }
  if (count < min_count) {
    fail("'" + std::string(keyword) + "' statement has " + std::to_string(count) +
         " values (at least " + std::to_string(min_count) + " required)");
  }
}

void ObjReader::parse_vertex(std::string_view rest) {
  // v x y z [w] | v x y z r g b [a]
  double values[7];
  std::size_t count = 0;
  parse_floats(rest, "v", 3, 7, values, count);
  positions_.insert(positions_.end(), {float(values[0]), float(values[1]), float(values[2])});
  if (count >= 6) {
    if (has_color_.empty()) {
      has_color_.assign(position_count_, 0);
      colors_.assign(3 * position_count_, 1.0f);
    }
    colors_.insert(colors_.end(), {float(values[3]), float(values[4]), float(values[5])});
    has_color_.push_back(1);
  } else if (!has_color_.empty()) {
    colors_.insert(colors_.end(), {1.0f, 1.0f, 1.0f});
    has_color_.push_back(0);
  }
  ++position_count_;
}

// Resolves an OBJ index (1-based, or negative: relative to the end) against `count`.
inline bool resolve_index(std::int64_t index, std::size_t count, std::uint32_t& out) {
  std::int64_t resolved = index > 0 ? index - 1 : std::int64_t(count) + index;
  if (index == 0 || resolved < 0 || resolved >= std::int64_t(count)) return false;
  out = std::uint32_t(resolved);
  return true;
}

void ObjReader::parse_corners(std::string_view rest, std::string_view what) {
  corners_.clear();
  const char* p = rest.data();
  const char* const end = rest.data() + rest.size();
  // [+-]digits, at most 18 of them (no overflow); the hot loop of a big file.
  auto parse_int = [&](std::int64_t& value) {
    const char* first = p;
    const bool negative = p < end && *p == '-';
    if (p < end && (*p == '-' || *p == '+')) ++p;
    const char* digits = p;
    std::int64_t magnitude = 0;
    while (p < end && unsigned(*p - '0') < 10 && p - digits < 18)
      magnitude = magnitude * 10 + (*p++ - '0');
    if (p == digits || (p < end && unsigned(*p - '0') < 10)) {
      const char* stop = first;
      while (stop < end && !is_space(*stop)) ++stop;
      fail("bad " + std::string(what) + " index " +
           in_quotes(
               std::string_view(first, std::size_t(std::min<std::ptrdiff_t>(stop - first, 40)))));
    }
    value = negative ? -magnitude : magnitude;
  };
  auto out_of_range = [&](std::int64_t index, std::size_t count, const char* kind) {
    fail(std::string(what) + " " + kind + "index " + std::to_string(index) + " out of range (" +
         std::to_string(count) + " " +
         (kind[0] == 't'   ? "texture coordinates"
          : kind[0] == 'n' ? "normals"
                           : "vertices") +
         ")");
  };
  for (;;) {
    while (p < end && is_space(*p)) ++p;
    if (p == end || *p == '#') break;
    Corner corner;
    std::int64_t index = 0;
    parse_int(index);
    if (!resolve_index(index, position_count_, corner.v)) out_of_range(index, position_count_, "");
    if (p < end && *p == '/') {
      ++p;
      if (p < end && *p != '/' && !is_space(*p)) {
        parse_int(index);
        if (!resolve_index(index, texcoord_count_, corner.vt)) {
          out_of_range(index, texcoord_count_, "texture coordinate ");
        }
      }
      if (p < end && *p == '/') {
        ++p;
        if (p < end && !is_space(*p)) {
          parse_int(index);
          if (!resolve_index(index, normal_count_, corner.vn)) {
            out_of_range(index, normal_count_, "normal ");
          }
        }
      }
    }
    if (p < end && !is_space(*p) && *p != '#') {
      fail("unexpected " + in_quotes(std::string_view(p, 1)) + " in " + std::string(what) +
           " statement");
    }
    corners_.push_back(corner);
  }
}

// The primitive of the current group and material for `mode`, created when needed.
std::size_t ObjReader::primitive(int mode) {
  const std::size_t slot = mode == TINYGLTF_MODE_POINTS ? 0 : mode == TINYGLTF_MODE_LINE ? 1 : 2;
  std::optional<std::size_t>& current = current_primitive_[slot];
  if (current) return *current;
  if (!current_group_) {
    const std::string key = object_name_ + '\x1f' + group_name_;
    auto [it, inserted] = group_index_.try_emplace(key, groups_.size());
    if (inserted) {
      Group group;
      group.name = !group_name_.empty() ? group_name_ : object_name_;
      if (group.name.empty()) group.name = file_.stem().string();
      groups_.push_back(std::move(group));
    }
    current_group_ = it->second;
  }
  Group& group = groups_[*current_group_];
  for (const std::size_t index : group.primitives) {
    if (primitives_[index].mode == mode && primitives_[index].material == material_name_) {
      current = index;
      return index;
    }
  }
  current = primitives_.size();
  group.primitives.push_back(primitives_.size());
  primitives_.emplace_back();
  primitives_.back().mode = mode;
  primitives_.back().material = material_name_;
  return *current;
}

// The index of `corner` in primitive `p`, deduplicated on the whole (v, vt, vn) triple.
std::uint32_t ObjReader::add_vertex(std::size_t p, const Corner& corner) {
  PrimitiveBuilder& builder = primitives_[p];
  if (corner.v >= position_owner_.size()) position_owner_.resize(position_count_);
  PositionOwner& owner = position_owner_[corner.v];
  if (owner.primitive == p && builder.vertices[owner.vertex] == corner) return owner.vertex;
  const std::uint32_t found = builder.map.find(corner, builder.vertices);
  if (found != no_index) return found;
  const std::uint32_t index = builder.append(corner);
  if (owner.primitive == p) {
    builder.map.insert(index, builder.vertices);  // a second (vt, vn) for this position
  } else {
    if (owner.primitive != no_index) {  // hand the other primitive's vertex to its map
      PrimitiveBuilder& other = primitives_[owner.primitive];
      other.map.insert(owner.vertex, other.vertices);
    }
    owner = {std::uint32_t(p), index};
  }
  return index;
}

void ObjReader::check_decoded_size() {
  // POSITION + NORMAL + COLOR_0 (12 bytes each) + TEXCOORD_0 (8) per vertex, 4 per index.
  const std::uint64_t bytes = decoded_vertices_ * 44 + decoded_indices_ * 4;
  if (bytes > options_.max_bytes || decoded_vertices_ >= no_index) {
    fail("decoded geometry exceeds the limit of " + std::to_string(options_.max_bytes) + " bytes");
  }
}

void ObjReader::add_face() {
  const std::size_t n = corners_.size();
  if (n < 3) {
    note("face with fewer than 3 vertices ignored");
    return;
  }
  if (n > max_polygon_corners_) {
    fail("face with " + std::to_string(n) + " vertices exceeds the limit of " +
         std::to_string(max_polygon_corners_) + " (from the " + std::to_string(options_.max_bytes) +
         "-byte limit)");
  }
  const std::size_t p = primitive(TINYGLTF_MODE_TRIANGLES);
  PrimitiveBuilder& builder = primitives_[p];
  const std::size_t vertices_before = builder.vertices.size();
  if (n == 3) {
    for (const Corner& corner : corners_) builder.indices.push_back(add_vertex(p, corner));
  } else {
    local_.resize(n);
    polygon_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      local_[i] = add_vertex(p, corners_[i]);
      const float* xyz = &positions_[3 * std::size_t(corners_[i].v)];
      polygon_[i] = {xyz[0], xyz[1], xyz[2]};
    }
    triangles_.clear();
    const detail::PolygonTriangulation result = detail::triangulate_polygon(polygon_, triangles_);
    if (result.reason == detail::FallbackReason::self_intersecting) {
      note("self-intersecting polygon triangulated by ear clipping or a fan");
    } else if (result.reason == detail::FallbackReason::degenerate) {
      note("degenerate polygon (collinear or coinciding corners) triangulated as read");
    }
    for (const std::uint32_t corner : triangles_) builder.indices.push_back(local_[corner]);
    if (n > 4096) {  // do not keep a huge polygon's scratch memory
      std::vector<std::uint32_t>().swap(local_);
      std::vector<std::uint32_t>().swap(triangles_);
      std::vector<Point3>().swap(polygon_);
    }
  }
  decoded_vertices_ += builder.vertices.size() - vertices_before;
  decoded_indices_ += 3 * (n - 2);
  check_decoded_size();
}

void ObjReader::add_line() {
  if (corners_.size() < 2) {
    note("line with fewer than 2 vertices ignored");
    return;
  }
  const std::size_t p = primitive(TINYGLTF_MODE_LINE);
  PrimitiveBuilder& builder = primitives_[p];
  const std::size_t vertices_before = builder.vertices.size();
  std::uint32_t previous = add_vertex(p, corners_[0]);
  for (std::size_t i = 1; i < corners_.size(); ++i) {
    const std::uint32_t next = add_vertex(p, corners_[i]);
    builder.indices.push_back(previous);
    builder.indices.push_back(next);
    previous = next;
  }
  decoded_vertices_ += builder.vertices.size() - vertices_before;
  decoded_indices_ += 2 * (corners_.size() - 1);
  check_decoded_size();
}

void ObjReader::add_points() {
  if (corners_.empty()) return;
  const std::size_t p = primitive(TINYGLTF_MODE_POINTS);
  PrimitiveBuilder& builder = primitives_[p];
  const std::size_t vertices_before = builder.vertices.size();
  for (const Corner& corner : corners_) builder.indices.push_back(add_vertex(p, corner));
  decoded_vertices_ += builder.vertices.size() - vertices_before;
  decoded_indices_ += corners_.size();
  check_decoded_size();
}

// ---- references to other files ------------------------------------------------------------

std::string normalized_reference(std::string_view written) {
  std::string path(trim(written));
  std::replace(path.begin(), path.end(), '\\', '/');
  while (path.size() > 2 && path[0] == '.' && path[1] == '/') path.erase(0, 2);
  return path;
}

// The file `written` refers to, relative to `folder`, or nullopt (with a warning naming
// `what`) when it is refused: a scheme, an absolute path or a path leaving the OBJ's folder
// without allow_external_uris.
std::optional<fs::path> ObjReader::resolve(const std::string& written, const fs::path& folder,
                                           const std::string& where, const std::string& what) {
  const std::string path = normalized_reference(written);
  if (path.empty()) {
    warn(where + ": " + what + " without a file name ignored");
    return std::nullopt;
  }
  const bool has_scheme = path.find("://") != std::string::npos || path.rfind("data:", 0) == 0;
  if (has_scheme) {
    warn(where + ": " + what + " is not a file path; skipped");
    return std::nullopt;
  }
  const bool drive_letter =
      path.size() >= 2 && path[1] == ':' && std::isalpha(static_cast<unsigned char>(path[0]));
  const fs::path relative(path);
  if (relative.is_absolute() || drive_letter) {
    if (!options_.allow_external_uris) {
      warn(where + ": " + what + " is an absolute path; skipped (external URIs are not allowed)");
      return std::nullopt;
    }
    return relative;
  }
  const fs::path full = (fs::absolute(folder) / relative).lexically_normal();
  if (!options_.allow_external_uris) {
    // Lexically inside, and still inside once symbolic links are followed.
    auto escapes = [](const fs::path& candidate, const fs::path& root) {
      const fs::path inside = candidate.lexically_relative(root);
      return inside.empty() || *inside.begin() == "..";
    };
    std::error_code error, root_error;
    const fs::path real = fs::weakly_canonical(full, error);
    const fs::path real_root = fs::weakly_canonical(root_, root_error);
    if (escapes(full, root_) || (!error && !root_error && escapes(real, real_root))) {
      warn(where + ": " + what +
           " is outside the OBJ's folder; skipped (external URIs are not allowed)");
      return std::nullopt;
    }
  }
  return full;
}

// ---- MTL ----------------------------------------------------------------------------------

void ObjReader::load_materials() {
  std::vector<MtlMaterial> materials;
  std::vector<fs::path> loaded;
  for (const auto& [written, line] : mtllibs_) {
    const std::string where = name_ + ": line " + std::to_string(line);
    // Several libraries per statement, separated by blanks; a single name with blanks too.
    std::vector<std::string> names;
    const fs::path whole = fs::path(file_).parent_path() / normalized_reference(written);
    std::error_code error;
    if (written.find_first_of(" \t") != std::string::npos && fs::is_regular_file(whole, error)) {
      names.push_back(written);
    } else {
      std::string_view rest = written;
      for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
        names.emplace_back(token);
      }
    }
    for (const std::string& mtl_written : names) {
      const std::optional<fs::path> mtl_file =
          resolve(mtl_written, root_, where, "material library " + in_quotes(mtl_written));
      if (!mtl_file) continue;
      if (std::find(loaded.begin(), loaded.end(), *mtl_file) != loaded.end()) continue;
      loaded.push_back(*mtl_file);
      const std::string mtl_name = mtl_file->filename().string();
      const std::optional<std::vector<std::uint8_t>> text =
          read_optional_file(*mtl_file, options_.max_bytes, mtl_name);
      if (!text) {
        warn(where + ": material library " + in_quotes(mtl_written) +
             " not found; its materials get default values");
        continue;
      }
      parse_mtl(std::string_view(reinterpret_cast<const char*>(text->data()), text->size()),
                *mtl_file, mtl_name, materials);
    }
  }

  for (const MtlMaterial& mtl : materials) {
    if (material_index_.count(mtl.name) != 0) {
      warn(mtl.where + ": material " + in_quotes(mtl.name) + " defined again; the first is used");
      continue;
    }
    material_index_[mtl.name] = make_material(mtl);
  }
  // Materials used but never defined: warned once each, default values.
  for (const PrimitiveBuilder& builder : primitives_) {
    if (builder.material.empty() || material_index_.count(builder.material) != 0) continue;
    warn(name_ + ": material " + in_quotes(builder.material) + " not found; using default values");
    MtlMaterial placeholder;
    placeholder.name = builder.material;
    material_index_[builder.material] = make_material(placeholder);
  }
}

// Statements whose value is a texture map (and may carry options).
bool is_map_keyword(std::string_view k) {
  return k.rfind("map_", 0) == 0 || k == "bump" || k == "norm" || k == "disp" || k == "decal" ||
         k == "refl";
}

void ObjReader::parse_mtl(std::string_view text, const fs::path& mtl_file,
                          const std::string& mtl_name, std::vector<MtlMaterial>& materials) {
  const fs::path folder = mtl_file.parent_path();
  std::map<std::string, std::pair<std::size_t, std::size_t>> unmapped;  // count, first line
  std::string_view all = text;
  std::size_t line_number = 0;
  MtlMaterial* current = nullptr;
  while (!all.empty()) {
    ++line_number;
    const std::size_t end = std::min(all.find('\n'), all.size());
    std::string_view rest = all.substr(0, end);
    all.remove_prefix(std::min(end + 1, all.size()));
    const std::string_view keyword = next_token(rest);
    if (keyword.empty() || keyword.front() == '#') continue;
    const std::string where = mtl_name + ": line " + std::to_string(line_number);
    if (keyword == "newmtl") {
      materials.emplace_back();
      current = &materials.back();
      current->name = std::string(trim(rest));
      current->where = where;
      continue;
    }
    if (current == nullptr) {
      warn(where + ": " + in_quotes(keyword) + " before any 'newmtl' ignored");
      continue;
    }
    auto numbers = [&](std::size_t min_count, std::size_t max_count) {
      std::vector<double> values;
      std::string_view tokens = rest;
      for (std::string_view token = next_token(tokens); !token.empty();
           token = next_token(tokens)) {
        double value = 0;
        if (parse_number(token, value) != NumberStatus::ok || !std::isfinite(value)) {
          values.clear();
          break;
        }
        values.push_back(value);
      }
      if (values.size() < min_count || values.size() > max_count) {
        warn(where + ": " + in_quotes(keyword) + " expects " + std::to_string(min_count) +
             (max_count > min_count ? " to " + std::to_string(max_count) : std::string()) +
             " numbers; kept in extras");
        return std::optional<std::vector<double>>();
      }
      return std::optional<std::vector<double>>(values);
    };
    auto colour = [&]() -> std::optional<std::array<double, 3>> {
      const auto values = numbers(1, 3);
      if (!values) return std::nullopt;
      const std::vector<double>& v = *values;
      return std::array<double, 3>{v[0], v.size() > 1 ? v[1] : v[0], v.size() > 2 ? v[2] : v[0]};
    };
    auto scalar = [&]() -> std::optional<double> {
      const auto values = numbers(1, 1);
      return values ? std::optional<double>((*values)[0]) : std::nullopt;
    };
    auto keep = [&]() {
      // Numbers as an array, anything else as the text written.
      std::vector<double> values;
      std::string_view tokens = rest;
      bool numeric = true;
      for (std::string_view token = next_token(tokens); !token.empty();
           token = next_token(tokens)) {
        double value = 0;
        numeric = numeric && parse_number(token, value) == NumberStatus::ok && std::isfinite(value);
        values.push_back(value);
      }
      tinygltf::Value value;
      if (numeric && values.size() == 1) {
        value = tinygltf::Value(values[0]);
      } else if (numeric && !values.empty()) {
        tinygltf::Value::Array array;
        for (const double v : values) array.emplace_back(v);
        value = tinygltf::Value(std::move(array));
      } else {
        value = tinygltf::Value(std::string(trim(rest)));
      }
      current->extras[std::string(keyword)] = std::move(value);
    };

    bool mapped = true;  // false: only kept in extras
    if (keyword == "Kd") {
      current->diffuse = colour();
      mapped = current->diffuse.has_value();
    } else if (keyword == "Ke") {
      current->emissive = colour();
      mapped = current->emissive.has_value();
    } else if (keyword == "d") {
      std::string_view tokens = rest;
      if (next_token(tokens) == "-halo") {
        rest = tokens;
        mapped = false;
      }
      current->dissolve = scalar();
      mapped = mapped && current->dissolve.has_value();
    } else if (keyword == "Tr") {
      current->transparency = scalar();
      mapped = current->transparency.has_value();
    } else if (keyword == "Ns") {
      current->shininess = scalar();
      mapped = false;  // roughness is derived from it; the exponent is kept
    } else if (keyword == "Pr") {
      current->roughness = scalar();
      mapped = current->roughness.has_value();
    } else if (keyword == "Pm") {
      current->metallic = scalar();
      mapped = current->metallic.has_value();
    } else if (keyword == "map_Kd") {
      current->diffuse_map = parse_texture(keyword, rest, folder, where);
    } else if (keyword == "map_Ke") {
      current->emissive_map = parse_texture(keyword, rest, folder, where);
    } else if (keyword == "norm") {
      current->normal_map = parse_texture(keyword, rest, folder, where);
    } else if (keyword == "map_Bump" || keyword == "map_bump" || keyword == "bump") {
      current->bump_map = parse_texture(keyword, rest, folder, where);
    } else {
      mapped = false;
      if (is_map_keyword(keyword)) {
        auto& seen = unmapped[std::string(keyword)];
        if (seen.first++ == 0) seen.second = line_number;
      }
    }
    if (!mapped) keep();
  }
  for (const auto& [keyword, seen] : unmapped) {
    warn(mtl_name + ": line " + std::to_string(seen.second) + ": " + in_quotes(keyword) +
         " has no glTF equivalent; kept in material extras" +
         (seen.first > 1 ? " (" + std::to_string(seen.first) + " times)" : ""));
  }
}

TextureRef ObjReader::parse_texture(std::string_view keyword, std::string_view rest,
                                    const fs::path& folder, const std::string& where) {
  TextureRef ref;
  ref.folder = folder;
  ref.where = where;
  // Options come first, each with a fixed number of arguments (-o, -s, -t: 1 to 3 numbers).
  static const std::map<std::string_view, int, std::less<>> argument_counts = {
      {"-blendu", 1},  {"-blendv", 1}, {"-boost", 1},  {"-mm", 2},    {"-o", 3},
      {"-s", 3},       {"-t", 3},      {"-texres", 1}, {"-clamp", 1}, {"-bm", 1},
      {"-imfchan", 1}, {"-type", 1},   {"-cc", 1}};
  for (;;) {
    std::string_view after = rest;
    const std::string_view option = next_token(after);
    const auto known = argument_counts.find(option);
    if (option.empty() || known == argument_counts.end()) break;
    rest = after;
    std::vector<double> values;
    std::string word;
    const bool vector_option = option == "-o" || option == "-s" || option == "-t";
    for (int k = 0; k < known->second; ++k) {
      std::string_view peek = rest;
      const std::string_view token = next_token(peek);
      double value = 0;
      const bool number = parse_number(token, value) == NumberStatus::ok;
      if (token.empty() || (vector_option && k > 0 && !number)) break;
      rest = peek;
      if (number)
        values.push_back(value);
      else
        word = std::string(token);
    }
    if ((option == "-o" || option == "-s") && !values.empty()) {
      std::array<double, 3>& target = option == "-o" ? ref.offset : ref.scale;
      for (std::size_t c = 0; c < values.size(); ++c) target[c] = values[c];
      ref.transformed = true;
    } else if (option == "-clamp" && (word == "on" || word == "off")) {
      ref.clamp = word == "on";
    } else if (option == "-bm" && values.size() == 1 &&
               (keyword == "map_Bump" || keyword == "map_bump" || keyword == "bump" ||
                keyword == "norm")) {
      ref.bump_multiplier = values[0];
    } else {
      warn(where + ": texture option " + std::string(option) + " of " + in_quotes(keyword) +
           " not supported; ignored");
    }
  }
  ref.path = normalized_reference(rest);
  return ref;
}

int ObjReader::make_material(const MtlMaterial& mtl) {
  tinygltf::Material material;
  material.name = mtl.name;
  const std::array<double, 3> diffuse = mtl.diffuse.value_or(std::array<double, 3>{1, 1, 1});
  double alpha = mtl.dissolve ? *mtl.dissolve : mtl.transparency ? 1.0 - *mtl.transparency : 1.0;
  alpha = std::clamp(alpha, 0.0, 1.0);
  auto unit = [](double v) { return std::clamp(v, 0.0, 1.0); };
  material.pbrMetallicRoughness.baseColorFactor = {unit(diffuse[0]), unit(diffuse[1]),
                                                   unit(diffuse[2]), alpha};
  if (alpha < 1) material.alphaMode = "BLEND";
  material.pbrMetallicRoughness.metallicFactor = unit(mtl.metallic.value_or(0.0));
  double roughness = 1.0;
  if (mtl.roughness) {
    roughness = *mtl.roughness;
  } else if (mtl.shininess) {
    roughness = std::sqrt(2.0 / (std::max(*mtl.shininess, 0.0) + 2.0));
  }
  material.pbrMetallicRoughness.roughnessFactor = unit(roughness);

  material.emissiveFactor = {0, 0, 0};
  if (mtl.emissive || mtl.emissive_map) {
    std::array<double, 3> emissive = mtl.emissive.value_or(std::array<double, 3>{1, 1, 1});
    const double strength = std::max({emissive[0], emissive[1], emissive[2]});
    if (strength > 1) {
      for (double& c : emissive) c /= strength;
      tinygltf::Value::Object extension;
      extension["emissiveStrength"] = tinygltf::Value(strength);
      material.extensions["KHR_materials_emissive_strength"] =
          tinygltf::Value(std::move(extension));
      add_extension_used(document_, "KHR_materials_emissive_strength", false);
    }
    material.emissiveFactor = {unit(emissive[0]), unit(emissive[1]), unit(emissive[2])};
  }

  if (mtl.diffuse_map)
    set_texture(*mtl.diffuse_map, mtl.name, material.pbrMetallicRoughness.baseColorTexture);
  if (mtl.emissive_map) set_texture(*mtl.emissive_map, mtl.name, material.emissiveTexture);
  const std::optional<TextureRef>& normal = mtl.normal_map ? mtl.normal_map : mtl.bump_map;
  if (normal) {
    tinygltf::TextureInfo info;
    set_texture(*normal, mtl.name, info);
    if (info.index >= 0) {
      material.normalTexture.index = info.index;
      material.normalTexture.extensions = std::move(info.extensions);
      if (normal->bump_multiplier) material.normalTexture.scale = *normal->bump_multiplier;
    }
  }
  if (!mtl.extras.empty()) {
    tinygltf::Value::Object extras;
    extras["mtl"] = tinygltf::Value(mtl.extras);
    material.extras = tinygltf::Value(std::move(extras));
  }
  document_.materials.push_back(std::move(material));
  return int(document_.materials.size() - 1);
}

void ObjReader::set_texture(const TextureRef& ref, const std::string& material,
                            tinygltf::TextureInfo& info) {
  info.index = texture_index(ref, material);
  if (info.index < 0 || !ref.transformed) return;
  // OBJ maps (u, v) to (s_u u + o_u, s_v v + o_v) with v up; in glTF's flipped v' = 1 - v:
  // v'' = 1 - (s_v (1 - v') + o_v) = s_v v' + (1 - s_v - o_v).
  tinygltf::Value::Object transform;
  transform["offset"] = tinygltf::Value(tinygltf::Value::Array{
      tinygltf::Value(ref.offset[0]), tinygltf::Value(1.0 - ref.scale[1] - ref.offset[1])});
  transform["scale"] = tinygltf::Value(
      tinygltf::Value::Array{tinygltf::Value(ref.scale[0]), tinygltf::Value(ref.scale[1])});
  info.extensions["KHR_texture_transform"] = tinygltf::Value(std::move(transform));
  add_extension_used(document_, "KHR_texture_transform", false);
}

// The MIME type of an image from its first bytes, else its extension; empty when unknown.
std::string image_mime_type(std::span<const std::uint8_t> bytes, const fs::path& file) {
  std::string sniffed = io::sniff_image_mime_type(bytes);
  if (!sniffed.empty()) return sniffed;
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension == ".png") return "image/png";
  if (extension == ".jpg" || extension == ".jpeg") return "image/jpeg";
  if (extension == ".webp") return "image/webp";
  if (extension == ".ktx2") return "image/ktx2";
  if (extension == ".tga") return "image/x-tga";
  return {};
}

int ObjReader::texture_index(const TextureRef& ref, const std::string& material) {
  const std::string what = "texture " + in_quotes(ref.path) + " of material " + in_quotes(material);
  const std::optional<fs::path> file = resolve(ref.path, ref.folder, ref.where, what);
  if (!file) return -1;
  const std::string key = file->string();
  int image = -1;
  if (const auto it = image_index_.find(key); it != image_index_.end()) {
    image = it->second;
  } else {
    image_index_[key] = -1;  // warn only once per file
    std::optional<std::vector<std::uint8_t>> bytes = read_optional_file(
        *file, options_.max_bytes, ref.where + ": texture " + in_quotes(ref.path));
    if (!bytes) {
      warn(ref.where + ": texture " + in_quotes(ref.path) + " of material " + in_quotes(material) +
           " not found; texture omitted");
      return -1;
    }
    const std::string mime_type = image_mime_type(*bytes, *file);
    if (mime_type != "image/png" && mime_type != "image/jpeg" && mime_type != "image/webp" &&
        mime_type != "image/ktx2") {
      warn(ref.where + ": texture " + in_quotes(ref.path) + " is not PNG, JPEG, WebP or KTX2 (" +
           (mime_type.empty() ? std::string("unknown format") : mime_type) +
           "), which glTF cannot reference; texture omitted");
      return -1;
    }
    tinygltf::Image gltf_image;
    gltf_image.name = file->stem().string();
    gltf_image.mimeType = mime_type;
    // The path as written (relative to the OBJ's folder when inside it) for writers to copy.
    const fs::path inside = file->lexically_relative(root_);
    gltf_image.uri =
        !inside.empty() && *inside.begin() != ".." ? inside.generic_string() : ref.path;
    gltf_image.image = std::move(*bytes);
    document_.images.push_back(std::move(gltf_image));
    image = int(document_.images.size() - 1);
    image_index_[key] = image;
  }
  if (image < 0) return -1;

  const auto [it, inserted] = texture_index_.try_emplace({image, ref.clamp}, -1);
  if (!inserted) return it->second;
  tinygltf::Texture texture;
  const std::string& mime_type = document_.images[std::size_t(image)].mimeType;
  if (mime_type == "image/webp" || mime_type == "image/ktx2") {
    const std::string extension =
        mime_type == "image/webp" ? "EXT_texture_webp" : "KHR_texture_basisu";
    tinygltf::Value::Object source;
    source["source"] = tinygltf::Value(image);
    texture.extensions[extension] = tinygltf::Value(std::move(source));
    add_extension_used(document_, extension, true);
  } else {
    texture.source = image;
  }
  if (ref.clamp) {
    if (clamp_sampler_ < 0) {
      tinygltf::Sampler sampler;
      sampler.name = "clamp";
      sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      document_.samplers.push_back(sampler);
      clamp_sampler_ = int(document_.samplers.size() - 1);
    }
    texture.sampler = clamp_sampler_;
  }
  document_.textures.push_back(std::move(texture));
  it->second = int(document_.textures.size() - 1);
  return it->second;
}

// ---- the scene ----------------------------------------------------------------------------

// A float accessor of `count` elements of `components` floats, element i written by
// fill(i, float*) straight into the accessor's bytes (a 1M-vertex file makes no extra copy).
template <class Fill>
AccessorData float_accessor(int components, std::size_t count, Fill fill) {
  AccessorData data;
  data.component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  data.type = components == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3;
  data.count = count;
  data.bytes.resize(count * std::size_t(components) * sizeof(float));
  std::uint8_t* out = data.bytes.data();
  float element[3];
  for (std::size_t i = 0; i < count; ++i, out += std::size_t(components) * sizeof(float)) {
    fill(i, element);
    std::memcpy(out, element, std::size_t(components) * sizeof(float));
  }
  return data;
}

void ObjReader::build_scene() {
  document_.asset.version = "2.0";
  document_.asset.generator = "curvify";
  scene_.source = file_;
  std::size_t missing_texcoords = 0, missing_normals = 0, zero_normals = 0;
  bool colours_out_of_range = false;

  tinygltf::Scene gltf_scene;
  for (const Group& group : groups_) {
    tinygltf::Mesh mesh;
    mesh.name = group.name;
    for (const std::size_t index : group.primitives) {
      PrimitiveBuilder& builder = primitives_[index];
      if (builder.indices.empty()) continue;
      builder.map.release();
      const std::vector<Corner>& vertices = builder.vertices;
      const std::size_t count = vertices.size();
      tinygltf::Primitive primitive;
      primitive.mode = builder.mode;
      if (!builder.material.empty()) primitive.material = material_index_.at(builder.material);

      primitive.attributes["POSITION"] =
          scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* p) {
            std::memcpy(p, &positions_[3 * std::size_t(vertices[i].v)], 3 * sizeof(float));
          }));
      if (builder.with_normal > 0) {
        missing_normals += count - builder.with_normal;
        primitive.attributes["NORMAL"] =
            scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* n) {
              if (vertices[i].vn == no_index) {
                n[0] = n[1] = n[2] = 0;
                return;
              }
              std::memcpy(n, &normals_[3 * std::size_t(vertices[i].vn)], 3 * sizeof(float));
              // glTF requires unit normals; those unit to float precision stay as read.
              const double length =
                  std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
              if (length == 0) {
                ++zero_normals;
              } else if (std::abs(length - 1) > 1e-6) {
                for (int c = 0; c < 3; ++c) n[c] = float(n[c] / length);
              }
            }));
      }
      if (builder.with_texcoord > 0) {
        missing_texcoords += count - builder.with_texcoord;
        primitive.attributes["TEXCOORD_0"] =
            scene_.add_accessor(float_accessor(2, count, [&](std::size_t i, float* t) {
              if (vertices[i].vt == no_index) {
                t[0] = t[1] = 0;
              } else {
                std::memcpy(t, &texcoords_[2 * std::size_t(vertices[i].vt)], 2 * sizeof(float));
              }
            }));
      }
      if (!has_color_.empty() &&
          std::any_of(vertices.begin(), vertices.end(),
                      [&](const Corner& c) { return has_color_[c.v] != 0; })) {
        primitive.attributes["COLOR_0"] =
            scene_.add_accessor(float_accessor(3, count, [&](std::size_t i, float* c) {
              std::memcpy(c, &colors_[3 * std::size_t(vertices[i].v)], 3 * sizeof(float));
              for (int k = 0; k < 3; ++k) {
                colours_out_of_range = colours_out_of_range || !(c[k] >= 0 && c[k] <= 1);
              }
            }));
      }
      primitive.indices = scene_.add_accessor(AccessorData::from_indices(builder.indices));
      mesh.primitives.push_back(std::move(primitive));
      builder = PrimitiveBuilder();  // release its memory early
    }
    if (mesh.primitives.empty()) continue;
    document_.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = group.name;
    node.mesh = int(document_.meshes.size() - 1);
    document_.nodes.push_back(std::move(node));
    gltf_scene.nodes.push_back(int(document_.nodes.size() - 1));
  }
  document_.scenes.push_back(std::move(gltf_scene));
  document_.defaultScene = 0;

  if (missing_texcoords > 0) {
    warn(name_ + ": " + std::to_string(missing_texcoords) +
         " vertices have no texture coordinate while other faces of their material do; set to "
         "(0, 0)");
  }
  if (missing_normals > 0) {
    warn(name_ + ": " + std::to_string(missing_normals) +
         " vertices have no normal while other faces of their material do; set to (0, 0, 0)");
  }
  if (zero_normals > 0) {
    warn(name_ + ": " + std::to_string(zero_normals) + " vertices have a zero-length normal");
  }
  if (colours_out_of_range) warn(name_ + ": vertex colours outside [0, 1] kept as read");
}

}  // namespace

Scene read_obj(const std::filesystem::path& file, const ReadOptions& options) {
  return ObjReader(file, options).read();
}

}  // namespace curvify
