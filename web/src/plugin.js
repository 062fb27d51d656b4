// The GLTFLoader plugin: reads CURVIFY_curved_space (docs/format.md) and turns every primitive
// that has _POSITION4D into a curved-space draw.
//
//   const loader = new GLTFLoader().register((parser) => new CurvedSpacePlugin(parser));
//   const gltf = await loader.loadAsync(url);
//   gltf.userData.curvedSpace  // a CurvedSpace (space.js): geometry, radius, draws, lights, cameras
//
// Files without the extension load untouched (gltf.userData.curvedSpace is undefined).
// What changes on the loaded objects: each curved primitive's material becomes a curved
// RawShaderMaterial (material.js); CurvedSpace.prepare sets its camera-relative matrices, eye
// and lights (object.curved) every frame, and its matrixWorld stays the identity; its frustum
// test is the geodesic bounding ball's; in elliptic and spherical space a second object (same
// geometry) beside it draws the antipodal / far copy.
// Primitives without _POSITION4D are hidden: they have no curved position.
// Format version 3: a skinned primitive (JOINTS_0, WEIGHTS_0, a skin with curved inverse bind
// matrices) and a primitive whose targets carry _POSITION4D deltas deform in the vertex stage;
// the animations are sampled by animation.js (CurvedSpace.pose(time)), not by three.js.
import { DataTexture, FloatType, Matrix4, NearestFilter, RGBAFormat } from 'three';

import { loadAnimations } from './animation.js';
import * as K from './math.js';
import { CurvedMaterials } from './material.js';
import { MAX_LIGHTS, MORPH_TEXTURE_WIDTH } from './shaders.js';
import { CurvedSpace, EXTENSION, MAX_JOINTS, MAX_MORPH_TARGETS } from './space.js';

export class CurvedSpacePlugin {
  constructor(parser, { warn } = {}) {
    this.name = EXTENSION;
    this.parser = parser;
    this.warn = warn || ((message) => console.warn(`curvify: ${message}`));
  }

  async afterRoot(gltf) {
    const json = this.parser.json;
    const root = json.extensions?.[EXTENSION];
    if (!root) return;
    const space = new CurvedSpace(json, root, this.warn);
    space.animations = await loadAnimations(json, (i) => this.parser.getDependency('accessor', i));
    const materials = new CurvedMaterials(this.parser, space.geometry, space.frame, this.warn);
    const associations = this.parser.associations;

    // The three.js objects of nodes and of (node, primitive) pairs.
    const primitives = new Map();
    gltf.scene.traverse((object) => {
      const a = associations.get(object);
      if (a && a.nodes !== undefined && space.nodes[a.nodes]) space.nodes[a.nodes].object = object;
    });
    gltf.scene.traverse((object) => {
      const a = associations.get(object);
      if (!a || a.primitives === undefined) return;
      let up = object;
      while (up && associations.get(up)?.nodes === undefined) up = up.parent;
      if (up) primitives.set(`${associations.get(up).nodes}/${a.primitives}`, object);
    });

    const work = [];
    space.walk((nodeIndex) => {
      const node = json.nodes[nodeIndex];
      if (node.mesh !== undefined) {
        const mesh = json.meshes[node.mesh];
        mesh.primitives.forEach((prim, p) => {
          const object = primitives.get(`${nodeIndex}/${p}`);
          if (!object) return;
          if (prim.attributes._POSITION4D === undefined) {
            this.warn(`meshes[${node.mesh}].primitives[${p}] has no _POSITION4D; not drawn`);
            object.visible = false;
            return;
          }
          const draw = { node: nodeIndex, mesh: node.mesh, primitive: p, objects: [] };
          space.draws.push(draw);
          work.push(this.makeDraw(space, materials, draw, prim, object));
        });
      }
      const light = node.extensions?.KHR_lights_punctual?.light;
      if (light !== undefined) {
        const def = json.extensions?.KHR_lights_punctual?.lights?.[light];
        if (def && (def.type === 'point' || def.type === 'spot')) {
          space.lights.push({
            node: nodeIndex,
            type: def.type,
            color: def.color || [1, 1, 1],
            intensity: def.intensity ?? 1,
            range: def.range ?? 0,
            innerCone: def.spot?.innerConeAngle ?? 0,
            outerCone: def.spot?.outerConeAngle ?? Math.PI / 4,
          });
        } else if (def) {
          this.warn(
            `lights[${light}] is ${def.type}; curved space has no directional light (convert it to a point light)`,
          );
        }
      }
      if (node.camera !== undefined) {
        const cam = (json.cameras || [])[node.camera];
        if (cam && cam.type === 'perspective') {
          const p = cam.perspective || {};
          space.cameras.push({
            node: nodeIndex,
            camera: node.camera,
            name: cam.name || node.name || '',
            yfov: p.yfov > 0 ? p.yfov : 0.8,
            znear: p.znear ?? 0,
            zfar: p.zfar ?? 0,
          });
        } else if (cam) {
          this.warn(`cameras[${node.camera}] is ${cam.type}; only perspective cameras are used`);
        }
      }
    });
    await Promise.all(work);
    space.pose();
    gltf.userData.curvedSpace = space;
  }

