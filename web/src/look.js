// How a picture looks, as curvify-view makes it (docs/viewer.md, "Light rig, exposure and tone
// mapping"; lib/render/src/look.cpp): the default light rig of a scene without lights, the auto
// exposure rule, and the ACES filmic curve (the shader's, here for tests).
import * as K from './math.js';

export const KEY_SPREAD = 0.8;
export const FILL_SPREAD = 0.6;
export const FILL_SHARE = 0.15;
export const METER_SIZE = 64;
export const METER_PERCENTILE = 0.95;
export const EXPOSURE_KEY = 1;

// The half-angle beta, at the subject, of the cap of the ball that fills the vertical field of
// view seen from distance f: s(r) = sin(yfov / 2) s(f), cos beta = t(r) / t(f).
function visibleCap(g, f, yfov) {
  const k = Math.sin(0.5 * yfov);
  let ratio;
  if (g === 'hyperbolic') ratio = Math.tanh(Math.asinh(k * Math.sinh(f))) / Math.tanh(f);
  else if (K.isCompact(g)) {
    if (f >= Math.PI / 2) return Math.PI / 2;
    ratio = Math.tan(Math.asin(k * Math.sin(f))) / Math.tan(f);
  } else ratio = k;
  return Math.acos(Math.min(Math.max(ratio, 0), 1));
}

// The default rig in curved world coordinates: a key light (upper left, irradiance 1 at the
// subject) and a fill (right, a little below, 0.15), each at the focus distance f from the
// subject S (f ahead of the eye), placed by isometries from the camera frame:
// C * T(exp(0, 0, -f)) * exp(f u), u at spread * beta from the view direction. Returns lights
// as CurvedSpace keeps them (position, direction, colour, intensity in source units).
export function defaultLights(space, view) {
  const g = space.geometry;
  const R = space.radius;
  const f = Math.max(view.focus, 1e-6);
  const beta = visibleCap(g, f, view.yfov);
  const atSubject = K.multiply(view.worldFromCamera, K.translation(g, K.expMap(g, [0, 0, -f])));
  const a = K.attenuation(g, K.origin(), K.expMap(g, [0, 0, f])) * R * R;
  const lights = [];
  for (const [spread, around, irradiance] of [
    [KEY_SPREAD, 120, 1],
    [FILL_SPREAD, -15, FILL_SHARE],
  ]) {
    const gamma = spread * beta,
      phi = (around * Math.PI) / 180;
    const u = [Math.sin(gamma) * Math.cos(phi), Math.sin(gamma) * Math.sin(phi), Math.cos(gamma)];
    lights.push({
      type: 'point',
      color: [1, 1, 1],
      intensity: irradiance * a,
      range: 0,
      position: K.apply(
        atSubject,
        K.expMap(
          g,
          u.map((x) => x * f),
        ),
      ),
      direction: K.apply(atSubject, [0, 0, -1, 0]),
    });
  }
  return lights;
}

// The exposure of a linear meter image (Float32Array RGBA): kExposureKey over the 95th
// percentile (nearest rank) of the luminance of the pixels at least half covered; 1 when none
// is, or the percentile is 0.
export function exposureOf(rgba) {
  const y = [];
  for (let i = 0; i < rgba.length; i += 4)
    if (rgba[i + 3] >= 0.5) y.push(0.2126 * rgba[i] + 0.7152 * rgba[i + 1] + 0.0722 * rgba[i + 2]);
  if (!y.length) return 1;
  y.sort((a, b) => a - b);
  const v = y[Math.ceil(METER_PERCENTILE * y.length) - 1];
  return v > 0 && isFinite(v) ? EXPOSURE_KEY / v : 1;
}

// The meter pass's size for a frame of width x height.
export function meterSize(width, height) {
  const s = Math.min(1, METER_SIZE / Math.max(width, height));
  return [Math.max(1, Math.round(width * s)), Math.max(1, Math.round(height * s))];
}

// ACES filmic (Stephen Hill's fit; three.js's ACESFilmicToneMapping with its 1 / 0.6): exposed
// linear colour to display-linear [0, 1].
export function acesFilmic(c) {
  const M_in = [
    [0.59719, 0.35458, 0.04823],
    [0.076, 0.90834, 0.01566],
    [0.0284, 0.13383, 0.83777],
  ];
  const M_out = [
    [1.60475, -0.53108, -0.07367],
    [-0.10208, 1.10813, -0.00605],
    [-0.00327, -0.07276, 1.07602],
  ];
  const v = M_in.map((r) => (r[0] * c[0] + r[1] * c[1] + r[2] * c[2]) / 0.6);
  const fit = v.map(
    (x) => (x * (x + 0.0245786) - 0.000090537) / (x * (0.983729 * x + 0.432951) + 0.238081),
  );
  return M_out.map((r) => Math.min(Math.max(r[0] * fit[0] + r[1] * fit[1] + r[2] * fit[2], 0), 1));
}
