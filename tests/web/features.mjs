// What the bundled samples do not have, in a scene this test writes: a spot light and a point
// light with a range, KHR_texture_transform (offset, rotation, non-uniform scale), base colour,
// metallic-roughness, occlusion, emissive and normal textures (a normal map without TANGENT:
// the frame from screen-space derivatives), alpha MASK, a double-sided material, COLOR_0.
// Converted by curvify into every curved geometry and drawn by the web viewer and by
// curvify-view at the default framing and at one eye: the images must agree as in samples.mjs
// (silhouette IoU >= 0.97, mean 8-bit colour difference over the silhouettes <= 2), in lit,
// unlit, normals and depth shading, and with fog. Curved skins and 4D morph targets (format
// version 3) in curvify-samples' skinned and morphed scenes, at animation times; each must also
// differ from the file's stored pose.
// With ../shared/assets present it adds glTF sample models that exercise more (Draco, a second
// texture coordinate set, the Fox's animated skin, instancing, vertex colours); without it,
// those are left out (CI clones the repository alone).
//
//   node tests/web/features.mjs --curvify PATH --view PATH --samples PATH (curvify-samples)
//        --work DIR [--assets DIR] [--only NAME,...]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { openViewer, pixels, serve } from '../../web/test/browser.mjs';
import { compare, encodePng, writePng } from '../../web/test/images.mjs';
import {
  agrees,
  args,
  browserWithWebGL,
  Checks,
  compareWithView,
  convert,
  editGlb,
  mkdirs,
} from './common.mjs';

const a = args();
const work = path.resolve(a.work);
const files = path.join(work, 'files');
mkdirs(files);
const SIZE = '320x240';

// ---- the scene ------------------------------------------------------------------------------

function pngUri(size, pixel) {
  const data = new Uint8Array(size * size * 4);
  for (let y = 0; y < size; ++y)
    for (let x = 0; x < size; ++x) data.set(pixel(x, y), 4 * (y * size + x));
  return `data:image/png;base64,${encodePng({ width: size, height: size, data }).toString('base64')}`;
}