  async makeDraw(space, materials, draw, prim, object) {
    const geometry = object.geometry;
    const positions = geometry.getAttribute('_position4d');
    draw.positions = positions;
    const ext = prim.extensions?.[EXTENSION];
    draw.frame = (ext && K.fromArray(ext.frame)) || K.identity();
    const hasNormals = geometry.hasAttribute('_normal4d');
    const hasTangents =
      hasNormals &&
      geometry.hasAttribute('_tangent4d') &&
      geometry.getAttribute('tangent')?.itemSize === 4;
    const hasColors = geometry.hasAttribute('color');
    const materialIndex = prim.material ?? -1;
    draw.skin = readSkin(space, draw, geometry, this.warn);
    draw.morph = await readMorphs(this.parser, prim, positions.count);
    draw.blended = (space.json.materials || [])[materialIndex]?.alphaMode === 'BLEND';
    draw.triangles = triangles(object, geometry);

    // The mean stored point (for the draw order, as curvify-view) and a geodesic ball around
    // it that holds every vertex (for culling; elliptic: of this representative, on S^3).
    const g = space.geometry;
    const mean = [0, 0, 0, 0];
    for (let i = 0; i < positions.count; ++i) {
      mean[0] += positions.getX(i);
      mean[1] += positions.getY(i);
      mean[2] += positions.getZ(i);
      mean[3] += positions.getW(i);
    }
    const n = Math.max(positions.count, 1);
    draw.center = mean.map((c) => c / n);
    const center = K.projectToGeometry(g, draw.center);
    const metric = g === 'elliptic' ? 'spherical' : g;
    let radius = 0;
    for (let i = 0; i < positions.count; ++i) {
      const p = K.projectToGeometry(g, [
        positions.getX(i),
        positions.getY(i),
        positions.getZ(i),
        positions.getW(i),
      ]);
      radius = Math.max(radius, K.distance(metric, center, p));
    }
    // Deforming draws have no ball (not culled): their vertices leave the stored pose.
    draw.ball = draw.skin || draw.morph ? null : { center, radius: radius * (1 + 1e-6) + 1e-7 };

    const copies = space.passes.map((pass, k) => {
      const o = k === 0 ? object : object.clone(false);
      if (k > 0) {
        o.name = `${object.name} (${g === 'elliptic' ? 'antipodal' : 'far'} copy)`;
        object.parent.add(o);
      }
      // three.js flips the winding of an object whose matrixWorld's 3x3 block has a negative
      // determinant (a mirrored affine transform). A 4D isometry's block can (the negated
      // antipodal copy always flips its sign), yet no 4D isometry of det +1 mirrors anything:
      // matrixWorld stays the identity, and the camera-relative clip matrix goes to the GPU as
      // modelViewMatrix through the material's onBeforeRender (material.js).
      o.matrixAutoUpdate = false;
      o.matrixWorldAutoUpdate = false;
      o.matrix.identity();
      o.matrixWorld.identity();
      // Per draw, set by CurvedSpace.prepare, read by the material's onBeforeRender.
      o.curved = {
        anti: pass.anti,
        draw,
        clip: new Matrix4(),
        modelView: new Matrix4(),
        eye: new Float32Array([0, 0, 0, 1]),
        lightPosition: new Float32Array(4 * MAX_LIGHTS),
        lightDirection: new Float32Array(4 * MAX_LIGHTS),
      };
      o.frustumCulled = true;
      o.intersectsFrustum = function () {
        return this.userData.inFrustum !== false;
      };
      if (g === 'spherical') {
        // The far copy goes into the far half of the depth range (three.js does not track
        // depthRange; CurvedRenderer restores it after the frame).
        o.onBeforeRender = (renderer) =>
          renderer.getContext().depthRange(pass.depth[0], pass.depth[1]);
      }
      return o;
    });
    const built = await Promise.all(
      space.passes.map((pass) =>
        materials.get(materialIndex, {
          hasNormals,
          hasTangents,
          hasColors,
          joints: draw.skin ? draw.skin.count : 0,
          eightInfluences: !!draw.skin?.eight,
          morphTargets: draw.morph ? draw.morph.targets : 0,
          farCopy: pass.pathOffset > 0,
        }),
      ),
    );
    copies.forEach((o, k) => (o.material = built[k]));
    draw.objects = copies;
  }
}

