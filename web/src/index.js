// curvify-three: draw CURVIFY_curved_space glTF files (docs/format.md) with three.js.
// docs/web.md shows the use in a few lines; docs/engine.md explains the math.
export { CurvedSpacePlugin } from './plugin.js';
export { CurvedSpace, EXTENSION, FORMAT_VERSION } from './space.js';
export { CurvedRenderer, DEFAULT_SETTINGS } from './renderer.js';
export { CurvedFlyControls } from './controls.js';
export { chooseView, defaultView, lookAtView, cameraView, orbitView } from './view.js';
export * as curvedMath from './math.js';
