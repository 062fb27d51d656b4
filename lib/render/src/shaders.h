// The one shader program of the renderer: the paper's vertex and fragment shaders (Sect. 7),
// with math.md's corrections. Its uniforms, as GL locations, are the renderer's whole interface
// to the GPU.
#pragma once

#include "gl.h"

namespace curvify {

constexpr int kMaxLights = 8;
// Skinned and morphed draws (docs/format.md, sections 4.1 and 8.1): the joints a skin may have and
// the morph targets blended, per draw; the texture unit of the morph deltas.
constexpr int kMaxJoints = 128;
constexpr int kMaxMorphTargets = 64;

// A material's textures, in the order of the shader's `maps` array; slot i uses texture unit i.
enum TextureSlot : int {
  kBaseSlot = 0,           // baseColorTexture (sRGB)
  kEmissiveSlot,           // emissiveTexture (sRGB)
  kMetallicRoughnessSlot,  // metallicRoughnessTexture: roughness in G, metallic in B
  kOcclusionSlot,          // occlusionTexture: R
  kNormalSlot,             // normalTexture, tangent space
  kTextureSlots
};

// Shading values of the `shading` uniform; kDistance writes the eye path length in source units
// to every channel (the depth AOV pass).
enum ShaderMode : int { kLit = 0, kUnlit = 1, kNormals = 2, kDepth = 3, kDistance = 4 };

// The display transform of lit colour (docs/viewer.md, "Exposure and tone mapping").
enum ToneMapMode : int { kLinear = 0, kAcesFilmic = 1 };

struct CurvedShader {
  GLuint program = 0;

  // Vertex stage.
  GLint clip = -1;        // P * anti * V * C * F, composed in double on the CPU, sent as float
  GLint model_view = -1;  // anti * V * C * F (normals shading: stored frame -> camera)
  GLint anti = -1;        // +1, or -1 for the antipodal / far copy (the drawn representative)
  // Skins and morphs: the joints' motions K_j in the stored frame (float mat4[kMaxJoints]), the
  // target count, the vertex count (the buffer's stride), weights, and the delta buffer's unit.
  GLint skinned = -1, joint_motion = -1, eight_influences = -1;
  GLint morph_count = -1, morph_vertices = -1, morph_weight = -1, morph_deltas = -1;
  // Geometry and pass.
  GLint curvature = -1;    // L: +1 elliptic and spherical, -1 hyperbolic, 0 Euclidean
  GLint elliptic = -1;     // antipodes identified
  GLint path_offset = -1;  // pi in the spherical far pass: the light went the long way round
  GLint radius = -1;       // source units per curved unit
  GLint shading = -1;      // ShaderMode
  GLint depth_scale = -1;  // depth shading: grey = 1 - path * depth_scale (curved units)
  // The eye in the primitive's stored frame, (V C F)^-1 g: shading runs in that frame, where the
  // drawn points are as well conditioned as the stored data (camera space is not, far out).
  GLint eye = -1;
  // Material.
  GLint base_color = -1, emissive = -1, metallic = -1, roughness = -1;
  // Texture slots (arrays of kTextureSlots): sampler units, flags, coordinate sets, and the
  // KHR_texture_transform matrices (mat3, column-major).
  GLint maps = -1, has_map = -1, map_uv = -1, map_transform = -1;
  GLint normal_scale = -1, occlusion_strength = -1;
  GLint alpha_mode = -1, alpha_cutoff = -1, unlit = -1, has_normals = -1, has_tangents = -1;
  // Lights, in the primitive's stored frame (like the eye).
  GLint light_count = -1, light_position = -1, light_direction = -1, light_radiance = -1,
        light_cone = -1, light_range = -1;
  GLint ambient = -1, exposure = -1, tone_map = -1, fog_distance = -1, fog_color = -1;

  // Compiles and links; throws Error with the GLSL log on failure. Only the alpha_mask variant
  // can discard fragments (alphaMode MASK): the other keeps the early depth test.
  static CurvedShader build(bool alpha_mask);
  void destroy();
};

// Vertex attribute locations.
enum Attribute : GLuint {
  kPosition4 = 0,  // _POSITION4D
  kNormal4 = 1,    // _NORMAL4D
  kTexcoord0 = 2,
  kTexcoord1 = 3,
  kColor0 = 4,
  kTangent4 = 5,    // _TANGENT4D
  kHandedness = 6,  // TANGENT.w
  kJoints0 = 7,     // JOINTS_0, as float
  kWeights0 = 8,    // WEIGHTS_0
  kJoints1 = 9,     // JOINTS_1, as float (8 influences)
  kWeights1 = 10,   // WEIGHTS_1
};
// The texture unit of the morph deltas (after the material's slots).
constexpr int kMorphUnit = 5;

}  // namespace curvify
