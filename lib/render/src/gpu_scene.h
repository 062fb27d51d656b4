// Stage 3: the scene on the GPU. Each primitive becomes a vertex array of float vec4 points and
// normals as stored in the file (small, near their frame: the placement stays in double on the
// CPU); materials become shader values; images are decoded with OpenImageIO from their bytes.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "curvify/render.h"
#include "gl.h"
#include "shaders.h"

namespace curvify {

struct GpuPrimitive {
  GLuint vertex_array = 0;
  std::vector<GLuint> buffers;
  GLenum mode = GL_TRIANGLES;
  GLsizei count = 0;  // indices, or vertices when not indexed
  bool indexed = false;
  bool has_normals = false;
  bool has_tangents = false;  // _TANGENT4D (with TANGENT's handedness)
  bool has_colors = false;
  int material = -1;
  bool skinned = false;           // JOINTS_0 and WEIGHTS_0 uploaded (kJoints0, kWeights0)
  bool eight_influences = false;  // and JOINTS_1, WEIGHTS_1 (kJoints1, kWeights1)
  int morph_targets = 0;          // targets with 4D deltas in morph_texture
  GLuint morph_buffer = 0;        // per target: vertex_count position deltas, then normal deltas
  GLuint morph_texture = 0;       // the buffer texture (RGBA32F) over morph_buffer
  GLsizei vertex_count = 0;
  Vec4 center;  // mean stored position, for sorting blended primitives
  std::size_t triangles = 0;
};

// One texture of a material: the GL texture (0: none), its sampler, the coordinate set, and
// the KHR_texture_transform matrix (column-major mat3 acting on (u, v, 1)).
struct GpuTexture {
  GLuint texture = 0;
  GLuint sampler = 0;
  int uv = 0;
  std::array<float, 9> transform{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

struct GpuMaterial {
  std::array<float, 4> base_color{1, 1, 1, 1};
  std::array<float, 3> emissive{0, 0, 0};
  std::array<GpuTexture, kTextureSlots> maps;  // indexed by TextureSlot
  float normal_scale = 1;
  float occlusion_strength = 1;
  float metallic = 1;
  float roughness = 1;
  int alpha_mode = 0;  // 0 opaque, 1 mask, 2 blend
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool unlit = false;  // KHR_materials_unlit
};

// KHR_texture_transform of a textureInfo: the matrix the shader applies to (u, v, 1), and the
// texCoord override (-1: none). Missing or malformed fields take the extension's defaults.
struct TextureTransform {
  std::array<float, 9> matrix{1, 0, 0, 0, 1, 0, 0, 0, 1};
  int tex_coord = -1;
};
TextureTransform texture_transform(const tinygltf::Value& extension);

class GpuScene {
 public:
  GpuScene(const Scene& scene, const WarningSink& warn);
  ~GpuScene();
  GpuScene(const GpuScene&) = delete;
  GpuScene& operator=(const GpuScene&) = delete;

  // nullptr when the primitive was not uploaded (no _POSITION4D, or unreadable).
  const GpuPrimitive* primitive(int mesh, int primitive) const;
  // The material of a primitive; a default white one for -1.
  const GpuMaterial& material(int index) const;
  std::size_t triangle_count() const;

  using Warning = std::function<void(const std::string&)>;

 private:
  // The constructor's steps (samplers first, then these in order).
  void upload_textures(const tinygltf::Model& doc, const Warning& warning);
  void bind_texture(const tinygltf::Model& doc, const tinygltf::TextureInfo& info,
                    const tinygltf::ExtensionMap& extensions, bool srgb, GpuTexture& out,
                    const Warning& warning) const;
  void upload_materials(const tinygltf::Model& doc, const Warning& warning);
  void upload_primitive(const Scene& scene, int mesh, int primitive, const Warning& warning);

  std::map<std::pair<int, int>, GpuPrimitive> primitives_;
  std::vector<GpuMaterial> materials_;
  GpuMaterial default_material_;
  // Per image and colour space (sRGB for colour, linear for data), 0 where it could not be decoded.
  std::map<std::pair<int, bool>, GLuint> textures_;
  std::vector<GLuint> samplers_;  // per glTF sampler, then one default at the end
};

}  // namespace curvify
