// GLSL ES 3.00 of the curved pipeline: a port of curvify-view's shaders
// (lib/render/src/shaders.cpp; docs/engine.md explains every line), so that the browser draws
// what curvify-view draws:
// - vertices arrive ported (_position4d) and normals mapped (_normal4d): the vertex stage is
//   one clip matrix P * anti * V * C * F composed in double (in three.js's modelViewMatrix,
//   which the plugin sets per draw);
// - shading runs in the primitive's stored frame, with the eye (V C F)^-1 g and the lights
//   carried there in double per draw: a point far from the eye is as well conditioned there as
//   the stored data (in camera space its coordinates grow like e^d and <p,p> cancels);
// - per fragment the interpolated point and normal go back onto the geometry (Eq. 36), and dot
//   products, normalization and light directions use the metric <u, v> = u^T J v;
// - a point light falls off as 1 / <Lv, Lv>: 1 / sin^2 d, 1 / sinh^2 d, 1 / d^2;
// - lit colour is scaled by the exposure and, for display output, tone mapped (ACES filmic).

export const MAX_LIGHTS = 8;
// Texels a row of a morph target texture: target k's position delta of vertex i at texel
// 2 k V + i, its normal delta at 2 k V + V + i (curvify-view's buffer texture, in rows).
export const MORPH_TEXTURE_WIDTH = 4096;

