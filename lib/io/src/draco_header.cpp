// Reads the counts a Draco bitstream declares ahead of its data. libdraco allocates its
// tables from these counts before it can tell that the data does not hold that many faces or
// points (a few hundred bytes can declare four billion points), so the reader checks them
// against the memory budget first. The layout is the Draco bitstream specification's
// (versions 1.0 to 2.3): header, optional metadata, then the encoder's first fields.
#include <algorithm>

#include "io_internal.h"

namespace curvify::io {

namespace {

class Cursor {
 public:
  explicit Cursor(std::span<const std::uint8_t> data) : data_(data) {}
  bool u8(std::uint32_t& v) {
    if (at_ >= data_.size()) return false;
    v = data_[at_++];
    return true;
  }
  bool u16(std::uint32_t& v) { return little_endian(2, v); }
  bool u32(std::uint32_t& v) { return little_endian(4, v); }
  // Draco's unsigned varint: 7 bits a byte, least significant first, at most 5 bytes; bits
  // past 32 are dropped, as libdraco's decoder drops them.
  bool varint(std::uint32_t& v) {
    std::uint64_t value = 0;
    for (int k = 0; k < 5; ++k) {
      std::uint32_t byte = 0;
      if (!u8(byte)) return false;
      value |= std::uint64_t(byte & 0x7F) << (7 * k);
      if ((byte & 0x80) == 0) {
        v = std::uint32_t(value);
        return true;
      }
    }
    return false;
  }
  bool skip(std::uint64_t n) {
    if (n > data_.size() - at_) return false;
    at_ += std::size_t(n);
    return true;
  }
  std::size_t remaining() const { return data_.size() - at_; }

 private:
  bool little_endian(int bytes, std::uint32_t& v) {
    if (remaining() < std::size_t(bytes)) return false;
    v = 0;
    for (int k = 0; k < bytes; ++k) v |= std::uint32_t(data_[at_++]) << (8 * k);
    return true;
  }
  std::span<const std::uint8_t> data_;
  std::size_t at_ = 0;
};

// One metadata block: entries (name, varint size, bytes) and nested blocks (name, block).
// Nested blocks are counted, not recursed into: each one consumes input, so the loop ends.
bool skip_metadata(Cursor& in, bool named) {
  std::uint64_t pending = 1;
  while (pending > 0) {
    --pending;
    std::uint32_t length = 0, entries = 0, nested = 0;
    if (named && (!in.u8(length) || !in.skip(length))) return false;
    named = true;  // every block below the first has a name
    if (!in.varint(entries)) return false;
    for (std::uint32_t e = 0; e < entries; ++e) {
      std::uint32_t size = 0;
      if (!in.u8(length) || !in.skip(length) || !in.varint(size) || size == 0 || !in.skip(size))
        return false;
    }
    if (!in.varint(nested) || nested > in.remaining()) return false;
    pending += nested;
  }
  return true;
}

bool skip_geometry_metadata(Cursor& in) {
  std::uint32_t attributes = 0;
  if (!in.varint(attributes)) return false;
  for (std::uint32_t a = 0; a < attributes; ++a) {
    std::uint32_t unique_id = 0;
    if (!in.varint(unique_id) || !skip_metadata(in, false)) return false;
  }
  return skip_metadata(in, false);
}

// A count that is a fixed 32-bit number before `version`, a varint from it on.
bool count(Cursor& in, std::uint32_t stream_version, std::uint32_t version, std::uint32_t& v) {
  return stream_version < version ? in.u32(v) : in.varint(v);
}

constexpr std::uint32_t bitstream(std::uint32_t major, std::uint32_t minor) {
  return major << 8 | minor;
}

}  // namespace

std::optional<DracoCounts> read_draco_counts(std::span<const std::uint8_t> data) {
  static constexpr std::uint8_t kMagic[] = {'D', 'R', 'A', 'C', 'O'};
  if (data.size() < 5 || !std::equal(kMagic, kMagic + 5, data.begin())) return std::nullopt;
  Cursor in(data);
  in.skip(5);
  std::uint32_t major = 0, minor = 0, encoder_type = 0, method = 0, flags = 0;
  if (!in.u8(major) || !in.u8(minor) || !in.u8(encoder_type) || !in.u8(method) || !in.u16(flags))
    return std::nullopt;
  const std::uint32_t version = bitstream(major, minor);
  if (version >= bitstream(1, 3) && (flags & 0x8000) && !skip_geometry_metadata(in))
    return std::nullopt;

  DracoCounts counts;
  std::uint32_t a = 0, b = 0;
  if (encoder_type == 0) {  // point cloud, sequential or kd-tree: an int32 point count
    if (!in.u32(a)) return std::nullopt;
    counts.points = a;
    return counts;
  }
  if (encoder_type != 1) return std::nullopt;
  counts.mesh = true;
  if (method == 0) {  // sequential: faces, points
    if (!count(in, version, bitstream(2, 2), a) || !count(in, version, bitstream(2, 2), b))
      return std::nullopt;
    counts.faces = a;
    counts.points = b;
    return counts;
  }
  if (method != 1) return std::nullopt;
  // Edgebreaker: the traversal type, (new vertices before 2.2), encoded vertices, faces.
  std::uint32_t traversal = 0, new_vertices = 0;
  if (!in.u8(traversal)) return std::nullopt;
  if (version < bitstream(2, 2) && !count(in, version, bitstream(2, 0), new_vertices))
    return std::nullopt;
  if (!count(in, version, bitstream(2, 0), a) || !count(in, version, bitstream(2, 0), b))
    return std::nullopt;
  counts.faces = b;
  counts.points = std::uint64_t(a) + new_vertices;  // seams of other attributes add points later
  return counts;
}

}  // namespace curvify::io