function featureScene() {
  const chunks = [];
  let offset = 0;
  const json = {
    asset: { version: '2.0', generator: 'curvify tests/web/features.mjs' },
    extensionsUsed: ['KHR_lights_punctual', 'KHR_texture_transform'],
    scene: 0,
    scenes: [{ nodes: [] }],
    nodes: [],
    meshes: [],
    accessors: [],
    bufferViews: [],
    buffers: [],
    materials: [],
    textures: [],
    images: [],
    samplers: [{ magFilter: 9729, minFilter: 9987, wrapS: 10497, wrapT: 33648 }],
    extensions: { KHR_lights_punctual: { lights: [] } },
  };
  const accessor = (array, type, extra = {}) => {
    const bytes = Buffer.from(array.buffer, array.byteOffset, array.byteLength);
    json.bufferViews.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length });
    chunks.push(bytes, Buffer.alloc((4 - (bytes.length % 4)) % 4));
    offset += bytes.length + ((4 - (bytes.length % 4)) % 4);
    const size = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 }[type];
    const a = {
      bufferView: json.bufferViews.length - 1,
      componentType: array instanceof Uint32Array ? 5125 : 5126,
      count: array.length / size,
      type,
      ...extra,
    };
    if (type === 'VEC3' && !(array instanceof Uint32Array)) {
      a.min = [0, 1, 2].map((c) => Math.min(...array.filter((_, i) => i % 3 === c)));
      a.max = [0, 1, 2].map((c) => Math.max(...array.filter((_, i) => i % 3 === c)));
    }
    json.accessors.push(a);
    return json.accessors.length - 1;
  };
  const texture = (uri) => {
    json.images.push({ uri });
    json.textures.push({ source: json.images.length - 1, sampler: 0 });
    return json.textures.length - 1;
  };
  const node = (n) => {
    json.nodes.push(n);
    json.scenes[0].nodes.push(json.nodes.length - 1);
  };

  const checker = texture(
    pngUri(64, (x, y) => (((x >> 3) + (y >> 3)) % 2 ? [230, 200, 120, 255] : [60, 90, 160, 255])),
  );
  const stripes = texture(
    pngUri(32, (x) => ((x >> 2) % 2 ? [250, 250, 250, 255] : [200, 40, 40, 90])),
  );
  // Metallic-roughness (G roughness, B metal) and occlusion (R) in one image.
  const orm = texture(pngUri(32, (x, y) => [120 + 4 * x, 60 + 5 * y, (x >> 3) % 2 ? 255 : 0, 255]));
  const glow = texture(
    pngUri(16, (x, y) => (((x >> 2) + (y >> 2)) % 2 ? [255, 160, 40, 255] : [0, 0, 0, 255])),
  );
  // A bumpy normal map: rows of ridges along u.
  const bumps = texture(
    pngUri(32, (x) => {
      const s = Math.sin((2 * Math.PI * x) / 8);
      return [
        Math.round(127.5 + 90 * s),
        128,
        Math.round(127.5 + 127 * Math.sqrt(1 - 0.5 * s * s)),
        255,
      ];
    }),
  );

  // Floor: 16 x 16 at y = 0, 4 x 4 quads.
  {
    const p = [],
      n = [],
      uv = [],
      idx = [];
    const cells = 4;
    for (let i = 0; i <= cells; ++i)
      for (let j = 0; j <= cells; ++j) {
        p.push(-8 + (16 * j) / cells, 0, -8 + (16 * i) / cells);
        n.push(0, 1, 0);
        uv.push(j / cells, i / cells);
      }
    for (let i = 0; i < cells; ++i)
      for (let j = 0; j < cells; ++j) {
        const at = (a, b) => a * (cells + 1) + b;
        idx.push(
          at(i, j),
          at(i + 1, j),
          at(i + 1, j + 1),
          at(i, j),
          at(i + 1, j + 1),
          at(i, j + 1),
        );
      }
    json.materials.push({
      name: 'floor',
      pbrMetallicRoughness: {
        baseColorTexture: {
          index: checker,
          extensions: {
            KHR_texture_transform: { offset: [0.1, 0.2], rotation: 0.3, scale: [3, 2] },
          },
        },
        metallicRoughnessTexture: { index: orm },
        metallicFactor: 0.3,
        roughnessFactor: 0.8,
      },
      occlusionTexture: { index: orm, strength: 0.7 },
    });
    json.meshes.push({
      primitives: [
        {
          attributes: {
            POSITION: accessor(new Float32Array(p), 'VEC3'),
            NORMAL: accessor(new Float32Array(n), 'VEC3'),
            TEXCOORD_0: accessor(new Float32Array(uv), 'VEC2'),
          },
          indices: accessor(new Uint32Array(idx), 'SCALAR'),
          material: json.materials.length - 1,
        },
      ],
    });
    node({ name: 'floor', mesh: json.meshes.length - 1 });
  }

  // A box of side 2: 6 faces with their own normals and coordinates (and colours).
  const box = (material, colors) => {
    const p = [],
      n = [],
      uv = [],
      c = [],
      idx = [];
    const faces = [
      [0, 1],
      [0, -1],
      [1, 1],
      [1, -1],
      [2, 1],
      [2, -1],
    ];
    for (const [axis, sign] of faces) {
      const u = (axis + 1) % 3,
        v = (axis + 2) % 3;
      const base = p.length / 3;
      for (const [su, sv] of [
        [-1, -1],
        [1, -1],
        [1, 1],
        [-1, 1],
      ]) {
        const q = [0, 0, 0];
        q[axis] = sign;
        q[u] = su * sign;
        q[v] = sv;
        p.push(...q);
        const m = [0, 0, 0];
        m[axis] = sign;
        n.push(...m);
        uv.push((su + 1) / 2, (sv + 1) / 2);
        c.push((q[0] + 1) / 2, (q[1] + 1) / 2, (q[2] + 1) / 2, 1);
      }
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
    const attributes = {
      POSITION: accessor(new Float32Array(p), 'VEC3'),
      NORMAL: accessor(new Float32Array(n), 'VEC3'),
      TEXCOORD_0: accessor(new Float32Array(uv), 'VEC2'),
    };
    if (colors) attributes.COLOR_0 = accessor(new Float32Array(c), 'VEC4');
    json.meshes.push({
      primitives: [{ attributes, indices: accessor(new Uint32Array(idx), 'SCALAR'), material }],
    });
    return json.meshes.length - 1;
  };
  json.materials.push({
    name: 'stripes',
    alphaMode: 'MASK',
    alphaCutoff: 0.5,
    doubleSided: true,
    pbrMetallicRoughness: {
      baseColorTexture: { index: stripes },
      metallicFactor: 0,
      roughnessFactor: 0.4,
    },
    emissiveTexture: { index: glow },
    emissiveFactor: [0.6, 0.6, 0.6],
  });
  node({ name: 'masked', mesh: box(json.materials.length - 1, false), translation: [-3, 1, 0] });
  json.materials.push({
    name: 'bumpy',
    pbrMetallicRoughness: { metallicFactor: 0.1, roughnessFactor: 0.35 },
    normalTexture: { index: bumps, scale: 0.8 },
  });
  node({
    name: 'coloured',
    mesh: box(json.materials.length - 1, true),
    translation: [3, 1, 0],
    rotation: [0, 0.3826834, 0, 0.9238795],
  });

  // A spot light straight down (its -z), and a point light, both with a range.
  const lights = json.extensions.KHR_lights_punctual.lights;
  lights.push({
    type: 'spot',
    color: [1, 0.9, 0.7],
    intensity: 300,
    range: 14,
    spot: { innerConeAngle: 0.3, outerConeAngle: 0.6 },
  });
  node({
    name: 'spot',
    translation: [0, 7, 1],
    rotation: [-0.7071068, 0, 0, 0.7071068],
    extensions: { KHR_lights_punctual: { light: 0 } },
  });
  lights.push({ type: 'point', color: [0.6, 0.8, 1], intensity: 60, range: 9 });
  node({
    name: 'lamp',
    translation: [-5, 3, 4],
    extensions: { KHR_lights_punctual: { light: 1 } },
  });

  const bin = Buffer.concat(chunks);
  json.buffers.push({
    byteLength: bin.length,
    uri: `data:application/octet-stream;base64,${bin.toString('base64')}`,
  });
  return json;
}

