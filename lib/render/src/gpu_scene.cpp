// Uploading a scene: vertex arrays of the curved attributes, materials, textures and samplers.
#include "gpu_scene.h"

#include "curvify/curved_space.h"
#include "shaders.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

namespace curvify {

namespace {

// The accessor's elements as `components` floats each: missing components are filled from
// (0, 0, 0, 1), so a VEC3 colour gets alpha 1; normalized integers map to [0, 1] or [-1, 1].
std::vector<float> floats(const AccessorData& a, int components) {
  std::vector<float> out(a.count * std::size_t(components));
  const int have = a.components();
  if (a.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT && have == components) {
    std::memcpy(out.data(), a.bytes.data(), out.size() * sizeof(float));
    return out;
  }
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < components; ++c)
      out[i * std::size_t(components) + std::size_t(c)] =
          c < have ? float(a.get(i, c)) : (c == 3 ? 1.0f : 0.0f);
  return out;
}

GLenum gl_mode(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return GL_POINTS;
    case TINYGLTF_MODE_LINE:
      return GL_LINES;
    case TINYGLTF_MODE_LINE_LOOP:
      return GL_LINE_LOOP;
    case TINYGLTF_MODE_LINE_STRIP:
      return GL_LINE_STRIP;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return GL_TRIANGLE_STRIP;
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return GL_TRIANGLE_FAN;
    default:
      return GL_TRIANGLES;
  }
}

std::size_t triangles_of(GLenum mode, std::size_t n) {
  if (mode == GL_TRIANGLES) return n / 3;
  if (mode == GL_TRIANGLE_STRIP || mode == GL_TRIANGLE_FAN) return n >= 3 ? n - 2 : 0;
  return 0;
}

// The image file's extension, from the MIME type or the first bytes.
std::string image_extension(const tinygltf::Image& image) {
  if (image.mimeType == "image/png") return "png";
  if (image.mimeType == "image/jpeg") return "jpg";
  if (image.mimeType == "image/webp") return "webp";
  const auto& b = image.image;
  if (b.size() >= 4 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "jpg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 &&
      std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return "webp";
  return {};
}

struct Pixels {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

// Decodes the image's bytes into RGBA8: from memory where the format's reader takes an
// IOProxy (PNG, JPEG in OpenImageIO 2.4), else through a temporary file.
std::optional<Pixels> decode(const tinygltf::Image& image, std::string& why) {
  const std::string ext = image_extension(image);
  if (ext.empty()) {
    why =
        "unknown image format (" + (image.mimeType.empty() ? "no MIME type" : image.mimeType) + ")";
    return std::nullopt;
  }
  const std::string name = "image." + ext;
  OIIO::Filesystem::IOMemReader memory(image.image.data(), image.image.size());
  auto input = OIIO::ImageInput::open(name, nullptr, &memory);
  std::filesystem::path temporary;
  if (!input) {
    std::random_device random;
    temporary = std::filesystem::temp_directory_path() /
                ("curvify-image-" + std::to_string(random()) + "." + ext);
    std::ofstream(temporary, std::ios::binary)
        .write(reinterpret_cast<const char*>(image.image.data()),
               std::streamsize(image.image.size()));
    input = OIIO::ImageInput::open(temporary.string());
  }
  auto cleanup = [&] {
    std::error_code ignored;
    if (!temporary.empty()) std::filesystem::remove(temporary, ignored);
  };
  if (!input) {
    why = OIIO::geterror();
    cleanup();
    return std::nullopt;
  }
  const OIIO::ImageSpec& spec = input->spec();
  const int channels = spec.nchannels;
  std::vector<unsigned char> raw(std::size_t(spec.width) * std::size_t(spec.height) *
                                 std::size_t(channels));
  const bool ok = input->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, raw.data());
  if (!ok) why = input->geterror();
  input->close();
  cleanup();
  if (!ok || channels < 1) return std::nullopt;
  Pixels px;
  px.width = spec.width;
  px.height = spec.height;
  px.rgba.resize(std::size_t(spec.width) * std::size_t(spec.height) * 4);
  for (std::size_t i = 0, n = std::size_t(spec.width) * std::size_t(spec.height); i < n; ++i) {
    const unsigned char* s = &raw[i * std::size_t(channels)];
    unsigned char* d = &px.rgba[i * 4];
    if (channels >= 3) {
      d[0] = s[0], d[1] = s[1], d[2] = s[2], d[3] = channels >= 4 ? s[3] : 255;
    } else {  // grey, grey + alpha
      d[0] = d[1] = d[2] = s[0], d[3] = channels == 2 ? s[1] : 255;
    }
  }
  return px;
}

}  // namespace

