// The curved scene of one loaded file (docs/format.md): geometry and radius from the root
// extension, each node's local isometry, each primitive's frame, lights and cameras, and the
// per-frame work of curvify-view's renderer (lib/render/src/pose.cpp, renderer.cpp) done on the
// three.js objects: curved world matrices C = C_parent * M composed in double, the
// camera-relative V * C * F of every draw (and its negation for the antipodal / far copy) in
// the object's `curved` record (with the clip matrix P * anti * V * C * F, the eye and the lights
// in the primitive's stored frame), which the curved material hands to three.js per draw,
// culling by geodesic bounding balls, and the draw order. pose(time) poses the animations at
// a time as curvify-view's `--time` does (animation.js), with skins and morph targets (format
// version 3): per skinned draw the joints' motions K_j = (C_N F)^-1 C_j(t) B_j F in the stored
// frame, per morphed draw its weights, both for the vertex stage (shaders.js).
import { Matrix4, Quaternion, Vector3 } from 'three';

import { morphWeights, posedLocals } from './animation.js';
import { defaultLights } from './look.js';
import * as K from './math.js';
import { MAX_LIGHTS } from './shaders.js';

export const EXTENSION = 'CURVIFY_curved_space';
// The newest version of docs/format.md this reader knows. Drawing is the same for 1 and 2
// (they differ in how the writer maps normals; the stored ones are used as they are); 3 adds
// curved skins and 4D morph targets.
export const FORMAT_VERSION = 3;
// As curvify-view (lib/render/src/shaders.h): joints a skin's vertex stage takes, morph targets.
export const MAX_JOINTS = 128;
export const MAX_MORPH_TARGETS = 64;

// Passes per geometry: anti = -1 draws -p; spherical splits the depth range (far copy behind).
export function passesOf(geometry) {
  if (geometry === 'elliptic')
    return [
      { anti: 1, depth: [0, 1], pathOffset: 0 },
      { anti: -1, depth: [0, 1], pathOffset: 0 },
    ];
  if (geometry === 'spherical')
    return [
      { anti: 1, depth: [0, 0.5], pathOffset: 0 },
      { anti: -1, depth: [0.5, 1], pathOffset: Math.PI },
    ];
  return [{ anti: 1, depth: [0, 1], pathOffset: 0 }];
}

// The length of the viewing geodesic to a camera-space point (the shader's eye_path).
function eyePath(g, p) {
  const r = Math.hypot(p[0], p[1], p[2]);
  const L = K.curvatureSign(g);
  if (L > 0) return Math.atan2(r, p[3]);
  if (L < 0) return Math.atanh(Math.min(r / p[3], 1 - 1e-16));
  return r / p[3];
}

export function frameUniforms() {
  return {
    radius: { value: 1 },
    depth_scale: { value: 1 },
    // Per draw (set by the material's onBeforeRender from object.curved):
    anti: { value: 1 },
    eye: { value: new Float32Array([0, 0, 0, 1]) },
    model_view: { value: new Matrix4() },
    light_position: { value: new Float32Array(4 * MAX_LIGHTS) },
    light_direction: { value: new Float32Array(4 * MAX_LIGHTS) },
    light_radiance: { value: new Float32Array(3 * MAX_LIGHTS) },
    light_cone: { value: new Float32Array(2 * MAX_LIGHTS) },
    light_range: { value: new Float32Array(MAX_LIGHTS) },
    ambient: { value: new Float32Array(3) },
    exposure: { value: 1 },
    fog_distance: { value: 0 },
    fog_color: { value: new Float32Array(3) },
  };
}

const SHADING = { lit: 0, unlit: 1, normals: 2, depth: 3 };

