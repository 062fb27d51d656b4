// GLSL of the curved pipeline (Szirmay-Kalos & Magdics 2021, Sect. 7, corrected as in
// docs/math.md errata 1-5):
// - vertices arrive already ported (_POSITION4D) and normals already transported (_NORMAL4D,
//   Eq. 30), so the vertex stage is a single camera-relative matrix and the perspective;
// - per fragment the interpolated point and normal are projected back (Eq. 36): the GPU
//   interpolates along the flat 4D triangle, whose central projection is the geodesic triangle;
// - dot products, normalization and directions use the metric <u,v> = u^T J v
//   (Lorentzian in hyperbolic space) and direction = to - L <from,to> from;
// - a point light's radiance is divided by the attenuation <Lv,Lv> (sin^2 d, sinh^2 d, d^2).
// Clip positions are camera-relative (one float matrix composed in double); shading runs in the
// primitive's stored frame, with the eye and the lights carried there in double: a point far from
// the eye is as well conditioned there as the stored data, while in camera space its coordinates
// grow like e^d and <p,p> cancels (hyperbolic lighting failed beyond about 8 R). Lit colour is
// scaled by the exposure and, for display output, tone mapped (ACES filmic) before it is written.
#include "shaders.h"

#include <string>

#include "curvify/scene.h"