TextureTransform texture_transform(const tinygltf::Value& extension) {
  TextureTransform out;
  auto number = [](const tinygltf::Value& v, double fallback) {
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
  };
  double offset[2] = {0, 0}, scale[2] = {1, 1}, rotation = 0;
  if (extension.Has("offset") && extension.Get("offset").IsArray())
    for (int i = 0; i < 2 && i < int(extension.Get("offset").ArrayLen()); ++i)
      offset[i] = number(extension.Get("offset").Get(i), 0);
  if (extension.Has("scale") && extension.Get("scale").IsArray())
    for (int i = 0; i < 2 && i < int(extension.Get("scale").ArrayLen()); ++i)
      scale[i] = number(extension.Get("scale").Get(i), 1);
  if (extension.Has("rotation")) rotation = number(extension.Get("rotation"), 0);
  if (extension.Has("texCoord") && extension.Get("texCoord").IsInt())
    out.tex_coord = extension.Get("texCoord").GetNumberAsInt();
  // uv' = T(offset) R(rotation) S(scale) uv, with R turning the UVs counter-clockwise in the
  // image's (u right, v down) frame: u' = c u + s v, v' = -s u + c v (the spec's example: offset
  // (0, 1), rotation pi/2, scale 0.5 samples the lower left quadrant).
  const double c = std::cos(rotation), s = std::sin(rotation);
  out.matrix = {float(c * scale[0]), float(-s * scale[0]), 0,
                float(s * scale[1]), float(c * scale[1]),  0,
                float(offset[0]),    float(offset[1]),     1};
  return out;
}

namespace {

GLint gl_wrap(int wrap) {
  if (wrap == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return GL_CLAMP_TO_EDGE;
  if (wrap == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return GL_MIRRORED_REPEAT;
  return GL_REPEAT;
}

GLuint make_sampler(const tinygltf::Sampler* s) {
  GLuint id = 0;
  glGenSamplers(1, &id);
  const int min = s ? s->minFilter : -1, mag = s ? s->magFilter : -1;
  glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, min >= 0 ? min : GL_LINEAR_MIPMAP_LINEAR);
  glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, mag >= 0 ? mag : GL_LINEAR);
  glSamplerParameteri(id, GL_TEXTURE_WRAP_S, gl_wrap(s ? s->wrapS : TINYGLTF_TEXTURE_WRAP_REPEAT));
  glSamplerParameteri(id, GL_TEXTURE_WRAP_T, gl_wrap(s ? s->wrapT : TINYGLTF_TEXTURE_WRAP_REPEAT));
  return id;
}

// The image a texture is drawn from: its core source, else the source of EXT_texture_webp
// (OpenImageIO may decode WebP); -1 when neither (KTX2 images of KHR_texture_basisu are not
// decoded here: a texture with only those is drawn untextured).
int drawn_image(const tinygltf::Texture& t) {
  if (t.source >= 0) return t.source;
  const auto it = t.extensions.find("EXT_texture_webp");
  if (it != t.extensions.end() && it->second.Get("source").IsInt())
    return it->second.Get("source").Get<int>();
  return -1;
}

// One primitive's vertex array, filled step by step (GpuScene::upload_primitive): every
// attribute a buffer of its own, checked against the vertex count.
class PrimitiveUpload {
 public:
  PrimitiveUpload(const Scene& scene, const tinygltf::Primitive& prim,
                  const AccessorData& positions, const std::string& where,
                  const GpuScene::Warning& warning, GpuPrimitive& g)
      : scene_(scene),
        prim_(prim),
        positions_(positions),
        where_(where),
        warning_(warning),
        g_(g) {}

