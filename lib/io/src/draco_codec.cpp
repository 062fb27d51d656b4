// KHR_draco_mesh_compression: decoding on read (our own, not tinygltf's, so that every
// index is checked before it is used) and optional encoding on write with Draco's encoder.
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io_internal.h"

namespace curvify::io {

namespace {

std::string status_text(const draco::Status& s) {
  return s.error_msg_string();
}

template <typename T>
bool convert_points(const draco::PointAttribute& att, std::size_t points, int components,
                    std::uint8_t* out) {
  T values[16];
  for (std::size_t i = 0; i < points; ++i) {
    const auto index = att.mapped_index(draco::PointIndex(draco::PointIndex::ValueType(i)));
    if (!att.ConvertValue<T>(index, std::int8_t(components), values)) return false;
    std::memcpy(out + i * sizeof(T) * std::size_t(components), values,
                sizeof(T) * std::size_t(components));
  }
  return true;
}

bool convert_attribute(const draco::PointAttribute& att, std::size_t points, AccessorData& d) {
  d.count = points;
  d.bytes.resize(points * d.element_size());
  const int n = d.components();
  std::uint8_t* out = d.bytes.data();
  switch (d.component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return convert_points<float>(att, points, n, out);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return convert_points<std::int8_t>(att, points, n, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return convert_points<std::uint8_t>(att, points, n, out);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return convert_points<std::int16_t>(att, points, n, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return convert_points<std::uint16_t>(att, points, n, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return convert_points<std::uint32_t>(att, points, n, out);
    default:
      return false;
  }
}

void put_index(AccessorData& d, std::size_t i, std::uint32_t v) {
  switch (d.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      d.bytes[i] = std::uint8_t(v);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const auto s = std::uint16_t(v);
      std::memcpy(d.bytes.data() + 2 * i, &s, 2);
      break;
    }
    default:
      std::memcpy(d.bytes.data() + 4 * i, &v, 4);
      break;
  }
}

std::uint64_t max_for(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 0xFF;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 0xFFFF;
    default:
      return 0xFFFFFFFFu;
  }
}

// Reads the faces of a decoded mesh (or 0..n-1 for a point cloud) into index data.
void fill_indices(const draco::PointCloud& pc, const draco::Mesh* mesh, AccessorData& d) {
  if (mesh == nullptr) {
    d.count = pc.num_points();
    d.bytes.resize(d.count * d.element_size());
    for (std::size_t i = 0; i < d.count; ++i) put_index(d, i, std::uint32_t(i));
    return;
  }
  d.count = std::size_t(mesh->num_faces()) * 3;
  d.bytes.resize(d.count * d.element_size());
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
    const auto& face = mesh->face(f);
    for (int k = 0; k < 3; ++k)
      put_index(d, std::size_t(f.value()) * 3 + std::size_t(k), face[k].value());
  }
}

// libdraco allocates from the counts in the header before it reads the data, so counts far
// beyond what the data holds would exhaust memory inside the decoder. Refuses them first, by
// an estimate of the decoder's peak: per face its corner table, face list and our index copy;
// per point, for each attribute the glTF primitive names, the decoder's integer values, its
// attribute buffer and our converted copy.
void check_declared_counts(const Scene& scene, const tinygltf::Primitive& primitive,
                           const tinygltf::Value& attributes,
                           std::span<const std::uint8_t> compressed, const ReadOptions& options,
                           std::uint64_t decoded_bytes, const std::string& where) {
  constexpr std::uint64_t kBytesPerFace = 96, kBytesPerPointComponent = 16, kBytesPerPoint = 8;
  const auto counts = read_draco_counts(compressed);
  if (!counts) return;  // libdraco refuses what we cannot read
  std::uint64_t per_point = kBytesPerPoint;
  for (const auto& name : attributes.Keys()) {
    auto it = primitive.attributes.find(name);
    if (it == primitive.attributes.end()) continue;  // reported after decoding
    per_point +=
        kBytesPerPointComponent *
        std::uint64_t(component_count(scene.document.accessors[std::size_t(it->second)].type));
  }
  std::uint64_t faces_bytes = 0, total = 0;
  if (!mul_add(counts->faces, kBytesPerFace, decoded_bytes, faces_bytes) ||
      !mul_add(counts->points, per_point, faces_bytes, total) || total > options.max_bytes)
    throw Error(ErrorKind::budget, {"", where},
                "the Draco data declares " + std::to_string(counts->faces) + " faces and " +
                    std::to_string(counts->points) +
                    " points; decoding them would exceed the limit of " +
                    std::to_string(options.max_bytes) + " bytes",
                Limit::bytes);
}

}  // namespace

void decode_draco_primitive(Scene& scene, tinygltf::Primitive& primitive,
                            std::span<const std::uint8_t> compressed, const ReadOptions& options,
                            std::uint64_t& decoded_bytes, const std::string& where) {
  const std::string ext_where = where + ": KHR_draco_mesh_compression";
  const tinygltf::Value& ext = primitive.extensions.at("KHR_draco_mesh_compression");
  const tinygltf::Value& attributes = ext.Get("attributes");
  if (!attributes.IsObject()) throw Error(ext_where + ": 'attributes' is not an object");

  check_declared_counts(scene, primitive, attributes, compressed, options, decoded_bytes,
                        ext_where);

  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(compressed.data()), compressed.size());
  auto geometry = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!geometry.ok())
    throw Error(ext_where + ": not Draco data (" + status_text(geometry.status()) + ")");
  draco::Decoder decoder;
  std::unique_ptr<draco::PointCloud> pc;
  const draco::Mesh* mesh = nullptr;
  if (geometry.value() == draco::TRIANGULAR_MESH) {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok())
      throw Error(ext_where + ": Draco decoding failed: " + status_text(decoded.status()));
    mesh = decoded.value().get();
    pc = std::move(decoded).value();
  } else if (geometry.value() == draco::POINT_CLOUD) {
    auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
    if (!decoded.ok())
      throw Error(ext_where + ": Draco decoding failed: " + status_text(decoded.status()));
    pc = std::move(decoded).value();
  } else {
    throw Error(ext_where + ": unsupported Draco geometry type");
  }
  const std::size_t points = pc->num_points();
  auto& doc = scene.document;

  for (const auto& name : attributes.Keys()) {
    const tinygltf::Value& id = attributes.Get(name);
    if (!id.IsInt() || id.Get<int>() < 0)
      throw Error(ext_where + ": attributes." + name + " is not a Draco attribute id");
    auto it = primitive.attributes.find(name);
    if (it == primitive.attributes.end())
      throw Error(ext_where + ": attribute " + name +
                  " is compressed but not in the primitive's attributes");
    const auto a = std::size_t(it->second);  // in range: check_document ran
    auto& accessor = doc.accessors[a];
    const draco::PointAttribute* att = pc->GetAttributeByUniqueId(std::uint32_t(id.Get<int>()));
    if (att == nullptr)
      throw Error(ext_where + ": attribute " + name + ": Draco data has no attribute with id " +
                  std::to_string(id.Get<int>()));
    const int components = component_count(accessor.type);
    if (att->num_components() != components)
      throw Error(ext_where + ": attribute " + name + " has " +
                  std::to_string(att->num_components()) + " components in the Draco data but " +
                  std::to_string(components) + " in " + index_name("accessors", a));
    AccessorData d;
    d.component_type = accessor.componentType;
    d.type = accessor.type;
    d.normalized = accessor.normalized;
    std::uint64_t bytes = 0;
    if (!mul_add(points, d.element_size(), decoded_bytes, bytes) || bytes > options.max_bytes)
      throw Error(
          ErrorKind::budget, {"", ext_where},
          "decoded data exceeds the limit of " + std::to_string(options.max_bytes) + " bytes",
          Limit::bytes);
    decoded_bytes = bytes;
    if (!convert_attribute(*att, points, d))
      throw Error(ext_where + ": attribute " + name +
                  " cannot be converted to the component type of " + index_name("accessors", a));
    if (accessor.count != points && options.warn)
      options.warn(ext_where + ": " + index_name("accessors", a) + " declares " +
                   std::to_string(accessor.count) + " elements, Draco decoded " +
                   std::to_string(points));
    accessor.count = points;
    scene.data[a] = std::move(d);
  }

  const std::size_t index_count = mesh ? std::size_t(mesh->num_faces()) * 3 : points;
  if (mesh != nullptr || primitive.indices >= 0) {
    AccessorData d;
    d.type = TINYGLTF_TYPE_SCALAR;
    d.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (primitive.indices >= 0) {
      const int declared = doc.accessors[std::size_t(primitive.indices)].componentType;
      if (declared == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
          declared == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
        d.component_type = declared;
      if (points > 0 && std::uint64_t(points - 1) > max_for(d.component_type))
        d.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    std::uint64_t bytes = 0;
    if (!mul_add(index_count, d.element_size(), decoded_bytes, bytes) || bytes > options.max_bytes)
      throw Error(
          ErrorKind::budget, {"", ext_where},
          "decoded data exceeds the limit of " + std::to_string(options.max_bytes) + " bytes",
          Limit::bytes);
    decoded_bytes = bytes;
    fill_indices(*pc, mesh, d);
    if (primitive.indices >= 0) {
      auto& accessor = doc.accessors[std::size_t(primitive.indices)];
      accessor.componentType = d.component_type;
      accessor.type = TINYGLTF_TYPE_SCALAR;
      accessor.normalized = false;
      accessor.count = d.count;
      scene.data[std::size_t(primitive.indices)] = std::move(d);
    } else {
      primitive.indices = scene.add_accessor(std::move(d));
    }
  }
  primitive.extensions.erase("KHR_draco_mesh_compression");
}

namespace {

draco::GeometryAttribute::Type draco_type(const std::string& name) {
  if (name == "POSITION") return draco::GeometryAttribute::POSITION;
  if (name == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (name.rfind("TEXCOORD_", 0) == 0) return draco::GeometryAttribute::TEX_COORD;
  if (name.rfind("COLOR_", 0) == 0) return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;
}

bool draco_data_type(int component_type, draco::DataType& out) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      out = draco::DT_FLOAT32;
      return true;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      out = draco::DT_INT8;
      return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      out = draco::DT_UINT8;
      return true;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      out = draco::DT_INT16;
      return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      out = draco::DT_UINT16;
      return true;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      out = draco::DT_UINT32;
      return true;
    default:
      return false;
  }
}

int configured_bits(draco::GeometryAttribute::Type type, const DracoOptions& o) {
  switch (type) {
    case draco::GeometryAttribute::POSITION:
      return o.position_bits;
    case draco::GeometryAttribute::NORMAL:
      return o.normal_bits;
    case draco::GeometryAttribute::TEX_COORD:
      return o.texcoord_bits;
    case draco::GeometryAttribute::COLOR:
      return o.color_bits;
    default:
      return o.generic_bits;
  }
}

// DracoOptions::kAutoBits for float data. Draco quantizes every component on one grid over the
// attribute's largest component range r with 2^b - 1 steps (the largest error is half a step),
// and normals on the octahedron [-1, 1]^2 (an angle of about 2.5 / 2^b at most); b is the
// fewest bits that keep that error within precision times the largest magnitude m:
// r / (2 (2^b - 1)) <= precision m.
int auto_bits(const AccessorData& d, bool normal, double precision) {
  const int n = d.components();
  double lo[4], hi[4], magnitude = 0;
  for (int c = 0; c < n; ++c) lo[c] = INFINITY, hi[c] = -INFINITY;
  for (std::size_t i = 0; i < d.count; ++i)
    for (int c = 0; c < n; ++c) {
      const double v = d.get(i, c);
      lo[c] = std::min(lo[c], v), hi[c] = std::max(hi[c], v);
      magnitude = std::max(magnitude, std::abs(v));
    }
  double range = 0;
  for (int c = 0; c < n; ++c) range = std::max(range, hi[c] - lo[c]);
  const double steps =
      normal ? 2.5 / precision : range / (2 * precision * std::max(magnitude, 1e-30)) + 1;
  const int bits = int(std::ceil(std::log2(std::max(steps, 2.0))));
  return std::clamp(bits, 8, 30);
}

}  // namespace