namespace curvify {

namespace {

const char* kVertexSource = R"(#version 330 core
uniform mat4 clip;         // P * anti * V * C * F, composed in double (camera-relative)
uniform float anti;        // the drawn representative: anti * p (elliptic and spherical copies)

layout(location = 0) in vec4 position4;
layout(location = 1) in vec4 normal4;
layout(location = 2) in vec2 texcoord0;
layout(location = 3) in vec2 texcoord1;
layout(location = 4) in vec4 color0;
layout(location = 5) in vec4 tangent4;    // _TANGENT4D
layout(location = 6) in float handedness;  // TANGENT.w
layout(location = 7) in vec4 joints0;      // JOINTS_0
layout(location = 8) in vec4 weights0;     // WEIGHTS_0
layout(location = 9) in vec4 joints1;      // JOINTS_1 (8 influences)
layout(location = 10) in vec4 weights1;    // WEIGHTS_1

// Skins and morph targets (docs/format.md, sections 4.1 and 8.1), in the stored frame: the
// morphed point p4 + sum w_k delta_k, blended by the joints' motions K_j, projected back once.
uniform float curvature;
uniform bool skinned;
uniform bool eight_influences;  // JOINTS_1 / WEIGHTS_1 bound (a disabled attribute reads 0,0,0,1)
uniform mat4 joint_motion[128];
uniform int morph_count;
uniform int morph_vertices;
uniform float morph_weight[64];
uniform samplerBuffer morph_deltas;  // per target: position deltas, then normal deltas

// In the primitive's stored frame, as drawn (times anti): shading happens there.
out vec4 v_position;
out vec4 v_normal;
out vec4 v_tangent;
out float v_handedness;
out vec2 v_uv0;
out vec2 v_uv1;
out vec4 v_color;

float vdot(vec4 a, vec4 b) { return dot(a.xyz, b.xyz) + curvature * a.w * b.w; }

void main() {
  vec4 p = position4, n = normal4, t = tangent4;
  if (morph_count > 0 || skinned) {
    for (int k = 0; k < morph_count; ++k) {
      if (morph_weight[k] == 0.0) continue;
      int at = 2 * k * morph_vertices + gl_VertexID;
      p += morph_weight[k] * texelFetch(morph_deltas, at);
      n += morph_weight[k] * texelFetch(morph_deltas, at + morph_vertices);
    }
    if (skinned) {
      mat4 s = weights0.x * joint_motion[int(joints0.x)] + weights0.y * joint_motion[int(joints0.y)] +
               weights0.z * joint_motion[int(joints0.z)] + weights0.w * joint_motion[int(joints0.w)];
      if (eight_influences)
        s += weights1.x * joint_motion[int(joints1.x)] + weights1.y * joint_motion[int(joints1.y)] +
             weights1.z * joint_motion[int(joints1.z)] + weights1.w * joint_motion[int(joints1.w)];
      p = s * p;
      n = s * n;
      t = s * t;
    }
    // Eq. 36: back onto the geometry, normals and tangents into its tangent space, unit.
    p = curvature == 0.0 ? p / p.w : p * inversesqrt(abs(vdot(p, p)));
    n = curvature == 0.0 ? vec4(n.xyz, 0.0) : n - curvature * vdot(p, n) * p;
    t = curvature == 0.0 ? vec4(t.xyz, 0.0) : t - curvature * vdot(p, t) * p;
    float nn = vdot(n, n), tt = vdot(t, t);
    n = nn > 0.0 ? n * inversesqrt(nn) : n;
    t = tt > 0.0 ? t * inversesqrt(tt) : t;
  }
  v_position = anti * p;
  v_normal = anti * n;  // -p's tangent space carries -n: the same surface side
  v_tangent = anti * t;
  v_handedness = handedness;
  v_uv0 = texcoord0;
  v_uv1 = texcoord1;
  v_color = color0;
  gl_Position = clip * p;
}
)";

const char* kFragmentSource = R"(
const int MAX_LIGHTS = 8;

uniform float curvature;    // L
uniform bool elliptic;      // points are diameters: p ~ -p
uniform float path_offset;  // curved units added to the eye path (spherical far pass)
uniform float radius;       // source units per curved unit
uniform int shading;        // 0 lit, 1 unlit, 2 normals, 3 depth, 4 distance (AOV)
uniform float depth_scale;
uniform mat4 model_view;    // anti * V * C * F: stored frame -> camera (normals shading)
uniform float anti;
uniform vec4 eye;           // the eye in the stored frame: (V C F)^-1 g

// The material's textures, one slot each (shaders.h, TextureSlot): base colour and emission
// (sRGB), metallic-roughness, occlusion and normal (linear). Each has its texture coordinate set
// and its KHR_texture_transform matrix (identity without one).
const int BASE = 0, EMISSIVE = 1, METALLIC_ROUGHNESS = 2, OCCLUSION = 3, NORMAL = 4;
uniform sampler2D maps[5];
uniform bool has_map[5];
uniform int map_uv[5];
uniform mat3 map_transform[5];
uniform float normal_scale;
uniform float occlusion_strength;

uniform vec4 base_color;
uniform vec3 emissive;
uniform float metallic;
uniform float roughness;
uniform int alpha_mode;     // 0 opaque, 1 mask, 2 blend
uniform float alpha_cutoff;
uniform bool unlit;
uniform bool has_normals;
uniform bool has_tangents;

uniform int light_count;
uniform vec4 light_position[MAX_LIGHTS];   // stored frame, like the eye
uniform vec4 light_direction[MAX_LIGHTS];  // spot axis, tangent at the light
uniform vec3 light_radiance[MAX_LIGHTS];   // colour * intensity / R^2
uniform vec2 light_cone[MAX_LIGHTS];       // cos outer, cos inner; x < -1.5 for point lights
uniform float light_range[MAX_LIGHTS];     // curved units; 0: unlimited
uniform vec3 ambient;
uniform float exposure;
uniform int tone_map;        // 0 linear (exposure only), 1 ACES filmic (display)
uniform float fog_distance;  // curved units; 0: none
uniform vec4 fog_color;

in vec4 v_position;
in vec4 v_normal;
in vec4 v_tangent;
in float v_handedness;
in vec2 v_uv0;
in vec2 v_uv1;
in vec4 v_color;

out vec4 frag_color;

// <a, b> = a^T J b, J = diag(1, 1, 1, L); Euclidean vectors have w = 0.
float mdot(vec4 a, vec4 b) { return dot(a.xyz, b.xyz) + curvature * a.w * b.w; }

// Eq. 36: back onto the geometry, and into the tangent space at p.
vec4 to_geometry(vec4 p) {
  return curvature == 0.0 ? p / p.w : p * inversesqrt(abs(mdot(p, p)));
}
vec4 to_tangent(vec4 p, vec4 v) {
  return curvature == 0.0 ? vec4(v.xyz, 0.0) : v - curvature * mdot(p, v) * p;
}
vec4 unit(vec4 v) {
  float n = mdot(v, v);
  return n > 0.0 ? v * inversesqrt(n) : vec4(0.0);
}
// Eq. 31 corrected (erratum 1): tangent at `from` toward `to`, metric length sin d / sinh d / d.
vec4 direction(vec4 from, vec4 to) {
  return curvature == 0.0 ? vec4(to.xyz - from.xyz, 0.0)
                          : to - curvature * mdot(from, to) * from;
}

// Geodesic length from the eye to the drawn point p (on the geometry), curved units, in the
// stored frame: c = <p, eye> and s = |direction(p, eye)| are cos d and sin d (-cosh d and
// sinh d). Hyperbolic: asinh(s) near the eye, acosh(cosh d) beyond d = 1.3 (s = <t, t> is a
// difference of large squares where p is far from the stored origin; cosh d is one dot product):
// the distance keeps float's relative precision at any distance.
// `to_eye` is direction(p, eye), which the caller has anyway (the view vector).
float eye_path(vec4 p, vec4 to_eye) {
  if (curvature == 0.0) return length(to_eye.xyz);
  float c = mdot(p, eye);
  float s = sqrt(max(mdot(to_eye, to_eye), 0.0));
  if (curvature > 0.0) return atan(s, c) + path_offset;
  return -c < 2.0 ? asinh(s) : acosh(-c);
}

// ACES filmic: Stephen Hill's fit of the ACES reference rendering and output transforms
// (sRGB primaries in and out), the curve three.js calls ACESFilmicToneMapping, including its
// 1 / 0.6 scale. Input: exposed linear radiance; output: display-linear [0, 1].
vec3 aces_filmic(vec3 c) {
  const mat3 to_aces = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383,
                            0.04823, 0.01566, 0.83777);
  const mat3 from_aces = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276,
                              -0.07367, -0.00605, 1.07602);
  vec3 v = to_aces * (c / 0.6);
  vec3 a = v * (v + 0.0245786) - 0.000090537;
  vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
  return clamp(from_aces * (a / b), 0.0, 1.0);
}

