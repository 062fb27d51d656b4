// Curved-space math in double (JavaScript numbers), a port of curvify's kernel
// (lib/kernel/src: manifold.cpp, isometry.cpp, camera.cpp) with the conventions of
// docs/format.md: column vectors, metric <u, v> = u^T J v with J = diag(1, 1, 1, L),
// L = +1 elliptic and spherical, -1 hyperbolic, 0 Euclidean; points (x, y, z, w) with
// <p, p> = L (Euclidean w = 1); 4x4 matrices as 16 numbers in column-major order, m[col * 4 + row].
// Everything here stays in double: only the camera-relative products reach the GPU (as float).

export const GEOMETRIES = ['euclidean', 'elliptic', 'spherical', 'hyperbolic'];

export function curvatureSign(g) {
  if (g === 'hyperbolic') return -1;
  if (g === 'euclidean') return 0;
  return 1;
}

export const isCompact = (g) => g === 'elliptic' || g === 'spherical';
const isCurved = (g) => g !== 'euclidean';

// ---- 4-vectors and matrices ---------------------------------------------------------------

export const origin = () => [0, 0, 0, 1];
export const dot4 = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
export const mdot = (g, a, b) =>
  a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + curvatureSign(g) * a[3] * b[3];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s, a[3] * s];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]];
const length3 = (v) => Math.hypot(v[0], v[1], v[2]);

export function identity() {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

export function fromArray(a) {
  if (!Array.isArray(a) || a.length !== 16 || !a.every((x) => typeof x === 'number' && isFinite(x)))
    return null;
  return Float64Array.from(a);
}

export function multiply(a, b) {
  const out = new Float64Array(16);
  for (let col = 0; col < 4; ++col)
    for (let row = 0; row < 4; ++row) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[k * 4 + row] * b[col * 4 + k];
      out[col * 4 + row] = s;
    }
  return out;
}

export function apply(m, v) {
  const out = [0, 0, 0, 0];
  for (let row = 0; row < 4; ++row)
    out[row] = m[row] * v[0] + m[4 + row] * v[1] + m[8 + row] * v[2] + m[12 + row] * v[3];
  return out;
}

export function column(m, col) {
  return [m[col * 4], m[col * 4 + 1], m[col * 4 + 2], m[col * 4 + 3]];
}

// An isometry's inverse: J M^T J (curved), the rigid affine inverse (Euclidean).
export function inverse(g, m) {
  const r = new Float64Array(16);
  if (!isCurved(g)) {
    for (let row = 0; row < 3; ++row) {
      let t = 0;
      for (let col = 0; col < 3; ++col) {
        r[col * 4 + row] = m[row * 4 + col];
        t -= m[row * 4 + col] * m[12 + col];
      }
      r[12 + row] = t;
    }
    r[15] = 1;
    return r;
  }
  const J = [1, 1, 1, curvatureSign(g)];
  for (let row = 0; row < 4; ++row)
    for (let col = 0; col < 4; ++col) r[col * 4 + row] = J[row] * m[row * 4 + col] * J[col];
  return r;
}

// ---- points, tangents, the exponential map --------------------------------------------------

// Eq. 36: back onto the geometry (hyperbolic: the upper sheet).
export function projectToGeometry(g, p) {
  if (g === 'euclidean')
    return p[3] === 0 ? [p[0], p[1], p[2], 1] : [p[0] / p[3], p[1] / p[3], p[2] / p[3], 1];
  if (isCompact(g)) {
    const n = Math.sqrt(dot4(p, p));
    return n === 0 ? origin() : scale(p, 1 / n);
  }
  let v = p[3] < 0 ? [-p[0], -p[1], -p[2]] : [p[0], p[1], p[2]];
  const w = Math.abs(p[3]);
  const r2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const k = (w - Math.sqrt(r2)) * (w + Math.sqrt(r2));
  const noise = 8 * Number.EPSILON * (w * w + r2);
  if (k > 0 && Math.abs(k - 1) > noise) v = v.map((x) => x / Math.sqrt(k));
  return [v[0], v[1], v[2], Math.sqrt(1 + v[0] * v[0] + v[1] * v[1] + v[2] * v[2])];
}

