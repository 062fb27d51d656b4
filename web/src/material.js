// Curved-space materials: a RawShaderMaterial per glTF material (and per attribute set and
// pass), with the factors read from the glTF JSON as curvify-view reads them
// (lib/render/src/gpu_scene.cpp) and the textures three.js's GLTFLoader decoded.
import {
  CustomBlending,
  DoubleSide,
  FrontSide,
  GLSL3,
  LessDepth,
  Matrix3,
  NoBlending,
  NoColorSpace,
  OneFactor,
  OneMinusSrcAlphaFactor,
  RawShaderMaterial,
  SRGBColorSpace,
  SrcAlphaFactor,
} from 'three';

import { curvatureSign } from './math.js';
import { fragmentShader, MORPH_TEXTURE_WIDTH, vertexShader } from './shaders.js';

// KHR_texture_transform as a column-major 3x3 matrix: uv' = T(offset) R(rotation) S(scale) uv,
// R turning the UVs counter-clockwise in the image's (u right, v down) frame (the glTF
// extension's shader; curvify-view's texture_transform).
export function textureTransform(extension) {
  const e = extension || {};
  const offset = Array.isArray(e.offset) ? e.offset : [0, 0];
  const scale = Array.isArray(e.scale) ? e.scale : [1, 1];
  const rotation = typeof e.rotation === 'number' ? e.rotation : 0;
  const c = Math.cos(rotation),
    s = Math.sin(rotation);
  const m = new Matrix3();
  m.fromArray([
    c * scale[0],
    -s * scale[0],
    0,
    s * scale[1],
    c * scale[1],
    0,
    offset[0],
    offset[1],
    1,
  ]);
  return m;
}

const SLOTS = [
  // uniform prefix, define, glTF texture info getter, sRGB
  ['base', 'HAS_BASE_MAP', (m) => m.pbrMetallicRoughness?.baseColorTexture, true],
  ['emissive', 'HAS_EMISSIVE_MAP', (m) => m.emissiveTexture, true],
  [
    'metallic_roughness',
    'HAS_METALLIC_ROUGHNESS_MAP',
    (m) => m.pbrMetallicRoughness?.metallicRoughnessTexture,
    false,
  ],
  ['occlusion', 'HAS_OCCLUSION_MAP', (m) => m.occlusionTexture, false],
  ['normal', 'HAS_NORMAL_MAP', (m) => m.normalTexture, false],
];

// The default material of a primitive without one: a neutral diffuse white (curvify-view's).
const DEFAULT_MATERIAL = { pbrMetallicRoughness: { metallicFactor: 0 } };

// Builds and caches curved materials for one loaded file.
export class CurvedMaterials {
  constructor(parser, geometry, frameUniforms, warn) {
    this.parser = parser;
    this.geometry = geometry;
    this.json = parser.json;
    this.frame = frameUniforms;
    this.warn = warn;
    this.textures = new Map(); // "index:srgb" -> Promise<Texture|null>
    this.materials = new Map(); // key -> Promise<RawShaderMaterial>
  }

  // The texture of a glTF texture index in the colour space its slot needs: base colour and
  // emission are sRGB, the others linear data (one three.js Texture each; they share the image).
  texture(index, srgb) {
    const key = `${index}:${srgb}`;
    if (!this.textures.has(key)) {
      const want = srgb ? SRGBColorSpace : NoColorSpace;
      this.textures.set(
        key,
        this.parser.getDependency('texture', index).then(
          (t) => {
            if (!t) return null;
            if (t.colorSpace === want) return t;
            const copy = t.clone();
            copy.colorSpace = want;
            return copy;
          },
          () => null,
        ),
      );
    }
    return this.textures.get(key);
  }

  // flags: { hasNormals, hasTangents, hasColors, joints, eightInfluences, morphTargets, farCopy }
  // (joints: the skin's joint count, 0 unskinned; eightInfluences: JOINTS_1 / WEIGHTS_1 too;
  // morphTargets: 4D targets, 0 none)
  get(materialIndex, flags) {
    const f = flags;
    const key = `${materialIndex}|${f.hasNormals}|${f.hasTangents}|${f.hasColors}|${f.joints}|${f.eightInfluences}|${f.morphTargets}|${f.farCopy}`;
    if (!this.materials.has(key)) this.materials.set(key, this.build(materialIndex, flags));
    return this.materials.get(key);
  }