  void buffer(GLuint location, const std::vector<float>& data, int components) {
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
    g_.buffers.push_back(buffer);
  }

  // An attribute the primitive may have; false when it has none or a wrong count.
  bool attribute(const char* name, GLuint location, int components) {
    const auto it = prim_.attributes.find(name);
    if (it == prim_.attributes.end()) return false;
    const AccessorData& a = scene_.accessor(it->second);
    if (a.count != positions_.count) {
      warning_(where_ + ": " + name + " has " + std::to_string(a.count) + " elements for " +
               std::to_string(positions_.count) + " vertices; ignored");
      return false;
    }
    buffer(location, floats(a, components), components);
    return true;
  }

  // _POSITION4D, and its mean (GpuPrimitive::center).
  void positions() {
    const std::vector<float> p4 = floats(positions_, 4);
    buffer(kPosition4, p4, 4);
    double sum[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < positions_.count; ++i)
      for (int c = 0; c < 4; ++c) sum[c] += p4[i * 4 + std::size_t(c)];
    const double n = double(std::max<std::size_t>(positions_.count, 1));
    g_.center = {sum[0] / n, sum[1] / n, sum[2] / n, sum[3] / n};
    g_.vertex_count = GLsizei(positions_.count);
  }

  void normals_and_tangents() {
    g_.has_normals = attribute(curved_space::kNormal4D, kNormal4, 4);
    // Normal maps need the handedness too; a _TANGENT4D without TANGENT is not drawn with it.
    if (g_.has_normals && prim_.attributes.count(curved_space::kTangent4D) &&
        prim_.attributes.count("TANGENT")) {
      const AccessorData& handed = scene_.accessor(prim_.attributes.at("TANGENT"));
      if (handed.components() == 4 && handed.count == positions_.count &&
          attribute(curved_space::kTangent4D, kTangent4, 4)) {
        std::vector<float> w(handed.count);
        for (std::size_t i = 0; i < handed.count; ++i) w[i] = float(handed.get(i, 3));
        buffer(kHandedness, w, 1);
        g_.has_tangents = true;
      }
    }
  }

  // Skins in curved space (docs/format.md, section 8.1): JOINTS_0 and WEIGHTS_0 together, and
  // JOINTS_1 and WEIGHTS_1 for 8 influences.
  void skin() {
    g_.skinned = influence_set(0, kJoints0, kWeights0);
    g_.eight_influences = g_.skinned && influence_set(1, kJoints1, kWeights1);
  }

  // One set of 4 influences (JOINTS_n and WEIGHTS_n, VEC4 of the vertex count): uploaded to the
  // two locations, or false.
  bool influence_set(int set, GLuint joints_at, GLuint weights_at) {
    const auto j = prim_.attributes.find("JOINTS_" + std::to_string(set));
    const auto w = prim_.attributes.find("WEIGHTS_" + std::to_string(set));
    if (j == prim_.attributes.end() || w == prim_.attributes.end()) return false;
    const AccessorData& jd = scene_.accessor(j->second);
    const AccessorData& wd = scene_.accessor(w->second);
    if (jd.components() != 4 || wd.components() != 4 || jd.count != positions_.count ||
        wd.count != positions_.count)
      return false;
    buffer(joints_at, floats(jd, 4), 4);
    buffer(weights_at, floats(wd, 4), 4);
    return true;
  }

