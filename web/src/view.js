// Cameras in curved space, as curvify-view chooses them (lib/render/src/view.cpp and
// tools/curvify-view/source.cpp): a view is { worldFromCamera (an isometry, columns right, up,
// back, eye), yfov (radians), near, far, focus (curved units) }.
import * as K from './math.js';

// The distance at which a ball of radius r fills the half angle `half`.
function framingDistance(g, r, half) {
  const s = Math.sin(half);
  if (g === 'hyperbolic') return Math.asinh(Math.sinh(r) / s);
  if (K.isCompact(g))
    return Math.sin(r) / s >= 1 || r >= Math.PI / 2 ? Math.PI / 2 : Math.asin(Math.sin(r) / s);
  return r / s;
}

// Near and far planes for an eye at distance `dist` from a ball of radius r.
function fitDepth(g, dist, r, view) {
  const scale = Math.max(dist, r);
  view.focus = Math.max(dist, 1e-6);
  view.near = Math.max((dist - r) * 0.5, 1e-3 * scale);
  if (K.isCompact(g)) {
    view.near = Math.min(view.near, 0.1);
    view.far = Math.PI - view.near;
  } else {
    view.far = Math.max(dist + 2 * r, 1.01 * view.near);
    view.far = Math.min(view.far, 700); // sinh overflows past 710
  }
  return view;
}

// The field of view the framing view uses: yfov, or in elliptic and spherical space, where a
// ball of radius r never looks smaller than r (from the equator), the one that frames bounds too
// large for yfov, at most 120 degrees (curvify-view's framing_fov).
export const MAX_FRAMING_FOV = 2.0944;
export function framingFov(space, bounds, yfov, aspect) {
  if (!K.isCompact(space.geometry)) return yfov;
  const half = 0.5 * Math.min(yfov, 2 * Math.atan(Math.tan(0.5 * yfov) * aspect));
  const need = 1.02 * 1.05 * bounds.radius;
  if (need <= half) return yfov;
  const wide = aspect >= 1 ? need : Math.atan(Math.tan(need) / aspect);
  return Math.min(2 * wide, MAX_FRAMING_FOV);
}

// The framing view: from the front right and above the scene's centre (three faces of a box).
export function defaultView(space, bounds, yfov, aspect) {
  const g = space.geometry;
  const half = 0.5 * Math.min(yfov, 2 * Math.atan(Math.tan(0.5 * yfov) * aspect));
  const dist = framingDistance(g, bounds.radius * 1.05, half);
  const l = Math.hypot(0.5, 0.45, 1);
  const fromCenter = [0.5 / l, 0.45 / l, 1 / l];
  const out = K.transportFromOrigin(g, bounds.center, fromCenter).map((x) => x * dist);
  const eye = K.expAt(g, bounds.center, out);
  const up = K.transportFromOrigin(g, eye, [0, 1, 0]);
  return fitDepth(g, dist, bounds.radius, {
    worldFromCamera: K.lookAt(g, eye, bounds.center, up),
    yfov,
  });
}

// A camera of the file (its node's curved world matrix).
export function cameraView(space, camera, bounds) {
  const g = space.geometry;
  const view = { worldFromCamera: camera.worldFromCamera, yfov: camera.yfov };
  fitDepth(
    g,
    K.distance(g, K.column(camera.worldFromCamera, 3), bounds.center),
    bounds.radius,
    view,
  );
  if (camera.znear > 0) view.near = camera.znear / space.radius;
  if (camera.zfar > 0) view.far = camera.zfar / space.radius;
  // A near plane written for a Euclidean scale can lie past the equator of a small compact
  // space, where the projection has no far side left: at most pi / 4 there.
  if (K.isCompact(g)) view.near = Math.min(view.near, Math.PI / 4);
  if (K.isCompact(g)) view.far = Math.min(view.far, Math.PI - view.near);
  view.far = Math.max(view.far, 1.01 * view.near);
  return view;
}

// Eye, target and up in source coordinates, ported with the exponential map (curvify-view's
// --eye/--target/--up); elliptic: along the shorter of the two geodesics to the target.
export function lookAtView(space, eye, target, up, yfov, bounds) {
  const g = space.geometry;
  const R = space.radius;
  const e = K.expMap(
    g,
    eye.map((x) => x / R),
  );
  const t = K.expMap(
    g,
    target.map((x) => x / R),
  );
  const l = Math.hypot(up[0], up[1], up[2]);
  const u = l > 0 ? up.map((x) => x / l) : [0, 1, 0];
  const view = { worldFromCamera: K.lookAt(g, e, t, K.transportFromOrigin(g, e, u)), yfov };
  return fitDepth(g, K.distance(g, e, bounds.center), bounds.radius, view);
}

// curvify-view's choice: options.camera (index or name), else eye/target/up, else the framing;
// then options.near / options.far (source units), far clamped below pi - near in compact spaces.
export function chooseView(space, bounds, options, aspect) {
  const g = space.geometry;
  const yfov = ((options.fov ?? 45) * Math.PI) / 180;
  let view;
  if (options.camera !== undefined && options.camera !== '') {
    const want = String(options.camera);
    const isIndex = /^\d+$/.test(want);
    const found = space.cameras.find((c) =>
      isIndex ? c.camera === Number(want) : c.name === want,
    );
    if (!found) {
      const names = space.cameras
        .map((c) => `${c.camera}${c.name ? ` '${c.name}'` : ''}`)
        .join(', ');
      throw new Error(
        `no camera ${isIndex ? want : `'${want}'`} (the file has ${space.cameras.length} placed: ${names || 'none'})`,
      );
    }
    view = cameraView(space, found, bounds);
    if (options.fov !== undefined) view.yfov = yfov;
  } else if (options.eye) {
    view = lookAtView(space, options.eye, options.target, options.up || [0, 1, 0], yfov, bounds);
  } else {
    // Without fov, compact spaces widen the view to frame the scene.
    const fov = options.fov !== undefined ? yfov : framingFov(space, bounds, yfov, aspect);
    view = defaultView(space, bounds, fov, aspect);
  }
  const R = space.radius;
  if (options.near !== undefined) view.near = options.near / R;
  if (options.far !== undefined) view.far = options.far / R;
  if (K.isCompact(g) && view.near >= Math.PI / 2)
    throw new Error(`near must be below pi/2 curvature radii in ${g} space`);
  if (K.isCompact(g)) view.far = Math.min(view.far, Math.PI - view.near);
  if (view.far <= view.near) throw new Error('the far plane must lie beyond the near plane');
  return view;
}

// The rotation about the vertical axis through `center` (curvify-view's orbit): T(c) Rot_y T(c)^-1.
export function orbitView(space, start, center, angle) {
  const g = space.geometry;
  const toCenter = K.translation(g, center);
  const turn = K.multiply(
    K.multiply(toCenter, K.axisAngle([0, 1, 0], angle)),
    K.inverse(g, toCenter),
  );
  return { ...start, worldFromCamera: K.multiply(turn, start.worldFromCamera) };
}