// The 4D cross product: orthogonal (plain dot) to a, b and c.
vec4 cross4(vec4 a, vec4 b, vec4 c) {
  return vec4(dot(a.yzw, cross(b.yzw, c.yzw)), -dot(a.xzw, cross(b.xzw, c.xzw)),
              dot(a.xyw, cross(b.xyw, c.xyw)), -dot(a.xyz, cross(b.xyz, c.xyz)));
}
// The metric-orthogonal complement of p, n and t in 4D (the bitangent direction): cross4 is
// orthogonal in the plain dot product, and J^-1 = J for L = +-1 makes it so in the metric.
// At the origin it is cross(n, t), glTF's bitangent before the handedness.
vec4 metric_cross(vec4 p, vec4 n, vec4 t) {
  vec4 c = cross4(p, n, t);
  return vec4(c.xyz, curvature * c.w);
}

// The texture coordinates of a slot, after its KHR_texture_transform.
vec2 map_coords(int slot) {
  vec2 uv = map_uv[slot] == 0 ? v_uv0 : v_uv1;
  return (map_transform[slot] * vec3(uv, 1.0)).xy;
}
// Sampler arrays take constant indices only in GLSL 3.30: a macro, not a function.
#define MAP(slot) texture(maps[slot], map_coords(slot))

// glTF normal mapping in the tangent space at p: the frame is the transported TANGENT where
// the file has one (handedness in TANGENT.w), else built from the screen-space derivatives of
// the drawn point and the normal map's coordinates, as glTF viewers do for untangented meshes.
vec4 mapped_normal(vec4 p, vec4 n) {
  vec3 m = MAP(NORMAL).xyz * 2.0 - 1.0;
  m.xy *= normal_scale;
  vec4 t;
  float w = 1.0;
  if (has_tangents) {
    t = to_tangent(p, v_tangent);
    w = v_handedness < 0.0 ? -1.0 : 1.0;
  } else {
    vec2 uv = map_coords(NORMAL);
    vec2 du = dFdx(uv), dv = dFdy(uv);
    float det = du.x * dv.y - dv.x * du.y;
    if (det == 0.0) return n;
    t = to_tangent(p, (dv.y * dFdx(v_position) - du.y * dFdy(v_position)) / det);
  }
  t = unit(t - mdot(t, n) * n);
  if (mdot(t, t) <= 0.0) return n;
  vec4 b = unit(metric_cross(p, n, t)) * w;
  vec4 mapped = unit(m.x * t + m.y * b + m.z * n);
  return mdot(mapped, mapped) > 0.0 ? mapped : n;
}

