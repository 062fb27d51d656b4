// Flying through curved space (as curvify-view --window): W/S/A/D/Q/E move, Shift is faster,
// dragging looks around. Every move is an isometry in the camera's own frame,
// C <- C * T(exp(v)) to fly and C <- C * Rot(q) to look, i.e. parallel transport along the
// geodesic, composed in double and re-orthonormalized: flying far from the origin never loses
// precision, because the GPU only ever sees camera-relative matrices.
import * as K from './math.js';

const KEYS = {
  KeyW: [2, -1],
  KeyS: [2, 1],
  KeyA: [0, -1],
  KeyD: [0, 1],
  KeyQ: [1, -1],
  KeyE: [1, 1],
};

export class CurvedFlyControls {
  // view: { worldFromCamera, yfov, ... } (view.js), changed in place; speed: curved units a second.
  constructor(space, view, element, { speed = 0.6 } = {}) {
    this.space = space;
    this.view = view;
    this.element = element;
    this.speed = speed;
    this.held = new Set();
    this.drag = null;
    this.look = [0, 0]; // pixels dragged since the last update
    this.onKeyDown = (e) => {
      if (e.code in KEYS || e.code.startsWith('Shift')) this.held.add(e.code);
    };
    this.onKeyUp = (e) => this.held.delete(e.code);
    this.onBlur = () => this.held.clear();
    this.onPointerDown = (e) => {
      this.drag = [e.clientX, e.clientY];
      element.setPointerCapture?.(e.pointerId);
    };
    this.onPointerMove = (e) => {
      if (!this.drag) return;
      this.look[0] += e.clientX - this.drag[0];
      this.look[1] += e.clientY - this.drag[1];
      this.drag = [e.clientX, e.clientY];
    };
    this.onPointerUp = () => (this.drag = null);
    window.addEventListener('keydown', this.onKeyDown);
    window.addEventListener('keyup', this.onKeyUp);
    window.addEventListener('blur', this.onBlur);
    element.addEventListener('pointerdown', this.onPointerDown);
    element.addEventListener('pointermove', this.onPointerMove);
    element.addEventListener('pointerup', this.onPointerUp);
  }

  get moving() {
    return [...this.held].some((k) => k in KEYS) || this.look[0] !== 0 || this.look[1] !== 0;
  }

  // Applies the keys held for dt seconds and the drag since the last call; true when it moved.
  update(dt) {
    if (!this.moving) return false;
    const g = this.space.geometry;
    let C = this.view.worldFromCamera;
    const step =
      this.speed * dt * (this.held.has('ShiftLeft') || this.held.has('ShiftRight') ? 4 : 1);
    const move = [0, 0, 0];
    for (const key of this.held) if (key in KEYS) move[KEYS[key][0]] += KEYS[key][1] * step;
    if (move.some((x) => x !== 0)) C = K.multiply(C, K.translation(g, K.expMap(g, move)));
    if (this.look[0] !== 0 || this.look[1] !== 0) {
      const k = this.view.yfov / Math.max(this.element.clientHeight, 1);
      C = K.multiply(
        C,
        K.multiply(
          K.axisAngle([0, 1, 0], -this.look[0] * k),
          K.axisAngle([1, 0, 0], -this.look[1] * k),
        ),
      );
      this.look = [0, 0];
    }
    this.view.worldFromCamera = K.reorthonormalize(g, C);
    return true;
  }

  dispose() {
    window.removeEventListener('keydown', this.onKeyDown);
    window.removeEventListener('keyup', this.onKeyUp);
    window.removeEventListener('blur', this.onBlur);
    this.element.removeEventListener('pointerdown', this.onPointerDown);
    this.element.removeEventListener('pointermove', this.onPointerMove);
    this.element.removeEventListener('pointerup', this.onPointerUp);
  }
}
