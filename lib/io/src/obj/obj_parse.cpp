// OBJ statements: the reader's entry point (read_obj), the one pass over the mapped text
// (continued lines, keywords, numbers, corner indices) and the primitives the faces, lines and
// points go to, with their vertices deduplicated on the (v, vt, vn) triple. The mapping to
// glTF is described in obj_reader.h.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io_internal.h"
#include "obj_reader.h"

namespace curvify {
namespace io::obj {

Scene ObjReader::read() {
  {
    // Mapped rather than read: no copy, no zero-filled buffer (for a 200 MB file those cost
    // more than parsing it).
    const MappedFile text(file_, options_.max_bytes, name_, MappedFile::Access::sequential);
    reserve(text.text());
    parse(text.text());
  }
  warn_notes();
  load_materials();
  build_scene();
  make_strings_utf8();
  return std::move(scene_);
}

// Statement-level warnings, once per kind, in order of their first line.
void ObjReader::warn_notes() const {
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

namespace {

// Resolves an OBJ index (1-based, or negative: relative to the end) against `count`.
inline bool resolve_index(std::int64_t index, std::size_t count, std::uint32_t& out) {
  std::int64_t resolved = index > 0 ? index - 1 : std::int64_t(count) + index;
  if (index == 0 || resolved < 0 || resolved >= std::int64_t(count)) return false;
  out = std::uint32_t(resolved);
  return true;
}

}  // namespace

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
    fail_over_budget("decoded geometry exceeds the limit of " + std::to_string(options_.max_bytes) +
                     " bytes");
  }
}

void ObjReader::add_face() {
  const std::size_t n = corners_.size();
  if (n < 3) {
    note("face with fewer than 3 vertices ignored");
    return;
  }
  if (n > max_polygon_corners_) {
    fail_over_budget("face with " + std::to_string(n) + " vertices exceeds the limit of " +
                     std::to_string(max_polygon_corners_) + " (from the " +
                     std::to_string(options_.max_bytes) + "-byte limit)");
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

}  // namespace io::obj

Scene read_obj(const std::filesystem::path& file, const ReadOptions& options) {
  return io::obj::ObjReader(file, options).read();
}

}  // namespace curvify