export class CurvedSpace {
  // root: the root extension object; json: the glTF JSON.
  constructor(json, root, warn) {
    const where = `${EXTENSION}`;
    if (!K.GEOMETRIES.includes(root.geometry))
      throw new Error(`${where}.geometry must be euclidean, elliptic, spherical or hyperbolic`);
    if (!(typeof root.radius === 'number' && root.radius > 0 && isFinite(root.radius)))
      throw new Error(`${where}.radius must be a positive number`);
    if (root.mapping !== undefined && root.mapping !== 'exponential')
      throw new Error(`${where}.mapping '${root.mapping}' is not supported (only exponential)`);
    const version = root.version ?? 1;
    if (!(Number.isInteger(version) && version >= 1))
      throw new Error(`${where}.version must be a positive integer`);
    if (version > FORMAT_VERSION)
      warn(
        `${where}.version ${version} is newer than this reader knows (${FORMAT_VERSION}); read as ${FORMAT_VERSION}`,
      );
    this.version = version;
    this.json = json;
    this.geometry = root.geometry;
    this.radius = root.radius;
    this.placement = root.placement;
    this.tolerance = root.tolerance;
    this.warn = warn;
    this.frame = frameUniforms();
    this.passes = passesOf(this.geometry);
    this.nodes = (json.nodes || []).map((def) => this.readNode(def));
    this.draws = []; // filled by the plugin, in pose order
    this.lights = [];
    this.cameras = [];
    this.animations = []; // animation.js's loadAnimations (the plugin fills it)
    this.locals = null; // the posed local isometries (pose)
    this.time = 0;
  }

  // A node's stored isometry M, else the object rule of its fallback translation and rotation.
  readNode(def) {
    const t = new Vector3(),
      r = new Quaternion(),
      s = new Vector3();
    if (Array.isArray(def.matrix) && def.matrix.length === 16)
      new Matrix4().fromArray(def.matrix).decompose(t, r, s);
    if (def.translation) t.fromArray(def.translation);
    if (def.rotation) r.fromArray(def.rotation);
    const fallback = { t: [t.x, t.y, t.z], r: [r.x, r.y, r.z, r.w] };
    const ext = def.extensions?.[EXTENSION];
    let matrix = ext ? K.fromArray(ext.matrix) : null;
    if (ext && !matrix)
      this.warn(
        `node '${def.name ?? ''}': ${EXTENSION}.matrix is not 16 numbers; using its translation and rotation`,
      );
    return { def, matrix, fallback, object: null, children: def.children || [] };
  }

  // The scene's root nodes (every node that is nobody's child when there are no scenes).
  roots() {
    const scenes = this.json.scenes || [];
    const index = this.json.scene ?? 0;
    if (index < scenes.length) return scenes[index].nodes || [];
    const child = new Set(this.nodes.flatMap((n) => n.children));
    return this.nodes.map((_, i) => i).filter((i) => !child.has(i));
  }

  // Visits nodes depth first as curvify-view's pose_scene does: visit(index, C).
  walk(visit) {
    const stack = this.roots()
      .slice()
      .reverse()
      .map((node) => ({ node, parent: K.identity(), depth: 0 }));
    while (stack.length) {
      const { node, parent, depth } = stack.pop();
      if (!(node >= 0 && node < this.nodes.length) || depth > 1024) continue;
      const world = K.multiply(parent, this.local(node));
      visit(node, world);
      const children = this.nodes[node].children;
      for (let i = children.length - 1; i >= 0; --i)
        stack.push({ node: children[i], parent: world, depth: depth + 1 });
    }
  }

  // The local isometry at the posed time (pose), else the stored one.
  local(index) {
    return this.locals ? this.locals[index] : this.storedLocal(index);
  }

  // The stored matrix, else the object rule T(exp(t / R)) Rot(r) of the fallback TRS.
  storedLocal(index) {
    const n = this.nodes[index];
    return n.matrix || K.nodeIsometry(this.geometry, n.fallback.t, n.fallback.r, this.radius);
  }

  // Every node's curved world matrix from the posed locals, through its parents whether or not
  // the scene holds it (joints; curvify-view's posed_world_matrices).
  allWorlds() {
    const n = this.nodes.length;
    const parent = new Array(n).fill(-1);
    this.nodes.forEach((node, i) => {
      for (const c of node.children) if (c >= 0 && c < n && parent[c] < 0) parent[c] = i;
    });
    const world = new Array(n);
    const state = new Uint8Array(n); // 0 new, 1 in progress, 2 done
    for (let start = 0; start < n; ++start) {
      const chain = [];
      for (let i = start; i >= 0 && state[i] === 0; i = parent[i]) {
        state[i] = 1;
        chain.push(i);
      }
      for (let k = chain.length - 1; k >= 0; --k) {
        const i = chain[k],
          p = parent[i];
        world[i] = p >= 0 && state[p] === 2 ? K.multiply(world[p], this.local(i)) : this.local(i);
        state[i] = 2;
      }
    }
    return world;
  }