// ---- the comparisons ------------------------------------------------------------------------

const checks = new Checks();
const sources = [];
const features = path.join(work, 'features.gltf');
fs.writeFileSync(features, JSON.stringify(featureScene()));
sources.push({
  name: 'features',
  file: features,
  views: [{}, { eye: '0,6,11', target: '0,0.5,0' }],
  modes: true,
  exposureTolerance: 0.1,
});
// Skins and morph targets (format version 3): curvify-samples' feature scenes (a column of
// boxes on two joints, the upper one bending 0.6 rad at t = 1 s; a sphere with two 4D morph
// targets, weights (0, 0), (1, 0.5), (0, 1) at t = 0, 1, 2 s), drawn at the default framing at
// animation times (curvify-view's --time, the viewer's time=). At each time the web viewer
// must also not agree with its own image of the file without animations (the stored, bind
// pose): a viewer that ignores animation fails.
const scenes = path.join(work, 'scenes');
mkdirs(scenes);
execFileSync(a.samples, [scenes, 'skinned', 'morphed', '--features', '--gltf'], {
  stdio: 'inherit',
});
for (const name of ['skinned', 'morphed'])
  sources.push({
    name,
    file: path.join(scenes, `${name}.gltf`),
    views: [{}],
    times: [0.5, 1],
    exposureTolerance: 0.1,
  });