export const vertexShader = /* glsl */ `
precision highp float;
precision highp int;

uniform mat4 modelViewMatrix;  // the clip matrix P * anti * V * C * F, composed in double
uniform float anti;            // the drawn representative anti * p (antipodal / far copies -1)

in vec4 _position4d;  // _POSITION4D
in vec4 _normal4d;    // _NORMAL4D
in vec4 _tangent4d;   // _TANGENT4D
in vec4 tangent;      // TANGENT: the handedness in w
in vec2 uv;           // TEXCOORD_0
in vec2 uv1;          // TEXCOORD_1
in vec4 color;        // COLOR_0
in vec4 skinIndex;    // JOINTS_0
in vec4 skinWeight;   // WEIGHTS_0
in vec4 joints_1;     // JOINTS_1 (8 influences; GLTFLoader's name)
in vec4 weights_1;    // WEIGHTS_1

// Skins and morph targets (docs/format.md, sections 4.1 and 8.1), in the stored frame: the
// morphed point p4 + sum w_k delta_k, blended by the joints' motions K_j = (C_N F)^-1 C_j B_j F
// (CurvedSpace.pose), projected back once, as curvify-view's vertex stage. JOINT_COUNT and
// MORPH_TARGETS are compile-time (material.js): no branch on a uniform.
#ifndef CURVATURE
#define CURVATURE 0.0
#endif
const float curvature = CURVATURE;
#ifdef JOINT_COUNT
uniform mat4 joint_motion[JOINT_COUNT];
#ifndef EIGHT_INFLUENCES
#define EIGHT_INFLUENCES false
#endif
const bool eight_influences = EIGHT_INFLUENCES;  // JOINTS_1 / WEIGHTS_1 present
#endif
#ifdef MORPH_TARGETS
uniform float morph_weight[MORPH_TARGETS];
uniform int morph_vertices;
uniform highp sampler2D morph_deltas;  // RGBA32F, MORPH_TEXTURE_WIDTH texels a row
vec4 morph_delta(int at) {
  return texelFetch(morph_deltas, ivec2(at % MORPH_TEXTURE_WIDTH, at / MORPH_TEXTURE_WIDTH), 0);
}
#endif

float vdot(vec4 a, vec4 b) { return dot(a.xyz, b.xyz) + curvature * a.w * b.w; }

out vec4 v_position;  // the stored frame, as drawn (times anti): shading happens there
// Only the varyings a primitive uses: each costs interpolation in every fragment.
#ifdef HAS_NORMALS
out vec4 v_normal;
#endif
#ifdef HAS_TANGENTS
out vec4 v_tangent;
out float v_handedness;
#endif
#ifdef HAS_UV
out vec2 v_uv0;
out vec2 v_uv1;
#endif
#ifdef HAS_COLORS
out vec4 v_color;
#endif

void main() {
  vec4 p = _position4d, n = _normal4d, t = _tangent4d;
#if defined(JOINT_COUNT) || defined(MORPH_TARGETS)
#ifdef MORPH_TARGETS
  for (int k = 0; k < MORPH_TARGETS; ++k) {
    if (morph_weight[k] == 0.0) continue;
    int at = 2 * k * morph_vertices + gl_VertexID;
    p += morph_weight[k] * morph_delta(at);
    n += morph_weight[k] * morph_delta(at + morph_vertices);
  }
#endif
#ifdef JOINT_COUNT
  mat4 s = skinWeight.x * joint_motion[int(skinIndex.x)] +
           skinWeight.y * joint_motion[int(skinIndex.y)] +
           skinWeight.z * joint_motion[int(skinIndex.z)] +
           skinWeight.w * joint_motion[int(skinIndex.w)];
  if (eight_influences)
    s += weights_1.x * joint_motion[int(joints_1.x)] + weights_1.y * joint_motion[int(joints_1.y)] +
         weights_1.z * joint_motion[int(joints_1.z)] + weights_1.w * joint_motion[int(joints_1.w)];
  p = s * p;
  n = s * n;
  t = s * t;
#endif
  // Eq. 36: back onto the geometry, normals and tangents into its tangent space, unit.
  p = curvature == 0.0 ? p / p.w : p * inversesqrt(abs(vdot(p, p)));
  n = curvature == 0.0 ? vec4(n.xyz, 0.0) : n - curvature * vdot(p, n) * p;
  t = curvature == 0.0 ? vec4(t.xyz, 0.0) : t - curvature * vdot(p, t) * p;
  float nn = vdot(n, n), tt = vdot(t, t);
  n = nn > 0.0 ? n * inversesqrt(nn) : n;
  t = tt > 0.0 ? t * inversesqrt(tt) : t;
#endif
  v_position = anti * p;
#ifdef HAS_NORMALS
  v_normal = anti * n;  // -p's tangent space carries -n: the same surface side
#endif
#ifdef HAS_TANGENTS
  v_tangent = anti * t;
  v_handedness = tangent.w;
#endif
#ifdef HAS_UV
  v_uv0 = uv;
  v_uv1 = uv1;
#endif
#ifdef HAS_COLORS
  v_color = color;
#endif
  gl_Position = modelViewMatrix * p;
  gl_PointSize = 1.0;
}
`;

