// Posing a curved scene at a time, as curvify-view does (lib/scene/src/curved_pose.cpp;
// docs/format.md, sections 3, 4.1, 5 and 8.1): glTF 2.0 animation sampling (linear with slerp
// for rotations, step, cubic spline; clamped at the first and last key), every animation of the
// file at the same time (a later channel on the same node and path wins), node local isometries
// by the object rule of their sampled translation and rotation, and morph weights.
// Not three.js's AnimationMixer: it blends actions that drive the same node (the Fox's three
// clips would be averaged) and loops them, where curvify-view's `--time T` clamps and overrides.
import * as K from './math.js';

// An accessor as a flat array of numbers (normalized integers mapped to [0, 1] / [-1, 1]) and
// its number of components; from the BufferAttribute GLTFLoader decoded.
function flat(attribute) {
  const n = attribute.itemSize;
  const out = new Float64Array(attribute.count * n);
  for (let i = 0; i < attribute.count; ++i)
    for (let c = 0; c < n; ++c) out[i * n + c] = attribute.getComponent(i, c);
  return { values: out, components: n, count: attribute.count };
}

// The animation data of a file: per animation its channels with their samplers' keys.
// accessor(index) -> Promise<BufferAttribute> (GLTFLoader's parser.getDependency).
export async function loadAnimations(json, accessor) {
  const loaded = new Map();
  const get = (index) => {
    if (!loaded.has(index)) loaded.set(index, accessor(index).then(flat));
    return loaded.get(index);
  };
  const animations = [];
  for (const a of json.animations || []) {
    const channels = [];
    for (const ch of a.channels || []) {
      const s = (a.samplers || [])[ch.sampler];
      const node = ch.target?.node;
      if (!s || !(node >= 0 && node < (json.nodes || []).length)) continue;
      channels.push({
        node,
        path: ch.target.path,
        interpolation: s.interpolation || 'LINEAR',
        input: await get(s.input),
        output: await get(s.output),
      });
    }
    animations.push(channels);
  }
  return animations;
}

// One channel's value at time t: `components` numbers (3 translation, 4 rotation, the target
// count for weights); zeros where the output is too short (curvify-view's sample_values).
export function sampleChannel(ch, t, components, rotation) {
  const input = ch.input.values;
  const out = ch.output;
  const keys = ch.input.count;
  const cubic = ch.interpolation === 'CUBICSPLINE';
  const stride = cubic ? 3 : 1; // in-tangent, value, out-tangent
  // Morph weights are SCALAR outputs, `components` scalars per key.
  const grouped = out.components === 1 && components > 1;
  if (keys === 0 || out.count < keys * stride * (grouped ? components : 1))
    return new Array(components).fill(0);
  const value = (key, part) => {
    const e = key * stride + part;
    const v = new Array(components);
    for (let c = 0; c < components; ++c)
      v[c] = grouped
        ? out.values[e * components + c]
        : c < out.components
          ? out.values[e * out.components + c]
          : 0;
    return v;
  };
  const mid = cubic ? 1 : 0;
  if (t <= input[0]) return value(0, mid);
  if (t >= input[keys - 1]) return value(keys - 1, mid);
  let k = 0;
  while (k + 1 < keys && input[k + 1] <= t) ++k;
  const t0 = input[k],
    t1 = input[k + 1];
  const dt = t1 - t0;
  const u = dt > 0 ? (t - t0) / dt : 0;
  if (ch.interpolation === 'STEP') return value(k, 0);
  const a = value(k, mid),
    b = value(k + 1, mid);
  if (cubic) {
    const outTangent = value(k, 2),
      inTangent = value(k + 1, 0);
    const u2 = u * u,
      u3 = u2 * u;
    return a.map(
      (_, c) =>
        (2 * u3 - 3 * u2 + 1) * a[c] +
        (u3 - 2 * u2 + u) * dt * outTangent[c] +
        (-2 * u3 + 3 * u2) * b[c] +
        (u3 - u2) * dt * inTangent[c],
    );
  }
  if (rotation) {
    // slerp, the shorter way
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const sign = d < 0 ? -1 : 1;
    d = Math.abs(d);
    let wa = 1 - u,
      wb = u;
    if (d < 0.9995) {
      const theta = Math.acos(d);
      wa = Math.sin((1 - u) * theta) / Math.sin(theta);
      wb = Math.sin(u * theta) / Math.sin(theta);
    }
    return a.map((_, c) => wa * a[c] + sign * wb * b[c]);
  }
  return a.map((_, c) => (1 - u) * a[c] + u * b[c]);
}

// The local isometry of every node at time t: animated nodes (a translation or rotation
// channel) by the object rule of their sampled translation and rotation (the other one from
// the node's fallback TRS), the others `stored(index)`.
export function posedLocals(space, animations, t, stored) {
  const animated = new Map();
  for (const channels of animations)
    for (const ch of channels) {
      if (ch.path !== 'translation' && ch.path !== 'rotation') continue;
      const pose = animated.get(ch.node) || {};
      if (ch.path === 'translation') pose.t = sampleChannel(ch, t, 3, false);
      else pose.r = sampleChannel(ch, t, 4, true);
      animated.set(ch.node, pose);
    }
  return space.nodes.map((n, index) => {
    const pose = animated.get(index);
    if (!pose) return stored(index);
    return K.nodeIsometry(
      space.geometry,
      pose.t || n.fallback.t,
      pose.r || n.fallback.r,
      space.radius,
    );
  });
}

// The morph weights of a node at time t: its `weights`, else its mesh's, overridden by a
// `weights` channel (curvify-view's morph_weights).
export function morphWeights(json, animations, node, t) {
  const n = json.nodes[node];
  let w = n.weights || (json.meshes || [])[n.mesh]?.weights || [];
  w = w.slice();
  if (!w.length) return w;
  for (const channels of animations)
    for (const ch of channels)
      if (ch.node === node && ch.path === 'weights') w = sampleChannel(ch, t, w.length, false);
  return w;
}