  // Poses the scene at `time` seconds of its animations (curvify-view's --time; 0 by default,
  // as there): the curved world matrices of every draw, light and camera, the joints' motions
  // of skinned draws and the weights of morphed ones.
  pose(time = 0) {
    this.time = time;
    this.locals = posedLocals(this, this.animations, time, (i) => this.storedLocal(i));
    const worlds = new Map();
    this.walk((node, world) => worlds.set(node, world));
    let all = null;
    for (const d of this.draws) {
      d.world = K.multiply(worlds.get(d.node) || K.identity(), d.frame);
      if (d.skin) {
        all ||= this.allWorlds();
        const storedInverse = K.inverse(this.geometry, d.world);
        for (let j = 0; j < d.skin.count; ++j) {
          const jn = d.skin.joints[j];
          const joint = jn >= 0 && jn < all.length ? all[jn] : K.identity();
          const motion = K.multiply(
            K.multiply(K.multiply(storedInverse, joint), d.skin.inverseBinds[j]),
            d.frame,
          );
          d.skin.motion.set(motion, 16 * j);
        }
      }
      if (d.morph) {
        const w = morphWeights(this.json, this.animations, d.node, time);
        d.morph.weights.fill(0);
        for (let k = 0; k < d.morph.targets && k < w.length; ++k) d.morph.weights[k] = w[k];
      }
    }
    for (const l of this.lights) {
      const C = worlds.get(l.node) || K.identity();
      l.position = K.apply(C, K.origin());
      l.direction = K.normalized(this.geometry, K.apply(C, [0, 0, -1, 0]));
    }
    for (const c of this.cameras) c.worldFromCamera = worlds.get(c.node) || K.identity();
    return this;
  }

  // The bounds of the posed scene (curvify-view's scene_bounds): the box of the points' log-map
  // coordinates, its centre as a point and the largest geodesic distance from it.
  bounds() {
    const g = this.geometry;
    let total = 0;
    for (const d of this.draws) total += d.positions.count;
    const step = Math.max(1, Math.floor(total / 200000));
    const lo = [Infinity, Infinity, Infinity],
      hi = [-Infinity, -Infinity, -Infinity];
    const points = [];
    for (const d of this.draws) {
      const a = d.positions;
      for (let i = 0; i < a.count; i += step) {
        const p = K.projectToGeometry(
          g,
          K.apply(d.world, [a.getX(i), a.getY(i), a.getZ(i), a.getW(i)]),
        );
        const x = K.logMap(g, p);
        for (let c = 0; c < 3; ++c) {
          lo[c] = Math.min(lo[c], x[c]);
          hi[c] = Math.max(hi[c], x[c]);
        }
        points.push(p);
      }
    }
    if (!points.length) return { center: K.origin(), radius: 0.5 };
    const center = K.expMap(
      g,
      [0, 1, 2].map((c) => 0.5 * (lo[c] + hi[c])),
    );
    let radius = 0;
    for (const p of points) radius = Math.max(radius, K.distance(g, center, p));
    return { center, radius: radius > 0 ? radius : 1e-3 };
  }