// The curved skin of a draw (docs/format.md, section 8.1), or null: its node's skin with
// curved inverse bind matrices and the primitive's JOINTS_0 and WEIGHTS_0, and JOINTS_1 and
// WEIGHTS_1 where both are there (8 influences, as curvify-view).
function readSkin(space, draw, geometry, warn) {
  const node = space.json.nodes[draw.node];
  if (node.skin === undefined) return null;
  const skin = (space.json.skins || [])[node.skin];
  const joints = geometry.getAttribute('skinIndex');
  const weights = geometry.getAttribute('skinWeight');
  if (!skin || !joints || !weights || joints.itemSize !== 4 || weights.itemSize !== 4) return null;
  const list = skin.extensions?.[EXTENSION]?.inverseBindMatrices;
  if (list === undefined) return null; // versions 1 and 2: drawn in the stored pose
  const at = `skins[${node.skin}].extensions.${EXTENSION}.inverseBindMatrices`;
  const jointNodes = skin.joints || [];
  if (!Array.isArray(list) || list.length !== jointNodes.length) {
    warn(
      `${at}: not an array of ${jointNodes.length} matrices (one per joint); drawn in its stored pose`,
    );
    return null;
  }
  const inverseBinds = list.map((m) => K.fromArray(m));
  const bad = inverseBinds.findIndex((m) => !m);
  if (bad >= 0) {
    warn(`${at}[${bad}]: not 16 numbers; drawn in its stored pose`);
    return null;
  }
  const count = Math.min(jointNodes.length, MAX_JOINTS);
  if (jointNodes.length > MAX_JOINTS)
    warn(`skins[${node.skin}] has ${jointNodes.length} joints; the first ${MAX_JOINTS} are used`);
  const j1 = geometry.getAttribute('joints_1'), w1 = geometry.getAttribute('weights_1');
  const eight = !!j1 && !!w1 && j1.itemSize === 4 && w1.itemSize === 4;
  return { joints: jointNodes, inverseBinds, count, eight, motion: new Float32Array(16 * count) };
}

// The 4D morph targets of a draw (docs/format.md, section 4.1), or null: the leading targets
// with a _POSITION4D delta of the primitive's vertex count (and their _NORMAL4D deltas, zero
// where absent) in a float texture, as curvify-view uploads them.
async function readMorphs(parser, prim, vertices) {
  const json = parser.json;
  const chosen = [];
  for (const target of prim.targets || []) {
    const p = target._POSITION4D;
    if (p === undefined || json.accessors?.[p]?.count !== vertices) break;
    const n = target._NORMAL4D;
    chosen.push([p, n !== undefined && json.accessors?.[n]?.count === vertices ? n : undefined]);
  }
  if (!chosen.length) return null;
  const targets = Math.min(chosen.length, MAX_MORPH_TARGETS);
  const texels = 2 * targets * vertices;
  const width = Math.min(MORPH_TEXTURE_WIDTH, texels);
  const height = Math.ceil(texels / width);
  const data = new Float32Array(4 * width * height);
  const get = (index) => parser.getDependency('accessor', index);
  for (let k = 0; k < targets; ++k) {
    const [p, n] = chosen[k];
    const parts = [await get(p), n === undefined ? null : await get(n)];
    parts.forEach((a, part) => {
      if (!a) return;
      const base = 4 * (2 * k + part) * vertices;
      for (let i = 0; i < vertices; ++i)
        for (let c = 0; c < 4; ++c)
          data[base + 4 * i + c] = c < a.itemSize ? a.getComponent(i, c) : 0;
    });
  }
  const texture = new DataTexture(data, width, height, RGBAFormat, FloatType);
  texture.minFilter = texture.magFilter = NearestFilter;
  texture.generateMipmaps = false;
  texture.needsUpdate = true;
  return { targets, vertices, texture, weights: new Float32Array(targets) };
}

function triangles(object, geometry) {
  const count = geometry.index
    ? geometry.index.count
    : (geometry.getAttribute('position')?.count ?? 0);
  if (!object.isMesh) return 0;
  return Math.floor(count / 3);
}