export function projectToTangent(g, p, v) {
  if (!isCurved(g)) return [v[0], v[1], v[2], 0];
  return sub(v, scale(p, curvatureSign(g) * mdot(g, p, v)));
}

export function normalized(g, v) {
  const n2 = mdot(g, v, v);
  return n2 > 0 ? scale(v, 1 / Math.sqrt(n2)) : [0, 0, 0, 0];
}

const SERIES_LIMIT = 1e-3;
const sinc = (x) =>
  Math.abs(x) < SERIES_LIMIT ? 1 - ((x * x) / 6) * (1 - (x * x) / 20) : Math.sin(x) / x;
const sinhc = (x) =>
  Math.abs(x) < SERIES_LIMIT ? 1 + ((x * x) / 6) * (1 + (x * x) / 20) : Math.sinh(x) / x;

// exp(X) = (S X, C) and T(exp X)'s block coefficient K = S^2 / (1 + C), from the half angle
// (kernel internal.h, ExpCoefficients): accurate for every |X|, no 0/0 at the antipode.
function expCoefficients(g, d2) {
  const h = 0.5 * Math.sqrt(d2);
  if (isCompact(g)) {
    const sh = Math.sin(h),
      ch = Math.cos(h),
      sc = sinc(h);
    return { S: sc * ch, C: 1 - 2 * sh * sh, K: 0.5 * sc * sc };
  }
  if (g === 'hyperbolic') {
    const em = Math.expm1(h),
      inv = 1 / (1 + em);
    const sh = 0.5 * (em + em * inv),
      ch = 0.5 * (1 + em + inv),
      sc = h < SERIES_LIMIT ? sinhc(h) : sh / h;
    return { S: sc * ch, C: 1 + 2 * sh * sh, K: 0.5 * sc * sc };
  }
  return { S: 1, C: 1, K: 0.5 };
}