// The sample models are drawn with one sample a pixel and compared at exposure 1: their many
// small, high-contrast edges (MetalRoughSpheres: 98 spheres) differ with the MSAA sample
// pattern (SwiftShader against llvmpipe: mean 2.1 with 4 samples, 0.9 with 1), and fine
// normal-mapped detail differs with texture filtering, which an auto exposure of 16 amplifies
// (WaterBottle, elliptic: mean 2.6 there, 1.1 at exposure 1). Their auto exposures are checked
// within 25%: the meter's 64 pixels see a few specular highlights of that detail, which move
// the 95th percentile (WaterBottle, elliptic: 16.6 against 13.7).
// The Fox (a skin of 24 joints, three clips: curvify-view poses every clip at the time, the
// last one, Run, wins where they overlap) is compared at two times, as the feature scenes.
const MODEL_FLAGS = { samples: 1, exposure: 1 };
const MODELS = [
  ['WaterBottle', 'WaterBottle/glTF-Draco/WaterBottle.gltf'],
  ['TextureTransformTest', 'TextureTransformTest/glTF/TextureTransformTest.gltf'],
  ['MultiUVTest', 'MultiUVTest/glTF-Binary/MultiUVTest.glb'],
  ['VertexColorTest', 'VertexColorTest/glTF-Binary/VertexColorTest.glb'],
  ['SimpleInstancing', 'SimpleInstancing/glTF-Binary/SimpleInstancing.glb'],
  ['Fox', 'Fox/glTF-Binary/Fox.glb', { times: [0.3, 0.6] }],
  ['OrientationTest', 'OrientationTest/glTF-Binary/OrientationTest.glb'],
  [
    'MetalRoughSpheresNoTextures',
    'MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb',
  ],
];
const models = a.assets && path.join(a.assets, 'glTF-Sample-Assets', 'Models');
if (models && fs.existsSync(models)) {
  for (const [name, file, more] of MODELS)
    if (fs.existsSync(path.join(models, file)))
      sources.push({
        name,
        file: path.join(models, file),
        views: [MODEL_FLAGS],
        exposureTolerance: 0.25,
        ...more,
      });
} else {
  console.log(`note: no shared assets at ${a.assets}; the glTF sample models are left out`);
}
// --only NAME[,NAME...]: a subset of the sources (for working on one).
if (a.only) {
  const only = new Set(a.only.split(','));
  sources.splice(0, sources.length, ...sources.filter((s) => only.has(s.name)));
}

const browser = await browserWithWebGL();
const server = await serve({ files });
const context = { browser, server, checks, view: a.view, work };
const rows = [];
try {
  for (const source of sources) {
    for (const geometry of ['elliptic', 'spherical', 'hyperbolic']) {
      const name = `${source.name}-${geometry}`;
      const file = path.join(files, `${name}.glb`);
      convert(a.curvify, source.file, file, geometry);
      const runs = [];
      source.views.forEach((v, k) => {
        if (!source.times) runs.push({ id: `${name}-view${k}`, flags: { size: SIZE, ...v } });
        for (const time of source.times || [])
          runs.push({ id: `${name}-view${k}-t${time}`, flags: { size: SIZE, ...v, time } });
      });
      if (source.modes) {
        for (const shading of ['unlit', 'normals', 'depth'])
          runs.push({ id: `${name}-${shading}`, flags: { size: SIZE, shading } });
        runs.push({
          id: `${name}-fog`,
          flags: { size: SIZE, fog: 12, background: '0.3,0.35,0.4' },
        });
      }
      // The file without its animations: what a viewer that ignores them draws.
      const still = path.join(files, `${name}-still.glb`);
      if (source.times) editGlb(file, still, (json) => delete json.animations);
      for (const { id, flags } of runs) {
        const m = await compareWithView(context, {
          id,
          src: `/files/${name}.glb`,
          file,
          flags,
          exposureTolerance: source.exposureTolerance,
        });
        if (!m) continue;
        const row = { id, ...m };
        rows.push(row);
        checks.expect(m.coverage >= 0.005, `${id}: the image is (nearly) empty`);
        if (flags.time === undefined) continue;
        const { title, page } = await openViewer(browser, server.url, {
          src: `/files/${name}-still.glb`,
          ...flags,
          exposure: m.exposure,
        });
        if (!checks.expect(title === 'curvify: drawn', `${id}: the still file: '${title}'`)) {
          await page.close();
          continue;
        }
        const stillImage = await pixels(page);
        await page.close();
        writePng(path.join(work, `${id}-still-web.png`), stillImage);
        row.still = compare(m.web, stillImage, m.background);
        checks.expect(
          !agrees(row.still),
          `${id}: the web viewer at t = ${flags.time} agrees with the file's stored pose ` +
            `(IoU ${row.still.iou.toFixed(4)}, mean ${row.still.mean.toFixed(2)}): not animated`,
        );
      }
    }
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(
  '| view | IoU | mean diff | p99 diff | coverage | against the stored pose: IoU, mean |\n|---|---|---|---|---|---|',
);
for (const r of rows)
  console.log(
    `| ${r.id} | ${r.iou.toFixed(4)} | ${r.mean.toFixed(2)} | ${r.p99} | ${(100 * r.coverage).toFixed(1)}% | ${r.still ? `${r.still.iou.toFixed(4)}, ${r.still.mean.toFixed(2)}` : '-'} |`,
  );
checks.finish();
