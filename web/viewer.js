// The web viewer (viewer.html): opens a converted file from ?src=URL, a file picker or drag and
// drop, draws it full-window and lets the user fly. Driveable for tests with curvify-view's
// camera flags as query parameters:
//   ?src=URL&eye=X,Y,Z&target=X,Y,Z&up=X,Y,Z&fov=DEG&size=WxH
//   (also camera=INDEX|NAME, near=D, far=D, shading=lit|unlit|normals|depth, samples=N,
//    ambient=A, exposure=auto|E, background=R,G,B[,A], fog=DIST, time=T)
// document.title becomes 'curvify: drawn' after the first complete frame, or
// 'curvify: error: ...'. window.curvify offers pixels(), step() and frameTime() to test harnesses.
import * as THREE from 'three';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

import {
  CurvedFlyControls,
  CurvedRenderer,
  CurvedSpacePlugin,
  chooseView,
  orbitView,
} from './src/index.js';

const $ = (id) => document.getElementById(id);

function fail(error) {
  const message = String(error && error.message ? error.message : error).split('\n')[0];
  document.title = `curvify: error: ${message}`;
  $('error').textContent = message;
  console.error(`curvify: ${message}`);
}
window.addEventListener('error', (e) => fail(e.error || e.message));
window.addEventListener('unhandledrejection', (e) => fail(e.reason));

// ---- options (curvify-view's flags) -------------------------------------------------------

function parseOptions(params) {
  const numbers = (name, counts) => {
    const text = params.get(name);
    if (text === null) return undefined;
    const v = text.split(',').map(Number);
    if (!counts.includes(v.length) || v.some((x) => !isFinite(x)))
      throw new Error(
        `${name} wants ${counts.join(' or ')} comma-separated numbers, got '${text}'`,
      );
    return v;
  };
  const number = (name) => numbers(name, [1])?.[0];
  const o = {
    src: params.get('src'),
    eye: numbers('eye', [3]),
    target: numbers('target', [3]),
    up: numbers('up', [3]),
    fov: number('fov'),
    camera: params.get('camera') ?? undefined,
    near: number('near'),
    far: number('far'),
    shading: params.get('shading') || 'lit',
    samples: number('samples') ?? 4,
    ambient: number('ambient') ?? 0.03,
    exposure: params.get('exposure') === 'auto' ? 'auto' : (number('exposure') ?? 'auto'),
    background: numbers('background', [3, 4]) ?? [0.05, 0.05, 0.06, 1],
    fog: number('fog') ?? 0,
    time: number('time') ?? 0,
  };
  if (o.background.length === 3) o.background.push(1);
  const size = params.get('size');
  if (size !== null) {
    const m = /^(\d+)x(\d+)$/.exec(size);
    if (!m || +m[1] < 1 || +m[2] < 1 || +m[1] > 16384 || +m[2] > 16384)
      throw new Error(`size wants WxH, got '${size}'`);
    o.size = [+m[1], +m[2]];
  }
  if (!!o.eye !== !!o.target) throw new Error('eye and target go together');
  if (o.up && !o.eye) throw new Error('up needs eye and target');
  if (o.eye && o.camera !== undefined) throw new Error('camera and eye exclude each other');
  if (o.fov !== undefined && !(o.fov > 0 && o.fov < 180))
    throw new Error('fov must be in (0, 180) degrees');
  if (o.near !== undefined && !(o.near > 0)) throw new Error('near must be positive');
  if (o.far !== undefined && !(o.far > 0)) throw new Error('far must be positive');
  if (!['lit', 'unlit', 'normals', 'depth'].includes(o.shading))
    throw new Error(`shading '${o.shading}' is not lit, unlit, normals or depth`);
  return o;
}

// ---- the page -------------------------------------------------------------------------------

let options;
try {
  options = parseOptions(new URLSearchParams(location.search));
} catch (e) {
  fail(e);
  throw e;
}

const renderer = new THREE.WebGLRenderer({
  antialias: false,
  alpha: false,
  powerPreference: 'high-performance',
});
renderer.setPixelRatio(options.size ? 1 : window.devicePixelRatio);
document.body.prepend(renderer.domElement);
const curved = new CurvedRenderer(renderer, options);

const loader = new GLTFLoader();
loader.setDRACOLoader(
  new DRACOLoader().setDecoderPath('./node_modules/three/examples/jsm/libs/draco/gltf/'),
);
loader.setMeshoptDecoder(MeshoptDecoder); // curvify --meshopt, gltfpack -c
loader.register((parser) => new CurvedSpacePlugin(parser));

let state = null; // { name, gltf, space, scene, bounds, view, start, controls, playing, ... }
let drawn = false;

function resize() {
  if (options.size) renderer.setSize(options.size[0], options.size[1]);
  else renderer.setSize(window.innerWidth, window.innerHeight);
  if (state) state.dirty = true;
}
window.addEventListener('resize', resize);
resize();

function showStatus() {
  const s = state.space;
  const triangles = s.draws.reduce((n, d) => n + d.triangles, 0);
  $('status').innerHTML = '';
  const b = document.createElement('b');
  b.textContent = state.name;
  $('status').append(
    b,
    ` — ${s.geometry}, R = ${+s.radius.toPrecision(4)}, ${triangles.toLocaleString('en')} triangles` +
      (s.lights.length
        ? `, ${s.lights.length} light${s.lights.length > 1 ? 's' : ''}`
        : ', headlight'),
  );
}

