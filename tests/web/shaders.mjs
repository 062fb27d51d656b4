// The web viewer's GLSL (web/src/shaders.js) is a port of curvify-view's
// (lib/render/src/shaders.cpp), not generated from it: curvify-view's is GLSL 3.30 with its
// choices as uniforms and the morph deltas in a buffer texture; the web's is GLSL ES 3.00 with
// compile-time #defines (a branch on a uniform costs nearly what it skips on SwiftShader) and a
// 2D float texture (WebGL2 has no buffer textures). What must stay the same is the math: this
// test finds every helper function both define and requires it to be the same text (comments
// and white space aside), and the vertex stage's skin blend and its projection back onto the
// geometry (Eq. 36) to be the same statements, up to the attribute names that differ by design.
// A change to one side's math without the other fails here.
//
//   node tests/web/shaders.mjs
// Node alone: no npm packages (common.mjs would load puppeteer).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { Checks } from './checks.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

const cpp = fs.readFileSync(path.join(repo, 'lib/render/src/shaders.cpp'), 'utf8');
const js = fs.readFileSync(path.join(repo, 'web/src/shaders.js'), 'utf8');

const normalized = (s) =>
  s
    .replace(/\/\/[^\n]*/g, '')
    .replace(/\s+/g, ' ')
    .replace(/\s*([(){}[\],;=+\-*/<>?:])\s*/g, '$1')
    .trim();

// name -> [normalized definitions] of the GLSL functions in a source.
function functions(source) {
  const out = new Map();
  const head = /^(?:float|vec[234]|mat[234]|bool|int)\s+(\w+)\s*\([^)]*\)\s*\{/gm;
  for (let m; (m = head.exec(source)); ) {
    let depth = 0,
      end = source.indexOf('{', m.index);
    for (; end < source.length; ++end) {
      if (source[end] === '{') ++depth;
      if (source[end] === '}' && --depth === 0) break;
    }
    if (!out.has(m[1])) out.set(m[1], []);
    out.get(m[1]).push(normalized(source.slice(m.index, end + 1)));
  }
  return out;
}

// Helpers whose text differs by design, and why.
const DIFFERENT = {
  eye_path: 'the far pass offset is the uniform path_offset there, the define PATH_OFFSET here',
  shade: 'the light loop runs to the uniform light_count there, to LIGHT_COUNT with #ifdefs here',
  mapped_normal: 'texture slots are an array there, named samplers here',
};

const checks = new Checks();
const a = functions(cpp),
  b = functions(js);
const shared = [...a.keys()].filter((name) => b.has(name) && name !== 'main');
checks.expect(shared.length >= 8, `only ${shared.length} helpers in common: ${shared.join(', ')}`);
for (const name of shared) {
  if (DIFFERENT[name]) continue;
  checks.expect(
    a.get(name).join('\n') === b.get(name).join('\n'),
    `${name}: shaders.js differs from shaders.cpp (port the change)\n  cpp: ${a.get(name)}\n  js:  ${b.get(name)}`,
  );
}

// The vertex stage's deformation, statement by statement, with the web's names mapped to
// curvify-view's (GLTFLoader names JOINTS_0 and WEIGHTS_0 skinIndex and skinWeight).
function statements(source, from, to) {
  const start = source.indexOf(from);
  const end = source.indexOf(to, start);
  if (start < 0 || end < 0) return null;
  return normalized(source.slice(start, end + to.length))
    .split(';')
    .filter((s) => s && !s.startsWith('#'));
}
const rename = (s) =>
  s
    .replace(/skinIndex/g, 'joints0')
    .replace(/skinWeight/g, 'weights0')
    .replace(/joints_1/g, 'joints1')
    .replace(/weights_1/g, 'weights1')
    .replace(/#(?:ifdef|endif|if)[^#]*?(?=[a-z])/g, '');
const blend = ['mat4 s =', 't = s * t;'];
const project = ['p = curvature == 0.0', 't = tt > 0.0 ? t * inversesqrt(tt) : t;'];
for (const [what, [from, to]] of Object.entries({ blend, project })) {
  const there = statements(cpp, from, to);
  const here = statements(js, from, to);
  if (!checks.expect(there && here, `${what}: not found in both shaders`)) continue;
  checks.expect(
    there.join(';') === here.map(rename).join(';'),
    `${what}: the vertex stages differ\n  cpp: ${there.join(';')}\n  js:  ${here.map(rename).join(';')}`,
  );
}
console.log(`helpers compared: ${shared.filter((n) => !DIFFERENT[n]).join(', ')}`);
checks.finish();