// Corrected Blinn-Phong (docs/math.md), evaluated at the drawn point p with its normal n and
// the unit direction V back along the viewing ray, all tangent at p. As in the paper's shaders
// the antipodal (elliptic) and far (spherical) copies are shaded with their drawn coordinates:
// the far copy of a spherical scene is lit by the light that went the long way round, like the
// view ray. Elliptic lights use the representative nearer p (points are diameters), so both
// images of a point look the same.
// `metal`, `rough`: the material's factors times its metallic-roughness texture; `ao` scales the
// ambient term only (glTF: occlusion applies to indirect light).
vec3 shade(vec4 p, vec4 n, vec4 V, vec3 albedo, float metal, float rough, float ao) {
  vec3 kd = albedo * (1.0 - metal);
  vec3 ks = mix(vec3(0.04), albedo, metal);
  float a = max(rough * rough, 1e-3);
  float s = max(2.0 / (a * a) - 2.0, 0.0);
  vec3 color = ambient * albedo * ao;
  for (int i = 0; i < light_count; ++i) {
    vec4 l = light_position[i];
    vec4 axis = light_direction[i];
    if (elliptic && mdot(p, l) < 0.0) {
      l = -l;
      axis = -axis;
    }
    vec4 Lv = direction(p, l);
    float att = mdot(Lv, Lv);  // sin^2 d, sinh^2 d, d^2 (erratum 4)
    if (att <= 0.0) continue;
    vec4 Lh = Lv * inversesqrt(att);
    float cos_t = mdot(n, Lh);
    if (cos_t <= 0.0) continue;
    float weight = 1.0;
    if (light_range[i] > 0.0) {  // glTF's window on the length of the arc the light took
      float sd = sqrt(att);
      float d = curvature > 0.0 ? atan(sd, mdot(p, l)) + path_offset
              : curvature < 0.0 ? asinh(sd) : sd;
      float q = d / light_range[i];
      float window = clamp(1.0 - q * q * q * q, 0.0, 1.0);
      weight = window * window;
    }
    if (light_cone[i].x > -1.5) {
      float c = mdot(unit(direction(l, p)), axis);
      float cone = clamp((c - light_cone[i].x) / max(light_cone[i].y - light_cone[i].x, 1e-4), 0.0, 1.0);
      weight *= cone * cone;
    }
    float cos_h = max(mdot(n, unit(Lh + V)), 0.0);
    vec3 f = kd + ks * ((s + 8.0) / 8.0) * pow(cos_h, s);
    color += f * cos_t * light_radiance[i] * (weight / att);
  }
  return color;
}

void main() {
  vec4 base = base_color * v_color;
  if (has_map[BASE]) base *= MAP(BASE);
#if ALPHA_MASK  // only here: a shader that can discard loses the early depth test
  if (alpha_mode == 1 && base.a < alpha_cutoff) discard;
#endif
  if (alpha_mode == 0) base.a = 1.0;

  vec4 p = to_geometry(v_position);
  // Back along the viewing ray toward the eye (for every t in (0, pi), also past the equator).
  vec4 to_eye = direction(p, eye);
  // The eye path only where it is used (the AOV, depth shading, fog): it costs a few percent.
  float path = shading >= 3 || fog_distance > 0.0 ? eye_path(p, to_eye) : 0.0;
  if (shading == 4) {
    frag_color = vec4(path * radius);
    return;
  }
  vec4 view = unit(to_eye);
  vec4 n;
  if (has_normals) {
    n = unit(to_tangent(p, v_normal));
    if (!gl_FrontFacing) n = -n;  // only double-sided faces reach here from the back
  } else {
    // No normals: the face's own, orthogonal in the metric to p and the triangle's plane.
    vec4 m = cross4(v_position, dFdx(v_position), dFdy(v_position));
    n = unit(to_tangent(p, vec4(m.xyz, curvature * m.w)));
    if (mdot(n, view) < 0.0) n = -n;
  }
  if (has_map[NORMAL] && shading != 3) n = mapped_normal(p, n);

  vec3 color;
  if (shading == 2) {  // the camera-space normal: model_view = anti V C F, n drawn (anti n)
    color = (anti * (model_view * n)).xyz * 0.5 + 0.5;
  } else if (shading == 3) {
    color = vec3(clamp(1.0 - path * depth_scale, 0.0, 1.0));
  } else if (shading == 1 || unlit) {
    color = base.rgb;
  } else {
    vec3 glow = emissive;
    if (has_map[EMISSIVE]) glow *= MAP(EMISSIVE).rgb;
    float metal = metallic, rough = roughness, ao = 1.0;
    if (has_map[METALLIC_ROUGHNESS]) {
      vec4 mr = MAP(METALLIC_ROUGHNESS);
      rough *= mr.g;
      metal *= mr.b;
    }
    if (has_map[OCCLUSION]) ao = 1.0 + occlusion_strength * (MAP(OCCLUSION).r - 1.0);
    color = (shade(p, n, view, base.rgb, metal, rough, ao) + glow) * exposure;
    if (tone_map == 1) color = aces_filmic(color);
  }
  if (fog_distance > 0.0) color = mix(fog_color.rgb, color, exp(-path / fog_distance));
  frag_color = vec4(color, base.a);
}
)";

