// The scene model: typed access to accessor data (the consistency checks that readers and writers
// run: scene_checks.cpp).
#include "curvify/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <utility>

#include "scene_internal.h"

namespace curvify {

using scene_detail::load;

namespace {
std::string joined(const ErrorPlace& place, const std::string& detail) {
  std::string text;
  for (const std::string* part : {&place.file, &place.where, &detail})
    if (!part->empty()) text += (text.empty() ? "" : ": ") + *part;
  return text;
}
}  // namespace

Error::Error(ErrorKind kind, ErrorPlace place, std::string detail, Limit limit)
    : std::runtime_error(joined(place, detail)),
      kind_(kind),
      limit_(limit),
      place_(std::move(place)),
      detail_(std::move(detail)) {}

namespace detail {
void check_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "curvify: internal error: CURVIFY_CHECK(%s) failed at %s:%d\n", condition,
               file, line);
  std::abort();
}
}  // namespace detail

int component_count(int accessor_type) {
  switch (accessor_type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

namespace {

template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

// Normalized integers after glTF 2.0, section 3.11 ("Animations", normalized values):
// unsigned c / (2^n - 1), signed max(c / (2^(n-1) - 1), -1).
template <typename T>
double decode_normalized(T v) {
  constexpr double max = double(std::numeric_limits<T>::max());
  return std::max(double(v) / max, -1.0);
}

template <typename T>
T encode_integer(double v, bool normalized) {
  constexpr double lo = double(std::numeric_limits<T>::lowest());
  constexpr double hi = double(std::numeric_limits<T>::max());
  if (std::isnan(v)) return T(0);
  if (normalized) v = std::clamp(v, std::is_signed_v<T> ? -1.0 : 0.0, 1.0) * hi;
  return T(std::clamp(std::round(v), lo, hi));
}

void check_element(const AccessorData& a, std::size_t i, int c) {
  if (i >= a.count || c < 0 || c >= a.components())
    throw Error("AccessorData: element " + std::to_string(i) + " component " + std::to_string(c) +
                " is out of range (count " + std::to_string(a.count) + ", " +
                std::to_string(a.components()) + " components)");
}

}  // namespace

double AccessorData::get(std::size_t i, int c) const {
  check_element(*this, i, c);
  const std::uint8_t* p = bytes.data() + (i * std::size_t(components()) + std::size_t(c)) *
                                             std::size_t(component_size(component_type));
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return load<double>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      auto v = load<std::int8_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      auto v = load<std::uint8_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      auto v = load<std::int16_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      auto v = load<std::uint16_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      auto v = load<std::int32_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      auto v = load<std::uint32_t>(p);
      return normalized ? decode_normalized(v) : v;
    }
    default:
      throw Error("AccessorData: unknown component type " + std::to_string(component_type));
  }
}

void AccessorData::set(std::size_t i, int c, double v) {
  check_element(*this, i, c);
  std::uint8_t* p = bytes.data() + (i * std::size_t(components()) + std::size_t(c)) *
                                       std::size_t(component_size(component_type));
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      store(p, float(v));
      break;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      store(p, v);
      break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      store(p, encode_integer<std::int8_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      store(p, encode_integer<std::uint8_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      store(p, encode_integer<std::int16_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      store(p, encode_integer<std::uint16_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_INT:
      store(p, encode_integer<std::int32_t>(v, normalized));
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      store(p, encode_integer<std::uint32_t>(v, normalized));
      break;
    default:
      throw Error("AccessorData: unknown component type " + std::to_string(component_type));
  }
}

AccessorData AccessorData::from_floats(int type, std::span<const float> values) {
  const int n = component_count(type);
  if (n == 0)
    throw Error("AccessorData::from_floats: unknown accessor type " + std::to_string(type));
  if (values.size() % std::size_t(n) != 0)
    throw Error("AccessorData::from_floats: " + std::to_string(values.size()) +
                " values are not a whole number of " + std::to_string(n) + "-component elements");
  AccessorData a;
  a.component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / std::size_t(n);
  const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
  a.bytes.assign(p, p + values.size_bytes());
  return a;
}

AccessorData AccessorData::from_indices(std::span<const std::uint32_t> indices) {
  AccessorData a;
  a.component_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = indices.size();
  const auto* p = reinterpret_cast<const std::uint8_t*>(indices.data());
  a.bytes.assign(p, p + indices.size_bytes());
  return a;
}

std::vector<double> AccessorData::to_doubles() const {
  const int n = components();
  std::vector<double> out(count * std::size_t(n));
  if (component_type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    // The common case without a per-component switch.
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = load<float>(bytes.data() + 4 * k);
    return out;
  }
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < n; ++c) out[i * std::size_t(n) + std::size_t(c)] = get(i, c);
  return out;
}

std::vector<std::uint32_t> AccessorData::to_indices() const {
  if (type != TINYGLTF_TYPE_SCALAR || normalized)
    throw Error("AccessorData::to_indices: data is not unnormalized SCALAR integers");
  std::vector<std::uint32_t> out(count);
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      for (std::size_t i = 0; i < count; ++i) out[i] = bytes[i];
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      for (std::size_t i = 0; i < count; ++i) out[i] = load<std::uint16_t>(bytes.data() + 2 * i);
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      if (count > 0) std::memcpy(out.data(), bytes.data(), count * 4);
      break;
    default:
      throw Error("AccessorData::to_indices: component type " + std::to_string(component_type) +
                  " is not an unsigned integer type");
  }
  return out;
}

int Scene::add_accessor(AccessorData values, const std::string& name) {
  tinygltf::Accessor a;
  a.bufferView = -1;
  a.byteOffset = 0;
  a.componentType = values.component_type;
  a.type = values.type;
  a.normalized = values.normalized;
  a.count = values.count;
  a.name = name;
  document.accessors.push_back(std::move(a));
  data.push_back(std::move(values));
  return int(document.accessors.size() - 1);
}

const AccessorData& Scene::accessor(int index) const {
  if (index < 0 || std::size_t(index) >= data.size())
    throw Error("accessor index " + std::to_string(index) + " is out of range (" +
                std::to_string(data.size()) + " accessors)");
  return data[std::size_t(index)];
}

AccessorData& Scene::accessor(int index) {
  return const_cast<AccessorData&>(std::as_const(*this).accessor(index));
}

std::vector<std::uint32_t> triangle_list(int mode, const std::vector<std::uint32_t>& v) {
  if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) return v;
  const std::size_t n = v.size() >= 3 ? v.size() - 2 : 0;
  std::vector<std::uint32_t> tris;
  tris.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      tris.insert(tris.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    else
      tris.insert(tris.end(), {v[i + 1], v[i + 2], v[0]});
  }
  return tris;
}

}  // namespace curvify
