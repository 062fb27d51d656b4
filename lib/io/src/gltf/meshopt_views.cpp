// glTF reading, stage 2 (after the buffers are matched with their bytes): buffer views
// compressed with EXT_meshopt_compression or KHR_meshopt_compression are decoded with
// libmeshoptimizer, each into a buffer of its own that the view then names, so that every
// later stage reads them like any other view. Fallback buffers (buffers[].extensions.*.
// fallback) are never read: a loader that knows the extension uses the compressed data.
//
// Hostile input: every property is checked before use; the decoded size (count x byteStride)
// must equal the view's byteLength and is charged to the memory budget before anything is
// allocated; libmeshoptimizer's decoders never read or write outside the spans they are given
// (and may return garbage for garbage, which the accessor and index checks of stage 4 see).
#include <meshoptimizer.h>

#include "gltf_reader.h"

namespace curvify::io::gltf {

namespace {

const char* const kMeshoptExtensions[] = {"EXT_meshopt_compression", "KHR_meshopt_compression"};

// The meshopt extension object of a buffer or bufferView (nullptr when it has none) and its name.
const json* meshopt_extension(const json& object, std::string& name) {
  if (!object.is_object() || !object.contains("extensions") || !object["extensions"].is_object())
    return nullptr;
  const json* found = nullptr;
  for (const char* ext : kMeshoptExtensions)
    if (object["extensions"].contains(ext)) {
      if (found) {
        name = "both EXT_meshopt_compression and KHR_meshopt_compression";
        return found;
      }
      found = &object["extensions"][ext];
      name = ext;
    }
  return found;
}

}  // namespace

bool GltfReader::is_meshopt_fallback(const json& buffer) const {
  std::string name;
  const json* ext = meshopt_extension(buffer, name);
  return ext && ext->is_object() && ext->value("fallback", false) == true;
}

void GltfReader::decode_meshopt_views(json& root) {
  if (!root.contains("bufferViews")) return;
  json& views = root["bufferViews"];
  for (std::size_t i = 0; i < views.size(); ++i) {
    json& view = views[i];
    const auto where = index_name("bufferViews", i);
    std::string name;
    const json* ext = meshopt_extension(view, name);
    const auto buffer = view["buffer"].get<std::size_t>();
    if (!ext) {
      if (fallback_buffers_.count(buffer))
        fail(where, "is not compressed but reads " + index_name("buffers", buffer) +
                        ", a meshopt fallback buffer (which holds no data)");
      continue;
    }
    if (name.rfind("both", 0) == 0) fail(where, "has " + name);
    std::vector<std::uint8_t> decoded = decode_meshopt_view(view, *ext, where + "." + name);
    // The decoded bytes become a buffer of their own, and the view reads all of it.
    owned_.push_back(std::move(decoded));
    buffers_.push_back(owned_.back());
    root["buffers"].push_back({{"byteLength", owned_.back().size()}});
    view["buffer"] = buffers_.size() - 1;
    view["byteOffset"] = 0;
    view["extensions"].erase(name);
    if (view["extensions"].empty()) view.erase("extensions");
  }
}

std::vector<std::uint8_t> GltfReader::decode_meshopt_view(const json& view, const json& ext,
                                                          const std::string& where) {
  if (!ext.is_object()) fail(where, "is not a JSON object");
  check_index(ext, "buffer", where, true);
  check_size(ext, "byteOffset", where, false);
  check_size(ext, "byteLength", where, true);
  check_size(ext, "byteStride", where, true);
  check_size(ext, "count", where, true);
  const auto buffer = ext["buffer"].get<std::uint64_t>();
  const std::uint64_t offset = ext.value("byteOffset", std::uint64_t(0));
  const auto length = ext["byteLength"].get<std::uint64_t>();
  const auto stride = ext["byteStride"].get<std::uint64_t>();
  const auto count = ext["count"].get<std::uint64_t>();
  if (buffer >= buffers_.size())
    fail(where + ".buffer", "refers to buffers[" + std::to_string(buffer) + "] but there are " +
                                std::to_string(buffers_.size()) + " buffers");
  if (fallback_buffers_.count(std::size_t(buffer)))
    fail(where + ".buffer", "refers to " + index_name("buffers", buffer) +
                                ", a fallback buffer (the compressed data must lie elsewhere)");
  const std::uint64_t size = buffers_[std::size_t(buffer)].size();
  if (offset > size || length > size - offset)
    fail(where, "byteOffset " + std::to_string(offset) + " + byteLength " + std::to_string(length) +
                    " reads past " + index_name("buffers", buffer) + " (" + std::to_string(size) +
                    " bytes)");
  auto text = [&](const char* key, const char* otherwise) {
    return ext.contains(key) && ext[key].is_string() ? ext[key].get<std::string>()
                                                     : std::string(otherwise);
  };
  const std::string mode = text("mode", "");
  const std::string filter = text("filter", "NONE");
  if (mode == "ATTRIBUTES") {
    if (stride == 0 || stride > 256 || stride % 4 != 0)
      fail(where, "byteStride " + std::to_string(stride) +
                      " is not a multiple of 4 in 4..256 (mode ATTRIBUTES)");
  } else if (mode == "TRIANGLES" || mode == "INDICES") {
    if (stride != 2 && stride != 4)
      fail(where, "byteStride " + std::to_string(stride) + " is not 2 or 4 (mode " + mode + ")");
    if (mode == "TRIANGLES" && count % 3 != 0)
      fail(where, "count " + std::to_string(count) + " is not a multiple of 3 (mode TRIANGLES)");
  } else {
    fail(where + ".mode", "'" + io::printable(mode) + "' is not ATTRIBUTES, TRIANGLES or INDICES");
  }
  check_meshopt_filter(filter, mode, stride, where);
  std::uint64_t decoded_size = 0;
  if (count == 0 || !mul_add(count, stride, 0, decoded_size) ||
      decoded_size != view["byteLength"].get<std::uint64_t>())
    fail(where, "count " + std::to_string(count) + " x byteStride " + std::to_string(stride) +
                    " is not the bufferView's byteLength " +
                    std::to_string(view["byteLength"].get<std::uint64_t>()));
  charge_decoded(count, stride, where);

  const std::uint8_t* data = buffers_[std::size_t(buffer)].data() + offset;
  // libmeshoptimizer 0.18 decodes version 0 of the vertex codec; KHR_meshopt_compression
  // allows version 1 as well (first byte 0xa1), which needs 0.23 or later.
  if (mode == "ATTRIBUTES" && length > 0 && (data[0] & 0xF0) == 0xA0 && (data[0] & 0x0F) > 0)
    fail(where, "vertex codec version " + std::to_string(data[0] & 0x0F) +
                    " is not supported (libmeshoptimizer " +
                    std::to_string(MESHOPTIMIZER_VERSION / 1000) + "." +
                    std::to_string(MESHOPTIMIZER_VERSION / 10 % 100) + " decodes version 0)");
  std::vector<std::uint8_t> out(static_cast<std::size_t>(decoded_size));
  int rc = 0;
  if (mode == "ATTRIBUTES")
    rc = meshopt_decodeVertexBuffer(out.data(), count, stride, data, length);
  else if (mode == "TRIANGLES")
    rc = meshopt_decodeIndexBuffer(out.data(), count, stride, data, length);
  else
    rc = meshopt_decodeIndexSequence(out.data(), count, stride, data, length);
  if (rc != 0)
    fail(where,
         "the compressed data does not decode (libmeshoptimizer error " + std::to_string(rc) + ")");
  if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
  if (filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), count, stride);
  if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), count, stride);
  return out;
}

void GltfReader::check_meshopt_filter(const std::string& filter, const std::string& mode,
                                      std::uint64_t stride, const std::string& where) const {
  if (filter == "NONE") return;
  if (mode != "ATTRIBUTES")
    fail(where + ".filter", filter + " needs mode ATTRIBUTES (mode is " + mode + ")");
  if (filter == "OCTAHEDRAL") {
    if (stride != 4 && stride != 8)
      fail(where, "byteStride " + std::to_string(stride) + " is not 4 or 8 (filter OCTAHEDRAL)");
  } else if (filter == "QUATERNION") {
    if (stride != 8)
      fail(where, "byteStride " + std::to_string(stride) + " is not 8 (filter QUATERNION)");
  } else if (filter != "EXPONENTIAL") {
    fail(where + ".filter", "'" + io::printable(filter) +
                                "' is not supported (NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL)");
  }
}

}  // namespace curvify::io::gltf