bool encode_draco_primitive(std::span<const DracoAttributeInput> attributes,
                            std::span<const std::uint32_t> indices, const DracoOptions& options,
                            DracoEncoded& out, const WriteOptions& write_options,
                            const std::string& where) {
  auto skip = [&](const std::string& why) {
    if (write_options.warn) write_options.warn(where + ": not Draco-compressed: " + why);
    return false;
  };
  if (attributes.empty()) return skip("no attributes");
  if (indices.empty() || indices.size() % 3 != 0) return skip("no whole triangles");
  const std::size_t points = attributes[0].data->count;
  if (points == 0 || points > std::size_t(std::numeric_limits<std::int32_t>::max()))
    return skip("vertex count out of Draco's range");

  draco::Mesh mesh;
  mesh.set_num_points(draco::PointIndex::ValueType(points));
  mesh.SetNumFaces(indices.size() / 3);
  for (std::size_t f = 0; f < indices.size() / 3; ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(indices[3 * f + std::size_t(k)]);
    mesh.SetFace(draco::FaceIndex(draco::FaceIndex::ValueType(f)), face);
  }
  std::vector<int> ids;
  for (const auto& input : attributes) {
    const AccessorData& d = *input.data;
    draco::DataType dt;
    if (!draco_data_type(d.component_type, dt))
      return skip("attribute " + input.name + " has an unsupported component type");
    if (d.components() > 4) return skip("attribute " + input.name + " is a matrix");
    if (d.count != points) return skip("attribute " + input.name + " has a different count");
    if (d.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
      // Draco's quantization takes max - min as a float: NaN, infinities or a span beyond
      // float's range crash its entropy coder (libdraco 1.5), so such data stays plain.
      float lo = std::numeric_limits<float>::max(), hi = -lo;
      for (std::size_t k = 0; k < d.bytes.size() / 4; ++k) {
        float v;
        std::memcpy(&v, d.bytes.data() + 4 * k, 4);
        if (!std::isfinite(v))
          return skip("attribute " + input.name + " has values that are not finite");
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      if (!std::isfinite(hi - lo))
        return skip("attribute " + input.name + " spans more than float's range");
    }
    draco::GeometryAttribute ga;
    ga.Init(draco_type(input.name), nullptr, std::uint8_t(d.components()), dt, d.normalized,
            std::int64_t(d.element_size()), 0);
    const int id = mesh.AddAttribute(ga, true, draco::PointIndex::ValueType(points));
    if (id < 0) return skip("Draco refused attribute " + input.name);
    draco::PointAttribute* pa = mesh.attribute(id);
    pa->buffer()->Write(0, d.bytes.data(), d.bytes.size());
    ids.push_back(id);
  }

  draco::ExpertEncoder encoder(mesh);
  const int speed = std::clamp(options.speed, 0, 10);
  encoder.SetSpeedOptions(speed, speed);
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    const AccessorData& d = *attributes[k].data;
    if (d.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;  // integers stay lossless
    const draco::GeometryAttribute::Type type = draco_type(attributes[k].name);
    int bits = configured_bits(type, options);
    if (bits == DracoOptions::kAutoBits)
      bits = auto_bits(d, type == draco::GeometryAttribute::NORMAL, options.precision);
    if (bits > 0) encoder.SetAttributeQuantization(ids[k], std::min(bits, 30));
  }
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok()) return skip("Draco encoder: " + status_text(status));

  // Decode what we wrote: Draco may reorder and split vertices, and the accessors must
  // describe what a decoder gets back (count, min/max).
  draco::DecoderBuffer in;
  in.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok())
    return skip("Draco cannot decode its own output: " + status_text(decoded.status()));
  const draco::Mesh& back = *decoded.value();
  out.bytes.assign(reinterpret_cast<const std::uint8_t*>(buffer.data()),
                   reinterpret_cast<const std::uint8_t*>(buffer.data()) + buffer.size());
  out.attribute_ids.clear();
  out.decoded.clear();
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    const int unique_id = int(mesh.attribute(ids[k])->unique_id());
    const draco::PointAttribute* att = back.GetAttributeByUniqueId(std::uint32_t(unique_id));
    if (att == nullptr) return skip("decoded Draco data lacks attribute " + attributes[k].name);
    AccessorData d;
    d.component_type = attributes[k].data->component_type;
    d.type = attributes[k].data->type;
    d.normalized = attributes[k].data->normalized;
    if (!convert_attribute(*att, back.num_points(), d))
      return skip("cannot convert decoded " + attributes[k].name);
    out.attribute_ids.push_back(unique_id);
    out.decoded.push_back(std::move(d));
  }
  out.decoded_index_count = std::size_t(back.num_faces()) * 3;
  out.decoded_min_index = std::numeric_limits<std::uint32_t>::max();
  out.decoded_max_index = 0;
  for (draco::FaceIndex f(0); f < back.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      out.decoded_min_index = std::min(out.decoded_min_index, back.face(f)[k].value());
      out.decoded_max_index = std::max(out.decoded_max_index, back.face(f)[k].value());
    }
  if (out.decoded_index_count == 0) return skip("Draco decoded no triangles");
  return true;
}

}  // namespace curvify::io