  // 4D morph targets (section 4.1) in one buffer texture: per target the position deltas, then
  // the normal deltas (zeros where a target has none); the first target without 4D position
  // deltas ends the list.
  void morph_targets() {
    std::vector<float> deltas;
    for (const auto& target : prim_.targets) {
      const auto d4 = target.find(curved_space::kPosition4D);
      if (d4 == target.end() || scene_.accessor(d4->second).count != positions_.count) break;
      const std::vector<float> d = floats(scene_.accessor(d4->second), 4);
      deltas.insert(deltas.end(), d.begin(), d.end());
      const auto n4 = target.find(curved_space::kNormal4D);
      if (n4 != target.end() && scene_.accessor(n4->second).count == positions_.count) {
        const std::vector<float> n = floats(scene_.accessor(n4->second), 4);
        deltas.insert(deltas.end(), n.begin(), n.end());
      } else {
        deltas.resize(deltas.size() + positions_.count * 4, 0.f);
      }
      ++g_.morph_targets;
    }
    if (g_.morph_targets == 0) return;
    glGenBuffers(1, &g_.morph_buffer);
    glBindBuffer(GL_TEXTURE_BUFFER, g_.morph_buffer);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(deltas.size() * sizeof(float)), deltas.data(),
                 GL_STATIC_DRAW);
    glGenTextures(1, &g_.morph_texture);
    glBindTexture(GL_TEXTURE_BUFFER, g_.morph_texture);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, g_.morph_buffer);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
  }

  // The element count to draw; false when an index is out of range (the primitive is not drawn).
  bool indices() {
    if (prim_.indices < 0) {
      g_.count = GLsizei(positions_.count);
      return true;
    }
    const std::vector<std::uint32_t> indices = scene_.accessor(prim_.indices).to_indices();
    for (std::uint32_t i : indices)
      if (i >= positions_.count) {
        warning_(where_ + ": index " + std::to_string(i) + " out of range; not drawn");
        return false;
      }
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    g_.buffers.push_back(buffer);
    g_.indexed = true;
    g_.count = GLsizei(indices.size());
    return true;
  }

 private:
  const Scene& scene_;
  const tinygltf::Primitive& prim_;
  const AccessorData& positions_;
  const std::string& where_;
  const GpuScene::Warning& warning_;
  GpuPrimitive& g_;
};

tinygltf::TextureInfo as_info(int index, int tex_coord) {
  tinygltf::TextureInfo info;
  info.index = index;
  info.texCoord = tex_coord;
  return info;
}

}  // namespace

GpuScene::GpuScene(const Scene& scene, const WarningSink& warn) {
  const std::string what = scene.source.empty() ? "scene" : scene.source.filename().string();
  const Warning warning = [&](const std::string& message) {
    if (warn) warn(what + ": " + message);
  };
  // Samplers, and the default one last.
  for (const tinygltf::Sampler& s : scene.document.samplers) samplers_.push_back(make_sampler(&s));
  samplers_.push_back(make_sampler(nullptr));
  upload_textures(scene.document, warning);
  upload_materials(scene.document, warning);
  // Primitives with curved positions.
  for (std::size_t mi = 0; mi < scene.document.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < scene.document.meshes[mi].primitives.size(); ++pi)
      upload_primitive(scene, int(mi), int(pi), warning);
  gl::check("uploading meshes");
}