  // Everything one frame needs before three.js draws it: matrices, culling, order, lights.
  // view: { worldFromCamera, yfov, near, far, focus } (curved units); frame: { shading, ambient,
  // exposure (a number), toneMap (bool), fog, background, reversed (depth) }.
  prepare(view, aspect, frame) {
    const g = this.geometry;
    const R = this.radius;
    const V = K.inverse(g, view.worldFromCamera);
    const u = this.frame;
    u.radius.value = R;
    u.depth_scale.value = 1 / (view.far + (g === 'spherical' ? Math.PI : 0));
    u.ambient.value.fill(frame.ambient);
    u.exposure.value = frame.exposure;
    u.fog_distance.value = frame.fog > 0 ? frame.fog / R : 0;
    u.fog_color.value.set(frame.background.slice(0, 3));

    // Lights in camera space (double); each draw carries them on to its stored frame. Without
    // lights of its own the scene gets the default rig (look.js).
    const lights = [];
    let ranged = false,
      spots = false;
    for (const l of this.lights.length ? this.lights : defaultLights(this, view)) {
      if (lights.length >= MAX_LIGHTS) break;
      const k = l.intensity / (R * R);
      const spot = l.type === 'spot';
      const n = lights.length;
      lights.push({ position: K.apply(V, l.position), direction: K.apply(V, l.direction) });
      u.light_radiance.value.set(
        l.color.map((c) => c * k),
        3 * n,
      );
      u.light_cone.value.set(
        spot ? [Math.cos(l.outerCone), Math.cos(l.innerCone)] : [-2, -1],
        2 * n,
      );
      u.light_range.value[n] = l.range / R;
      ranged ||= l.range > 0;
      spots ||= spot;
    }
    this.setVariant({
      LIGHT_COUNT: lights.length,
      HAS_RANGED_LIGHTS: ranged,
      HAS_SPOT_LIGHTS: spots,
      SHADING: SHADING[frame.shading] ?? 0,
      HAS_FOG: frame.fog > 0,
      TONE_MAP: !!frame.toneMap,
    });
    const P = (frame.reversed ? K.perspectiveReversed : K.perspective)(
      g,
      view.yfov,
      aspect,
      view.near,
      view.far,
    );

    // Per draw and pass: the camera-relative matrices in double, rounded to float only by the
    // upload; the eye and the lights in the stored frame; culling against the frustum's side
    // planes; the order curvify-view draws in (solid front to back, blended back to front,
    // across all passes).
    const sy = Math.tan(0.5 * view.yfov),
      sx = aspect * sy;
    const planes = [
      [1 / sx, 0, -1],
      [-1 / sx, 0, -1],
      [0, 1 / sy, -1],
      [0, -1 / sy, -1],
    ].map((n) => {
      const l = Math.hypot(n[0], n[1], n[2]);
      return [n[0] / l, n[1] / l, n[2] / l];
    });
    const solid = [],
      blended = [];
    for (let k = 0; k < this.passes.length; ++k) {
      const pass = this.passes[k];
      for (const d of this.draws) {
        const object = d.objects[k];
        if (!object) continue;
        const cameraFromStored = K.multiply(V, d.world);
        const MV = cameraFromStored.map((x) => x * pass.anti);
        const c = object.curved;
        c.anti = pass.anti;
        c.modelView.fromArray(MV);
        c.clip.fromArray(K.multiply(P, MV));
        const storedFromCamera = K.inverse(g, cameraFromStored);
        c.eye.set(K.column(storedFromCamera, 3));
        lights.forEach((l, i) => {
          c.lightPosition.set(K.apply(storedFromCamera, l.position), 4 * i);
          c.lightDirection.set(K.apply(storedFromCamera, l.direction), 4 * i);
        });
        // Skinned and morphed vertices leave the stored pose's ball: always drawn.
        object.userData.inFrustum =
          !d.ball || this.ballInFrustum(K.apply(MV, d.ball.center), d.ball.radius, planes);
        const item = { path: eyePath(g, K.apply(MV, d.center)) + pass.pathOffset, object };
        (d.blended ? blended : solid).push(item);
      }
    }
    solid.sort((a, b) => a.path - b.path); // Array.prototype.sort is stable
    blended.sort((a, b) => b.path - a.path);
    solid.forEach((item, i) => (item.object.renderOrder = i));
    blended.forEach((item, i) => (item.object.renderOrder = i));
  }

  // The frame's compile-time choices in every curved material (a recompile when they change:
  // the light count, the shading mode or fog on/off; a loop of fixed length and no unused
  // branch make the fragment stage measurably cheaper on software rasterizers).
  setVariant(variant) {
    const key = JSON.stringify(variant);
    if (key === this.variantKey) return;
    this.variantKey = key;
    const materials = new Set(this.draws.flatMap((d) => d.objects.map((o) => o.material)));
    for (const m of materials) {
      for (const [name, value] of Object.entries(variant)) {
        if (value === false) delete m.defines[name];
        else m.defines[name] = value === true ? 1 : value;
      }
      m.needsUpdate = true;
    }
  }

  // Whether a geodesic ball (camera-space centre c, radius r) reaches inside the frustum's four
  // side planes, geodesic planes through the eye with unit normals n (w = 0): the signed
  // distance s from c to such a plane satisfies <n, c> = sin s, sinh s or s, so the ball lies
  // wholly outside when <n, c> < -sin r (-sinh r, -r). No near/far test: that is depth clipping.
  ballInFrustum(c, r, planes) {
    const g = this.geometry;
    if (K.isCompact(g) && r >= Math.PI / 2) return true;
    const reach = g === 'hyperbolic' ? Math.sinh(r) : K.isCompact(g) ? Math.sin(r) : r;
    const norm = g === 'euclidean' ? c[3] : Math.sqrt(Math.abs(K.mdot(g, c, c)));
    for (const n of planes)
      if ((n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) / norm < -reach) return false;
    return true;
  }
}
