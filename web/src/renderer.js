// Drawing a frame of a curved scene with a three.js WebGLRenderer, the way curvify-view does
// (lib/render/src/renderer.cpp): into a linear half-float target with MSAA and a 32-bit float
// depth buffer, then an output pass that clamps and sRGB-encodes onto the canvas.
//
//   const curved = new CurvedRenderer(renderer);
//   curved.render(scene, space, view);   // view: see view.js
import {
  BufferAttribute,
  BufferGeometry,
  Camera,
  Color,
  DepthTexture,
  FloatType,
  GLSL3,
  HalfFloatType,
  LinearSRGBColorSpace,
  Mesh,
  RawShaderMaterial,
  Scene,
  Vector2,
  WebGLRenderTarget,
} from 'three';

import * as K from './math.js';
import { outputFragmentShader, outputVertexShader } from './shaders.js';

export const DEFAULT_SETTINGS = {
  samples: 4,
  background: [0.05, 0.05, 0.06, 1], // linear
  shading: 'lit', // lit | unlit | normals | depth
  ambient: 0.03,
  exposure: 1,
  fog: 0, // source units; 0: none
};

export class CurvedRenderer {
  constructor(renderer, settings = {}) {
    this.renderer = renderer;
    this.settings = { ...DEFAULT_SETTINGS, ...settings };
    // three.js's camera stays at the identity: object matrices are already camera-relative.
    this.camera = new Camera();
    this.target = null;
    const quad = new BufferGeometry();
    quad.setAttribute(
      'position',
      new BufferAttribute(new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]), 3),
    );
    this.output = new Mesh(
      quad,
      new RawShaderMaterial({
        glslVersion: GLSL3,
        vertexShader: outputVertexShader,
        fragmentShader: outputFragmentShader,
        uniforms: { frame: { value: null } },
        depthTest: false,
        depthWrite: false,
      }),
    );
    this.output.frustumCulled = false;
    this.outputScene = new Scene().add(this.output);
  }

  // The half-float target of the drawing buffer's size (re)made when the size changes.
  ensureTarget(width, height) {
    const samples = Math.max(
      1,
      Math.min(this.settings.samples, this.renderer.capabilities.maxSamples),
    );
    const t = this.target;
    if (t && t.width === width && t.height === height && t.samples === (samples > 1 ? samples : 0))
      return t;
    if (t) t.dispose();
    this.target = new WebGLRenderTarget(width, height, {
      type: HalfFloatType,
      samples: samples > 1 ? samples : 0,
      depthBuffer: true,
      depthTexture: new DepthTexture(width, height, FloatType), // DEPTH_COMPONENT32F, as curvify-view
      resolveDepthBuffer: false,
    });
    return this.target;
  }

  // Draws `scene` (which holds the loaded gltf.scene) for `space` seen by `view`.
  render(scene, space, view, target = null) {
    const r = this.renderer;
    const size = r.getDrawingBufferSize(new Vector2());
    const aspect = size.x / size.y;
    const s = this.settings;
    space.prepare(view, aspect, s);
    this.camera.projectionMatrix.fromArray(
      K.perspective(space.geometry, view.yfov, aspect, view.near, view.far),
    );
    this.camera.projectionMatrixInverse.copy(this.camera.projectionMatrix).invert();

    const frame = this.ensureTarget(size.x, size.y);
    const clearColor = new Color(),
      clearAlpha = r.getClearAlpha(),
      autoClear = r.autoClear;
    r.getClearColor(clearColor);
    const b = s.background;
    // Premultiplied, like everything blending writes.
    r.setClearColor(
      new Color().setRGB(b[0] * b[3], b[1] * b[3], b[2] * b[3], LinearSRGBColorSpace),
      b[3],
    );
    r.autoClear = true;
    r.setRenderTarget(frame);
    const background = scene.background;
    scene.background = null;
    r.render(scene, this.camera);
    scene.background = background;
    r.getContext().depthRange(0, 1);

    this.output.material.uniforms.frame.value = frame.texture;
    r.setRenderTarget(target);
    r.render(this.outputScene, this.camera);
    r.setClearColor(clearColor, clearAlpha);
    r.autoClear = autoClear;
  }

  // The canvas's pixels right after a render (RGBA8, top row first); call in the same task.
  readPixels() {
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth,
      h = gl.drawingBufferHeight;
    const rows = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rows);
    const out = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; ++y)
      out.set(rows.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    return { width: w, height: h, data: out };
  }

  dispose() {
    if (this.target) this.target.dispose();
    this.output.geometry.dispose();
    this.output.material.dispose();
  }
}