// The images materials use, each decoded once per colour space it is used in: base colour and
// emission are sRGB, metallic-roughness, occlusion and normal maps are linear data.
void GpuScene::upload_textures(const tinygltf::Model& doc, const Warning& warning) {
  std::map<std::pair<int, bool>, bool> wanted;
  std::set<int> undrawable;
  auto want = [&](const tinygltf::TextureInfo& info, bool srgb) {
    if (info.index >= 0 && info.index < int(doc.textures.size())) {
      const int source = drawn_image(doc.textures[std::size_t(info.index)]);
      if (source >= 0 && source < int(doc.images.size()))
        wanted[{source, srgb}] = true;
      else if (undrawable.insert(info.index).second)
        warning("textures[" + std::to_string(info.index) +
                "] has no image curvify-view can decode (only KHR_texture_basisu's KTX2, or none); "
                "drawn untextured, in the material's colour");
    }
  };
  for (const tinygltf::Material& m : doc.materials) {
    want(m.pbrMetallicRoughness.baseColorTexture, true);
    want(m.emissiveTexture, true);
    want(m.pbrMetallicRoughness.metallicRoughnessTexture, false);
    want(as_info(m.occlusionTexture.index, m.occlusionTexture.texCoord), false);
    want(as_info(m.normalTexture.index, m.normalTexture.texCoord), false);
  }
  std::map<int, std::optional<Pixels>> decoded;
  for (const auto& [key, unused] : wanted) {
    const auto [image, srgb] = key;
    auto it = decoded.find(image);
    if (it == decoded.end()) {
      std::string why;
      it = decoded.emplace(image, decode(doc.images[std::size_t(image)], why)).first;
      if (!it->second)
        warning("images[" + std::to_string(image) + "] cannot be decoded (" + why +
                "); drawn untextured, in the material's colour");
    }
    if (!it->second) continue;
    const Pixels& px = *it->second;
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, px.width, px.height, 0,
                 GL_RGBA, GL_UNSIGNED_BYTE, px.rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, 0);
    textures_[key] = id;
  }
  gl::check("uploading textures");
}

// A material's texture: the uploaded image, its sampler, its coordinate set and transform
// (KHR_texture_transform); left empty where the image was not uploaded.
void GpuScene::bind_texture(const tinygltf::Model& doc, const tinygltf::TextureInfo& info,
                            const tinygltf::ExtensionMap& extensions, bool srgb, GpuTexture& out,
                            const Warning& warning) const {
  if (info.index < 0 || info.index >= int(doc.textures.size())) return;
  const tinygltf::Texture& t = doc.textures[std::size_t(info.index)];
  const auto tex = textures_.find({drawn_image(t), srgb});
  if (tex == textures_.end()) return;
  out.texture = tex->second;
  out.sampler = t.sampler >= 0 && t.sampler < int(doc.samplers.size())
                    ? samplers_[std::size_t(t.sampler)]
                    : samplers_.back();
  int tex_coord = info.texCoord;
  const auto transform = extensions.find("KHR_texture_transform");
  if (transform != extensions.end()) {
    const TextureTransform tt = texture_transform(transform->second);
    out.transform = tt.matrix;
    if (tt.tex_coord >= 0) tex_coord = tt.tex_coord;
  }
  out.uv = std::clamp(tex_coord, 0, 1);
  if (tex_coord > 1)
    warning("TEXCOORD_" + std::to_string(tex_coord) + " not supported; using TEXCOORD_1");
}

void GpuScene::upload_materials(const tinygltf::Model& doc, const Warning& warning) {
  for (const tinygltf::Material& m : doc.materials) {
    GpuMaterial g;
    const auto& pbr = m.pbrMetallicRoughness;
    for (std::size_t c = 0; c < 4 && c < pbr.baseColorFactor.size(); ++c)
      g.base_color[c] = float(pbr.baseColorFactor[c]);
    bind_texture(doc, pbr.baseColorTexture, pbr.baseColorTexture.extensions, true,
                 g.maps[kBaseSlot], warning);
    bind_texture(doc, pbr.metallicRoughnessTexture, pbr.metallicRoughnessTexture.extensions, false,
                 g.maps[kMetallicRoughnessSlot], warning);
    bind_texture(doc, as_info(m.occlusionTexture.index, m.occlusionTexture.texCoord),
                 m.occlusionTexture.extensions, false, g.maps[kOcclusionSlot], warning);
    g.occlusion_strength = float(m.occlusionTexture.strength);
    bind_texture(doc, as_info(m.normalTexture.index, m.normalTexture.texCoord),
                 m.normalTexture.extensions, false, g.maps[kNormalSlot], warning);
    g.normal_scale = float(m.normalTexture.scale);
    double strength = 1;
    const auto es = m.extensions.find("KHR_materials_emissive_strength");
    if (es != m.extensions.end() && es->second.Has("emissiveStrength"))
      strength = es->second.Get("emissiveStrength").GetNumberAsDouble();
    for (std::size_t c = 0; c < 3 && c < m.emissiveFactor.size(); ++c)
      g.emissive[c] = float(m.emissiveFactor[c] * strength);
    bind_texture(doc, m.emissiveTexture, m.emissiveTexture.extensions, true, g.maps[kEmissiveSlot],
                 warning);
    g.metallic = float(pbr.metallicFactor);
    g.roughness = float(pbr.roughnessFactor);
    g.alpha_mode = m.alphaMode == "MASK" ? 1 : m.alphaMode == "BLEND" ? 2 : 0;
    g.alpha_cutoff = float(m.alphaCutoff);
    g.double_sided = m.doubleSided;
    g.unlit = m.extensions.count("KHR_materials_unlit") > 0;
    materials_.push_back(g);
  }
  default_material_.metallic = 0;  // a neutral diffuse white, as viewers show untextured models
}