  async build(
    materialIndex,
    { hasNormals, hasTangents, hasColors, joints, eightInfluences, morphTargets, farCopy },
  ) {
    const def = (this.json.materials || [])[materialIndex] || DEFAULT_MATERIAL;
    const pbr = def.pbrMetallicRoughness || {};
    const ext = def.extensions || {};
    const strength = ext.KHR_materials_emissive_strength?.emissiveStrength ?? 1;
    const emissive = def.emissiveFactor || [0, 0, 0];
    const alphaMode = def.alphaMode === 'MASK' ? 1 : def.alphaMode === 'BLEND' ? 2 : 0;
    const defines = {};
    const uniforms = {
      ...this.frame,
      base_color: { value: Float32Array.from(pbr.baseColorFactor || [1, 1, 1, 1]) },
      emissive: { value: Float32Array.from(emissive.map((c) => c * strength)) },
      metallic: { value: pbr.metallicFactor ?? 1 },
      roughness: { value: pbr.roughnessFactor ?? 1 },
      alpha_mode: { value: alphaMode },
      alpha_cutoff: { value: def.alphaCutoff ?? 0.5 },
      normal_scale: { value: def.normalTexture?.scale ?? 1 },
      occlusion_strength: { value: def.occlusionTexture?.strength ?? 1 },
    };
    for (const [slot, define, info, srgb] of SLOTS) {
      const t = info(def);
      uniforms[`${slot}_map`] = { value: null };
      uniforms[`${slot}_uv`] = { value: 0 };
      uniforms[`${slot}_transform`] = { value: new Matrix3() };
      if (!t || typeof t.index !== 'number') continue;
      if (slot === 'normal' && !hasNormals) continue; // nothing to perturb: the face normal as is
      const texture = await this.texture(t.index, srgb);
      if (!texture) continue;
      const transform = t.extensions?.KHR_texture_transform;
      let set = t.texCoord ?? 0;
      if (transform && typeof transform.texCoord === 'number') set = transform.texCoord;
      if (set > 1) this.warn(`TEXCOORD_${set} not supported; using TEXCOORD_1`);
      uniforms[`${slot}_map`].value = texture;
      uniforms[`${slot}_uv`].value = Math.min(Math.max(set, 0), 1);
      uniforms[`${slot}_transform`].value = textureTransform(transform);
      defines[define] = 1;
    }
    if (Object.keys(defines).length) defines.HAS_UV = 1;
    if (hasNormals) defines.HAS_NORMALS = 1;
    if (defines.HAS_NORMAL_MAP && hasTangents) defines.HAS_TANGENTS = 1;
    if (hasColors) defines.HAS_COLORS = 1;
    if (ext.KHR_materials_unlit) defines.UNLIT = 1;
    defines.CURVATURE = curvatureSign(this.geometry).toFixed(1);
    if (this.geometry === 'elliptic') defines.ELLIPTIC = 1;
    if (alphaMode === 1) defines.ALPHA_MASK = 1;
    if (farCopy) defines.PATH_OFFSET = Math.PI.toFixed(9);
    // Skins and morph targets (per draw: the joints' motions, the weights, the deltas).
    if (joints > 0) {
      defines.JOINT_COUNT = joints;
      if (eightInfluences) defines.EIGHT_INFLUENCES = 'true';
      uniforms.joint_motion = { value: new Float32Array(16 * joints) };
    }
    if (morphTargets > 0) {
      defines.MORPH_TARGETS = morphTargets;
      defines.MORPH_TEXTURE_WIDTH = MORPH_TEXTURE_WIDTH;
      uniforms.morph_weight = { value: new Float32Array(morphTargets) };
      uniforms.morph_deltas = { value: null };
      uniforms.morph_vertices = { value: 0 };
    }

    const material = new RawShaderMaterial({
      name: (def.name || `material_${materialIndex}`) + (farCopy ? ' (far copy)' : ''),
      glslVersion: GLSL3,
      vertexShader,
      fragmentShader,
      uniforms,
      defines,
      side: def.doubleSided ? DoubleSide : FrontSide,
      depthFunc: LessDepth,
      transparent: alphaMode === 2,
      depthWrite: alphaMode !== 2,
      blending: alphaMode === 2 ? CustomBlending : NoBlending,
      blendSrc: SrcAlphaFactor,
      blendDst: OneMinusSrcAlphaFactor,
      blendSrcAlpha: OneFactor,
      blendDstAlpha: OneMinusSrcAlphaFactor,
      forceSinglePass: true, // a blended double-sided surface in one draw, as curvify-view does
    });
    // The values of attributes a primitive lacks (curvify-view's glVertexAttrib defaults).
    material.defaultAttributeValues = {
      color: [1, 1, 1, 1],
      uv: [0, 0],
      uv1: [0, 0],
      _normal4d: [0, 0, 0, 0],
      _tangent4d: [0, 0, 0, 0],
      tangent: [0, 0, 0, 1],
      skinIndex: [0, 0, 0, 0],
      skinWeight: [0, 0, 0, 0],
    };
    // Per draw (CurvedSpace.prepare, in double): the clip matrix P * anti * V * C * F in place of
    // the modelViewMatrix three.js just computed from matrixWorld, and the eye, the lights and
    // the stored-to-camera matrix for the fragment stage; uniformsNeedUpdate uploads them.
    material.onBeforeRender = (renderer, scene, camera, geometry, object) => {
      const c = object.curved;
      if (!c) return;
      object.modelViewMatrix.copy(c.clip);
      const u = material.uniforms;
      u.anti.value = c.anti;
      u.eye.value = c.eye;
      u.model_view.value = c.modelView;
      u.light_position.value = c.lightPosition;
      u.light_direction.value = c.lightDirection;
      if (u.joint_motion) u.joint_motion.value = c.draw.skin.motion;
      if (u.morph_weight) {
        u.morph_weight.value = c.draw.morph.weights;
        u.morph_deltas.value = c.draw.morph.texture;
        u.morph_vertices.value = c.draw.morph.vertices;
      }
      material.uniformsNeedUpdate = true;
    };
    material.userData.gltfMaterial = materialIndex;
    return material;
  }
}
