// Drawing a frame of a curved scene with a three.js WebGLRenderer, the way curvify-view does
// (lib/render/src/renderer.cpp, look.cpp): auto exposure from a low-resolution meter pass, the
// frame into a half-float target with MSAA and a 32-bit float depth buffer (lit colour exposed
// and ACES-filmic tone mapped in the shader), then an output pass that clamps and sRGB-encodes
// onto the canvas.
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

import { exposureOf, meterSize } from './look.js';
import * as K from './math.js';
import { outputFragmentShader, outputVertexShader } from './shaders.js';

export const DEFAULT_SETTINGS = {
  samples: 4,
  background: [0.05, 0.05, 0.06, 1], // linear
  shading: 'lit', // lit | unlit | normals | depth
  ambient: 0.03,
  exposure: 'auto', // 'auto' (measured on the first frame, look.js) or a number
  toneMap: 'aces', // 'aces' (ACES filmic, display output) or 'linear'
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
    const s = this.settings;
    const lit = s.shading === 'lit';
    let exposure = typeof s.exposure === 'number' ? s.exposure : 1;
    if (s.exposure === 'auto' && lit) {
      if (this.autoExposure === undefined) this.autoExposure = this.meter(scene, space, view);
      exposure = this.autoExposure;
    }
    const frame = this.ensureTarget(size.x, size.y);
    this.draw(scene, space, view, frame, size.x / size.y, {
      ...s,
      exposure,
      toneMap: s.toneMap === 'aces' && lit,
    });
    this.output.material.uniforms.frame.value = frame.texture;
    r.setRenderTarget(target);
    r.render(this.outputScene, this.camera);
  }

  // Measures the exposure again on the next frame (auto exposure; after opening a file).
  remeter() {
    this.autoExposure = undefined;
  }

  // Auto exposure (curvify-view's auto_exposure): the same scene and view once more at low
  // resolution (the longer side 64 pixels, one sample, linear, exposure 1, no tone map, no fog,
  // a transparent background), then exposureOf its pixels (look.js).
  meter(scene, space, view) {
    const size = this.renderer.getDrawingBufferSize(new Vector2());
    const [w, h] = meterSize(size.x, size.y);
    const target = new WebGLRenderTarget(w, h, {
      type: FloatType,
      depthBuffer: true,
      depthTexture: new DepthTexture(w, h, FloatType),
    });
    this.draw(scene, space, view, target, w / h, {
      ...this.settings,
      exposure: 1,
      toneMap: false,
      fog: 0,
      background: [0, 0, 0, 0],
    });
    const rgba = new Float32Array(w * h * 4);
    this.renderer.readRenderTargetPixels(target, 0, 0, w, h, rgba);
    target.depthTexture.dispose();
    target.dispose();
    return exposureOf(rgba);
  }

  // One frame of the curved scene into `target` with the frame settings `frame` (prepare's).
  // Hyperbolic depth is reversed (EXT_clip_control, clip range [0, 1], depth cleared to 0,
  // GREATER), as curvify-view does: the standard form resolves distance only to
  // 2^-24 sinh^2 d / (sinh(n) e^n) (z-fighting from about 5 R with a small near plane).
  draw(scene, space, view, target, aspect, frame) {
    const r = this.renderer;
    const depth = r.state.buffers.depth;
    const wasReversed = depth.getReversed();
    const reversed = space.geometry === 'hyperbolic' && r.extensions.has('EXT_clip_control');
    space.prepare(view, aspect, { ...frame, reversed });
    this.camera.projectionMatrix.fromArray(
      (reversed ? K.perspectiveReversed : K.perspective)(
        space.geometry,
        view.yfov,
        aspect,
        view.near,
        view.far,
      ),
    );
    this.camera.projectionMatrixInverse.copy(this.camera.projectionMatrix).invert();
    // three.js reverses depth functions and the depth clear itself (its state's setReversed);
    // the flag keeps it from recomputing this camera's projection.
    depth.setReversed(reversed);
    this.camera._reversedDepth = reversed;

    const clearColor = new Color(),
      clearAlpha = r.getClearAlpha(),
      autoClear = r.autoClear;
    r.getClearColor(clearColor);
    const b = frame.background;
    // Premultiplied, like everything blending writes.
    r.setClearColor(
      new Color().setRGB(b[0] * b[3], b[1] * b[3], b[2] * b[3], LinearSRGBColorSpace),
      b[3],
    );
    r.autoClear = true;
    r.setRenderTarget(target);
    const background = scene.background;
    scene.background = null;
    r.render(scene, this.camera);
    scene.background = background;
    r.getContext().depthRange(0, 1);
    depth.setReversed(wasReversed);
    this.camera._reversedDepth = wasReversed;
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