async function open(name, load) {
  $('open').classList.remove('shown');
  $('error').textContent = '';
  $('status').textContent = `loading ${name} ...`;
  document.title = 'curvify: loading';
  drawn = false;
  const gltf = await load();
  const space = gltf.userData.curvedSpace;
  if (!space)
    throw new Error(
      `${name}: not a curved-space file (no CURVIFY_curved_space extension); convert it with curvify`,
    );
  if (state) {
    state.controls.dispose();
    disposeScene(state.scene);
    for (const d of state.space.draws) d.morph?.texture.dispose(); // one a morphed draw
  }
  const scene = new THREE.Scene().add(gltf.scene);
  space.pose(options.time); // the animations at `time` seconds, as curvify-view's --time
  const size = renderer.getDrawingBufferSize(new THREE.Vector2());
  const bounds = space.bounds();
  const view = chooseView(space, bounds, options, size.x / size.y);
  const follow =
    options.camera !== undefined
      ? space.cameras.find((c) => c.worldFromCamera === view.worldFromCamera)
      : null;
  const controls = new CurvedFlyControls(space, view, renderer.domElement, {
    speed: Math.max(bounds.radius, 0.05) * 0.6,
  });
  state = {
    name,
    gltf,
    space,
    scene,
    bounds,
    view,
    start: { ...view },
    controls,
    follow,
    playing: false,
    dirty: true,
  };
  curved.remeter();
  showStatus();
}

// Frees the GPU resources of a file that is replaced by another.
function disposeScene(scene) {
  const materials = new Set();
  scene.traverse((o) => {
    o.geometry?.dispose();
    if (o.material) materials.add(o.material);
  });
  for (const m of materials) {
    for (const u of Object.values(m.uniforms || {})) if (u.value?.isTexture) u.value.dispose();
    m.dispose();
  }
  scene.clear();
}

function openUrl(url) {
  const name = decodeURIComponent(url.split('/').pop().split('?')[0]) || url;
  return open(name, () => loader.loadAsync(url)).catch(fail);
}

function openFile(file) {
  return open(file.name, async () => {
    const buffer = await file.arrayBuffer();
    return loader.parseAsync(buffer, '');
  }).catch(fail);
}

// ---- drawing ----------------------------------------------------------------------------------

function draw() {
  curved.render(state.scene, state.space, state.view);
}

let last = performance.now();
function frame(now) {
  requestAnimationFrame(frame);
  const dt = Math.min((now - last) / 1000, 0.1);
  last = now;
  if (!state) return;
  if (state.playing) {
    state.space.pose(state.space.time + dt);
    if (state.follow && !state.controls.moving)
      state.view.worldFromCamera = state.follow.worldFromCamera;
    state.dirty = true;
  }
  if (!state.manual && state.controls.update(dt)) {
    state.follow = null; // the user took over
    state.dirty = true;
  }
  if (!state.dirty) return;
  state.dirty = false;
  draw();
  if (!drawn) {
    // A one-pixel read waits for the GPU: the frame is complete before the title says so.
    const gl = renderer.getContext();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    drawn = true;
    document.title = 'curvify: drawn';
  }
}
requestAnimationFrame(frame);

window.addEventListener('keydown', (e) => {
  if (e.code === 'KeyO') $('file').click();
  if (e.code === 'Space' && state) {
    e.preventDefault();
    // Plays the animations from the time drawn (curvify-view's window: from --time).
    state.playing = !state.playing && state.space.animations.length > 0;
  }
});
$('file').addEventListener('change', (e) => e.target.files[0] && openFile(e.target.files[0]));
document.addEventListener('dragover', (e) => {
  e.preventDefault();
  document.body.classList.add('dragging');
});
document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
document.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  const file = e.dataTransfer.files[0];
  if (file) openFile(file);
});

if (options.src) openUrl(options.src);
else $('open').classList.add('shown');

// ---- for test harnesses and benchmarks ----------------------------------------------------------

function base64(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000)
    s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

window.curvify = {
  get state() {
    return state;
  },
  // The current view drawn now, as { width, height, rgba: base64 of RGBA8, top row first }.
  pixels() {
    draw();
    const p = curved.readPixels();
    return { width: p.width, height: p.height, rgba: base64(p.data) };
  },
  // The exposure the frames use (auto: the measured one).
  exposure() {
    return typeof curved.settings.exposure === 'number'
      ? curved.settings.exposure
      : curved.autoExposure;
  },
  // Flies as if the keys held now were held for `frames` frames of `dt` seconds each, and
  // stops the page's own frame loop from moving the camera (for reproducible tests).
  step(frames = 1, dt = 1 / 30) {
    state.manual = true;
    for (let k = 0; k < frames; ++k) state.controls.update(dt);
    state.dirty = true;
  },
  // Milliseconds to draw frame k of an orbit about the scene's centre (48 steps a turn, as
  // curvify-view's bench_render), waiting for the GPU (a one-pixel read).
  frameTime(k) {
    const gl = renderer.getContext();
    const angle = (2 * Math.PI * k) / 48;
    state.view.worldFromCamera = orbitView(
      state.space,
      state.start,
      state.bounds.center,
      angle,
    ).worldFromCamera;
    const t0 = performance.now();
    draw();
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    const ms = performance.now() - t0;
    state.view.worldFromCamera = state.start.worldFromCamera;
    return ms;
  },
};