// The exponential map at the origin, X in curved units.
export function expMap(g, X) {
  if (!isCurved(g)) return [X[0], X[1], X[2], 1];
  const e = expCoefficients(g, X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
  return [X[0] * e.S, X[1] * e.S, X[2] * e.S, e.C];
}

export function logMap(g, p) {
  const v = [p[0], p[1], p[2]];
  if (!isCurved(g)) return v.map((x) => x / p[3]);
  const s = length3(v);
  if (s === 0) return isCompact(g) && p[3] < 0 ? [Math.PI, 0, 0] : [0, 0, 0];
  const d = isCompact(g) ? Math.atan2(s, p[3]) : Math.asinh(s);
  return v.map((x) => x * (d / s));
}

export function distance(g, p, q) {
  if (g === 'euclidean') return Math.hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
  const dm = sub(p, q);
  if (isCompact(g)) {
    const dp = add(p, q);
    const a = Math.sqrt(dot4(dm, dm)),
      b = Math.sqrt(dot4(dp, dp));
    // Elliptic: antipodes are one point, the shorter of the two arcs.
    return g === 'elliptic' ? 2 * Math.atan2(Math.min(a, b), Math.max(a, b)) : 2 * Math.atan2(a, b);
  }
  const chord2 = mdot(g, dm, dm);
  if (chord2 < 4) return 2 * Math.asinh(0.5 * Math.sqrt(Math.max(0, chord2)));
  return Math.acosh(Math.max(1, -mdot(g, p, q)));
}

// Eq. 31 corrected (erratum 1): the tangent at `from` toward `to`, metric length sin d, sinh d, d.
// Elliptic: toward the nearer representative of `to`.
export function direction(g, from, to) {
  if (!isCurved(g)) return [to[0] - from[0], to[1] - from[1], to[2] - from[2], 0];
  const q = g === 'elliptic' && dot4(from, to) < 0 ? scale(to, -1) : to;
  return sub(q, scale(from, curvatureSign(g) * mdot(g, from, q)));
}

// sin^2 d, sinh^2 d, d^2 (erratum 4).
export function attenuation(g, from, to) {
  const d = direction(g, from, to);
  return mdot(g, d, d);
}

export function expAt(g, p, v) {
  if (!isCurved(g)) return [p[0] + v[0], p[1] + v[1], p[2] + v[2], p[3]];
  const d = Math.sqrt(Math.max(0, mdot(g, v, v)));
  const L = curvatureSign(g);
  const c = L > 0 ? Math.cos(d) : Math.cosh(d);
  return add(scale(p, c), scale(v, L > 0 ? sinc(d) : sinhc(d)));
}

// ---- isometries -----------------------------------------------------------------------------

// T(q)'s 3x3 block is I - f u u^T (format.md section 1); for q beyond the equator of S^3 the
// form f = 1 - qw, u = qv / |qv| keeps its digits (kernel isometry.cpp).
function translationBlock(L, qv, qw) {
  if (L > 0 && qw < 0) {
    const s = length3(qv);
    if (s === 0) return { u: [1, 0, 0], f: 1 - qw };
    return { u: qv.map((x) => x / s), f: 1 - qw };
  }
  return { u: qv, f: L / (1 + qw) };
}

function translationFromBlock(L, b, qv, qw) {
  const m = new Float64Array(16);
  for (let col = 0; col < 3; ++col) {
    for (let row = 0; row < 3; ++row)
      m[col * 4 + row] = (row === col ? 1 : 0) - b.f * b.u[row] * b.u[col];
    m[col * 4 + 3] = -L * qv[col];
    m[12 + col] = qv[col];
  }
  m[15] = qw;
  return m;
}

// The translation taking the origin to the point q.
export function translation(g, q) {
  const L = curvatureSign(g);
  const qv = [q[0], q[1], q[2]];
  return translationFromBlock(L, translationBlock(L, qv, q[3]), qv, q[3]);
}

// The rotation by quaternion r = [x, y, z, w] (need not be unit).
export function rotation(r) {
  const [x, y, z, w] = r;
  const n = x * x + y * y + z * z + w * w;
  const m = identity();
  if (n === 0) return m;
  const s = 2 / n;
  m[0] = 1 - s * (y * y + z * z);
  m[4] = s * (x * y - z * w);
  m[8] = s * (x * z + y * w);
  m[1] = s * (x * y + z * w);
  m[5] = 1 - s * (x * x + z * z);
  m[9] = s * (y * z - x * w);
  m[2] = s * (x * z - y * w);
  m[6] = s * (y * z + x * w);
  m[10] = 1 - s * (x * x + y * y);
  return m;
}

export function axisAngle(axis, angle) {
  const s = Math.sin(angle / 2);
  return rotation([axis[0] * s, axis[1] * s, axis[2] * s, Math.cos(angle / 2)]);
}

// The object rule of docs/format.md section 5: T(exp(t / R)) Rot(r), t in source units.
export function nodeIsometry(g, t, r, radius) {
  const L = curvatureSign(g);
  const X = [t[0] / radius, t[1] / radius, t[2] / radius];
  let T;
  if (isCurved(g)) {
    const e = expCoefficients(g, X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
    T = translationFromBlock(
      L,
      { u: X, f: L * e.K },
      X.map((x) => x * e.S),
      e.C,
    );
  } else {
    T = translationFromBlock(0, { u: X, f: 0 }, X, 1);
  }
  return multiply(T, rotation(r));
}

// Eq. 30: the vector V at the origin carried to q by parallel transport, T(q) (V, 0).
export function transportFromOrigin(g, q, V) {
  const L = curvatureSign(g);
  const qv = [q[0], q[1], q[2]];
  const b = translationBlock(L, qv, q[3]);
  const k = b.f * (b.u[0] * V[0] + b.u[1] * V[1] + b.u[2] * V[2]);
  return [
    V[0] - b.u[0] * k,
    V[1] - b.u[1] * k,
    V[2] - b.u[2] * k,
    -L * (qv[0] * V[0] + qv[1] * V[1] + qv[2] * V[2]),
  ];
}

const det3 = (a0, a1, a2, b0, b1, b2, c0, c1, c2) =>
  a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);

// The plain 4D cross product: orthogonal (dot4) to a, b and c.
export function cross4(a, b, c) {
  return [
    det3(a[1], a[2], a[3], b[1], b[2], b[3], c[1], c[2], c[3]),
    -det3(a[0], a[2], a[3], b[0], b[2], b[3], c[0], c[2], c[3]),
    det3(a[0], a[1], a[3], b[0], b[1], b[3], c[0], c[1], c[3]),
    -det3(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]),
  ];
}

