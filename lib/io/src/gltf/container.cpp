// glTF reading, stage 1: the container and the JSON. A .glb's header and chunk lengths are
// checked against the file's size before anything is read from them; the JSON text (the whole
// .gltf, or the GLB's JSON chunk) is checked for nesting depth and parsed with nlohmann.
#include <algorithm>
#include <cctype>

#include "gltf_reader.h"

namespace curvify::io::gltf {

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;
constexpr int kMaxJsonDepth = 512;  // glTF itself needs 8; extras may nest more

std::uint32_t read_u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}

}  // namespace

void GltfReader::read_container(json& root) {
  file_map_ = MappedFile(file_, options_.max_bytes, what_);
  const std::span<const std::uint8_t> file = file_map_.bytes();
  const std::uint64_t size = file.size();
  if (size == 0) fail("", "file is empty");
  std::string ext = file_.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  std::string_view json_text;
  if (size >= 4 && read_u32(file.data()) == kGlbMagic) {
    glb_ = true;
    if (size < 20)
      fail("GLB", "file is " + std::to_string(size) +
                      " bytes, too short for a GLB header and a chunk (20 bytes)");
    const std::uint32_t version = read_u32(file.data() + 4);
    const std::uint32_t length = read_u32(file.data() + 8);
    if (version != 2)
      fail("GLB", "container version " + std::to_string(version) + " is not supported (only 2)");
    if (length > size)
      fail("GLB", "header declares " + std::to_string(length) + " bytes but the file has " +
                      std::to_string(size) + " (truncated?)");
    if (length < 20)
      fail("GLB", "header declares " + std::to_string(length) + " bytes, too few for a JSON chunk");
    if (length < size)
      warn("GLB: " + std::to_string(size - length) + " bytes after the declared length ignored");
    const std::uint32_t json_length = read_u32(file.data() + 12);
    if (read_u32(file.data() + 16) != kChunkJson)
      fail("GLB", "the first chunk is not a JSON chunk");
    if (std::uint64_t(json_length) > std::uint64_t(length) - 20)
      fail("GLB", "JSON chunk of " + std::to_string(json_length) +
                      " bytes runs past the end of the file (" + std::to_string(length) +
                      " bytes)");
    json_text = {reinterpret_cast<const char*>(file.data()) + 20, json_length};
    while (!json_text.empty() && json_text.back() == '\0')
      json_text.remove_suffix(1);  // NUL padding seen in the wild
    // Further chunks: the first BIN chunk is the buffer, unknown ones are skipped (spec).
    std::uint64_t offset = 20 + std::uint64_t(json_length);
    while (offset + 8 <= length) {
      const std::uint64_t chunk_length = read_u32(file.data() + offset);
      const std::uint32_t type = read_u32(file.data() + offset + 4);
      if (chunk_length > std::uint64_t(length) - offset - 8)
        fail("GLB", "chunk of " + std::to_string(chunk_length) + " bytes at offset " +
                        std::to_string(offset) + " runs past the end of the file (" +
                        std::to_string(length) + " bytes)");
      if (type == kChunkBin && !has_bin_) {
        has_bin_ = true;
        bin_offset_ = offset + 8;
        bin_length_ = chunk_length;
      }
      offset += 8 + chunk_length;
    }
    if (offset < length)
      warn("GLB: " + std::to_string(length - offset) + " stray bytes after the last chunk ignored");
  } else {
    if (ext == ".glb") fail("GLB", "not a GLB file (the first 4 bytes are not 'glTF')");
    json_text = {reinterpret_cast<const char*>(file.data()), file.size()};
  }
  if (json_text.size() >= 3 && json_text.substr(0, 3) == "\xEF\xBB\xBF") {
    warn("JSON starts with a byte order mark; ignored");
    json_text.remove_prefix(3);
  }
  // nlohmann's parser does not recurse, but copying and dumping a JSON value and tinygltf's
  // reading of it do: nesting is bounded so that a small file cannot overflow the stack.
  int depth = 0;
  for (std::size_t i = 0, in_string = 0; i < json_text.size(); ++i) {
    const char c = json_text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = 0;
    } else if (c == '"') {
      in_string = 1;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        fail("", "invalid JSON: nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::exception& e) {
    // parse_error: "[json.exception.parse_error.101] parse error at line 1, column 2: ...";
    // out_of_range.406 for a number beyond double's range ("number overflow parsing '3E4962'").
    std::string why = e.what();
    if (auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    fail("", "invalid JSON: " + io::printable(why, 400));
  }
  if (!root.is_object()) fail("", "JSON root is not an object");
}

}  // namespace curvify::io::gltf