GLuint compile(GLenum stage, const char* prelude, const char* source) {
  const GLuint shader = glCreateShader(stage);
  const char* sources[2] = {prelude, source};
  glShaderSource(shader, 2, sources, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw Error(std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                " shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

CurvedShader CurvedShader::build(bool alpha_mask) {
  const GLuint vs = compile(GL_VERTEX_SHADER, "", kVertexSource);
  const GLuint fs = compile(GL_FRAGMENT_SHADER,
                            alpha_mask ? "#version 330 core\n#define ALPHA_MASK 1\n"
                                       : "#version 330 core\n#define ALPHA_MASK 0\n",
                            kFragmentSource);
  CurvedShader s;
  s.program = glCreateProgram();
  glAttachShader(s.program, vs);
  glAttachShader(s.program, fs);
  glLinkProgram(s.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(s.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(s.program, sizeof log, nullptr, log);
    glDeleteProgram(s.program);
    throw Error(std::string("shader program does not link: ") + log);
  }
  auto at = [&](const char* name) { return glGetUniformLocation(s.program, name); };
  s.model_view = at("model_view");
  s.clip = at("clip");
  s.anti = at("anti");
  s.skinned = at("skinned");
  s.joint_motion = at("joint_motion");
  s.eight_influences = at("eight_influences");
  s.morph_count = at("morph_count");
  s.morph_vertices = at("morph_vertices");
  s.morph_weight = at("morph_weight");
  s.morph_deltas = at("morph_deltas");
  s.eye = at("eye");
  s.curvature = at("curvature");
  s.path_offset = at("path_offset");
  s.radius = at("radius");
  s.shading = at("shading");
  s.depth_scale = at("depth_scale");
  s.base_color = at("base_color");
  s.emissive = at("emissive");
  s.maps = at("maps");
  s.has_map = at("has_map");
  s.map_uv = at("map_uv");
  s.map_transform = at("map_transform");
  s.normal_scale = at("normal_scale");
  s.occlusion_strength = at("occlusion_strength");
  s.has_tangents = at("has_tangents");
  s.metallic = at("metallic");
  s.roughness = at("roughness");
  s.alpha_mode = at("alpha_mode");
  s.alpha_cutoff = at("alpha_cutoff");
  s.unlit = at("unlit");
  s.has_normals = at("has_normals");
  s.light_count = at("light_count");
  s.light_position = at("light_position");
  s.light_direction = at("light_direction");
  s.light_radiance = at("light_radiance");
  s.light_cone = at("light_cone");
  s.light_range = at("light_range");
  s.elliptic = at("elliptic");
  s.ambient = at("ambient");
  s.exposure = at("exposure");
  s.tone_map = at("tone_map");
  s.fog_distance = at("fog_distance");
  s.fog_color = at("fog_color");
  glUseProgram(s.program);
  const GLint units[kTextureSlots] = {0, 1, 2, 3, 4};  // slot i samples texture unit i
  glUniform1iv(s.maps, kTextureSlots, units);
  glUniform1i(s.morph_deltas, kMorphUnit);
  glUseProgram(0);
  return s;
}

void CurvedShader::destroy() {
  if (program) glDeleteProgram(program);
  program = 0;
}

}  // namespace curvify