// A camera isometry at `eye` looking at `target`, columns right, up, back, eye (kernel look_at:
// metric Gram-Schmidt, each projection twice).
export function lookAt(g, eye, target, up) {
  const reject = (v, e) => sub(v, scale(e, mdot(g, v, e)));
  const norm = (v) => Math.sqrt(Math.max(0, mdot(g, v, v)));
  const dir = projectToTangent(g, eye, direction(g, eye, target));
  const back = scale(normalized(g, projectToTangent(g, eye, dir)), -1);
  let upUnit = [0, 0, 0, 0];
  for (const c of [up, [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 0]]) {
    const t = projectToTangent(g, eye, projectToTangent(g, eye, c));
    const before = norm(t);
    const o = projectToTangent(g, eye, reject(reject(t, back), back));
    if (before > 0 && norm(o) > 1e-6 * before) {
      upUnit = normalized(g, o);
      break;
    }
  }
  let right;
  if (isCurved(g)) {
    const m = cross4(upUnit, back, eye);
    right = normalized(g, [m[0], m[1], m[2], curvatureSign(g) * m[3]]);
  } else {
    const [a, b] = [upUnit, back];
    const r = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const l = length3(r);
    right = [r[0] / l, r[1] / l, r[2] / l, 0];
  }
  return Float64Array.from([...right, ...upUnit, ...back, ...eye]);
}

// The perspective for OpenGL clip space (Eq. 28 transposed; docs/engine.md): near and far are
// geodesic distances in curved units. Hyperbolic: sinh(n + f) / sinh(f - n) and
// sinh(f) / sinh(f - n) divided by e^f / 2 (the kernel's overflow-free form: sinh overflows
// past 710), with expm1 keeping f - n -> 0 exact.
export function perspective(g, fovy, aspect, n, f) {
  let a, b;
  if (g === 'hyperbolic') {
    const span = Math.expm1(-2 * (f - n));
    a = (-Math.exp(2 * n) * Math.expm1(-2 * (n + f))) / span;
    b = (-2 * Math.sinh(n) * Math.exp(n) * Math.expm1(-2 * f)) / span;
  } else if (isCompact(g)) {
    a = -Math.sin(n + f) / Math.sin(f - n);
    b = (-2 * Math.sin(n) * Math.sin(f)) / Math.sin(f - n);
  } else {
    a = -(n + f) / (f - n);
    b = (-2 * n * f) / (f - n);
  }
  return projection(fovy, aspect, a, b);
}

// The reversed perspective for the clip range [0, 1] (EXT_clip_control): near at depth 1, far
// at 0 (the kernel's perspective_reversed). With a float depth buffer, hyperbolic depth then
// falls like e^-2t toward far, where float keeps its relative precision.
export function perspectiveReversed(g, fovy, aspect, n, f) {
  let A, B;
  if (g === 'hyperbolic') {
    const span = Math.expm1(-2 * (f - n));
    B = (Math.sinh(n) * Math.exp(n) * Math.expm1(-2 * f)) / span;
    A = (-Math.sinh(n) * Math.exp(n) * (1 + Math.exp(-2 * f))) / span;
  } else if (isCompact(g)) {
    A = (Math.sin(n) * Math.cos(f)) / Math.sin(f - n);
    B = (Math.sin(n) * Math.sin(f)) / Math.sin(f - n);
  } else {
    A = n / (f - n);
    B = (n * f) / (f - n);
  }
  return projection(fovy, aspect, A, B);
}

function projection(fovy, aspect, a, b) {
  const sy = Math.tan(0.5 * fovy),
    sx = aspect * sy;
  const P = new Float64Array(16);
  P[0] = 1 / sx;
  P[5] = 1 / sy;
  P[10] = a;
  P[14] = b;
  P[11] = -1;
  return P;
}

// Keeps a camera frame an isometry to double precision after many small moves (as
// curvify-view's window does): the eye back on the geometry, the frame rebuilt from it.
export function reorthonormalize(g, C) {
  const eye = projectToGeometry(g, column(C, 3));
  const ahead = normalized(g, projectToTangent(g, eye, scale(column(C, 2), -1)));
  return lookAt(g, eye, expAt(g, eye, ahead), column(C, 1));
}