void GpuScene::upload_primitive(const Scene& scene, int mesh, int primitive,
                                const Warning& warning) {
  const tinygltf::Primitive& prim =
      scene.document.meshes[std::size_t(mesh)].primitives[std::size_t(primitive)];
  const auto pos = prim.attributes.find(curved_space::kPosition4D);
  if (pos == prim.attributes.end()) return;
  const std::string where =
      "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(primitive) + "]";
  const AccessorData& positions = scene.accessor(pos->second);
  if (positions.components() != 4) {
    warning(where + ": " + curved_space::kPosition4D + " is not VEC4; not drawn");
    return;
  }
  GpuPrimitive g;
  g.mode = gl_mode(prim.mode);
  g.material = prim.material >= 0 && prim.material < int(materials_.size()) ? prim.material : -1;
  glGenVertexArrays(1, &g.vertex_array);
  glBindVertexArray(g.vertex_array);
  PrimitiveUpload upload(scene, prim, positions, where, warning, g);
  upload.positions();
  upload.normals_and_tangents();
  upload.skin();  // skins and morph targets in curved space (docs/format.md, 4.1 and 8.1)
  upload.morph_targets();
  upload.attribute("TEXCOORD_0", kTexcoord0, 2);
  upload.attribute("TEXCOORD_1", kTexcoord1, 2);
  g.has_colors = upload.attribute("COLOR_0", kColor0, 4);
  const bool drawn = upload.indices();
  glBindVertexArray(0);
  if (!drawn) {
    glDeleteBuffers(GLsizei(g.buffers.size()), g.buffers.data());
    glDeleteVertexArrays(1, &g.vertex_array);
    return;
  }
  g.triangles = triangles_of(g.mode, std::size_t(g.count));
  primitives_[{mesh, primitive}] = std::move(g);
}

GpuScene::~GpuScene() {
  for (auto& [key, p] : primitives_) {
    glDeleteBuffers(GLsizei(p.buffers.size()), p.buffers.data());
    glDeleteVertexArrays(1, &p.vertex_array);
    if (p.morph_texture) glDeleteTextures(1, &p.morph_texture);
    if (p.morph_buffer) glDeleteBuffers(1, &p.morph_buffer);
  }
  for (const auto& [key, t] : textures_)
    if (t) glDeleteTextures(1, &t);
  glDeleteSamplers(GLsizei(samplers_.size()), samplers_.data());
}

const GpuPrimitive* GpuScene::primitive(int mesh, int primitive) const {
  const auto it = primitives_.find({mesh, primitive});
  return it == primitives_.end() ? nullptr : &it->second;
}

const GpuMaterial& GpuScene::material(int index) const {
  return index >= 0 && index < int(materials_.size()) ? materials_[std::size_t(index)]
                                                      : default_material_;
}

std::size_t GpuScene::triangle_count() const {
  std::size_t n = 0;
  for (const auto& [key, p] : primitives_) n += p.triangles;
  return n;
}

}  // namespace curvify
