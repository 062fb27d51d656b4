// The web viewer's animation sampling (web/src/animation.js) on hand-computed cases, the rules
// curvify-view's sample_values follows (glTF 2.0): linear, slerp the shorter way, step, cubic
// spline, clamping before the first and after the last key, morph weights as SCALAR outputs,
// a later animation overriding an earlier one on the same node, zeros for a short output. The
// images at animation times (features.mjs) cover linear sampling only.
//
//   node tests/web/animation.mjs
import { morphWeights, posedLocals, sampleChannel } from '../../web/src/animation.js';
import * as K from '../../web/src/math.js';
import { Checks } from './checks.mjs';

const checks = new Checks();
const keys = (values, components) => ({
  values: Float64Array.from(values),
  components,
  count: values.length / components,
});
const channel = (input, output, components, interpolation = 'LINEAR', extra = {}) => ({
  input: keys(input, 1),
  output: keys(output, components),
  interpolation,
  ...extra,
});
const near = (a, b, what) =>
  checks.expect(
    a.length === b.length && a.every((x, i) => Math.abs(x - b[i]) < 1e-12),
    `${what}: ${JSON.stringify(a)}, want ${JSON.stringify(b)}`,
  );

const move = channel([0, 2], [0, 0, 0, 2, 4, 6], 3);
near(sampleChannel(move, 0.5, 3, false), [0.5, 1, 1.5], 'linear at 0.5');
near(sampleChannel(move, -1, 3, false), [0, 0, 0], 'clamped before the first key');
near(sampleChannel(move, 5, 3, false), [2, 4, 6], 'clamped after the last key');

const step = channel([0, 1, 2], [0, 10, 20], 1, 'STEP');
near(sampleChannel(step, 1.5, 1, false), [10], 'step');
near(sampleChannel(step, 2, 1, false), [20], 'step at the last key');

// Cubic spline: in-tangent, value, out-tangent per key; keys 0 and 1 s, values 0 and 1, the
// first key's out-tangent 1: at u = 0.5, (-2u^3 + 3u^2) + (u^3 - 2u^2 + u) = 0.5 + 0.125.
const cubic = channel([0, 1], [9, 0, 1, 0, 1, 9], 1, 'CUBICSPLINE');
near(sampleChannel(cubic, 0.5, 1, false), [0.625], 'cubic spline');
near(sampleChannel(cubic, 3, 1, false), [1], 'cubic spline clamped: the value, not a tangent');

// Slerp from the identity to 90 degrees about z: 45 degrees halfway; the far representative
// of the end (negated) gives the same rotation (the shorter way).
const q90 = [0, 0, Math.SQRT1_2, Math.SQRT1_2];
const q45 = [0, 0, Math.sin(Math.PI / 8), Math.cos(Math.PI / 8)];
near(sampleChannel(channel([0, 1], [0, 0, 0, 1, ...q90], 4), 0.5, 4, true), q45, 'slerp');
near(
  sampleChannel(channel([0, 1], [0, 0, 0, 1, ...q90.map((x) => -x)], 4), 0.5, 4, true),
  q45,
  'slerp the shorter way',
);

// Morph weights: SCALAR outputs, two targets a key.
const weights = channel([0, 1], [0, 0, 1, 0.5], 1, 'LINEAR', { node: 0, path: 'weights' });
near(sampleChannel(weights, 0.5, 2, false), [0.5, 0.25], 'grouped weights');
near(sampleChannel(channel([0, 1], [1, 2, 3], 1), 0.5, 2, false), [0, 0], 'a short output');

const json = {
  nodes: [{ mesh: 0 }, { translation: [1, 0, 0] }],
  meshes: [{ weights: [0.3, 0.7] }],
};
near(morphWeights(json, [], 0, 0.5), [0.3, 0.7], "the mesh's default weights");
near(morphWeights(json, [[weights]], 0, 0.5), [0.5, 0.25], 'weights animated');

// Two animations move node 1: the later one wins; its rotation stays the fallback's.
const space = {
  geometry: 'hyperbolic',
  radius: 2,
  nodes: json.nodes.map((def) => ({
    fallback: { t: def.translation || [0, 0, 0], r: [0, 0, 0, 1] },
  })),
};
const first = { ...channel([0, 1], [0, 0, 0, 1, 0, 0], 3), node: 1, path: 'translation' };
const second = { ...channel([0, 1], [0, 0, 0, 0, 2, 0], 3), node: 1, path: 'translation' };
const stored = () => 'stored';
const locals = posedLocals(space, [[first], [second]], 0.5, stored);
checks.expect(locals[0] === 'stored', 'an unanimated node keeps its stored matrix');
near(locals[1], K.nodeIsometry('hyperbolic', [0, 1, 0], [0, 0, 0, 1], 2), 'the later animation');
checks.finish();