export const fragmentShader = /* glsl */ `
precision highp float;
precision highp int;

// Compile-time choices (material.js; CurvedSpace.prepare sets the frame's): SHADING 0 lit,
// 1 unlit, 2 normals, 3 depth; LIGHT_COUNT lights (1 to MAX_LIGHTS), HAS_RANGED_LIGHTS,
// HAS_SPOT_LIGHTS; HAS_FOG; TONE_MAP (display output); PATH_OFFSET. On software rasterizers
// (SwiftShader) a branch on a uniform costs nearly as much as the code it skips, so the shader
// has none.
#define MAX_LIGHTS ${MAX_LIGHTS}
#ifndef CURVATURE
#define CURVATURE 0.0
#endif
#ifndef SHADING
#define SHADING 0
#endif
#ifndef LIGHT_COUNT
#define LIGHT_COUNT 1
#endif
#ifndef PATH_OFFSET
#define PATH_OFFSET 0.0  // curved units added to the eye path: pi in the spherical far pass
#endif

// CURVATURE: L as a float literal; ELLIPTIC: points are diameters, p ~ -p (material.js).
const float curvature = CURVATURE;
uniform float radius;     // source units per curved unit
uniform vec4 eye;         // the eye in the stored frame: (V C F)^-1 g
uniform mat4 model_view;  // anti * V * C * F: stored frame -> camera (normals shading)
uniform float anti;
uniform float depth_scale;

uniform vec4 base_color;
uniform vec3 emissive;
uniform float metallic;
uniform float roughness;
uniform float alpha_cutoff;
uniform int alpha_mode;  // 0 opaque, 1 mask, 2 blend
uniform float normal_scale;
uniform float occlusion_strength;

// One texture a slot, each with its coordinate set and KHR_texture_transform matrix.
uniform sampler2D base_map;
uniform sampler2D emissive_map;
uniform sampler2D metallic_roughness_map;
uniform sampler2D occlusion_map;
uniform sampler2D normal_map;
uniform int base_uv, emissive_uv, metallic_roughness_uv, occlusion_uv, normal_uv;
uniform mat3 base_transform, emissive_transform, metallic_roughness_transform,
    occlusion_transform, normal_transform;

uniform vec4 light_position[MAX_LIGHTS];   // the stored frame, like the eye
uniform vec4 light_direction[MAX_LIGHTS];  // spot axis, tangent at the light
uniform vec3 light_radiance[MAX_LIGHTS];   // colour * intensity / R^2
uniform vec2 light_cone[MAX_LIGHTS];       // cos outer, cos inner; x < -1.5 for point lights
uniform float light_range[MAX_LIGHTS];     // curved units; 0: unlimited
uniform vec3 ambient;
uniform float exposure;
uniform float fog_distance;  // curved units; 0: none
uniform vec3 fog_color;

in vec4 v_position;
#ifdef HAS_NORMALS
in vec4 v_normal;
#endif
#ifdef HAS_TANGENTS
in vec4 v_tangent;
in float v_handedness;
#endif
#ifdef HAS_UV
in vec2 v_uv0;
in vec2 v_uv1;
#endif
#ifdef HAS_COLORS
in vec4 v_color;
#endif

out vec4 frag_color;

// <a, b> = a^T J b, J = diag(1, 1, 1, L) (erratum 2: never dot/normalize on 4D vectors).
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
// Eq. 31 corrected (erratum 1): tangent at from toward to, metric length sin d, sinh d, d.
vec4 direction(vec4 from, vec4 to) {
  return curvature == 0.0 ? vec4(to.xyz - from.xyz, 0.0) : to - curvature * mdot(from, to) * from;
}

// Geodesic length from the eye to the drawn point p (on the geometry), curved units, in the
// stored frame: c = <p, eye> and s = |to_eye| (to_eye = direction(p, eye), which the caller has
// anyway: the view vector) are cos d and sin d (-cosh d and sinh d). Hyperbolic: asinh(s) near
// the eye, acosh(-c) beyond cosh d = 2, where s is a difference of large squares: float's
// relative precision at any distance.
float eye_path(vec4 p, vec4 to_eye) {
  if (curvature == 0.0) return length(to_eye.xyz);
  float c = mdot(p, eye);
  float s = sqrt(max(mdot(to_eye, to_eye), 0.0));
  if (curvature > 0.0) return atan(s, c) + PATH_OFFSET;
  return -c < 2.0 ? asinh(s) : acosh(-c);
}

// ACES filmic: Stephen Hill's fit of the ACES reference rendering and output transforms (sRGB
// primaries in and out), three.js's ACESFilmicToneMapping with its 1 / 0.6 scale (curvify-view's
// aces_filmic). Input: exposed linear radiance; output: display-linear [0, 1].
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
// The metric-orthogonal complement of p, n and t (the bitangent direction).
vec4 metric_cross(vec4 p, vec4 n, vec4 t) {
  vec4 c = cross4(p, n, t);
  return vec4(c.xyz, curvature * c.w);
}

#ifdef HAS_UV
vec2 coords(int set, mat3 transform) {
  return (transform * vec3(set == 0 ? v_uv0 : v_uv1, 1.0)).xy;
}
#endif

#ifdef HAS_NORMAL_MAP
// glTF normal mapping in the tangent space at p: the transported TANGENT where the file has one,
// else a frame from the screen-space derivatives of the point and the map's coordinates.
vec4 mapped_normal(vec4 p, vec4 n) {
  vec3 m = texture(normal_map, coords(normal_uv, normal_transform)).xyz * 2.0 - 1.0;
  m.xy *= normal_scale;
  vec4 t;
  float w = 1.0;
#ifdef HAS_TANGENTS
  t = to_tangent(p, v_tangent);
  w = v_handedness < 0.0 ? -1.0 : 1.0;
#else
  vec2 uv = coords(normal_uv, normal_transform);
  vec2 du = dFdx(uv), dv = dFdy(uv);
  float det = du.x * dv.y - dv.x * du.y;
  if (det == 0.0) return n;
  t = to_tangent(p, (dv.y * dFdx(v_position) - du.y * dFdy(v_position)) / det);
#endif
  t = unit(t - mdot(t, n) * n);
  if (mdot(t, t) <= 0.0) return n;
  vec4 b = unit(metric_cross(p, n, t)) * w;
  vec4 mapped = unit(m.x * t + m.y * b + m.z * n);
  return mdot(mapped, mapped) > 0.0 ? mapped : n;
}
#endif

// One light's contribution; called with constant indices (no loop: an index into a uniform
// array that the compiler cannot fold is slow on software rasterizers).
vec3 light(int i, vec4 p, vec4 n, vec4 V, vec3 kd, vec3 ks, float s) {
  vec4 l = light_position[i];
  vec4 axis = light_direction[i];
#ifdef ELLIPTIC
  if (mdot(p, l) < 0.0) {
    l = -l;
    axis = -axis;
  }
#endif
  vec4 Lv = direction(p, l);
  float att = mdot(Lv, Lv);  // sin^2 d, sinh^2 d, d^2 (erratum 4)
  if (att <= 0.0) return vec3(0.0);
  vec4 Lh = Lv * inversesqrt(att);
  float cos_t = mdot(n, Lh);
  if (cos_t <= 0.0) return vec3(0.0);
  float weight = 1.0;
#ifdef HAS_RANGED_LIGHTS  // compiled only when some light has one: even untaken, it costs
  if (light_range[i] > 0.0) {  // glTF's window on the length of the arc the light took
    float sd = sqrt(att);
    float d = curvature > 0.0 ? atan(sd, mdot(p, l)) + PATH_OFFSET
            : curvature < 0.0 ? asinh(sd) : sd;
    float q = d / light_range[i];
    float window = clamp(1.0 - q * q * q * q, 0.0, 1.0);
    weight = window * window;
  }
#endif
#ifdef HAS_SPOT_LIGHTS
  if (light_cone[i].x > -1.5) {
    float c = mdot(unit(direction(l, p)), axis);
    float cone = clamp((c - light_cone[i].x) / max(light_cone[i].y - light_cone[i].x, 1e-4), 0.0, 1.0);
    weight *= cone * cone;
  }
#endif
  float cos_h = max(mdot(n, unit(Lh + V)), 0.0);
  vec3 f = kd + ks * ((s + 8.0) / 8.0) * pow(cos_h, s);
  return f * cos_t * light_radiance[i] * (weight / att);
}

// Corrected Blinn-Phong at the drawn point p (normal n, V back along the viewing ray). The
// antipodal and far copies are shaded with their drawn coordinates, as in the paper's shaders;
// elliptic lights use the representative nearer p, so both images of a point look alike.
vec3 shade(vec4 p, vec4 n, vec4 V, vec3 albedo, float metal, float rough, float ao) {
  vec3 kd = albedo * (1.0 - metal);
  vec3 ks = mix(vec3(0.04), albedo, metal);
  float a = max(rough * rough, 1e-3);
  float s = max(2.0 / (a * a) - 2.0, 0.0);
  vec3 color = ambient * albedo * ao;
#define LIGHT(i) if (LIGHT_COUNT > i) color += light(i, p, n, V, kd, ks, s);
  LIGHT(0) LIGHT(1) LIGHT(2) LIGHT(3) LIGHT(4) LIGHT(5) LIGHT(6) LIGHT(7)
  return color;
}

void main() {
#ifdef HAS_COLORS
  vec4 base = base_color * v_color;
#else
  vec4 base = base_color;
#endif
#ifdef HAS_BASE_MAP
  base *= texture(base_map, coords(base_uv, base_transform));
#endif
#ifdef ALPHA_MASK  // only here: a shader that can discard loses the early depth test
  if (base.a < alpha_cutoff) discard;
#endif
  if (alpha_mode == 0) base.a = 1.0;

  vec4 p = to_geometry(v_position);
  vec4 to_eye = direction(p, eye);  // back along the viewing ray
#if SHADING == 3 || defined(HAS_FOG)
  float path = eye_path(p, to_eye);
#endif
  vec4 view = unit(to_eye);
  vec4 n;
#ifdef HAS_NORMALS
  n = unit(to_tangent(p, v_normal));
  if (!gl_FrontFacing) n = -n;  // only double-sided faces reach here from the back
#else
  vec4 m = cross4(v_position, dFdx(v_position), dFdy(v_position));
  n = unit(to_tangent(p, vec4(m.xyz, curvature * m.w)));
  if (mdot(n, view) < 0.0) n = -n;
#endif
#if defined(HAS_NORMAL_MAP) && SHADING != 3
  n = mapped_normal(p, n);
#endif

#if SHADING == 2
  vec3 color = (anti * (model_view * n)).xyz * 0.5 + 0.5;  // the camera-space normal
#elif SHADING == 3
  vec3 color = vec3(clamp(1.0 - path * depth_scale, 0.0, 1.0));
#elif SHADING == 1 || defined(UNLIT)
  vec3 color = base.rgb;
#else
  vec3 glow = emissive;
#ifdef HAS_EMISSIVE_MAP
  glow *= texture(emissive_map, coords(emissive_uv, emissive_transform)).rgb;
#endif
  float metal = metallic, rough = roughness, ao = 1.0;
#ifdef HAS_METALLIC_ROUGHNESS_MAP
  vec4 mr = texture(metallic_roughness_map, coords(metallic_roughness_uv, metallic_roughness_transform));
  rough *= mr.g;
  metal *= mr.b;
#endif
#ifdef HAS_OCCLUSION_MAP
  ao = 1.0 + occlusion_strength * (texture(occlusion_map, coords(occlusion_uv, occlusion_transform)).r - 1.0);
#endif
  vec3 color = (shade(p, n, view, base.rgb, metal, rough, ao) + glow) * exposure;
#ifdef TONE_MAP
  color = aces_filmic(color);
#endif
#endif
#ifdef HAS_FOG
  color = mix(fog_color, color, exp(-path / fog_distance));
#endif
  frag_color = vec4(color, base.a);
}
`;

// The output pass: the linear frame (premultiplied, as curvify-view's) to the canvas, clamped
// and sRGB-encoded like curvify-view's 8-bit images (lib/render/src/image.cpp).
export const outputVertexShader = /* glsl */ `
precision highp float;
in vec3 position;
out vec2 v_uv;
void main() {
  v_uv = position.xy * 0.5 + 0.5;
  gl_Position = vec4(position.xy, 0.0, 1.0);
}
`;

export const outputFragmentShader = /* glsl */ `
precision highp float;
uniform sampler2D frame;
in vec2 v_uv;
out vec4 frag_color;
float srgb(float linear) {
  float c = clamp(linear, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec4 c = texture(frame, v_uv);
  float un = c.a > 0.0 && c.a < 1.0 ? 1.0 / c.a : 1.0;  // straight alpha, as PNG output
  frag_color = vec4(srgb(c.r * un), srgb(c.g * un), srgb(c.b * un), clamp(c.a, 0.0, 1.0));
}
`;
